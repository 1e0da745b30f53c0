#pragma once
// A headless Vulkan compute context: instance (validation layers on request), the
// best physical device (a GPU, else lavapipe), one compute queue, buffers, pipelines.
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace slvk::vk {

struct ContextOptions {
  bool validation = false;  // also enabled by SLVK_VALIDATION=1
  bool preferCpu = false;   // force lavapipe (SLVK_DEVICE=cpu)
  // A window to present to (slview): the instance extensions its window system needs
  // and a function that makes its surface once the instance exists. The queue then
  // does graphics and presents to it, and the device enables VK_KHR_swapchain.
  std::vector<std::string> instanceExtensions;
  std::function<VkSurfaceKHR(VkInstance)> makeSurface;
};

class Context;

// A host-visible, persistently mapped storage buffer, also readable as a uniform texel
// buffer or a uniform buffer.
class Buffer {
 public:
  Buffer(Context& ctx, VkDeviceSize size);
  ~Buffer();
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* data() const { return mapped_; }
  template <class T>
  T* as() const {
    return static_cast<T*>(mapped_);
  }
  // A view of the whole buffer as texels of `format`, made when first asked for.
  VkBufferView texelView(VkFormat format) const;

 private:
  Context& ctx_;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  mutable std::vector<std::pair<VkFormat, VkBufferView>> views_;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

// How a pipeline's binding reads its buffer: as a storage buffer, as a uniform texel
// buffer of a format, or as a uniform buffer over its first kUniformRange bytes. A
// format converts to a binding (VK_FORMAT_UNDEFINED: storage), so lists of formats
// describe pipelines without uniform buffers.
struct Binding {
  enum class Kind { Storage, Texels, Uniform } kind = Kind::Storage;
  VkFormat format = VK_FORMAT_UNDEFINED;
  Binding() = default;
  Binding(VkFormat f)  // NOLINT(google-explicit-constructor): see above
      : kind(f == VK_FORMAT_UNDEFINED ? Kind::Storage : Kind::Texels), format(f) {}
  static Binding uniform() {
    Binding b;
    b.kind = Kind::Uniform;
    return b;
  }
};
// The bytes a uniform-buffer binding reaches: every device's maxUniformBufferRange is
// at least this (the spec's least, and lavapipe's and NVIDIA's value).
inline constexpr VkDeviceSize kUniformRange = 65536;

// A compute pipeline over N buffers (bindings 0..N-1) with push constants, each bound as
// `bindings` says (storage where it says nothing). On lavapipe (Mesa 22) a read whose
// address differs per lane is a branch per lane from a storage buffer and a vector
// gather from a texel or uniform buffer; a read at an address known to be the same for
// every lane is one scalar load from a uniform buffer anywhere, but from a storage buffer
// only outside control flow (inside, it is the loop over the lanes again).
class ComputePipeline {
 public:
  // `specConstants[i]` specialises constant i (the shading kernels': prelude.glsl's
  // SLVK_GRID_PACKED and SLVK_RECORDS_UNIFORM).
  ComputePipeline(Context& ctx, const std::vector<uint32_t>& spirv, uint32_t bufferCount,
                  uint32_t pushBytes, const std::vector<uint32_t>& specConstants = {},
                  const std::vector<Binding>& bindings = {});
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;
  // Records a dispatch with the given buffers bound (descriptor sets are pooled per pipeline).
  void dispatch(VkCommandBuffer cmd, const std::vector<const Buffer*>& buffers, const void* push,
                uint32_t groupsX, uint32_t groupsY = 1);
  // The same, with the workgroup count read by the device from `args` (a
  // VkDispatchIndirectCommand at byte `offset`), as an earlier pass wrote it.
  void dispatchIndirect(VkCommandBuffer cmd, const std::vector<const Buffer*>& buffers,
                        const void* push, const Buffer& args, VkDeviceSize offset = 0);
  // Frees the pooled descriptor sets (nothing to do with push descriptors).
  void resetDescriptors();

 private:
  // The descriptor write of `buffer` at `binding` (its info or view kept in `info`, `view`).
  void describe(const Buffer& buffer, uint32_t binding, VkDescriptorBufferInfo& info,
                VkBufferView& view, VkWriteDescriptorSet& write) const;
  // Binds the pipeline, its buffers and push constants for the next dispatch.
  void bind(VkCommandBuffer cmd, const std::vector<const Buffer*>& buffers, const void* push);

  Context& ctx_;
  uint32_t bufferCount_;
  uint32_t pushBytes_;
  std::vector<Binding> bindings_;
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
};

class Context {
 public:
  explicit Context(const ContextOptions& opts = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkDevice device() const { return device_; }
  VkInstance instance() const { return instance_; }
  VkQueue queue() const { return queue_; }
  uint32_t queueFamily() const { return queueFamily_; }
  VkSurfaceKHR surface() const { return surface_; }  // null without a window
  VkPhysicalDevice physicalDevice() const { return physical_; }
  const std::string& deviceName() const { return deviceName_; }
  bool isCpu() const { return isCpu_; }
  uint32_t maxTexelBufferElements() const { return maxTexelBufferElements_; }
  uint32_t findMemoryType(uint32_t bits, VkMemoryPropertyFlags flags) const;

  // Records commands into a fresh command buffer, submits and waits.
  template <class F>
  void run(F&& record) {
    VkCommandBuffer cmd = begin();
    record(cmd);
    submitAndWait(cmd);
  }
  VkCommandBuffer begin();
  void submitAndWait(VkCommandBuffer cmd);
  // A command buffer submitted and not yet waited for: the host goes on (dicing the
  // next batch) while the device runs it.
  struct Submission {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    explicit operator bool() const { return cmd != VK_NULL_HANDLE; }
  };
  Submission submit(VkCommandBuffer cmd);
  void wait(Submission& s);  // then frees it; a second wait does nothing
  // VK_KHR_push_descriptor: descriptors recorded into the command buffer, so that
  // submissions in flight need no descriptor pools of their own. Null without it.
  PFN_vkCmdPushDescriptorSetKHR pushDescriptorSet() const { return pushDescriptorSet_; }
  static void computeBarrier(VkCommandBuffer cmd);

  // Messages of severity error reported by the validation layers so far.
  int validationErrors() const { return validationErrors_.load(); }
  bool validationEnabled() const { return validation_; }

 private:
  friend VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                      VkDebugUtilsMessageTypeFlagsEXT,
                                                      const VkDebugUtilsMessengerCallbackDataEXT*,
                                                      void*);
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queueFamily_ = 0;
  VkCommandPool cmdPool_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  PFN_vkCmdPushDescriptorSetKHR pushDescriptorSet_ = nullptr;
  uint32_t maxTexelBufferElements_ = 65536;  // the spec's least
  VkPhysicalDeviceMemoryProperties memProps_{};
  std::string deviceName_;
  bool isCpu_ = false;
  bool validation_ = false;
  std::atomic<int> validationErrors_{0};
};

}  // namespace slvk::vk
