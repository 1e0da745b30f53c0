#include "vk/context.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/memory.h"

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

namespace slvk::vk {

namespace {

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS)
    throw std::runtime_error(std::string("Vulkan: ") + what + " failed (" + std::to_string(r) +
                             ")");
}

bool envOn(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

bool hasLayer(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> props(n);
  vkEnumerateInstanceLayerProperties(&n, props.data());
  for (auto& p : props)
    if (std::strcmp(p.layerName, name) == 0) return true;
  return false;
}

// lavapipe's threads (LP_NUM_THREADS), when the user has not chosen them: two per core.
// llvmpipe (Mesa 22) splits each dispatch into one run of consecutive workgroups per
// thread, each taken once, so that a dispatch lasts as long as its slowest run; with a
// thread per core, a run that shares its core with the host's dicing, or that holds the
// costlier part of the work, leaves the other core idle at the end. With more runs than
// cores, a thread that is done takes the next run. On the project's 2-core machine, 4
// threads against 2 (six rounds alternated): the hider's device time 0.80-0.95x,
// frames 0.81-0.96x. 8 threads gained as much on frames but made the test suite (many
// small dispatches, two processes at a time) 1.45x slower; 4 left it as it was. Read
// when the driver creates its device, so set before the instance.
void spreadLavapipeThreads() {
  if (std::getenv("LP_NUM_THREADS")) return;
  unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  setenv("LP_NUM_THREADS", std::to_string(2u * cores).c_str(), 0);  // (llvmpipe caps it)
}

// Denormal floats flushed to zero (MXCSR's FTZ and DAZ) on this thread while it makes
// the instance and device, and as they were again after: llvmpipe starts its compute
// threads then, they keep the flags they start with, and llvmpipe (Mesa 22) sets these
// for its rasteriser threads only. A denormal operand or result can cost x86 a
// microcode assist, and the compute threads' MXCSR showed the denormal-operand and
// underflow flags set during frames. Vulkan leaves 32-bit denormals to the
// implementation unless a shader asks to preserve them, and GPUs flush them. The bench
// scenes' images are byte-identical; four rounds alternated: frames 0.85-0.90x, hiding
// 0.87-0.92x, filter 0.80-0.90x, shading 0.89-0.92x.
class DenormalsFlushedForNewThreads {
 public:
#if defined(__x86_64__) || defined(__i386__)
  DenormalsFlushedForNewThreads() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFtzDaz); }
  ~DenormalsFlushedForNewThreads() { restore(); }
  void restore() { _mm_setcsr(saved_); }

 private:
  static constexpr unsigned kFtzDaz = 0x8040;  // flush to zero (bit 15), denormals are zero (6)
  unsigned saved_;
#else
  void restore() {}
#endif
};

// Storage buffers of one kernel (push descriptors allow 32 on lavapipe, 32+ on GPUs).
constexpr uint32_t kMaxBindings = 16;

}  // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data,
                                             void* user) {
  auto* ctx = static_cast<Context*>(user);
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    ctx->validationErrors_++;
    std::fprintf(stderr, "slvk: validation error: %s\n", data->pMessage);
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    std::fprintf(stderr, "slvk: validation warning: %s\n", data->pMessage);
  }
  return VK_FALSE;
}

Context::Context(const ContextOptions& opts) {
  spreadLavapipeThreads();
  // (Until the device exists: lavapipe's threads start with the flags of this one.)
  DenormalsFlushedForNewThreads flushing;
  validation_ =
      (opts.validation || envOn("SLVK_VALIDATION")) && hasLayer("VK_LAYER_KHRONOS_validation");
  if ((opts.validation || envOn("SLVK_VALIDATION")) && !validation_)
    std::fprintf(stderr, "slvk: warning: validation layers requested but not installed\n");

  VkApplicationInfo app{};

  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "slvk";
  app.apiVersion = VK_API_VERSION_1_2;
  std::vector<const char*> layers, exts;
  if (validation_) {
    layers.push_back("VK_LAYER_KHRONOS_validation");
    exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  for (const auto& e : opts.instanceExtensions) exts.push_back(e.c_str());
  VkInstanceCreateInfo ici{};
  ici.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  ici.enabledExtensionCount = static_cast<uint32_t>(exts.size());
  ici.ppEnabledExtensionNames = exts.data();
  VkDebugUtilsMessengerCreateInfoEXT dci{};
  dci.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  dci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
  dci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  dci.pfnUserCallback = debugCallback;
  dci.pUserData = this;
  if (validation_) ici.pNext = &dci;
  check(vkCreateInstance(&ici, nullptr, &instance_), "vkCreateInstance");
  if (validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (create) create(instance_, &dci, nullptr, &messenger_);
  }

  if (opts.makeSurface) surface_ = opts.makeSurface(instance_);
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance_, &n, nullptr);
  if (n == 0)
    throw std::runtime_error("Vulkan: no physical device (is mesa-vulkan-drivers installed?)");
  std::vector<VkPhysicalDevice> devs(n);
  vkEnumeratePhysicalDevices(instance_, &n, devs.data());
  bool preferCpu = opts.preferCpu || (std::getenv("SLVK_DEVICE") &&
                                      std::strcmp(std::getenv("SLVK_DEVICE"), "cpu") == 0);
  int best = -1, bestScore = -1;
  for (uint32_t i = 0; i < n; ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devs[i], &p);
    int score = p.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 4
                : p.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 3
                : p.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU            ? 1
                                                                         : 0;
    if (preferCpu && p.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) score = 10;
    VkPhysicalDeviceFeatures f;
    vkGetPhysicalDeviceFeatures(devs[i], &f);
    if (!f.shaderInt64) continue;
    if (score > bestScore) {
      bestScore = score;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) throw std::runtime_error("Vulkan: no device supports 64-bit integers in shaders");
  physical_ = devs[static_cast<size_t>(best)];
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  deviceName_ = props.deviceName;
  maxTexelBufferElements_ = props.limits.maxTexelBufferElements;
  isCpu_ = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memProps_);

  uint32_t qn = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &qn, nullptr);
  std::vector<VkQueueFamilyProperties> qprops(qn);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &qn, qprops.data());
  bool found = false;
  for (uint32_t i = 0; i < qn; ++i) {
    if (!(qprops[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
    if (surface_) {
      // A window: the same queue draws the panel and presents.
      VkBool32 present = VK_FALSE;
      vkGetPhysicalDeviceSurfaceSupportKHR(physical_, i, surface_, &present);
      if (!present || !(qprops[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
    }
    queueFamily_ = i;
    found = true;
    break;
  }
  if (!found)
    throw std::runtime_error(surface_
                                 ? "Vulkan: no queue computes, draws and presents to the window"
                                 : "Vulkan: no compute queue");

  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{};
  qci.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  qci.queueFamilyIndex = queueFamily_;
  qci.queueCount = 1;
  qci.pQueuePriorities = &prio;
  VkPhysicalDeviceVulkan12Features f12{};
  f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
  f12.shaderBufferInt64Atomics = VK_TRUE;
  VkPhysicalDeviceFeatures2 f2{};
  f2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
  f2.pNext = &f12;
  f2.features.shaderInt64 = VK_TRUE;
  uint32_t en = 0;
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &en, nullptr);
  std::vector<VkExtensionProperties> devExts(en);
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &en, devExts.data());
  std::vector<const char*> enable;
  for (const auto& e : devExts)
    if (std::strcmp(e.extensionName, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME) == 0)
      enable.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  if (surface_) enable.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  bool pushDescriptors =
      !enable.empty() && enable[0] == std::string(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  VkDeviceCreateInfo dci2{};
  dci2.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  dci2.pNext = &f2;
  dci2.queueCreateInfoCount = 1;
  dci2.pQueueCreateInfos = &qci;
  dci2.enabledExtensionCount = static_cast<uint32_t>(enable.size());
  dci2.ppEnabledExtensionNames = enable.data();
  check(vkCreateDevice(physical_, &dci2, nullptr, &device_), "vkCreateDevice");
  flushing.restore();
  if (pushDescriptors)
    pushDescriptorSet_ = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);

  VkCommandPoolCreateInfo pci{};

  pci.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = queueFamily_;
  check(vkCreateCommandPool(device_, &pci, nullptr, &cmdPool_), "vkCreateCommandPool");
  VkFenceCreateInfo fci{};
  fci.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  check(vkCreateFence(device_, &fci, nullptr, &fence_), "vkCreateFence");
}

Context::~Context() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    vkDestroyFence(device_, fence_, nullptr);
    vkDestroyCommandPool(device_, cmdPool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

uint32_t Context::findMemoryType(uint32_t bits, VkMemoryPropertyFlags flags) const {
  for (uint32_t i = 0; i < memProps_.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (memProps_.memoryTypes[i].propertyFlags & flags) == flags) return i;
  throw std::runtime_error("Vulkan: no suitable memory type");
}

VkCommandBuffer Context::begin() {
  VkCommandBufferAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  ai.commandPool = cmdPool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  check(vkAllocateCommandBuffers(device_, &ai, &cmd), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vkBeginCommandBuffer(cmd, &bi);
  return cmd;
}

void Context::submitAndWait(VkCommandBuffer cmd) {
  vkEndCommandBuffer(cmd);
  VkSubmitInfo si{};
  si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  check(vkQueueSubmit(queue_, 1, &si, fence_), "vkQueueSubmit");
  check(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  vkResetFences(device_, 1, &fence_);
  vkFreeCommandBuffers(device_, cmdPool_, 1, &cmd);
}

Context::Submission Context::submit(VkCommandBuffer cmd) {
  vkEndCommandBuffer(cmd);
  Submission s{cmd, VK_NULL_HANDLE};
  VkFenceCreateInfo fci{};
  fci.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  check(vkCreateFence(device_, &fci, nullptr, &s.fence), "vkCreateFence");
  VkSubmitInfo si{};
  si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  check(vkQueueSubmit(queue_, 1, &si, s.fence), "vkQueueSubmit");
  return s;
}

void Context::wait(Submission& s) {
  if (!s) return;
  check(vkWaitForFences(device_, 1, &s.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  vkDestroyFence(device_, s.fence, nullptr);
  vkFreeCommandBuffers(device_, cmdPool_, 1, &s.cmd);
  s = {};
}

void Context::computeBarrier(VkCommandBuffer cmd) {
  VkMemoryBarrier mb{};
  mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  // Indirect dispatches read their counts from buffers that kernels write and reset.
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                     VK_ACCESS_UNIFORM_READ_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT |
                     VK_ACCESS_TRANSFER_WRITE_BIT;
  VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                                VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT |
                                VK_PIPELINE_STAGE_TRANSFER_BIT;
  vkCmdPipelineBarrier(cmd, stages, stages, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

Buffer::Buffer(Context& ctx, VkDeviceSize size) : ctx_(ctx), size_(size) {
  VkBufferCreateInfo bci{};
  bci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  bci.size = size;
  bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
              VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
              VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
  bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check(vkCreateBuffer(ctx.device(), &bci, nullptr, &buffer_), "vkCreateBuffer");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
  VkMemoryAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  ai.allocationSize = req.size;
  ai.memoryTypeIndex =
      ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                 VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  check(vkAllocateMemory(ctx.device(), &ai, nullptr, &memory_), "vkAllocateMemory");
  vkBindBufferMemory(ctx.device(), buffer_, memory_, 0);
  check(vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
  // lavapipe's device memory is the process's own: ask for huge pages before the first
  // touch, or faulting in a bucket's sample buffers costs more than clearing them.
  if (ctx.isCpu()) adviseHugePages(mapped_, size);
}

Buffer::~Buffer() {
  for (auto& [format, view] : views_) vkDestroyBufferView(ctx_.device(), view, nullptr);
  vkUnmapMemory(ctx_.device(), memory_);
  vkDestroyBuffer(ctx_.device(), buffer_, nullptr);
  vkFreeMemory(ctx_.device(), memory_, nullptr);
}

VkBufferView Buffer::texelView(VkFormat format) const {
  for (auto& [f, view] : views_)
    if (f == format) return view;
  VkBufferViewCreateInfo vci{};
  vci.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
  vci.buffer = buffer_;
  vci.format = format;
  vci.offset = 0;
  // A view reaches at most the device's texel limit (past it, reads return 0).
  VkDeviceSize texel = format == VK_FORMAT_R32G32B32A32_SFLOAT ? 16
                       : format == VK_FORMAT_R32G32_UINT       ? 8
                                                               : 4;
  VkDeviceSize most = static_cast<VkDeviceSize>(ctx_.maxTexelBufferElements()) * texel;
  vci.range = size_ <= most ? VK_WHOLE_SIZE : most;
  VkBufferView view;
  check(vkCreateBufferView(ctx_.device(), &vci, nullptr, &view), "vkCreateBufferView");
  views_.emplace_back(format, view);
  return view;
}

namespace {
VkDescriptorType descriptorType(const Binding& b) {
  switch (b.kind) {
    case Binding::Kind::Texels:
      return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    case Binding::Kind::Uniform:
      return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    case Binding::Kind::Storage:
      break;
  }
  return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}
}  // namespace

ComputePipeline::ComputePipeline(Context& ctx, const std::vector<uint32_t>& spirv,
                                 uint32_t bufferCount, uint32_t pushBytes,
                                 const std::vector<uint32_t>& specConstants,
                                 const std::vector<Binding>& bindings)
    : ctx_(ctx), bufferCount_(bufferCount), pushBytes_(pushBytes), bindings_(bindings) {
  if (bufferCount > kMaxBindings) throw std::runtime_error("internal: too many kernel bindings");
  bindings_.resize(bufferCount);
  VkDevice dev = ctx.device();
  std::vector<VkDescriptorSetLayoutBinding> layoutBindings(bufferCount);
  for (uint32_t i = 0; i < bufferCount; ++i) {
    layoutBindings[i] = {};
    layoutBindings[i].binding = i;
    layoutBindings[i].descriptorType = descriptorType(bindings_[i]);
    layoutBindings[i].descriptorCount = 1;
    layoutBindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo lci{};
  lci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  if (ctx.pushDescriptorSet()) lci.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  lci.bindingCount = bufferCount;
  lci.pBindings = layoutBindings.data();
  check(vkCreateDescriptorSetLayout(dev, &lci, nullptr, &setLayout_), "descriptor set layout");
  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes};
  VkPipelineLayoutCreateInfo plci{};
  plci.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  plci.setLayoutCount = 1;
  plci.pSetLayouts = &setLayout_;
  plci.pushConstantRangeCount = pushBytes ? 1 : 0;
  plci.pPushConstantRanges = &range;
  check(vkCreatePipelineLayout(dev, &plci, nullptr, &layout_), "pipeline layout");
  VkShaderModuleCreateInfo smci{};
  smci.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  smci.codeSize = spirv.size() * 4;
  smci.pCode = spirv.data();
  VkShaderModule module;
  check(vkCreateShaderModule(dev, &smci, nullptr, &module), "shader module");
  VkComputePipelineCreateInfo cpci{};
  cpci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  cpci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  cpci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  cpci.stage.module = module;
  cpci.stage.pName = "main";
  std::vector<VkSpecializationMapEntry> entries;
  for (uint32_t i = 0; i < specConstants.size(); ++i)
    entries.push_back({i, i * static_cast<uint32_t>(sizeof(uint32_t)), sizeof(uint32_t)});
  VkSpecializationInfo spec{static_cast<uint32_t>(entries.size()), entries.data(),
                            specConstants.size() * sizeof(uint32_t), specConstants.data()};
  if (!specConstants.empty()) cpci.stage.pSpecializationInfo = &spec;
  cpci.layout = layout_;
  VkResult r = vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline_);
  vkDestroyShaderModule(dev, module, nullptr);
  check(r, "compute pipeline");
  if (ctx.pushDescriptorSet()) return;
  VkDescriptorPoolSize ps[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 256 * bufferCount},
                                {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 256 * bufferCount},
                                {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 256 * bufferCount}};
  VkDescriptorPoolCreateInfo dpci{};
  dpci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  dpci.maxSets = 256;
  dpci.poolSizeCount = 3;
  dpci.pPoolSizes = ps;
  check(vkCreateDescriptorPool(dev, &dpci, nullptr, &pool_), "descriptor pool");
}

ComputePipeline::~ComputePipeline() {
  VkDevice dev = ctx_.device();
  if (pool_) vkDestroyDescriptorPool(dev, pool_, nullptr);
  vkDestroyPipeline(dev, pipeline_, nullptr);
  vkDestroyPipelineLayout(dev, layout_, nullptr);
  vkDestroyDescriptorSetLayout(dev, setLayout_, nullptr);
}

void ComputePipeline::resetDescriptors() {
  if (pool_) vkResetDescriptorPool(ctx_.device(), pool_, 0);
}

void ComputePipeline::dispatch(VkCommandBuffer cmd, const std::vector<const Buffer*>& buffers,
                               const void* push, uint32_t groupsX, uint32_t groupsY) {
  bind(cmd, buffers, push);
  vkCmdDispatch(cmd, groupsX, groupsY, 1);
}

void ComputePipeline::dispatchIndirect(VkCommandBuffer cmd,
                                       const std::vector<const Buffer*>& buffers, const void* push,
                                       const Buffer& args, VkDeviceSize offset) {
  bind(cmd, buffers, push);
  vkCmdDispatchIndirect(cmd, args.handle(), offset);
}

void ComputePipeline::describe(const Buffer& buffer, uint32_t binding, VkDescriptorBufferInfo& info,
                               VkBufferView& view, VkWriteDescriptorSet& write) const {
  write = {};
  write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
  write.dstBinding = binding;
  write.descriptorCount = 1;
  const Binding& b = bindings_[binding];
  write.descriptorType = descriptorType(b);
  if (b.kind == Binding::Kind::Texels) {
    view = buffer.texelView(b.format);
    write.pTexelBufferView = &view;
    return;
  }
  if (b.kind == Binding::Kind::Uniform && buffer.size() < kUniformRange)
    throw std::runtime_error("internal: a uniform binding's buffer is smaller than its range");
  info = {buffer.handle(), 0, b.kind == Binding::Kind::Uniform ? kUniformRange : VK_WHOLE_SIZE};
  write.pBufferInfo = &info;
}

void ComputePipeline::bind(VkCommandBuffer cmd, const std::vector<const Buffer*>& buffers,
                           const void* push) {
  if (auto pushSet = ctx_.pushDescriptorSet()) {
    VkDescriptorBufferInfo infos[kMaxBindings];
    VkBufferView views[kMaxBindings];
    VkWriteDescriptorSet writes[kMaxBindings];
    for (uint32_t i = 0; i < bufferCount_; ++i)
      describe(*buffers[i], i, infos[i], views[i], writes[i]);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    pushSet(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, bufferCount_, writes);
    if (pushBytes_)
      vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes_, push);
    return;
  }
  VkDescriptorSetAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  ai.descriptorPool = pool_;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &setLayout_;
  VkDescriptorSet set;
  if (vkAllocateDescriptorSets(ctx_.device(), &ai, &set) != VK_SUCCESS) {
    // The pool is full: the caller waits on every submit, so earlier sets are free.
    resetDescriptors();
    check(vkAllocateDescriptorSets(ctx_.device(), &ai, &set), "descriptor set");
  }
  VkDescriptorBufferInfo infos[kMaxBindings];
  VkBufferView views[kMaxBindings];
  VkWriteDescriptorSet writes[kMaxBindings];
  for (uint32_t i = 0; i < bufferCount_; ++i) {
    describe(*buffers[i], i, infos[i], views[i], writes[i]);
    writes[i].dstSet = set;
  }
  vkUpdateDescriptorSets(ctx_.device(), bufferCount_, writes, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set, 0, nullptr);
  if (pushBytes_)
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes_, push);
}

}  // namespace slvk::vk
