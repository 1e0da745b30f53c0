#include "vk/device_timer.h"

#include <cstdint>

namespace slvk::vk {

DeviceTimer::DeviceTimer(Context& ctx, uint32_t capacity) : ctx_(ctx), capacity_(capacity) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(ctx.physicalDevice(), &props);
  if (!props.limits.timestampComputeAndGraphics) return;
  period_ = static_cast<double>(props.limits.timestampPeriod) * 1e-9;
  VkQueryPoolCreateInfo qi{};
  qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
  qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
  qi.queryCount = capacity;
  if (vkCreateQueryPool(ctx.device(), &qi, nullptr, &pool_) != VK_SUCCESS) pool_ = VK_NULL_HANDLE;
}

DeviceTimer::~DeviceTimer() {
  if (pool_) vkDestroyQueryPool(ctx_.device(), pool_, nullptr);
}

void DeviceTimer::start(VkCommandBuffer cmd) {
  sums_.clear();
  open_ = pool_ != VK_NULL_HANDLE;
  if (!open_) return;
  vkCmdResetQueryPool(cmd, pool_, 0, capacity_);
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, 0);
}

void DeviceTimer::stamp(VkCommandBuffer cmd, double* sum) {
  if (!open_ || sums_.size() + 1 >= capacity_) return;
  sums_.push_back(sum);
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_,
                      static_cast<uint32_t>(sums_.size()));
}

void DeviceTimer::collect() {
  if (!open_ || sums_.empty()) return;
  std::vector<uint64_t> ticks(sums_.size() + 1);
  vkGetQueryPoolResults(ctx_.device(), pool_, 0, static_cast<uint32_t>(ticks.size()),
                        ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
                        VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
  for (size_t i = 0; i < sums_.size(); ++i)
    *sums_[i] += static_cast<double>(ticks[i + 1] - ticks[i]) * period_;
  sums_.clear();
  open_ = false;
}

}  // namespace slvk::vk
