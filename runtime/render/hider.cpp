#include "render/hider.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/memory.h"
#include "globals.h"
#include "prelude_sources.h"
#include "shade/kernel_pipeline.h"
#include "slvk_abi.h"

namespace slvk {

namespace {

using abi::FilterPush;
using abi::HidePush;
using abi::ResolvePush;

constexpr uint32_t kFirstPoolCapacity = 1u << 16;
// Fragments per sample of a bucket's region that frames with solids make room for (a ray
// through a solid crosses at least two of its surfaces; through a cut one, more).
constexpr uint32_t kSolidFragmentsPerSample = 4;
// A storage buffer binding holds at most 128 MiB on lavapipe.
constexpr uint32_t kMaxPoolCapacity = (128u << 20) / (abi::kFragmentWords * 4) - 1;

// Coverage tiles across `px` pixels.
int tilesAcross(int px) {
  return (px + (1 << abi::kCoverageTileShift) - 1) >> abi::kCoverageTileShift;
}

uint32_t pack16(int a, int b) {
  return static_cast<uint32_t>(a) | (static_cast<uint32_t>(b) << 16);
}

}  // namespace

void HiderKernels::build(vk::Context& ctx) {
  if (cull) return;
  // On two threads: a frame waits for these before its first bucket.
  auto culling = std::async(std::launch::async, [&] {
    cull = buildPipeline(ctx, slc::prelude::cullKernel(), "the occlusion-culling kernel", 3,
                         sizeof(abi::CullPush));
    tileDepth = buildPipeline(ctx, slc::prelude::tileDepthKernel(), "the tile-depth kernel", 3,
                              sizeof(abi::TileDepthPush), {}, {VK_FORMAT_R32G32_UINT});
  });
  hide(ctx, Hide::Opaque);
  culling.get();
}

vk::ComputePipeline& HiderKernels::resolveKernel(vk::Context& ctx) {
  if (!resolve)
    resolve = buildPipeline(ctx, slc::prelude::resolveKernel(), "the resolve kernel", 7,
                            sizeof(ResolvePush));
  return *resolve;
}

vk::ComputePipeline& HiderKernels::hide(vk::Context& ctx, Hide which, uint32_t features) {
  Lazy& h = hides_[static_cast<int>(which)][features & 7u];
  bool trims = (features & kTrims) != 0, particles = (features & kParticles) != 0;
  bool records = (features & kRecord) != 0;
  std::call_once(h.built, [&] {
    bool moving = which == Hide::Moving, sampled = moving || which == Hide::Sampled;
    bool opaque = which == Hide::Opaque;
    std::string glsl = slc::prelude::hideKernel();
    glsl.insert(glsl.find('\n') + 1, std::string("#define SLVK_HIDE_SAMPLED ") +
                                         (sampled ? "1" : "0") + "\n#define SLVK_HIDE_MOTION " +
                                         (moving ? "1" : "0") + "\n#define SLVK_HIDE_OPAQUE " +
                                         (opaque ? "1" : "0") + "\n#define SLVK_HIDE_TRIM " +
                                         (trims ? "1" : "0") + "\n#define SLVK_HIDE_PARTICLES " +
                                         (particles ? "1" : "0") + "\n#define SLVK_HIDE_RECORD " +
                                         (records ? "1" : "0") + "\n");
    h.pipeline = buildPipeline(
        ctx, glsl,
        moving    ? "the motion-blur hider kernel"
        : sampled ? "the depth-of-field hider kernel"
        : records ? "the hider's record kernel"
        : opaque  ? "the opaque hider kernel"
                  : "the hider kernel",
        11, sizeof(HidePush), {},
        {VK_FORMAT_R32_UINT, VK_FORMAT_R32_SFLOAT, VK_FORMAT_UNDEFINED, VK_FORMAT_UNDEFINED,
         VK_FORMAT_UNDEFINED, VK_FORMAT_UNDEFINED, VK_FORMAT_UNDEFINED, VK_FORMAT_R32_UINT,
         VK_FORMAT_UNDEFINED, VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32_UINT});
  });
  return *h.pipeline;
}

vk::ComputePipeline& HiderKernels::filter(vk::Context& ctx, const FilterVariant& v) {
  std::lock_guard<std::mutex> lock(filterLock_);
  auto& f = filters_[v];
  if (!f)
    f = buildPipeline(ctx, filterKernelSource(v), filterKernelName(v), 5, sizeof(FilterPush), {},
                      {VK_FORMAT_R32G32_UINT, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_UNDEFINED,
                       VK_FORMAT_R32_SFLOAT});
  return *f;
}

int Hider::marginX(const HiderSettings& s) {
  return static_cast<int>(std::ceil(s.filterWidth[0] * 0.5f));
}
int Hider::marginY(const HiderSettings& s) {
  return static_cast<int>(std::ceil(s.filterWidth[1] * 0.5f));
}
size_t Hider::bytesPerSample(const HiderSettings& s) {
  // Keys; list heads when transparency is expected; full-float colour; output variables.
  // With solids, their fragments too: rays through them cross several surfaces each.
  return 8 + (s.expectTransparency ? 4 : 0) + (s.fullFloat ? 16 : 0) + 4 * s.aovPlanes.size() +
         (s.solids.empty() ? 0 : kSolidFragmentsPerSample * abi::kFragmentWords * 4);
}

Hider::Hider(vk::Context& ctx, HiderKernels& kernels, const HiderSettings& settings, int maxRegionW,
             int maxRegionH, vk::DeviceTimer& timer, FrameStats::Device& device)
    : ctx_(ctx), settings_(settings), kernels_(kernels), timer_(timer), device_(device) {
  if (settings_.aovPlanes.size() > abi::kAovMaxChannels)
    throw std::runtime_error("more than 16 output variable channels");
  kernels_.build(ctx);
  size_t samples =
      static_cast<size_t>(maxRegionW) * maxRegionH * settings.samplesX * settings.samplesY;
  samples = std::max<size_t>(samples, 1);
  keys_ = std::make_unique<vk::Buffer>(ctx, samples * 8);
  maxSamples_ = samples;
  // Packed samples need the colour buffer only to resolve transparency: made on demand.
  colors_ = std::make_unique<vk::Buffer>(ctx, settings.fullFloat ? samples * 16 : 16);
  aovs_ = std::make_unique<vk::Buffer>(
      ctx, std::max<size_t>(samples * 4 * settings.aovPlanes.size(), 4));
  pixels_ = std::make_unique<vk::Buffer>(
      ctx, static_cast<size_t>(maxRegionW) * maxRegionH * 4 * (5 + settings.aovPlanes.size()));
  size_t tileCount = static_cast<size_t>(tilesAcross(maxRegionW)) * tilesAcross(maxRegionH);
  touched_ = std::make_unique<vk::Buffer>(ctx, tileCount * 4);
  tileDepth_ = std::make_unique<vk::Buffer>(ctx, tileCount * 4);
  listedBy_.assign(tileCount, 0);
  // Without transparency in sight, no pool and no list heads (a third of the memory per
  // sample): the first transparent hit overflows the empty pool, which then grows with
  // them, and its bucket is rendered again.
  heads_ = std::make_unique<vk::Buffer>(ctx, 4);
  allocatePool(0);
  maxRegionW_ = maxRegionW;
  maxRegionH_ = maxRegionH;
  startFrame();
}

bool Hider::fits(const HiderSettings& s, int maxRegionW, int maxRegionH) const {
  return s.samplesX == settings_.samplesX && s.samplesY == settings_.samplesY &&
         s.fullFloat == settings_.fullFloat && s.aovPlanes.size() == settings_.aovPlanes.size() &&
         maxRegionW <= maxRegionW_ && maxRegionH <= maxRegionH_;
}

void Hider::newFrame(const HiderSettings& s) {
  if (filterReady_.valid()) filterReady_.wait();
  if (hideReady_.valid()) hideReady_.wait();
  settings_ = s;
  clean_ = false;  // whatever the last frame left (it may have stopped in a bucket)
  dropped_ = 0;
  culled_ = 0;
  startFrame();
}

void Hider::changeSettings(const HiderSettings& s) {
  uint32_t dropped = dropped_;
  long long culled = culled_;
  newFrame(s);
  dropped_ = dropped, culled_ = culled;
}

void Hider::startFrame() {
  // Transparency expected: the list heads and a pool of a fragment per four samples
  // (more with solids, which the buckets' size allowed for).
  if (settings_.expectTransparency) {
    if (!hasLists()) heads_ = std::make_unique<vk::Buffer>(ctx_, maxSamples_ * 4);
    uint64_t want = std::max<uint64_t>(
        settings_.solids.empty() ? maxSamples_ / 4 : maxSamples_ * kSolidFragmentsPerSample,
        kFirstPoolCapacity);
    if (poolCapacity_ < want)
      allocatePool(static_cast<uint32_t>(std::min<uint64_t>(want, kMaxPoolCapacity)));
  }
  // The solids' programs (one word at least: a binding is never empty).
  size_t solidBytes = std::max<size_t>(settings_.solids.size(), 1) * 4;
  if (!solids_ || solids_->size() < solidBytes)
    solids_ = std::make_unique<vk::Buffer>(ctx_, solidBytes);
  if (!settings_.solids.empty())
    std::memcpy(solids_->data(), settings_.solids.data(), settings_.solids.size() * 4);
  filterReady_ = std::async(std::launch::async,
                            [this] { kernels_.filter(ctx_, filterVariant(settings_, false)); });
  // (The plain opaque kernel is built with the renderer; the others on a thread here.)
  if (hideKernel() != HiderKernels::Hide::Opaque || hideFeatures() != 0)
    hideReady_ = std::async(std::launch::async,
                            [this] { kernels_.hide(ctx_, hideKernel(), hideFeatures()); });
}

HiderKernels::Hide Hider::hideKernel() const {
  if (settings_.shutterLength > 0) return HiderKernels::Hide::Moving;
  if (settings_.lensRadius > 0) return HiderKernels::Hide::Sampled;
  // A pool means transparency was expected, or met (by this frame or one before, on
  // these buffers): the opaque kernel counts fragments into it and is not enough.
  bool general =
      settings_.fullFloat || poolCapacity_ > 0 || settings_.trimmed || !settings_.solids.empty();
  return general ? HiderKernels::Hide::General : HiderKernels::Hide::Opaque;
}

uint32_t Hider::hideFeatures() const {
  return (settings_.trimmed ? HiderKernels::kTrims : 0u) |
         (settings_.particles ? HiderKernels::kParticles : 0u);
}

Hider::~Hider() {
  if (filterReady_.valid()) filterReady_.wait();
  if (hideReady_.valid()) hideReady_.wait();
}

void Hider::allocatePool(uint32_t capacity) {
  pool_ = std::make_unique<vk::Buffer>(
      ctx_, (abi::kPoolHeaderWords + static_cast<size_t>(capacity) * abi::kFragmentWords) * 4);
  poolCapacity_ = capacity;
}

size_t Hider::deviceBytes() const {
  return keys_->size() + heads_->size() + colors_->size() + aovs_->size() + pixels_->size() +
         pool_->size() + touched_->size() + tileDepth_->size() + (solids_ ? solids_->size() : 0);
}

void Hider::begin(const PixelRect& region, const PixelRect& tile) {
  region_ = region;
  tile_ = tile;
  uint32_t* pool = pool_->as<uint32_t>();
  pool[0] = 0;
  pool[1] = poolCapacity_;
  pool[2] = 0;
  if (!clean_) clearSamples(true);  // every sample, whatever region wrote them
  clean_ = false;
  // No coverage tile reached yet, none covered (host-visible memory; the device is
  // idle here).
  std::memset(touched_->data(), 0, touched_->size());
  std::memset(tileDepth_->data(), 0xff, tileDepth_->size());
  std::fill(listedBy_.begin(), listedBy_.end(), 0u);
  tilesX_ = tilesAcross(region.w);
}

void Hider::reachTiles(uint32_t first, uint32_t last, uint32_t batch, std::vector<uint32_t>& list) {
  // (The device writes it only for displaced grids, the same value.)
  uint32_t* touched = touched_->as<uint32_t>();
  for (uint32_t ty = first >> 16; ty <= last >> 16; ++ty)
    for (uint32_t tx = first & 0xffffu; tx <= (last & 0xffffu); ++tx) {
      uint32_t t = ty * static_cast<uint32_t>(tilesX_) + tx;
      touched[t] = 1;
      if (listedBy_[t] == batch + 1) continue;
      listedBy_[t] = batch + 1;
      list.push_back(t);
    }
}

void Hider::reachTiles(const std::vector<uint32_t>& list) {
  uint32_t* touched = touched_->as<uint32_t>();
  for (uint32_t t : list) touched[t] = 1;
}

void Hider::listTiles(vk::Context& ctx, const std::vector<uint32_t>& list,
                      std::unique_ptr<vk::Buffer>& buffer) {
  size_t bytes = (abi::kTileListHeaderWords + list.size()) * 4;
  if (!buffer || buffer->size() < bytes)
    buffer = std::make_unique<vk::Buffer>(
        ctx, std::max<size_t>(bytes, buffer ? 2 * buffer->size() : 1024));
  uint32_t* words = buffer->as<uint32_t>();
  // VkDispatchIndirectCommand: a workgroup per tile, 1, 1.
  words[0] = static_cast<uint32_t>(list.size()), words[1] = 1, words[2] = 1;
  std::copy(list.begin(), list.end(), words + abi::kTileListHeaderWords);
}

bool Hider::tileSpan(const geom::RasterBound& b, uint32_t& first, uint32_t& last) const {
  // The pixels the hider rasterises for the bound, clipped to the region.
  float x0 = std::max(std::floor(b.lo[0]), static_cast<float>(region_.x0));
  float y0 = std::max(std::floor(b.lo[1]), static_cast<float>(region_.y0));
  float x1 = std::min(std::floor(b.hi[0]), static_cast<float>(region_.x0 + region_.w - 1));
  float y1 = std::min(std::floor(b.hi[1]), static_cast<float>(region_.y0 + region_.h - 1));
  if (!(x0 <= x1 && y0 <= y1)) return false;
  auto tile = [](float px, int origin) {
    return static_cast<uint32_t>(static_cast<int>(px) - origin) >> abi::kCoverageTileShift;
  };
  first = tile(x0, region_.x0) | tile(y0, region_.y0) << 16;
  last = tile(x1, region_.x0) | tile(y1, region_.y0) << 16;
  return true;
}

uint32_t Hider::cullDepth(float nearZ) {
  if (!(nearZ > 0) || !(nearZ < 1e30f)) return 0;  // never culled
  float z = nearZ * (1.f - 1e-5f);
  uint32_t bits;
  std::memcpy(&bits, &z, 4);
  return bits;
}

bool Hider::occluded(const geom::RasterBound& b) const {
  uint32_t first, last, depth = cullDepth(b.nearZ);
  if (!settings_.occlusion || !tileSpan(b, first, last)) return false;
  // Written by the device as batches complete; a 32-bit word is never torn.
  const volatile uint32_t* tiles = tileDepth_->as<uint32_t>();
  for (uint32_t ty = first >> 16; ty <= last >> 16; ++ty)
    for (uint32_t tx = first & 0xffffu; tx <= (last & 0xffffu); ++tx)
      if (tiles[ty * static_cast<uint32_t>(tilesX_) + tx] >= depth) return false;
  return true;
}

void Hider::recordCull(VkCommandBuffer cmd, const vk::Buffer& grids, const vk::Buffer& entries,
                       uint32_t gridCount, uint32_t gridWords) {
  abi::CullPush cp{static_cast<uint32_t>(tilesX_), gridCount, gridWords};
  kernels_.cull->dispatch(cmd, {&grids, &entries, tileDepth_.get()}, &cp, (gridCount + 63) / 64);
  vk::Context::computeBarrier(cmd);
}

void Hider::record(VkCommandBuffer cmd, const vk::Buffer& grids, const vk::Buffer& var,
                   const vk::Buffer& mpEntries, const vk::Buffer& trims, const vk::Buffer& tileList,
                   uint32_t micropolygons, uint32_t stride, uint32_t gridWords, uint32_t batchTag) {
  HidePush hp{};
  std::memcpy(hp.toRaster.m, &settings_.toRaster[0][0], 64);
  hp.stride = stride;
  hp.gridWordsAovs = gridWords | static_cast<uint32_t>(settings_.aovPlanes.size())
                                     << 16;  // both below 2^16
  hp.shutterLength = settings_.shutterLength;
  hp.regionOrigin = pack16(region_.x0, region_.y0);
  hp.regionSize = pack16(region_.w, region_.h);
  hp.samplesXY = pack16(settings_.samplesX, settings_.samplesY);
  hp.seed = settings_.seed;
  hp.near = settings_.near;
  hp.far = settings_.far;
  for (size_t c = 0; c < settings_.aovPlanes.size(); ++c)
    hp.aovPlanes[c / 4] |= static_cast<uint32_t>(settings_.aovPlanes[c]) << (8 * (c % 4));
  std::vector<const vk::Buffer*> bufs{&grids,         &var,         keys_.get(),     colors_.get(),
                                      pool_.get(),    heads_.get(), aovs_.get(),     &mpEntries,
                                      touched_.get(), &trims,       tileDepth_.get()};
  hp.lensRadius = settings_.lensRadius;
  hp.invFocus = settings_.invFocus;
  for (uint32_t pass = 0; pass < (settings_.fullFloat ? 2u : 1u); ++pass) {
    hp.passTag = (pass ? abi::kHidePassWrite : 0u) | (settings_.fullFloat ? 0u : abi::kHidePacked) |
                 (batchTag << abi::kHideBatchShift);
    if (hideReady_.valid()) hideReady_.get();  // rethrows what failed there
    kernels_.hide(ctx_, hideKernel(), hideFeatures())
        .dispatch(cmd, bufs, &hp, (micropolygons + 255) / 256);
    vk::Context::computeBarrier(cmd);
  }
  if (recordHits_) {
    hp.passTag = abi::kHidePacked | (batchTag << abi::kHideBatchShift);
    kernels_.hide(ctx_, HiderKernels::Hide::Opaque, HiderKernels::kRecord)
        .dispatch(cmd, bufs, &hp, (micropolygons + 255) / 256);
    vk::Context::computeBarrier(cmd);
  }
  if (!settings_.occlusion) return;
  abi::TileDepthPush tp{pack16(region_.w, region_.h),
                        pack16(settings_.samplesX, settings_.samplesY),
                        settings_.fullFloat ? 0u : 1u};
  kernels_.tileDepth->dispatchIndirect(cmd, {keys_.get(), &tileList, tileDepth_.get()}, &tp,
                                       tileList);
  vk::Context::computeBarrier(cmd);
}

void Hider::clearSamples(bool everySample) {
  // Keys to "no hit", list heads to empty. The host does it while the device is idle
  // between buckets: one thread's memset is several times faster than a lavapipe pass,
  // whose stores branch per lane. Only the runs of marked tiles along each pixel row,
  // unless every sample.
  auto t0 = std::chrono::steady_clock::now();
  if (everySample) {
    std::memset(keys_->data(), 0xff, keys_->size());
    if (hasLists()) std::memset(heads_->data(), 0xff, heads_->size());
  } else {
    clearTouchedTiles();
  }
  device_.clear += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Hider::clearTouchedTiles() {
  const uint32_t* touched = touched_->as<const uint32_t>();
  const size_t spp = static_cast<size_t>(settings_.samplesX) * settings_.samplesY;
  const int tile = 1 << abi::kCoverageTileShift, tilesY = tilesAcross(region_.h);
  auto* keys = keys_->as<uint64_t>();
  auto* heads = hasLists() ? heads_->as<uint32_t>() : nullptr;
  for (int ty = 0; ty < tilesY; ++ty)
    for (int tx = 0; tx < tilesX_;) {
      if (!touched[ty * tilesX_ + tx]) {
        ++tx;
        continue;
      }
      int end = tx;
      while (end < tilesX_ && touched[ty * tilesX_ + end]) ++end;
      size_t x0 = static_cast<size_t>(tx) * tile;
      size_t x1 = std::min(static_cast<size_t>(end) * tile, static_cast<size_t>(region_.w));
      for (int py = ty * tile; py < std::min((ty + 1) * tile, region_.h); ++py) {
        size_t first = (static_cast<size_t>(py) * region_.w + x0) * spp;
        size_t count = (x1 - x0) * spp;
        std::memset(keys + first, 0xff, count * sizeof *keys);
        if (heads) std::memset(heads + first, 0xff, count * sizeof *heads);
      }
      tx = end;
    }
}

bool Hider::canRecordHits() const {
  return !settings_.fullFloat && settings_.aovPlanes.empty() &&
         hideKernel() == HiderKernels::Hide::Opaque && hideFeatures() == 0;
}

void Hider::recordHits(bool on) {
  recordHits_ = on && canRecordHits();
  if (recordHits_ && colors_->size() < maxSamples_ * 16)
    colors_ = std::make_unique<vk::Buffer>(ctx_, maxSamples_ * 16);
}

Hider::Samples Hider::samples() const {
  return {keys_->as<const uint64_t>(), recordHits_ ? colors_->as<const uint32_t>() : nullptr,
          region_, tile_, &settings_};
}

void Hider::resetDescriptors() {
  kernels_.hide(ctx_, hideKernel(), hideFeatures()).resetDescriptors();
  if (recordHits_)
    kernels_.hide(ctx_, HiderKernels::Hide::Opaque, HiderKernels::kRecord).resetDescriptors();
  kernels_.cull->resetDescriptors();
  kernels_.tileDepth->resetDescriptors();
}

bool Hider::poolHeld() {
  uint32_t appended = pool_->as<uint32_t>()[0];
  if (appended <= poolCapacity_) return true;
  if (!poolCanGrow()) {
    dropped_ += appended - poolCapacity_;
    return true;
  }
  uint64_t want = std::max<uint64_t>(
      {static_cast<uint64_t>(appended) * 5 / 4, poolCapacity_ * 2ull, kFirstPoolCapacity});
  allocatePool(static_cast<uint32_t>(std::min<uint64_t>(want, kMaxPoolCapacity)));
  // begin() clears them with the keys (the bucket is not clean).
  if (!hasLists()) heads_ = std::make_unique<vk::Buffer>(ctx_, maxSamples_ * 4);
  return false;
}

bool Hider::poolCanGrow() const { return poolCapacity_ < kMaxPoolCapacity; }

void Hider::finish(std::vector<float>& tilePixels) {
  uint32_t aovs = static_cast<uint32_t>(settings_.aovPlanes.size());
  uint32_t spp = static_cast<uint32_t>(settings_.samplesX * settings_.samplesY);
  ResolvePush rp{static_cast<uint32_t>(region_.w * region_.h) * spp, aovs,
                 settings_.fullFloat ? 0u : 1u, pack16(region_.w, region_.h), spp};
  FilterPush fp{pack16(region_.x0, region_.y0),
                pack16(region_.w, region_.h),
                pack16(tile_.x0, tile_.y0),
                pack16(tile_.w, tile_.h),
                settings_.seed,
                aovs};
  // Without transparent fragments the filter reads the winning hits as they are.
  bool resolve = pool_->as<uint32_t>()[0] > 0;
  culled_ += pool_->as<uint32_t>()[2];  // (the bucket's last drawing: a retry started again)
  if (resolve && colors_->size() < maxSamples_ * 16)
    colors_ = std::make_unique<vk::Buffer>(ctx_, maxSamples_ * 16);
  if (resolve) {
    // The coverage tiles the bucket reached: only they hold hits or fragments.
    const uint32_t* touched = touched_->as<const uint32_t>();
    resolveList_.clear();
    for (uint32_t t = 0, n = static_cast<uint32_t>(tilesX_ * tilesAcross(region_.h)); t < n; ++t)
      if (touched[t]) resolveList_.push_back(t);
    listTiles(ctx_, resolveList_, resolveTiles_);
  }
  if (filterReady_.valid()) filterReady_.get();  // rethrows what failed there
  // Pixels that no sample in reach covered stay as this (filter.comp skips them).
  float* px = pixels_->as<float>();
  for (size_t p = 0, n = static_cast<size_t>(tile_.w) * tile_.h; p < n; ++p) {
    float* o = px + p * (5 + aovs);
    std::fill(o, o + 5 + aovs, 0.f);
    o[4] = std::numeric_limits<float>::max();
  }
  FilterVariant variant = filterVariant(settings_, resolve);
  vk::ComputePipeline& filter = kernels_.filter(ctx_, variant);
  // filter.comp: 8 strips side by side
  const uint32_t groupW = 8 * static_cast<uint32_t>(filterStripColumns(variant)),
                 groupH = kFilterStripRows;
  ctx_.run([&](VkCommandBuffer cmd) {
    timer_.start(cmd);
    if (resolve) {
      kernels_.resolveKernel(ctx_).dispatchIndirect(
          cmd,
          {keys_.get(), colors_.get(), pool_.get(), heads_.get(), aovs_.get(), solids_.get(),
           resolveTiles_.get()},
          &rp, *resolveTiles_);
      vk::Context::computeBarrier(cmd);
      timer_.stamp(cmd, &device_.resolve);
    }
    filter.dispatch(cmd, {keys_.get(), colors_.get(), pixels_.get(), aovs_.get(), touched_.get()},
                    &fp, (static_cast<uint32_t>(tile_.w) + groupW - 1) / groupW,
                    (static_cast<uint32_t>(tile_.h) + groupH - 1) / groupH);
    timer_.stamp(cmd, &device_.filter);
  });
  clearSamples(false);
  clean_ = true;
  timer_.collect();
  if (resolve) kernels_.resolveKernel(ctx_).resetDescriptors();
  filter.resetDescriptors();
  size_t n = static_cast<size_t>(tile_.w) * tile_.h * (5 + aovs);
  reserveFresh(tilePixels, n);
  tilePixels.assign(pixels_->as<float>(), pixels_->as<float>() + n);
}

}  // namespace slvk
