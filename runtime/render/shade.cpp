// The shade stage: the kernels of a batch's runs, in one submit with the hider's passes.
#include <chrono>

#include "render/grid_batch.h"

namespace slvk {

void GridBatch::dispatchStage(VkCommandBuffer cmd, Stage Range::*stage) {
  bool ran = false;
  for (const Range& r : ranges_) {
    const Stage& st = r.*stage;
    if (!st.pipeline) continue;
    abi::ShadePush sp = r.push;
    sp.surfaceBase = st.base;
    st.pipeline->dispatch(cmd, {&grids_, &params_, &var_, &prints_.buffer()}, &sp, sp.gridCount);
    ran = true;
  }
  if (ran) vk::Context::computeBarrier(cmd);
}

std::string GridBatch::flush(Hider& hider, const KernelCache& kernels, slc::StringTable& strings,
                             FrameStats& stats) {
  if (used_ == 0) return "";
  auto t0 = std::chrono::steady_clock::now();
  ctx_.run([&](VkCommandBuffer cmd) {
    timer_.start(cmd);
    // Every run's displacement, then surfaces, then atmospheres (Ci, Oi before the
    // hider); a barrier after each stage that ran.
    dispatchStage(cmd, &Range::displace);
    for (const Range& r : ranges_)
      r.pipeline->dispatch(cmd, {&grids_, &params_, &var_, &prints_.buffer()}, &r.push,
                           r.push.gridCount);
    vk::Context::computeBarrier(cmd);
    dispatchStage(cmd, &Range::atmos);
    timer_.stamp(cmd, &stats.device.shade);
    mpStart_.as<uint32_t>()[used_] = micropolygons_;
    hider.record(cmd, grids_, var_, mpStart_, micropolygons_, stride_, gridWords_, used_,
                 batchTag_++);
    timer_.stamp(cmd, &stats.device.hide);
  });
  timer_.collect();
  for (const Range& r : ranges_) {
    r.pipeline->resetDescriptors();
    for (const Stage* st : {&r.displace, &r.atmos})
      if (st->pipeline) st->pipeline->resetDescriptors();
  }
  hider.resetDescriptors();
  stats.shadeSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ranges_.clear();
  used_ = 0;
  micropolygons_ = 0;
  // printf output of this batch, in point order.
  return prints_.flush(kernels.printSites(), strings);
}

}  // namespace slvk
