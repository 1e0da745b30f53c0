#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <list>
#include <stdexcept>

#include "geom/dicer.h"
#include "globals.h"
#include "image/write_image.h"
#include "prelude_sources.h"
#include "scene/aov.h"
#include "shade/kernel_runner.h"
#include "shade/shader_library.h"
#include "slvk_abi.h"

namespace slvk {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

constexpr uint32_t kBatchGrids = 1024;
constexpr uint32_t kGridPoints = abi::kGridMaxPoints;

using abi::ShadePush;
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
  float frame = o.frameAspect > 0
                    ? o.frameAspect
                    : static_cast<float>(o.xres) * o.pixelAspect / static_cast<float>(o.yres);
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

namespace {
std::string variantKey(const slc::KernelVariant& v) {
  std::string key = std::to_string(v.uniformColors) + std::to_string(v.ngIsN);
  for (const auto& [name, plane] : v.paramPlanes) key += "/" + name + "@" + std::to_string(plane);
  for (const auto& [name, plane] : v.outputPlanes) key += "/>" + name + "@" + std::to_string(plane);
  return key;
}
}  // namespace

Renderer::Kernel& Renderer::kernel(const slc::CompiledShader& surface,
                                   const std::vector<const slc::CompiledShader*>& lights,
                                   const slc::KernelVariant& variant) {
  // Pipelines are specialised by the surface, the ordered light shaders and what the
  // grids let the kernel assume (uniform Cs and Os, N = Ng, parameters given per
  // point), so new instances and parameter values never need a new kernel.
  std::string key =
      std::to_string(reinterpret_cast<uintptr_t>(&surface)) + ":" + variantKey(variant);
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

// The imager runs over the filtered pixels as grids of 256: P is the pixel centre in
// raster space, Ci the colour, Oi and alpha the coverage.
void Renderer::applyImager(const Instance& imager, RenderedImage& img, int fullWidth,
                           int fullHeight) {
  uint32_t n = static_cast<uint32_t>(img.width * img.height);
  uint32_t grids = (n + kGridPoints - 1) / kGridPoints;
  KernelRunner k(ctx_, shaders_.strings(), *imager.shader, {}, grids, false);
  k.setInstances(imager.params, {});
  auto planeOf = [](slc::Global g) { return slc::globalInfo(g).plane; };
  using G = slc::Global;
  for (uint32_t i = 0; i < n; ++i) {
    const float* px = &img.rgba[static_cast<size_t>(i) * 4];
    uint32_t w = static_cast<uint32_t>(img.width);
    k.plane(planeOf(G::P))[i] = static_cast<float>(img.originX + static_cast<int>(i % w)) + 0.5f;
    k.plane(planeOf(G::P) + 1)[i] =
        static_cast<float>(img.originY + static_cast<int>(i / w)) + 0.5f;
    // s and t (not imager variables in the spec; older imagers read them): NDC.
    k.plane(planeOf(G::s))[i] = k.plane(planeOf(G::P))[i] / static_cast<float>(fullWidth);
    k.plane(planeOf(G::t))[i] = k.plane(planeOf(G::P) + 1)[i] / static_cast<float>(fullHeight);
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

namespace {

// Pixels x with ceil(xres * xmin) <= x < ceil(xres * xmax) (RI spec 3.2, CropWindow).
PixelRect cropRect(const Options& o) {
  auto edge = [](int res, float f) {
    return std::clamp(static_cast<int>(std::ceil(static_cast<float>(res) * f)), 0, res);
  };
  PixelRect r;
  r.x0 = edge(o.xres, o.crop[0]);
  r.y0 = edge(o.yres, o.crop[2]);
  r.w = std::max(edge(o.xres, o.crop[1]) - r.x0, 1);
  r.h = std::max(edge(o.yres, o.crop[3]) - r.y0, 1);
  return r;
}

// Device memory the samples of one bucket may take, and the most one binding holds.
constexpr size_t kSampleBudget = size_t(192) << 20;
constexpr size_t kBindingBytes = size_t(120) << 20;

// The buckets: tiles of the crop window in rows. One tile when its samples fit the
// budget (nothing is shaded twice), else square tiles that do; Option "limits"
// "bucketsize" picks the size.
std::vector<PixelRect> planTiles(const PixelRect& crop, const Options& o, const HiderSettings& hs) {
  int mx = Hider::marginX(hs), my = Hider::marginY(hs);
  size_t spp = static_cast<size_t>(hs.samplesX * hs.samplesY);
  size_t maxSamples = std::min(kSampleBudget / Hider::bytesPerSample(hs),
                               kBindingBytes / (4 * (4 + hs.aovPlanes.size())));
  int tw = o.bucketSize[0], th = o.bucketSize[1];
  if (tw <= 0 || th <= 0) {
    size_t whole = static_cast<size_t>(crop.w + 2 * mx) * (crop.h + 2 * my) * spp;
    if (whole <= maxSamples) {
      tw = crop.w, th = crop.h;
    } else {
      int side =
          static_cast<int>(std::sqrt(static_cast<double>(maxSamples / spp))) - 2 * std::max(mx, my);
      tw = th = std::max(16, side / 16 * 16);
    }
  }
  std::vector<PixelRect> tiles;
  for (int y = crop.y0; y < crop.y0 + crop.h; y += th)
    for (int x = crop.x0; x < crop.x0 + crop.w; x += tw)
      tiles.push_back(
          {x, y, std::min(tw, crop.x0 + crop.w - x), std::min(th, crop.y0 + crop.h - y)});
  return tiles;
}

// A tile's region: the tile and the samples its filter reaches, inside the frame.
PixelRect regionOf(const PixelRect& t, const Options& o, const HiderSettings& hs) {
  int mx = Hider::marginX(hs), my = Hider::marginY(hs);
  PixelRect r;
  r.x0 = std::max(t.x0 - mx, 0);
  r.y0 = std::max(t.y0 - my, 0);
  r.w = std::min(t.x0 + t.w + mx, o.xres) - r.x0;
  r.h = std::min(t.y0 + t.h + my, o.yres) - r.y0;
  return r;
}

uint32_t filterIndex(const std::string& name) {
  static const char* filters[] = {"box", "triangle", "catmull-rom", "gaussian", "sinc"};
  for (uint32_t i = 0; i < 5; ++i)
    if (name == filters[i]) return i;
  return 3;
}

// Level of detail: the raster area of the Detail bound, times RelativeDetail, against
// the DetailRange. A representation is drawn where it is at least half visible: the
// transitions switch at their midpoints (no dissolve between representations).
bool detailVisible(const Attributes& a, const glm::mat4& toRaster, const Options& o) {
  float detail = 1e38f;  // a bound reaching behind the eye is as near as can be
  if (a.detailSet) {
    glm::vec2 lo(1e30f), hi(-1e30f);
    bool behind = false;
    for (const glm::vec3& c : a.detailCorners) {
      if (c.z <= o.near) {
        behind = true;
        break;
      }
      glm::vec4 h = toRaster * glm::vec4(c, 1.f);
      glm::vec2 r(h.x / h.w, h.y / h.w);
      lo = glm::min(lo, r);
      hi = glm::max(hi, r);
    }
    if (!behind) detail = (hi.x - lo.x) * (hi.y - lo.y) * o.relativeDetail;
  }
  const float* r = a.detailRange;
  float w = 0;
  if (detail < r[0] || detail > r[3])
    w = 0;
  else if (detail < r[1])
    w = (detail - r[0]) / std::max(r[1] - r[0], 1e-30f);
  else if (detail <= r[2])
    w = 1;
  else
    w = (r[3] - detail) / std::max(r[3] - r[2], 1e-30f);
  return w >= 0.5f;
}

// How far a displacement bound reaches in camera space.
float cameraDisplacement(const Attributes& a, const glm::mat4& objectToCamera,
                         const glm::mat4& worldToCamera) {
  if (a.displacementBound <= 0) return 0;
  const glm::mat4& m = a.boundSpace == "camera"  ? glm::mat4(1.f)
                       : a.boundSpace == "world" ? worldToCamera
                                                 : objectToCamera;
  float scale = std::max(
      {glm::length(glm::vec3(m[0])), glm::length(glm::vec3(m[1])), glm::length(glm::vec3(m[2]))});
  return a.displacementBound * scale;
}

// Binds a primitive's variables: Cs and Os make the colours per point, N replaces the
// diced normal (Ng stays geometric), and the others feed the shaders' parameters of
// their name. Varying parameters read them per point from a plane of their own; a
// uniform float or color parameter of the surface takes a value that is the same at
// every corner through a copy of the instance record made for the primitive.
void bindPrimVars(const geom::PrimVars& vars, slc::KernelVariant& variant,
                  std::vector<std::pair<std::string, int>>& userPlanes, const Instance*& surface,
                  const Instance* displacement, const Instance* atmosphere,
                  std::map<std::string, int>& userPlaneOf, int& planes,
                  std::list<Instance>& overridden) {
  Instance* copy = nullptr;
  for (const geom::PrimVar& var : vars) {
    if (var.name == "Cs" || var.name == "Os") {
      variant.uniformColors = false;
      continue;
    }
    if (var.name == "N") {
      variant.ngIsN = false;
      continue;
    }
    if (var.name == "s" || var.name == "t") continue;
    bool perPoint = false;
    for (const Instance* inst : {surface, displacement, atmosphere}) {
      if (!inst) continue;
      const slc::CompiledShader& sh = *inst->shader;
      int idx = sh.paramIndex(var.name);
      if (idx < 0) continue;
      const slc::ParamInfo& pi = sh.params[static_cast<size_t>(idx)];
      int comps = slc::componentCount(pi.type.base);
      bool numeric = pi.type.base != slc::Base::String && pi.type.base != slc::Base::Matrix;
      if (!numeric || pi.type.isArray() || comps != var.comps) continue;
      if (pi.varying) {
        perPoint = true;
        continue;
      }
      bool same = true;
      for (int k = 1; k < 4; ++k)
        for (int c = 0; c < comps; ++c)
          same &=
              var.values[static_cast<size_t>(k * comps + c)] == var.values[static_cast<size_t>(c)];
      bool colorOrFloat = pi.type.base == slc::Base::Float || pi.type.base == slc::Base::Color;
      if (inst != surface || !same || !colorOrFloat || var.values.size() != 4u * comps) continue;
      if (!copy) {
        overridden.push_back(*surface);
        copy = &overridden.back();
        surface = copy;
      }
      std::memcpy(&copy->record[pi.offset], var.values.data(), 4 * static_cast<size_t>(comps));
      copy->record[abi::kInstanceMatrixWords + static_cast<uint32_t>(idx) / 32] |= 1u << (idx % 32);
    }
    if (!perPoint) continue;
    std::string key = var.name + ":" + std::to_string(var.comps);
    auto it = userPlaneOf.find(key);
    if (it == userPlaneOf.end()) {
      it = userPlaneOf.emplace(key, planes).first;
      planes += var.comps;
    }
    variant.paramPlanes.emplace_back(var.name, it->second);
    userPlanes.emplace_back(var.name, it->second);
  }
  std::sort(variant.paramPlanes.begin(), variant.paramPlanes.end());
}

}  // namespace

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
  std::vector<uint32_t> words(abi::kFrameCoordSysCount + 1, 0u);
  glm::mat4 w2c = scene.worldToCamera();
  glm::mat4 ndc(1.f);  // raster -> NDC
  ndc[0][0] = 1.f / static_cast<float>(opt.xres);
  ndc[1][1] = 1.f / static_cast<float>(opt.yres);
  putMatrix(words, abi::kFrameWorldToCurrent, w2c);
  putMatrix(words, abi::kFrameCurrentToWorld, glm::inverse(w2c));
  putMatrix(words, abi::kFrameCurrentToScreen, toScreen);
  putMatrix(words, abi::kFrameScreenToCurrent, glm::inverse(toScreen));
  putMatrix(words, abi::kFrameCurrentToRaster, toRaster);
  putMatrix(words, abi::kFrameRasterToCurrent, glm::inverse(toRaster));
  putMatrix(words, abi::kFrameCurrentToNdc, ndc * toRaster);
  putMatrix(words, abi::kFrameNdcToCurrent, glm::inverse(ndc * toRaster));
  std::memcpy(&words[abi::kFrameNear], &opt.near, 4);
  std::memcpy(&words[abi::kFrameFar], &opt.far, 4);
  words[abi::kFramePerspective] = opt.perspective ? 1u : 0u;
  const auto& systems = scene.coordinateSystems();
  words[abi::kFrameCoordSysCount] = static_cast<uint32_t>(systems.size());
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
    // What the primitive's variables let the kernels assume, and where user
    // variables go.
    slc::KernelVariant variant;
    std::vector<std::pair<std::string, int>> userPlanes;
    std::vector<int> zeroPlanes;  // output variables this primitive's shader does not have
    // Filled per group: the kernels, and what every grid of the job shares.
    vk::ComputePipeline *pipeline = nullptr, *displacePipe = nullptr, *atmosPipe = nullptr;
    ShadePush push{};
    uint32_t flags = 0;
  };
  std::map<std::string, std::vector<Job>> groups;
  size_t maxLights = 0;
  // User variables' planes follow the globals' (one set for the frame).
  int planes = slc::globalPlaneCount();
  std::map<std::string, int> userPlaneOf;
  // Instances copied for primitives whose uniform variables override parameters.
  std::list<Instance> overridden;
  // Display modes that name a surface shader's output parameter: a plane each, which
  // the shaders having it store into and the other primitives' grids leave at zero.
  struct OutputVar {
    std::string name;
    int comps = 0, plane = -1;
  };
  std::vector<OutputVar> outputVars;
  for (const auto& d : opt.displays) {
    if (aovPlanes(d.mode).first >= 0 || isColorMode(d.mode)) continue;
    bool seen = false;
    for (const auto& o : outputVars) seen |= o.name == d.mode;
    if (seen) continue;
    OutputVar ov{d.mode};
    for (const auto& p : scene.primitives()) {
      const Instance* s = p.attrs->surface.get();
      if (!s || ov.comps) continue;
      if (int idx = s->shader->paramIndex(d.mode); idx >= 0) {
        const slc::ParamInfo& pi = s->shader->params[static_cast<size_t>(idx)];
        int comps = slc::componentCount(pi.type.base);
        if (pi.output && !pi.type.isArray() && (comps == 1 || comps == 3) &&
            pi.type.base != slc::Base::String && pi.type.base != slc::Base::Matrix)
          ov.comps = comps;
      }
    }
    if (ov.comps == 0) {
      messages.push_back("display mode '" + d.mode +
                         "' is neither a global variable nor an output parameter of a surface "
                         "shader in the scene; '" +
                         d.name + "' is not written");
      continue;
    }
    ov.plane = planes;
    planes += ov.comps;
    outputVars.push_back(ov);
  }
  for (const auto& p : scene.primitives()) {
    Job j;
    j.prim = &p;
    j.surface = p.attrs->surface ? p.attrs->surface.get() : defaultInst.get();
    j.displacement = p.attrs->displacement.get();
    j.atmosphere = p.attrs->atmosphere.get();
    j.variant.uniformColors = true;
    j.variant.ngIsN = true;
    if (p.vars)
      bindPrimVars(*p.vars, j.variant, j.userPlanes, j.surface, j.displacement, j.atmosphere,
                   userPlaneOf, planes, overridden);
    for (const OutputVar& ov : outputVars) {
      int idx = j.surface->shader->paramIndex(ov.name);
      bool has = idx >= 0 && j.surface->shader->params[static_cast<size_t>(idx)].output &&
                 slc::componentCount(
                     j.surface->shader->params[static_cast<size_t>(idx)].type.base) == ov.comps;
      if (has)
        j.variant.outputPlanes.emplace_back(ov.name, ov.plane);
      else
        for (int c = 0; c < ov.comps; ++c) j.zeroPlanes.push_back(ov.plane + c);
    }
    std::string key = std::to_string(reinterpret_cast<uintptr_t>(j.surface->shader.get())) + "|" +
                      variantKey(j.variant);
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
    words.resize(j.objectBase + abi::kObjectRecordWords, 0u);
    std::memcpy(&words[j.objectBase + abi::kObjectCs], &p.attrs->color[0], 12);
    std::memcpy(&words[j.objectBase + abi::kObjectOs], &p.attrs->opacity[0], 12);
    placeInstance(j.surface);
    if (j.displacement) placeInstance(j.displacement);
    if (j.atmosphere) placeInstance(j.atmosphere);
    for (auto* l : j.lights) placeInstance(l);
    groups[key].push_back(std::move(j));
  }

  uint32_t gridWords =
      abi::kGridHeaderWords + static_cast<uint32_t>(std::max<size_t>(maxLights, 1));
  uint32_t stride = kBatchGrids * kGridPoints;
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

  // The hider and its buckets.
  HiderSettings hs;
  hs.toRaster = toRaster;
  hs.near = opt.near;
  hs.samplesX = opt.samplesX;
  hs.samplesY = opt.samplesY;
  hs.filterType = filterIndex(opt.filter);
  hs.filterWidth[0] = opt.filterWidth[0];
  hs.filterWidth[1] = opt.filterWidth[1];
  if (opt.perspective && opt.fstop < 1e29f && opt.fstop > 0 && opt.focalLength > 0 &&
      opt.focalDistance > 0) {
    hs.lensRadius = view.lensRadius = opt.focalLength / (2.f * opt.fstop);
    hs.invFocus = view.invFocus = 1.f / opt.focalDistance;
  }
  RenderedImage img;
  for (const auto& d : opt.displays) {
    auto [first, comps] = aovPlanes(d.mode);
    for (const OutputVar& ov : outputVars)
      if (ov.name == d.mode) first = ov.plane, comps = ov.comps;
    if (first < 0 || img.aov(d.mode)) continue;
    img.aovs.push_back({d.mode, comps, {}});
    for (int c = 0; c < comps; ++c) hs.aovPlanes.push_back(first + c);
  }
  // Colour packed into the sample keys is enough for 8-bit files; anything finer, and
  // output variables, take full-float samples.
  hs.fullFloat = !hs.aovPlanes.empty() || opt.quantOne <= 0 || opt.quantMax > 255;
  for (const auto& p : scene.primitives()) {
    const glm::vec3& os = p.attrs->opacity;
    if (os.r < 1 || os.g < 1 || os.b < 1) hs.expectTransparency = true;
  }
  for (const auto& d : opt.displays)
    if (d.mode.find('z') != std::string::npos) hs.fullFloat = true;  // a float file
  PixelRect crop = cropRect(opt);
  std::vector<PixelRect> tiles = planTiles(crop, opt, hs);
  int maxRegionW = 0, maxRegionH = 0;
  for (const auto& t : tiles) {
    PixelRect r = regionOf(t, opt, hs);
    maxRegionW = std::max(maxRegionW, r.w);
    maxRegionH = std::max(maxRegionH, r.h);
  }
  Hider hider(ctx_, hiderKernels_, hs, maxRegionW, maxRegionH);
  stats_.hiderBytes = hider.deviceBytes();
  stats_.buckets = static_cast<int>(tiles.size());

  // Split every primitive into grids, each with its raster bound, so that a bucket
  // dices and shades only the grids that reach into it (and none off screen).
  struct GridRef {
    const Job* job;
    geom::GridSpec spec;
    geom::RasterBound bound;
    bool shaded = false;  // printf speaks only the first time a grid is shaded
  };
  std::vector<GridRef> refs;
  {
    auto t0 = Clock::now();
    std::vector<geom::GridSpec> specs;
    for (auto& [key, jobs] : groups) {
      const slc::CompiledShader& surf = *jobs.front().surface->shader;
      const slc::KernelVariant& variant = jobs.front().variant;
      std::vector<const slc::CompiledShader*> lightShaders;
      for (auto* l : jobs.front().lights) lightShaders.push_back(l->shader.get());
      const Instance* disp = jobs.front().displacement;
      const Instance* atm = jobs.front().atmosphere;
      Kernel* kp = nullptr;
      vk::ComputePipeline *displacePipe = nullptr, *atmosPipe = nullptr;
      try {
        kp = &kernel(surf, lightShaders, variant);
        if (disp) displacePipe = kernel(*disp->shader, {}, variant).pipeline.get();
        if (atm) atmosPipe = kernel(*atm->shader, {}, variant).pipeline.get();
      } catch (const std::exception& e) {
        // A combination slvk cannot build (a limitation it names): the rest renders.
        messages.push_back("'" + surf.name + "' with its lights is not rendered: " + e.what());
        continue;
      }
      Kernel& kern = *kp;
      for (Job& j : jobs) {
        j.pipeline = kern.pipeline.get();
        j.displacePipe = displacePipe;
        j.atmosPipe = atmosPipe;
        j.push.stride = stride;
        j.push.gridWords = gridWords;
        j.push.surfaceBase = instanceBase[j.surface];
        j.push.objectBase = j.objectBase;
        j.push.lightCount = static_cast<uint32_t>(j.lights.size());
        j.push.kernelId = kern.id;
        for (size_t l = 0; l < j.lights.size() && l < static_cast<size_t>(abi::kPushLights); ++l)
          j.push.lightBase[l] = instanceBase[j.lights[l]];
        const Attributes& a = *j.prim->attrs;
        j.flags = (a.sides == 1 ? abi::kGridFlagOneSided : 0u) |
                  (a.flipOrientation ? abi::kGridFlagFlipped : 0u) |
                  (a.matte ? abi::kGridFlagMatte : 0u) |
                  (a.constantShading ? abi::kGridFlagConstant : 0u);
        const geom::Surface& s = *j.prim->surface;
        if (geom::culled(s.bound(), j.prim->objectToCamera, view, 2.f * opt.filterWidth[0]))
          continue;
        if (a.detailRangeSet && !detailVisible(a, toRaster, opt)) continue;
        specs.clear();
        geom::split(s, j.prim->objectToCamera, view, a.shadingRate,
                    std::min(opt.gridSize, static_cast<int>(kGridPoints)), specs);
        float reach = j.displacement ? cameraDisplacement(a, j.prim->objectToCamera, w2c) : 0.f;
        for (const auto& g : specs) {
          refs.push_back({&j, g, geom::rasterBound(s, g, j.prim->objectToCamera, view, reach)});
        }
      }
    }
    stats_.diceSeconds += since(t0);
  }

  vk::Buffer gridBuf(ctx_, static_cast<VkDeviceSize>(kBatchGrids) * gridWords * 4);
  vk::Buffer varBuf(ctx_, static_cast<VkDeviceSize>(planes) * stride * 4);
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
  uint32_t used = 0, batchTag = 0;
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
      hider.record(cmd, gridBuf, varBuf, stride, gridWords, used, batchTag++);
    });
    for (const Range& r : ranges) {
      r.pipeline->resetDescriptors();
      for (const Stage* st : {&r.displace, &r.atmos})
        if (st->pipeline) st->pipeline->resetDescriptors();
    }
    hider.resetDescriptors();
    stats_.shadeSeconds += since(t0);
    ranges.clear();
    // printf output of this batch, in point order.
    std::vector<const std::vector<slc::PrintSite>*> sites(kernels_.size(), nullptr);
    for (const auto& [key, k] : kernels_) sites[k->id] = &k->prints;
    std::string text = prints_.flush(sites, shaders_.strings());
    if (!text.empty()) printOutput(text);
    used = 0;
  };

  // Dices a grid into the batch, behind the run of grids it can share a dispatch with.
  auto addGrid = [&](GridRef& ref) {
    if (used == kBatchGrids) flush();
    const Job& j = *ref.job;
    auto t0 = Clock::now();
    Stage displace{j.displacePipe, j.displacement ? instanceBase[j.displacement] : 0u};
    Stage atmos{j.atmosPipe, j.atmosphere ? instanceBase[j.atmosphere] : 0u};
    if (ranges.empty() || ranges.back().pipeline != j.pipeline ||
        ranges.back().displace != displace || ranges.back().atmos != atmos ||
        std::memcmp(&ranges.back().push.surfaceBase, &j.push.surfaceBase,
                    sizeof(ShadePush) - offsetof(ShadePush, surfaceBase)) != 0) {
      ranges.push_back({j.pipeline, j.push, displace, atmos});
      ranges.back().push.firstGrid = used;
    }
    ++ranges.back().push.gridCount;
    geom::DiceAttributes da;
    da.Cs = j.prim->attrs->color;
    if (j.prim->attrs->textureCoordinatesSet)
      da.textureCoordinates = j.prim->attrs->textureCoordinates;
    da.Os = j.prim->attrs->opacity;
    da.flipNormals = j.prim->attrs->flipOrientation;
    // The kernels read uniform Cs and Os from the object record, and Ng from N, unless
    // the primitive's variables say otherwise.
    da.colorPlanes = !j.variant.uniformColors;
    da.ngPlane = !j.variant.ngIsN;
    da.vars = j.prim->vars.get();
    da.userPlanes = &j.userPlanes;
    da.zeroPlanes = &j.zeroPlanes;
    const geom::GridSpec& g = ref.spec;
    uint32_t slot = used * kGridPoints;
    geom::dice(*j.prim->surface, g, j.prim->objectToCamera, da,
               geom::PlaneWriter{var, stride, slot});
    uint32_t* rec = grid + static_cast<size_t>(used) * gridWords;
    rec[abi::kGridFirstPoint] = slot;
    rec[abi::kGridPointCount] = static_cast<uint32_t>(g.nu * g.nv);
    rec[abi::kGridNu] = static_cast<uint32_t>(g.nu);
    rec[abi::kGridNv] = static_cast<uint32_t>(g.nv);
    rec[abi::kGridSurfaceBase] = j.push.surfaceBase;
    rec[abi::kGridObjectBase] = j.objectBase;
    rec[abi::kGridLightCount] = static_cast<uint32_t>(j.lights.size());
    rec[abi::kGridFlags] = j.flags | (ref.shaded ? abi::kGridFlagQuiet : 0u);
    for (size_t l = 0; l < j.lights.size(); ++l)
      rec[abi::kGridLightBases + l] = instanceBase[j.lights[l]];
    ++used;
    if (ref.shaded) {
      ++stats_.gridsReshaded;
    } else {
      ref.shaded = true;
      ++stats_.grids;
      stats_.points += g.nu * g.nv;
      stats_.micropolygons += (g.nu - 1) * (g.nv - 1);
    }
    stats_.diceSeconds += since(t0);
  };

  size_t pixels = static_cast<size_t>(crop.w) * crop.h;
  img.width = crop.w;
  img.height = crop.h;
  img.originX = crop.x0;
  img.originY = crop.y0;
  img.rgba.assign(pixels * 4, 0.f);
  img.z.assign(pixels, 0.f);
  for (auto& c : img.aovs) c.data.assign(pixels * static_cast<size_t>(c.comps), 0.f);
  std::vector<float> tilePixels;
  size_t channels = 5 + hs.aovPlanes.size();
  for (size_t t = 0; t < tiles.size(); ++t) {
    const PixelRect& tile = tiles[t];
    PixelRect region = regionOf(tile, opt, hs);
    for (;;) {
      hider.begin(region, tile);
      size_t done = 0;
      for (GridRef& ref : refs) {
        ++done;
        if (!region.overlaps(ref.bound.lo[0], ref.bound.lo[1], ref.bound.hi[0], ref.bound.hi[1]))
          continue;
        addGrid(ref);
        if (progress && used == kBatchGrids)
          progress((static_cast<double>(t) + static_cast<double>(done) / refs.size()) /
                   static_cast<double>(tiles.size()));
      }
      flush();
      if (hider.poolHeld()) break;
      ++stats_.bucketRetries;  // more transparent layers than the pool held: once more
    }
    auto tf = Clock::now();
    hider.finish(tilePixels);
    for (int y = 0; y < tile.h; ++y)
      for (int x = 0; x < tile.w; ++x) {
        const float* px = &tilePixels[(static_cast<size_t>(y) * tile.w + x) * channels];
        size_t o = static_cast<size_t>(tile.y0 - crop.y0 + y) * crop.w + (tile.x0 - crop.x0 + x);
        std::memcpy(&img.rgba[o * 4], px, 16);
        img.z[o] = px[4];
        size_t c = 5;
        for (auto& a : img.aovs)
          for (int k = 0; k < a.comps; ++k) a.data[o * a.comps + k] = px[c++];
      }
    stats_.filterSeconds += since(tf);
    if (progress) progress(static_cast<double>(t + 1) / static_cast<double>(tiles.size()));
  }
  stats_.hiderBytes = hider.deviceBytes();  // the colour buffer may have been added
  stats_.fragmentsDropped = hider.fragmentsDropped();
  if (stats_.fragmentsDropped > 0)
    messages.push_back(std::to_string(stats_.fragmentsDropped) +
                       " transparent fragments did not fit the hider's pool and were dropped; "
                       "a smaller Option \"limits\" \"bucketsize\" lowers the layers per bucket");
  if (opt.imager) applyImager(*opt.imager, img, opt.xres, opt.yres);
  for (size_t d = 0; writeFiles && d < opt.displays.size(); ++d) {
    std::string path = d == 0 && !outputPath.empty() ? outputPath : opt.displays[d].name;
    if (path.empty()) continue;
    std::string e = writeImage(img, opt, opt.displays[d], path);
    if (!e.empty()) messages.push_back(e);
  }
  stats_.totalSeconds = since(tStart);
  return img;
}

}  // namespace slvk
