#pragma once
// Device time of the spans of a command buffer, from timestamp queries: a frame's
// stages that share one submit (shade, hide; resolve, filter) are timed apart.
// Where the queue has no timestamps the spans read zero.
#include <vulkan/vulkan.h>

#include <vector>

#include "vk/context.h"

namespace slvk::vk {

class DeviceTimer {
 public:
  explicit DeviceTimer(Context& ctx, uint32_t capacity = 64);
  ~DeviceTimer();
  DeviceTimer(const DeviceTimer&) = delete;
  DeviceTimer& operator=(const DeviceTimer&) = delete;

  // Opens a command buffer's spans: resets the queries and writes the first stamp.
  void start(VkCommandBuffer cmd);
  // Ends the span that began at the previous stamp; its seconds are added to *sum
  // by collect().
  void stamp(VkCommandBuffer cmd, double* sum);
  // After the command buffer has completed: adds each span's seconds to its sum.
  void collect();

 private:
  Context& ctx_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t capacity_;
  double period_ = 0;          // seconds per tick
  std::vector<double*> sums_;  // the span ending at stamp i + 1
  bool open_ = false;
};

}  // namespace slvk::vk
