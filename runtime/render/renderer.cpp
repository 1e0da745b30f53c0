#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "geom/dicer.h"
#include "globals.h"
#include "layout.h"
#include "prelude_sources.h"
#include "shade/kernel_runner.h"
#include "shade/shader_library.h"

namespace slvk {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

constexpr uint32_t kBatchGrids = 1024;
constexpr uint32_t kGridPoints = slc::kGridMaxPoints;

using slc::ShadePush;
struct HidePush {
  float toRaster[16];
  uint32_t stride, gridWords, gridCount, width, height, sx, sy, seed;
  float near;
};
struct FilterPush {
  uint32_t width, height, sx, sy, seed, filter;
  float xwidth, ywidth;
};

std::vector<uint32_t> compileGlsl(const std::string& glsl, const std::string& what) {
  std::vector<uint32_t> spv;
  std::string log;
  if (!slc::glslToSpirv(glsl, spv, log))
    throw std::runtime_error("internal: " + what + " kernel does not compile:\n" + log);
  return spv;
}

void putMatrix(std::vector<uint32_t>& w, uint32_t at, const glm::mat4& m) {
  if (w.size() < at + 16) w.resize(at + 16, 0u);
  std::memcpy(&w[at], &m[0][0], 64);
}

// Camera -> screen and screen -> raster for the options.
void cameraMatrices(const Options& o, glm::mat4& toScreen, glm::mat4& toRaster) {
  float frame = static_cast<float>(o.xres) * o.pixelAspect / static_cast<float>(o.yres);
  float l, r, b, t;
  if (o.screenWindowSet) {
    l = o.screen[0], r = o.screen[1], b = o.screen[2], t = o.screen[3];
  } else if (frame >= 1) {
    l = -frame, r = frame, b = -1, t = 1;
  } else {
    l = -1, r = 1, b = -1 / frame, t = 1 / frame;
  }
  toScreen = glm::mat4(1.f);
  if (o.perspective) {
    float f = 1.f / std::tan(glm::radians(o.fov) * 0.5f);
    // Screen (x, y) = f * (x, y) / z; w = z. Depth (z) is kept in raster .z by the hider.
    toScreen = glm::mat4(0.f);
    toScreen[0][0] = f;
    toScreen[1][1] = f;
    toScreen[2][2] = 1.f;
    toScreen[2][3] = 1.f;
  }
  glm::mat4 sr(1.f);
  sr[0][0] = static_cast<float>(o.xres) / (r - l);
  sr[3][0] = -l * sr[0][0];
  sr[1][1] = -static_cast<float>(o.yres) / (t - b);
  sr[3][1] = t * static_cast<float>(o.yres) / (t - b);
  toRaster = sr * toScreen;
}

}  // namespace

struct Renderer::Kernel {
  std::unique_ptr<vk::ComputePipeline> pipeline;
  std::vector<slc::PrintSite> prints;
  uint32_t id = 0;  // tags its printf records
};

Renderer::Renderer(vk::Context& ctx, ShaderLibrary& shaders)
    : ctx_(ctx), shaders_(shaders), instances_(ctx, shaders.strings()), prints_(ctx) {
  printOutput = [](const std::string& text) {
    std::fputs(text.c_str(), stdout);
    std::fflush(stdout);
  };
}
Renderer::~Renderer() = default;

Renderer::Kernel& Renderer::kernel(const slc::CompiledShader& surface,
                                   const std::vector<const slc::CompiledShader*>& lights) {
  // Pipelines are specialised by the surface, the ordered light shaders and what the
  // grids let the kernel assume, so new instances and parameter values never need a
  // new kernel. Primitives have no primitive variables yet: Cs and Os are uniform
  // and the diced N is the geometric normal.
  slc::KernelVariant variant;
  variant.uniformColors = true;
  variant.ngIsN = true;
  std::string key = std::to_string(reinterpret_cast<uintptr_t>(&surface)) + ":" +
                    std::to_string(variant.uniformColors) + std::to_string(variant.ngIsN);
  for (auto* l : lights) key += "," + std::to_string(reinterpret_cast<uintptr_t>(l));
  ++stats_.kernelProbes;
  auto it = kernels_.find(key);
  if (it != kernels_.end()) return *it->second;
  auto t0 = Clock::now();
  slc::KernelSource src = slc::emitKernel(surface, lights, shaders_.strings(), variant);
  auto k = std::make_unique<Kernel>();
  k->pipeline = std::make_unique<vk::ComputePipeline>(ctx_, compileGlsl(src.glsl, surface.name), 4,
                                                      sizeof(ShadePush));
  k->prints = src.prints;
  k->id = static_cast<uint32_t>(kernels_.size());
  stats_.compileSeconds += since(t0);
  ++stats_.kernelsBuilt;
  return *(kernels_[key] = std::move(k));
}

vk::ComputePipeline& Renderer::utilityPipeline(int which) {
  if (which == 0) {
    if (!hide_)
      hide_ = std::make_unique<vk::ComputePipeline>(
          ctx_, compileGlsl(slc::prelude::hideKernel(), "hider"), 3, sizeof(HidePush));
    return *hide_;
  }
  if (!filter_)
    filter_ = std::make_unique<vk::ComputePipeline>(
        ctx_, compileGlsl(slc::prelude::filterKernel(), "filter"), 2, sizeof(FilterPush));
  return *filter_;
}

// The imager runs over the filtered pixels as grids of 256: P is the pixel centre in
// raster space, Ci the colour, Oi and alpha the coverage.
void Renderer::applyImager(const Instance& imager, RenderedImage& img) {
  uint32_t n = static_cast<uint32_t>(img.width * img.height);
  uint32_t grids = (n + kGridPoints - 1) / kGridPoints;
  KernelRunner k(ctx_, shaders_.strings(), *imager.shader, {}, grids, false);
  k.setInstances(imager.params, {});
  auto planeOf = [](slc::Global g) { return slc::globalInfo(g).plane; };
  using G = slc::Global;
  for (uint32_t i = 0; i < n; ++i) {
    const float* px = &img.rgba[static_cast<size_t>(i) * 4];
    k.plane(planeOf(G::P))[i] = static_cast<float>(i % static_cast<uint32_t>(img.width)) + 0.5f;
    k.plane(planeOf(G::P) + 1)[i] = static_cast<float>(i / static_cast<uint32_t>(img.width)) + 0.5f;
    for (int c = 0; c < 3; ++c) {
      k.plane(planeOf(G::Ci) + c)[i] = px[c];
      k.plane(planeOf(G::Oi) + c)[i] = px[3];
    }
    k.plane(planeOf(G::alpha))[i] = px[3];
  }
  k.run();
  bool writesAlpha = imager.shader->globalsWritten & slc::globalBit(G::alpha);
  for (uint32_t i = 0; i < n; ++i) {
    float* px = &img.rgba[static_cast<size_t>(i) * 4];
    for (int c = 0; c < 3; ++c) px[c] = k.plane(planeOf(G::Ci) + c)[i];
    if (writesAlpha) px[3] = k.plane(planeOf(G::alpha))[i];
  }
  if (!k.printed().empty()) printOutput(k.printed());
}

RenderedImage Renderer::render(const Scene& scene, const std::string& outputPath) {
  auto tStart = Clock::now();
  stats_ = {};
  messages.clear();
  const Options& opt = scene.options;
  glm::mat4 toScreen, toRaster;
  cameraMatrices(opt, toScreen, toRaster);
  geom::View view;
  view.toRaster = toRaster;
  view.near = opt.near;
  view.far = opt.far;
  view.width = opt.xres;
  view.height = opt.yres;

  // The parameter buffer: the frame record, then object and instance records.
  std::vector<uint32_t> words(slc::layout::kCoordSysCount + 1, 0u);
  glm::mat4 w2c = scene.worldToCamera();
  glm::mat4 ndc(1.f);  // raster -> NDC
  ndc[0][0] = 1.f / static_cast<float>(opt.xres);
  ndc[1][1] = 1.f / static_cast<float>(opt.yres);
  putMatrix(words, slc::layout::kWorldToCurrent, w2c);
  putMatrix(words, slc::layout::kCurrentToWorld, glm::inverse(w2c));
  putMatrix(words, slc::layout::kCurrentToScreen, toScreen);
  putMatrix(words, slc::layout::kScreenToCurrent, glm::inverse(toScreen));
  putMatrix(words, slc::layout::kCurrentToRaster, toRaster);
  putMatrix(words, slc::layout::kRasterToCurrent, glm::inverse(toRaster));
  putMatrix(words, slc::layout::kCurrentToNdc, ndc * toRaster);
  putMatrix(words, slc::layout::kNdcToCurrent, glm::inverse(ndc * toRaster));
  std::memcpy(&words[slc::layout::kNear], &opt.near, 4);
  std::memcpy(&words[slc::layout::kFar], &opt.far, 4);
  words[slc::layout::kPerspective] = opt.perspective ? 1u : 0u;
  const auto& systems = scene.coordinateSystems();
  words[slc::layout::kCoordSysCount] = static_cast<uint32_t>(systems.size());
  for (const auto& [name, m] : systems) {
    uint32_t at = static_cast<uint32_t>(words.size());
    words.push_back(shaders_.strings().intern(name));
    putMatrix(words, at + 1, m);
    putMatrix(words, at + 17, glm::inverse(m));
  }
  std::map<const Instance*, uint32_t> instanceBase;
  auto placeInstance = [&](const Instance* inst) {
    auto it = instanceBase.find(inst);
    if (it != instanceBase.end()) return it->second;
    uint32_t base = static_cast<uint32_t>(words.size());
    words.insert(words.end(), inst->record.begin(), inst->record.end());
    return instanceBase[inst] = base;
  };

  // Group primitives by kernel: (surface shader, light shaders in handle order).
  std::string err;
  auto fallback = shaders_.find("defaultsurface", err);
  if (!fallback) throw std::runtime_error("the default surface shader is missing: " + err);
  auto defaultInst = std::make_shared<Instance>();
  defaultInst->shader = fallback;
  defaultInst->record.assign(fallback->recordWords, 0u);
  putMatrix(defaultInst->record, 0, glm::mat4(1.f));
  putMatrix(defaultInst->record, 16, glm::mat4(1.f));
  struct Job {
    const Primitive* prim;
    const Instance* surface;
    const Instance* displacement;  // may be null
    const Instance* atmosphere;    // may be null
    std::vector<const Instance*> lights;
    uint32_t objectBase;
  };
  std::map<std::string, std::vector<Job>> groups;
  size_t maxLights = 0;
  for (const auto& p : scene.primitives()) {
    Job j;
    j.prim = &p;
    j.surface = p.attrs->surface ? p.attrs->surface.get() : defaultInst.get();
    j.displacement = p.attrs->displacement.get();
    j.atmosphere = p.attrs->atmosphere.get();
    std::string key = std::to_string(reinterpret_cast<uintptr_t>(j.surface->shader.get()));
    if (j.displacement)
      key += "/d" + std::to_string(reinterpret_cast<uintptr_t>(j.displacement->shader.get()));
    if (j.atmosphere)
      key += "/a" + std::to_string(reinterpret_cast<uintptr_t>(j.atmosphere->shader.get()));
    // Lights are compiled into the kernel only when the surface looks at them.
    if (j.surface->shader->usesIlluminance || j.surface->shader->usesAmbient) {
      for (int h : p.attrs->lightsOn) {
        const Instance* li = scene.lights()[static_cast<size_t>(h)].instance.get();
        if (!li) continue;
        j.lights.push_back(li);
        key += "," + std::to_string(reinterpret_cast<uintptr_t>(li->shader.get()));
      }
    }
    maxLights = std::max(maxLights, j.lights.size());
    j.objectBase = static_cast<uint32_t>(words.size());
    putMatrix(words, j.objectBase, p.objectToCamera);
    putMatrix(words, j.objectBase + 16, glm::inverse(p.objectToCamera));
    words.resize(j.objectBase + slc::layout::kObjectRecordWords, 0u);
    std::memcpy(&words[j.objectBase + slc::layout::kObjectCs], &p.attrs->color[0], 12);
    std::memcpy(&words[j.objectBase + slc::layout::kObjectOs], &p.attrs->opacity[0], 12);
    placeInstance(j.surface);
    if (j.displacement) placeInstance(j.displacement);
    if (j.atmosphere) placeInstance(j.atmosphere);
    for (auto* l : j.lights) placeInstance(l);
    groups[key].push_back(std::move(j));
  }

  uint32_t gridWords =
      slc::kGridRecordHeader + static_cast<uint32_t>(std::max<size_t>(maxLights, 1));
  uint32_t stride = kBatchGrids * kGridPoints;
  int planes = slc::globalPlaneCount();
  vk::Buffer paramBuf(ctx_, std::max<size_t>(words.size(), 1) * 4);
  std::memcpy(paramBuf.data(), words.data(), words.size() * 4);
  {
    // Elaborate the instances: defaults that were not given, once per instance.
    auto t0 = Clock::now();
    std::vector<std::pair<const slc::CompiledShader*, uint32_t>> todo;
    for (auto& [inst, base] : instanceBase) todo.emplace_back(inst->shader.get(), base);
    instances_.run(paramBuf, todo);
    stats_.elaborateSeconds = since(t0);
    stats_.instancesElaborated = static_cast<int>(todo.size());
  }
  vk::Buffer gridBuf(ctx_, static_cast<VkDeviceSize>(kBatchGrids) * gridWords * 4);
  vk::Buffer varBuf(ctx_, static_cast<VkDeviceSize>(planes) * stride * 4);
  uint32_t spp = static_cast<uint32_t>(opt.samplesX * opt.samplesY);
  VkDeviceSize sampleBytes = static_cast<VkDeviceSize>(opt.xres) * opt.yres * spp * 8;
  vk::Buffer sampleBuf(ctx_, sampleBytes);
  vk::Buffer pixelBuf(ctx_, static_cast<VkDeviceSize>(opt.xres) * opt.yres * 16);
  ctx_.run([&](VkCommandBuffer cmd) {
    vkCmdFillBuffer(cmd, sampleBuf.handle(), 0, VK_WHOLE_SIZE, 0xFFFFFFFFu);
  });

  vk::ComputePipeline& hide = utilityPipeline(0);
  uint32_t* grid = gridBuf.as<uint32_t>();
  float* var = varBuf.as<float>();
  // A run of grids shaded by one dispatch: same kernel and same instances; displaced
  // first when the primitive has a displacement shader.
  struct Stage {  // a shader run on the same grids with its own instance record
    vk::ComputePipeline* pipeline = nullptr;
    uint32_t base = 0;
    bool operator!=(const Stage& o) const { return pipeline != o.pipeline || base != o.base; }
  };
  struct Range {
    vk::ComputePipeline* pipeline;
    ShadePush push;
    Stage displace, atmos;
  };
  std::vector<Range> ranges;
  uint32_t used = 0;
  auto flush = [&] {
    if (used == 0) return;
    auto t0 = Clock::now();
    ctx_.run([&](VkCommandBuffer cmd) {
      // Every range's displacement, then surfaces, then atmospheres (Ci, Oi before the
      // hider); a barrier after each stage that ran.
      auto runStage = [&](Stage Range::*stage) {
        bool ran = false;
        for (const Range& r : ranges) {
          const Stage& st = r.*stage;
          if (!st.pipeline) continue;
          ShadePush sp = r.push;
          sp.surfaceBase = st.base;
          st.pipeline->dispatch(cmd, {&gridBuf, &paramBuf, &varBuf, &prints_.buffer()}, &sp,
                                sp.gridCount);
          ran = true;
        }
        if (ran) vk::Context::computeBarrier(cmd);
      };
      runStage(&Range::displace);
      for (const Range& r : ranges)
        r.pipeline->dispatch(cmd, {&gridBuf, &paramBuf, &varBuf, &prints_.buffer()}, &r.push,
                             r.push.gridCount);
      vk::Context::computeBarrier(cmd);
      runStage(&Range::atmos);
      HidePush hp{};
      std::memcpy(hp.toRaster, &toRaster[0][0], 64);
      hp.stride = stride;
      hp.gridWords = gridWords;
      hp.gridCount = used;
      hp.width = static_cast<uint32_t>(opt.xres);
      hp.height = static_cast<uint32_t>(opt.yres);
      hp.sx = static_cast<uint32_t>(opt.samplesX);
      hp.sy = static_cast<uint32_t>(opt.samplesY);
      hp.seed = 0x5eed;
      hp.near = opt.near;
      hide.dispatch(cmd, {&gridBuf, &varBuf, &sampleBuf}, &hp, used);
    });
    for (const Range& r : ranges) {
      r.pipeline->resetDescriptors();
      for (const Stage* st : {&r.displace, &r.atmos})
        if (st->pipeline) st->pipeline->resetDescriptors();
    }
    hide.resetDescriptors();
    stats_.shadeSeconds += since(t0);
    ranges.clear();
    // printf output of this batch, in point order.
    std::vector<const std::vector<slc::PrintSite>*> sites(kernels_.size(), nullptr);
    for (const auto& [key, k] : kernels_) sites[k->id] = &k->prints;
    std::string text = prints_.flush(sites, shaders_.strings());
    if (!text.empty()) printOutput(text);
    used = 0;
  };

  std::vector<geom::GridSpec> specs;
  size_t primsDone = 0, primsTotal = std::max<size_t>(scene.primitives().size(), 1);
  for (auto& [key, jobs] : groups) {
    const slc::CompiledShader& surf = *jobs.front().surface->shader;
    std::vector<const slc::CompiledShader*> lightShaders;
    for (auto* l : jobs.front().lights) lightShaders.push_back(l->shader.get());
    Kernel& kern = kernel(surf, lightShaders);
    vk::ComputePipeline* pipe = kern.pipeline.get();
    const Instance* disp = jobs.front().displacement;
    vk::ComputePipeline* displacePipe = disp ? kernel(*disp->shader, {}).pipeline.get() : nullptr;
    const Instance* atm = jobs.front().atmosphere;
    vk::ComputePipeline* atmosPipe = atm ? kernel(*atm->shader, {}).pipeline.get() : nullptr;
    for (const Job& j : jobs) {
      if (progress && (++primsDone % 16 == 0 || primsDone == primsTotal))
        progress(static_cast<double>(primsDone) / static_cast<double>(primsTotal));
      auto t0 = Clock::now();
      const geom::Surface& s = *j.prim->surface;
      if (geom::culled(s.bound(), j.prim->objectToCamera, view, 2.f * opt.filterWidth[0])) continue;
      specs.clear();
      geom::split(s, j.prim->objectToCamera, view, j.prim->attrs->shadingRate,
                  static_cast<int>(kGridPoints), specs);
      ShadePush push{};
      push.stride = stride;
      push.gridWords = gridWords;
      push.surfaceBase = instanceBase[j.surface];
      push.objectBase = j.objectBase;
      push.lightCount = static_cast<uint32_t>(j.lights.size());
      push.kernelId = kern.id;
      for (size_t l = 0; l < j.lights.size() && l < static_cast<size_t>(slc::kPushLights); ++l)
        push.lightBase[l] = instanceBase[j.lights[l]];
      geom::DiceAttributes da;
      da.Cs = j.prim->attrs->color;
      da.Os = j.prim->attrs->opacity;
      da.flipNormals = j.prim->attrs->flipOrientation;
      da.colorPlanes = false;  // the kernels read the uniform Cs and Os from the object record
      da.ngPlane = false;      // and Ng from N
      for (const auto& g : specs) {
        if (used == kBatchGrids) {
          stats_.diceSeconds += since(t0);
          flush();
          t0 = Clock::now();
        }
        Stage displace{displacePipe, j.displacement ? instanceBase[j.displacement] : 0u};
        Stage atmos{atmosPipe, j.atmosphere ? instanceBase[j.atmosphere] : 0u};
        if (ranges.empty() || ranges.back().pipeline != pipe ||
            ranges.back().displace != displace || ranges.back().atmos != atmos ||
            std::memcmp(&ranges.back().push.surfaceBase, &push.surfaceBase,
                        sizeof(ShadePush) - offsetof(ShadePush, surfaceBase)) != 0) {
          ranges.push_back({pipe, push, displace, atmos});
          ranges.back().push.firstGrid = used;
        }
        ++ranges.back().push.gridCount;
        uint32_t slot = used * kGridPoints;
        geom::dice(s, g, j.prim->objectToCamera, da, geom::PlaneWriter{var, stride, slot});
        uint32_t* rec = grid + static_cast<size_t>(used) * gridWords;
        rec[slc::layout::kGridFirstPoint] = slot;
        rec[slc::layout::kGridPointCount] = static_cast<uint32_t>(g.nu * g.nv);
        rec[slc::layout::kGridNu] = static_cast<uint32_t>(g.nu);
        rec[slc::layout::kGridNv] = static_cast<uint32_t>(g.nv);
        rec[slc::layout::kGridSurfaceBase] = instanceBase[j.surface];
        rec[slc::layout::kGridObjectBase] = j.objectBase;
        rec[slc::layout::kGridLightCount] = static_cast<uint32_t>(j.lights.size());
        rec[slc::layout::kGridFlags] =
            (j.prim->attrs->sides == 1 ? 1u : 0u) | (j.prim->attrs->flipOrientation ? 2u : 0u) |
            (j.prim->attrs->matte ? 4u : 0u) | (j.prim->attrs->constantShading ? 8u : 0u);
        for (size_t l = 0; l < j.lights.size(); ++l)
          rec[slc::layout::kGridLightBases + l] = instanceBase[j.lights[l]];
        ++used;
        ++stats_.grids;
        stats_.points += g.nu * g.nv;
        stats_.micropolygons += (g.nu - 1) * (g.nv - 1);
      }
      stats_.diceSeconds += since(t0);
    }
    flush();
  }

  // Filter the samples into pixels.
  auto tf = Clock::now();
  vk::ComputePipeline& filt = utilityPipeline(1);
  static const char* filters[] = {"box", "triangle", "catmull-rom", "gaussian", "sinc"};
  uint32_t filterIndex = 3;
  for (uint32_t i = 0; i < 5; ++i)
    if (opt.filter == filters[i]) filterIndex = i;
  FilterPush fp{static_cast<uint32_t>(opt.xres),
                static_cast<uint32_t>(opt.yres),
                static_cast<uint32_t>(opt.samplesX),
                static_cast<uint32_t>(opt.samplesY),
                0x5eed,
                filterIndex,
                opt.filterWidth[0],
                opt.filterWidth[1]};
  ctx_.run([&](VkCommandBuffer cmd) {
    filt.dispatch(cmd, {&sampleBuf, &pixelBuf}, &fp, (fp.width + 7) / 8, (fp.height + 7) / 8);
  });
  filt.resetDescriptors();
  RenderedImage img;
  img.width = opt.xres;
  img.height = opt.yres;
  img.rgba.assign(pixelBuf.as<float>(),
                  pixelBuf.as<float>() + static_cast<size_t>(opt.xres) * opt.yres * 4);
  stats_.filterSeconds = since(tf);
  if (opt.imager) applyImager(*opt.imager, img);
  if (!outputPath.empty()) {
    std::string e = writeImage(img, opt, outputPath);
    if (!e.empty()) messages.push_back(e);
  }
  stats_.totalSeconds = since(tStart);
  return img;
}

}  // namespace slvk
