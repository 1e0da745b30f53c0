// The shade stage: the kernels of a batch's runs, in one submit with the hider's passes.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "globals.h"
#include "render/grid_batch.h"

namespace slvk {

std::vector<const vk::Buffer*> GridBatch::buffers(const Slot& s) const {
  return {&s.grids,       &params_, &s.var,   &prints_.buffer(), &maps_.texels(),
          &maps_.table(), &s.var,   &s.grids, &objects_,         &params_};
}

void GridBatch::dispatchStage(VkCommandBuffer cmd, Slot& s, Stage Range::*stage) {
  bool ran = false;
  for (const Range& r : s.ranges) {
    const Stage& st = r.*stage;
    if (!st.pipeline) continue;
    abi::ShadePush sp = r.push;
    sp.surfaceBase = st.base;
    st.pipeline->dispatch(cmd, buffers(s), &sp, sp.gridCount);
    ran = true;
  }
  if (ran) vk::Context::computeBarrier(cmd);
}

std::string GridBatch::complete(Slot& s, const KernelCache& kernels, slc::StringTable& strings) {
  if (!s.inFlight) return "";
  await(s, *s.stats);
  // Without push descriptors the pipelines' pooled sets are free only now.
  for (const Range& r : s.ranges) {
    r.pipeline->resetDescriptors();
    for (const Stage* st : {&r.displace, &r.atmos})
      if (st->pipeline) st->pipeline->resetDescriptors();
  }
  // printf output of this batch, in point order.
  return prints_.flush(kernels.printSites(), strings);
}

std::string GridBatch::flush(Hider& hider, const KernelCache& kernels, slc::StringTable& strings,
                             FrameStats& stats) {
  if (!slots_[current_] || slot().used == 0) return "";
  Slot& s = slot();
  auto t0 = std::chrono::steady_clock::now();
  layOut(s);
  VkCommandBuffer cmd = ctx_.begin();
  // After the batch before it on the queue (the samples it hid).
  vk::Context::computeBarrier(cmd);
  s.timer.start(cmd);
  if (hider.occlusion()) hider.recordCull(cmd, s.grids, s.cull, s.used, gridWords_);
  // Every run's displacement, then surfaces and atmospheres (recordShadeAndHide); a
  // barrier after each stage that ran.
  if (keep_ && !s.displacedPlanes.empty()) keepUndisplaced(s, false);
  dispatchStage(cmd, s, &Range::displace);
  if (keep_) {
    s.holdsBatch = true;
    s.keptMicropolygons = s.micropolygons;
    s.keptGrids = s.used;
    s.tag = batchTag_;
  }
  recordShadeAndHide(cmd, s, hider, s.micropolygons, batchTag_++, stats);
  s.inFlight = ctx_.submit(cmd);
  s.stats = &stats;
  s.used = 0;
  s.points = 0;
  s.micropolygons = 0;
  stats.shadeSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string out;
  if (oneAtATime(kernels)) {
    out = complete(s, kernels, strings);
    hider.resetDescriptors();
  }
  if (!keep_) s.ranges.clear();
  current_ ^= 1;
  limit_ = std::min(limit_ * 2, kGrids);
  // The batch before this one, complete, is kept; the next is diced into a fresh slot.
  if (keep_) out += keepSlot(current_, kernels, strings);
  return out;
}

void GridBatch::markDisplacedPlanes(Slot& s, const Shading& j) const {
  const slc::ShaderInterface& d = *j.displacement->shader;
  s.displacedPlanes.resize(planes_);
  auto mark = [&](int plane, int comps) {
    for (int c = 0; c < comps && plane + c < static_cast<int>(planes_); ++c)
      s.displacedPlanes[static_cast<size_t>(plane + c)] = 1;
  };
  for (int g = 0; g < slc::kGlobalCount; ++g) {
    const slc::GlobalInfo& gi = slc::globalInfo(slc::Global(g));
    if (((d.globalsWritten >> g) & 1u) && gi.plane >= 0)
      mark(gi.plane, slc::componentCount(gi.type));
  }
  // Its output parameters that the frame samples (as glsl_emit stores them).
  for (const auto& [name, plane] : j.variant.outputPlanes)
    if (int i = d.paramIndex(name); i >= 0 && d.params[static_cast<size_t>(i)].output)
      mark(plane, slc::componentCount(d.params[static_cast<size_t>(i)].type.base));
}

void GridBatch::keepUndisplaced(Slot& s, bool restore) const {
  auto* var = static_cast<uint32_t*>(s.var.data());
  size_t marked = static_cast<size_t>(
      std::count(s.displacedPlanes.begin(), s.displacedPlanes.end(), uint8_t(1)));
  // The batch's points (from 0 on, as diced); after the batch ran, s.points is 0 again.
  size_t n = restore ? s.undisplaced.size() / std::max<size_t>(marked, 1) : s.points;
  if (!restore) s.undisplaced.resize(marked * n);
  size_t at = 0;
  for (size_t p = 0; p < s.displacedPlanes.size(); ++p) {
    if (!s.displacedPlanes[p]) continue;
    uint32_t* plane = var + p * s.pointCapacity;
    if (restore)
      std::memcpy(plane, s.undisplaced.data() + at, n * 4);
    else
      std::memcpy(s.undisplaced.data() + at, plane, n * 4);
    at += n;
  }
}

bool GridBatch::oneAtATime(const KernelCache& kernels) const {
  // printf output must come out batch by batch, and pooled descriptor sets (without
  // push descriptors) are shared: then each batch completes before the next.
  bool printing = false;
  for (const auto* sites : kernels.printSites()) printing |= !sites->empty();
  return printing || !ctx_.pushDescriptorSet();
}

void GridBatch::recordShade(VkCommandBuffer cmd, Slot& s, FrameStats& stats) {
  for (const Range& r : s.ranges) {
    vk::ComputePipeline* p = r.pipeline;
    if (swap_)
      if (auto it = swap_->find(p); it != swap_->end()) p = it->second;
    p->dispatch(cmd, buffers(s), &r.push, r.push.gridCount);
  }
  vk::Context::computeBarrier(cmd);
  dispatchStage(cmd, s, &Range::atmos);
  s.timer.stamp(cmd, &stats.device.shade);
}

void GridBatch::recordShadeAndHide(VkCommandBuffer cmd, Slot& s, Hider& hider,
                                   uint32_t micropolygons, uint32_t tag, FrameStats& stats) {
  recordShade(cmd, s, stats);
  hider.record(cmd, s.grids, s.var, s.mpEntries, *s.trims, *s.tileList, micropolygons,
               s.pointCapacity, gridWords_, tag);
  s.timer.stamp(cmd, &stats.device.hide);
}

std::string GridBatch::keepSlot(int i, const KernelCache& kernels, slc::StringTable& strings) {
  if (!slots_[i] || !slots_[i]->holdsBatch) return "";
  std::string out = complete(*slots_[i], kernels, strings);
  kept_.back().push_back(std::move(slots_[i]));  // add() makes the next
  return out;
}

std::string GridBatch::replayBucket(size_t bucket, Hider& hider, const KernelCache& kernels,
                                    slc::StringTable& strings, FrameStats& stats, bool redisplace) {
  bool inOrder = oneAtATime(kernels);
  std::string out;
  for (auto& kept : kept_.at(bucket)) {
    Slot& s = *kept;
    hider.reachTiles(s.tileIds);
    bool displace = redisplace && !s.undisplaced.empty();
    if (displace) {
      ctx_.wait(s.inFlight);  // (complete since its last replay; the planes are the host's)
      keepUndisplaced(s, true);
    }
    VkCommandBuffer cmd = ctx_.begin();
    vk::Context::computeBarrier(cmd);
    s.timer.start(cmd);
    if (displace) dispatchStage(cmd, s, &Range::displace);
    recordShadeAndHide(cmd, s, hider, s.keptMicropolygons, s.tag, stats);
    s.inFlight = ctx_.submit(cmd);
    s.stats = &stats;
    if (inOrder) {
      out += complete(s, kernels, strings);
      hider.resetDescriptors();
    }
  }
  for (auto& kept : kept_[bucket]) out += complete(*kept, kernels, strings);
  return out;
}

std::string GridBatch::reshadeKept(const KernelCache& kernels, slc::StringTable& strings,
                                   FrameStats& stats, const GridFilter& needed,
                                   const PipelineSwap* swap) {
  bool inOrder = oneAtATime(kernels);
  swap_ = swap;
  std::string out;
  // Grids not needed are marked culled for this pass (the shading kernels skip them),
  // then given back their flags.
  std::vector<std::pair<uint32_t*, uint32_t>> flagsBefore;
  size_t batch = 0;
  for (auto& bucket : kept_)
    for (auto& kept : bucket) {
      Slot& s = *kept;
      auto* records = s.grids.as<uint32_t>();
      for (uint32_t g = 0; g < s.keptGrids; ++g) {
        uint32_t* rec = records + static_cast<size_t>(g) * gridWords_;
        uint32_t& flags = rec[abi::kGridFlags];
        if ((flags & abi::kGridFlagCulled) != 0 ||
            needed(batch, rec[abi::kGridFirstPoint], rec[abi::kGridPointCount]))
          continue;
        flagsBefore.emplace_back(&flags, flags);
        flags |= abi::kGridFlagCulled;
      }
      ++batch;
      VkCommandBuffer cmd = ctx_.begin();
      vk::Context::computeBarrier(cmd);
      s.timer.start(cmd);
      recordShade(cmd, s, stats);
      s.inFlight = ctx_.submit(cmd);
      s.stats = &stats;
      if (inOrder) out += complete(s, kernels, strings);
    }
  for (auto& bucket : kept_)
    for (auto& kept : bucket) out += complete(*kept, kernels, strings);
  for (auto& [word, flags] : flagsBefore) *word = flags;
  swap_ = nullptr;
  return out;
}

std::vector<GridBatch::KeptPlanes> GridBatch::keptPlanes(size_t bucket) const {
  std::vector<KeptPlanes> planes;
  for (const auto& kept : kept_.at(bucket))
    planes.push_back({kept->tag, kept->var.as<const float>(), kept->pointCapacity});
  return planes;
}

void GridBatch::await(Slot& s, FrameStats& stats) {
  if (!s.inFlight) return;
  auto t0 = std::chrono::steady_clock::now();
  ctx_.wait(s.inFlight);
  s.timer.collect();
  account(s, stats);
  stats.shadeSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string GridBatch::drain(const KernelCache& kernels, slc::StringTable& strings) {
  // The older batch first (printf order).
  std::string out;
  for (int i : {current_, current_ ^ 1})
    if (slots_[i]) out += complete(*slots_[i], kernels, strings);
  if (keep_) {
    out += keepSlot(current_, kernels, strings);
    out += keepSlot(current_ ^ 1, kernels, strings);
  }
  return out;
}

}  // namespace slvk
