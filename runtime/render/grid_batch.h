#pragma once
// A batch of grids on the device, the unit of the dice, shade and hide stages. Grids
// are diced into the batch's planes (dice.cpp) behind the run of grids they can share
// a dispatch with; a flush (shade.cpp) runs every run's displacement, then surface
// (its lights compiled in), then atmosphere kernels, and records the hider's passes
// over the shaded batch, all in one submit.
#include <cstdint>
#include <string>
#include <vector>

#include "render/frame_stats.h"
#include "render/hider.h"
#include "render/kernel_cache.h"
#include "render/split.h"
#include "shade/print_buffer.h"
#include "vk/device_timer.h"

namespace slvk {

class GridBatch {
 public:
  static constexpr uint32_t kGrids = 1024;

  GridBatch(vk::Context& ctx, const FramePlan& plan, vk::Buffer& params, PrintBuffer& prints,
            vk::DeviceTimer& timer);
  bool full() const { return used_ == kGrids; }
  // Dices the grid into the next slot of the batch (dice.cpp).
  void add(GridRef& ref, FrameStats& stats);
  // Shades the batch and records the hider over it (shade.cpp); returns printf output.
  std::string flush(Hider& hider, const KernelCache& kernels, slc::StringTable& strings,
                    FrameStats& stats);

 private:
  // A shader run over a range's grids with an instance record of its own.
  struct Stage {
    vk::ComputePipeline* pipeline = nullptr;
    uint32_t base = 0;
    bool operator!=(const Stage& o) const { return pipeline != o.pipeline || base != o.base; }
  };
  // A run of grids shaded by one dispatch: same kernels and same instances.
  struct Range {
    vk::ComputePipeline* pipeline;
    abi::ShadePush push;
    Stage displace, atmos;
  };
  void dispatchStage(VkCommandBuffer cmd, Stage Range::*stage);

  vk::Context& ctx_;
  vk::Buffer& params_;
  PrintBuffer& prints_;
  vk::DeviceTimer& timer_;
  uint32_t gridWords_, stride_;
  vk::Buffer grids_, var_;
  vk::Buffer mpStart_;  // the first micropolygon of each grid, for the hider
  uint32_t micropolygons_ = 0;
  std::vector<Range> ranges_;
  uint32_t used_ = 0, batchTag_ = 0;
};

}  // namespace slvk
