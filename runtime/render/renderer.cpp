#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include "core/memory.h"
#include "image/write_image.h"
#include "render/buckets.h"
#include "render/frame_maps.h"
#include "render/grid_batch.h"
#include "render/imager.h"
#include "render/kept_frame.h"
#include "render/recolour_map.h"
#include "shade/shader_library.h"

namespace slvk {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A tile's pixels (rgba, z, output variables) into the frame's image.
void copyTile(const std::vector<float>& tilePixels, const PixelRect& tile, const PixelRect& crop,
              RenderedImage& img) {
  size_t channels = 5;
  for (const auto& a : img.aovs) channels += static_cast<size_t>(a.comps);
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
}

}  // namespace

Renderer::Renderer(vk::Context& ctx, ShaderLibrary& shaders)
    : ctx_(ctx),
      shaders_(shaders),
      kernels_(ctx, shaders.strings()),
      instances_(ctx, shaders.strings()),
      maps_(ctx),
      prints_(ctx),
      timer_(ctx) {
  hiderKernelsReady_ = std::async(std::launch::async, [this] { hiderKernels_.build(ctx_); });
  printOutput = [](const std::string& text) {
    std::fputs(text.c_str(), stdout);
    std::fflush(stdout);
  };
}
Renderer::~Renderer() {
  if (hiderKernelsReady_.valid()) hiderKernelsReady_.wait();
}

void Renderer::print(const std::string& text) {
  if (!text.empty()) printOutput(text);
}

void Renderer::prepareMaps(const FramePlan& plan, const Scene& scene) {
  MapSettings ms;
  ms.budgetBytes = scene.options.textureMemoryKB * 1024;
  ms.searchPath = scene.options.textureSearchPath;
  ms.shadowBias = scene.options.shadowBias;
  auto names = frameMapNames(plan, scene, shaders_.strings());
  maps_.prepare(names, shaders_.strings(), ms, messages);
  const MapStats& m = maps_.stats();
  stats_.maps = {
      m.maps,  m.read,        m.levels,     m.levelsDropped, static_cast<int>(names.size()),
      m.bytes, m.budgetBytes, m.readSeconds};
}

std::unique_ptr<PreparedFrame> Renderer::prepare(const FrameProcedurals& scenes) {
  const Scene& scene = *scenes.scenes().front();
  auto f = std::make_unique<PreparedFrame>();
  f->scene = &scene;
  f->plan = planFrame(scenes.scenes(), shaders_, messages);
  f->params = f->plan.records->upload(ctx_);
  f->objects = f->plan.records->uploadObjects(ctx_);
  stats_.recordWords = static_cast<long long>(f->plan.records->words().size());
  stats_.recordsUniform = f->plan.records->fitsUniform();
  // The maps the instances name, on the device before any kernel runs.
  prepareMaps(f->plan, scene);
  // Elaborate the instances: defaults that were not given, once per instance.
  auto t0 = Clock::now();
  std::vector<std::pair<const slc::ShaderInterface*, uint32_t>> todo;
  for (const auto& [key, base] : f->plan.records->instances())
    todo.emplace_back(static_cast<const Instance*>(key)->shader.get(), base);
  instances_.run(*f->params, todo);
  stats_.elaborateSeconds += since(t0);
  stats_.instancesElaborated += static_cast<int>(todo.size());
  // Kernels for every job, then the grids with their raster bounds.
  t0 = Clock::now();
  bindKernels(f->plan, kernels_, messages);
  f->grids = splitPrimitives(f->plan, scene);
  // Front to back, so that occlusion culling finds what is hidden behind what was drawn.
  std::stable_sort(f->grids.begin(), f->grids.end(), [](const GridRef& a, const GridRef& b) {
    return a.bound.nearZ < b.bound.nearZ;
  });
  f->procedurals = scenes.waiting(f->plan.camera.view);
  stats_.diceSeconds += since(t0);
  return f;
}

void Renderer::renderBucket(PreparedFrame& frame, GridBatch& batch, Hider& hider,
                            const PixelRect& region, const PixelRect& tile, double done, double of,
                            std::vector<FrameProcedurals::Waiting>& reached, uint32_t fromScene) {
  for (;;) {
    if (fromScene == 0) hider.begin(region, tile);
    batch.beginBucket();
    reached.clear();
    // The waiting procedurals meet the grids in their order, nearest first: one is
    // reached when its bound reaches the region and is not behind what was drawn. What
    // was drawn is finished on the device first, so that the test sees all of it: a
    // procedural may read files or run programs, and one behind a wall never should.
    size_t next = 0;
    bool undrained = false;
    auto reachProcedurals = [&](float nearZ) {
      for (; next < frame.procedurals.size() && frame.procedurals[next].bound.nearZ <= nearZ;
           ++next) {
        const geom::RasterBound& b = frame.procedurals[next].bound;
        if (!region.overlaps(b.lo[0], b.lo[1], b.hi[0], b.hi[1]) || hider.occluded(b)) continue;
        if (undrained) {
          print(batch.flush(hider, kernels_, shaders_.strings(), stats_));
          print(batch.drain(kernels_, shaders_.strings()));
          undrained = false;
          if (hider.occluded(b)) continue;
        }
        reached.push_back(frame.procedurals[next]);
      }
    };
    size_t n = 0;
    for (GridRef& ref : frame.grids) {
      if (stop && stop->load(std::memory_order_relaxed)) throw RenderStopped();
      ++n;
      const geom::RasterBound& b = ref.bound;
      // (Once one is reached, the rest of the grids are drawn all the same, so that the
      // procedurals behind them are tested against them.)
      reachProcedurals(b.nearZ);
      // (The bound first: it is in the GridRef, the job a pointer chase away.)
      if (!region.overlaps(b.lo[0], b.lo[1], b.hi[0], b.hi[1])) continue;
      if (ref.job->scene < fromScene) continue;  // drawn before the procedurals ran
      if (hider.occluded(b)) {
        ++stats_.gridsCulled;
        continue;
      }
      if (batch.full()) {
        print(batch.flush(hider, kernels_, shaders_.strings(), stats_));
        if (progress) progress((done + static_cast<double>(n) / frame.grids.size()) / of);
      }
      batch.add(ref, stats_, hider);
      undrained = true;
    }
    print(batch.flush(hider, kernels_, shaders_.strings(), stats_));
    print(batch.drain(kernels_, shaders_.strings()));
    reachProcedurals(1e38f);
    if (hider.poolHeld() || !reached.empty()) return;
    ++stats_.bucketRetries;  // more transparent layers than the pool held: once more
    fromScene = 0;           // (and every grid again)
  }
}

bool Renderer::renderBuckets(const Scene& scene, const FramePlan& plan, const HiderSettings& hs,
                             const std::vector<PixelRect>& tiles, RenderedImage& img,
                             const std::string& outputPath, const BucketFn& bucket) {
  const Options& opt = scene.options;
  PixelRect crop = cropRect(opt);
  int maxRegionW = 0, maxRegionH = 0;
  for (const auto& t : tiles) {
    PixelRect r = regionOf(t, opt, hs);
    maxRegionW = std::max(maxRegionW, r.w);
    maxRegionH = std::max(maxRegionH, r.h);
  }
  if (hiderKernelsReady_.valid()) hiderKernelsReady_.get();  // rethrows what failed there
  // The last frame's hider when its buffers fit (their memory is touched already).
  if (hider_ && hider_->fits(hs, maxRegionW, maxRegionH)) {
    hider_->newFrame(hs);
  } else {
    hider_.reset();  // its memory goes before the new one's comes
    hider_ = std::make_unique<Hider>(ctx_, hiderKernels_, hs, maxRegionW, maxRegionH, timer_,
                                     stats_.device);
  }
  Hider& hider = *hider_;
  hider.recordHits(false);  // (a replay's buckets ask for the record pass themselves)
  stats_.buckets = static_cast<int>(tiles.size());
  for (const PixelRect& t : tiles) {
    stats_.bucketWidth = std::max(stats_.bucketWidth, t.w);
    stats_.bucketHeight = std::max(stats_.bucketHeight, t.h);
  }

  beginImage(plan, crop, img);
  std::vector<float> tilePixels;
  for (size_t t = 0; t < tiles.size(); ++t) {
    if (stop && stop->load(std::memory_order_relaxed)) throw RenderStopped();
    if (!bucket(t, hider, regionOf(tiles[t], opt, hs), tiles[t])) return false;
    auto tf = Clock::now();
    hider.finish(tilePixels);
    copyTile(tilePixels, tiles[t], crop, img);
    stats_.filterSeconds += since(tf);
    if (progress) progress(static_cast<double>(t + 1) / static_cast<double>(tiles.size()));
  }
  stats_.hiderBytes = hider.deviceBytes();  // the colour buffer may have been added
  stats_.fragmentsDropped = hider.fragmentsDropped();
  stats_.micropolygonsCulledInHider = hider.micropolygonsCulled();
  if (stats_.fragmentsDropped > 0)
    messages.push_back(std::to_string(stats_.fragmentsDropped) +
                       " transparent fragments did not fit the hider's pool and were dropped; "
                       "a smaller Option \"limits\" \"bucketsize\" lowers the layers per bucket");
  finishImage(scene, img, outputPath);
  return true;
}

void Renderer::beginImage(const FramePlan& plan, const PixelRect& crop, RenderedImage& img) {
  size_t pixels = static_cast<size_t>(crop.w) * crop.h;
  img.width = crop.w;
  {
    // Depth files keep the camera: current space is camera space here.
    const FrameSpaces& sp = plan.camera.spaces;
    glm::mat4 toScreen = sp.currentToScreen * sp.worldToCurrent;
    std::memcpy(img.worldToCamera, &sp.worldToCurrent[0][0], 64);
    std::memcpy(img.worldToScreen, &toScreen[0][0], 64);
  }
  img.height = crop.h;
  img.originX = crop.x0;
  img.originY = crop.y0;
  assignFresh(img.rgba, pixels * 4, 0.f);
  assignFresh(img.z, pixels, 0.f);
  for (auto& c : img.aovs) assignFresh(c.data, pixels * static_cast<size_t>(c.comps), 0.f);
}

void Renderer::finishImage(const Scene& scene, RenderedImage& img, const std::string& outputPath) {
  const Options& opt = scene.options;
  // Nothing non-finite reaches a file: such channels are counted, said and made 0.
  auto finite = [&](std::vector<float>& values) {
    for (float& v : values)
      if (!std::isfinite(v)) v = 0, ++stats_.nonFiniteValues;
  };
  finite(img.rgba);
  for (auto& c : img.aovs) finite(c.data);
  if (stats_.nonFiniteValues > 0)
    messages.push_back(std::to_string(stats_.nonFiniteValues) +
                       " pixel channels were NaN or infinite (a shader's result or the scene's "
                       "numbers) and are written as 0");
  // Normals as output variables are unit length per pixel (the diced N is as long as
  // dPdu x dPdv, and the filter sums what the samples saw).
  for (auto& c : img.aovs)
    if ((c.name == "N" || c.name == "Ng") && c.comps == 3)
      for (size_t p = 0; p + 2 < c.data.size(); p += 3) {
        float* n = &c.data[p];
        float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 0) n[0] /= len, n[1] /= len, n[2] /= len;
      }
  if (opt.imager)
    print(applyImager(ctx_, shaders_.strings(), *opt.imager, img, opt.xres, opt.yres, maps_,
                      messages));
  if (writeFiles) stats_.displaysNotWritten = writeDisplays(img, opt, outputPath, messages);
}

RenderedImage Renderer::renderPrepared(std::unique_ptr<PreparedFrame>& frame,
                                       FrameProcedurals& scenes, const std::string& outputPath) {
  const Scene& scene = *frame->scene;
  RenderedImage img;
  HiderSettings hs = hiderSettings(scenes.scenes(), frame->plan, img);
  std::vector<PixelRect> tiles = planTiles(cropRect(scene.options), scene.options, hs);
  auto newBatch = [&] {
    return std::make_unique<GridBatch>(ctx_, frame->plan, *frame->params, *frame->objects, prints_,
                                       maps_, keepGrids, keepGrids ? &spareSlots_ : nullptr);
  };
  auto batch = newBatch();
  std::vector<FrameProcedurals::Waiting> reached;
  std::set<const slc::ShaderInterface*> loopsStopped;
  renderBuckets(scene, frame->plan, hs, tiles, img, outputPath,
                [&](size_t t, Hider& hider, const PixelRect& region, const PixelRect& tile) {
                  uint32_t fromScene = 0;
                  for (;;) {
                    renderBucket(*frame, *batch, hider, region, tile, static_cast<double>(t),
                                 static_cast<double>(tiles.size()), reached, fromScene);
                    if (reached.empty()) return true;
                    // Expanded, then the frame planned again with what they made, which
                    // joins the bucket's samples (the buckets before it never reached
                    // them). When it needs other hider kernels (trims, particles, solids,
                    // transparency, motion), the bucket is drawn again from the start.
                    auto te = Clock::now();
                    fromScene = static_cast<uint32_t>(scenes.scenes().size());
                    scenes.expand(reached);
                    stats_.proceduralSeconds += since(te);
                    ++stats_.proceduralRounds;
                    loopsStopped.insert(batch->loopsStopped().begin(), batch->loopsStopped().end());
                    batch.reset();
                    frame = prepare(scenes);
                    batch = newBatch();
                    HiderSettings now = hiderSettings(scenes.scenes(), frame->plan, img);
                    if (!sameHiderKernels(now, hider.settings())) {
                      hider.changeSettings(now);
                      fromScene = 0;
                    }
                  }
                });
  loopsStopped.insert(batch->loopsStopped().begin(), batch->loopsStopped().end());
  stats_.proceduralsExpanded = scenes.expanded();
  stats_.proceduralsWaiting = scenes.waitingCount();
  for (const slc::ShaderInterface* sh : loopsStopped) {
    std::string sites;
    for (const std::string& site : sh->loopSites) sites += (sites.empty() ? "" : ", ") + site;
    int budget = scene.options.shaderLoops > 0 ? scene.options.shaderLoops
                                               : static_cast<int>(abi::kDefaultLoopBudget);
    messages.push_back("shader '" + sh->name + "': a loop (of those at " + sites + ") ran past " +
                       std::to_string(budget) +
                       " iterations at some points and was stopped there; they keep the values "
                       "it had (Option \"limits\" \"shaderloops\" sets the budget)");
  }
  // Kept when shading the grids again gives the same (no transparency: culling then
  // hides nothing a later edit could uncover, and a replay meeting transparency knows).
  // (A frame with procedurals is not: what they make is not the scene's to replay.)
  if (keepGrids && stats_.bucketRetries == 0 && hider_->opaqueOnly() &&
      batch->keptBuckets() == tiles.size() && reshadeable(frame->plan) &&
      scenes.scenes().size() == 1 && scenes.waitingCount() == 0) {
    auto k = std::make_unique<KeptFrame>();
    k->params = frame->params;
    k->objects = frame->objects;
    k->batches = std::move(batch);
    k->tiles = tiles;
    k->hider = hs;
    describePlan(frame->plan, scene, *k);
    kept_.insert(kept_.begin(), std::move(k));
    if (kept_.size() > 2) kept_.pop_back();
    keptThisFrame_ = true;
  }
  return img;
}

size_t Renderer::recolourBytes() const {
  size_t bytes = 0;
  for (const auto& k : kept_)
    if (k->recolour) bytes += k->recolour->bytes();
  return bytes;
}

size_t Renderer::keptBytes() const {
  size_t bytes = GridBatch::slotBytes(spareSlots_);
  for (const auto& k : kept_) bytes += k->batches->deviceBytes();
  return bytes;
}

bool Renderer::replay(const Scene& scene, const std::string& outputPath, RenderedImage& img) {
  if (kept_.empty()) return false;
  std::vector<std::string> planMessages;
  FramePlan plan = planFrame(scene, shaders_, planMessages);
  RenderedImage out;
  HiderSettings hs = hiderSettings(FrameScenes{&scene}, plan, out);
  std::vector<PixelRect> tiles = planTiles(cropRect(scene.options), scene.options, hs);
  std::vector<KeptFrame::Span> edited;
  bool redisplace = false;
  auto it = std::find_if(kept_.begin(), kept_.end(), [&](const std::unique_ptr<KeptFrame>& k) {
    return editedInstances(*k, plan, scene, hs, tiles, edited, redisplace);
  });
  if (it == kept_.end()) return false;
  KeptFrame& k = **it;
  for (auto& m : planMessages) messages.push_back(m);
  prepareMaps(plan, scene);
  // The edited records into the kept parameters, elaborated again.
  auto t0 = Clock::now();
  std::vector<std::pair<const slc::ShaderInterface*, uint32_t>> todo;
  for (const KeptFrame::Span& s : edited) {
    std::memcpy(k.params->as<uint32_t>() + s.base, plan.records->words().data() + s.base,
                static_cast<size_t>(s.size) * 4);
    todo.emplace_back(s.shader, s.base);
  }
  instances_.run(*k.params, todo);
  stats_.elaborateSeconds = since(t0);
  stats_.instancesElaborated = static_cast<int>(todo.size());
  const slc::ShaderInterface* splitShader = nullptr;
  std::string splitParam = editedSurfaceParameter(k, plan, edited, splitShader);
  bool recoloured = recolourEdits && !redisplace && k.recolour &&
                    recolour(k, scene, plan, outputPath, out, splitShader, splitParam);
  if (!recoloured) {
    k.splitShader = nullptr;  // the map (and the grids it names) are made again
    // Hidden and filtered again; with recolourEdits, the hider records the winners for
    // the next edit's map (a displacement edit's too: the map follows the new surfaces).
    k.recolour.reset();
    PixelRect crop = cropRect(scene.options);
    std::unique_ptr<RecolourMap> map;
    if (recolourEdits) map = std::make_unique<RecolourMap>(crop.w, crop.h, crop.x0, crop.y0);
    bool whole =
        renderBuckets(scene, plan, hs, tiles, out, outputPath,
                      [&](size_t t, Hider& hider, const PixelRect& region, const PixelRect& tile) {
                        hider.begin(region, tile);
                        hider.recordHits(map != nullptr);
                        print(k.batches->replayBucket(t, hider, kernels_, shaders_.strings(),
                                                      stats_, redisplace));
                        bool held = hider.poolHeld();  // false: an edit made something transparent
                        if (map) {
                          auto tm = Clock::now();
                          if (!(held && hider.recordingHits() &&
                                map->addTile(hider.samples(), k.batches->keptPlanes(t))))
                            map.reset();
                          stats_.recolourMapSeconds += since(tm);
                        }
                        return held;
                      });
    hider_->recordHits(false);
    if (!whole) {
      kept_.erase(it);
      return false;
    }
    k.recolour = std::move(map);
  }
  k.words = plan.records->words();
  k.objectWords = plan.records->objectWords();
  // The counts of the frame the grids were kept from; this frame's times.
  FrameStats timed = stats_;
  stats_ = k.stats;
  stats_.replayed = true;
  stats_.redisplaced = redisplace;
  stats_.recoloured = recoloured;
  stats_.splitReplayed = timed.splitReplayed;
  stats_.device = timed.device;
  stats_.shadeSeconds = timed.shadeSeconds;
  stats_.filterSeconds = timed.filterSeconds;
  stats_.elaborateSeconds = timed.elaborateSeconds;
  stats_.recolourMapSeconds = timed.recolourMapSeconds;
  stats_.instancesElaborated = timed.instancesElaborated;
  stats_.maps = timed.maps;
  stats_.hiderBytes = timed.hiderBytes;
  stats_.displaysNotWritten = timed.displaysNotWritten;
  stats_.diceSeconds = 0;
  std::rotate(kept_.begin(), it, it + 1);  // the latest first
  img = std::move(out);
  return true;
}

GridBatch::PipelineSwap Renderer::splitKernels(const FramePlan& plan,
                                               const slc::ShaderInterface& shader,
                                               const std::string& param, bool record,
                                               uint32_t plane) {
  GridBatch::PipelineSwap swap;
  for (const auto& [key, jobs] : plan.groups) {
    const Shading& first = *jobs.front().shading;
    if (first.surface->shader.get() != &shader) continue;
    std::vector<const slc::ShaderInterface*> lights;
    for (auto* l : first.lights) lights.push_back(l->shader.get());
    try {
      if (slc::splitFloats(shader, lights, param, abi::kSplitCacheFloats) == 0) return {};
      bool uniform = plan.records->fitsUniform();
      KernelCache::Kernel& whole = kernels_.get(shader, lights, first.variant, uniform);
      if (!whole.prints.empty()) return {};  // (printf's sites are the whole kernel's)
      slc::KernelVariant v = first.variant;
      v.split = record ? slc::KernelVariant::Split::Record : slc::KernelVariant::Split::Replay;
      v.splitParam = param;
      v.splitPlane = static_cast<int>(plane);
      swap[whole.pipeline.get()] = kernels_.get(shader, lights, v, uniform).pipeline.get();
    } catch (const std::exception&) {
      return {};  // not split: shaded whole
    }
  }
  return swap;
}

bool Renderer::recolour(KeptFrame& k, const Scene& scene, const FramePlan& plan,
                        const std::string& outputPath, RenderedImage& img,
                        const slc::ShaderInterface* splitShader, const std::string& splitParam) {
  const RecolourMap& map = *k.recolour;
  // An edit of one surface parameter shades the split kernels: the first records the
  // values the parameter does not reach, the next edits of it load them.
  GridBatch::PipelineSwap swap;
  bool replaySplit = splitShader && splitShader == k.splitShader && splitParam == k.splitParam;
  if (splitShader)
    swap = splitKernels(plan, *splitShader, splitParam, !replaySplit, k.batches->splitPlane());
  k.splitShader = swap.empty() ? nullptr : splitShader;
  k.splitParam = swap.empty() ? "" : splitParam;
  stats_.splitReplayed = !swap.empty() && replaySplit;
  print(k.batches->reshadeKept(
      kernels_, shaders_.strings(), stats_,
      [&](size_t batch, uint32_t first, uint32_t points) {
        return map.needs(batch, first, points);
      },
      swap.empty() ? nullptr : &swap));
  auto t0 = Clock::now();
  beginImage(plan, cropRect(scene.options), img);
  if (!map.apply(img)) return false;  // a winner turned transparent
  stats_.filterSeconds = since(t0);
  finishImage(scene, img, outputPath);
  return true;
}

RenderedImage Renderer::render(const Scene& scene, const std::string& outputPath) {
  auto tStart = Clock::now();
  stats_ = {};
  messages.clear();
  int probes = kernels_.probes, built = kernels_.built;
  double compile = kernels_.compileSeconds;
  RenderedImage img;
  keptThisFrame_ = false;
  FrameProcedurals scenes(scene);
  if (!keepGrids || !replay(scene, outputPath, img)) {
    // A replay that gave up said what the full render will say again.
    stats_ = {};
    messages.clear();
    auto frame = prepare(scenes);
    img = renderPrepared(frame, scenes, outputPath);
  }
  FrameStats::KindCounts byKind(stats_);
  for (const Scene* s : scenes.scenes())
    for (const Primitive& p : s->primitives()) ++byKind[p.kind].primitives;
  stats_.kernelProbes = kernels_.probes - probes;
  stats_.kernelsBuilt = kernels_.built - built;
  stats_.compileSeconds = kernels_.compileSeconds - compile;
  stats_.totalSeconds = since(tStart);
  // A frame kept just now keeps what it counted, for the frames replayed over it.
  if (keptThisFrame_) kept_.front()->stats = stats_;
  return img;
}

}  // namespace slvk
