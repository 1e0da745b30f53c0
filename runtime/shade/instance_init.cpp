#include "shade/instance_init.h"

#include <stdexcept>

#include "compiler.h"
#include "shade/kernel_pipeline.h"

namespace slvk {

InstanceInitializer::InstanceInitializer(vk::Context& ctx, slc::StringTable& strings)
    : ctx_(ctx), strings_(strings), dummy_(std::make_unique<vk::Buffer>(ctx, 256)) {}

InstanceInitializer::~InstanceInitializer() = default;

vk::ComputePipeline& InstanceInitializer::pipeline(const slc::ShaderInterface& s) {
  auto& p = pipelines_[&s];
  if (!p) {
    p = buildPipeline(ctx_, slc::emitInstanceInitKernel(s, strings_).glsl,
                      "the instance kernel of '" + s.name + "'", 4, sizeof(abi::ShadePush));
    ++built_;
  }
  return *p;
}

void InstanceInitializer::run(
    vk::Buffer& params,
    const std::vector<std::pair<const slc::ShaderInterface*, uint32_t>>& instances) {
  if (instances.empty()) return;
  std::vector<vk::ComputePipeline*> used;
  for (auto& [s, base] : instances) used.push_back(&pipeline(*s));
  // Records do not overlap, so the dispatches need no barriers between them.
  for (size_t start = 0; start < instances.size(); start += 200) {
    size_t end = std::min(instances.size(), start + 200);
    ctx_.run([&](VkCommandBuffer cmd) {
      for (size_t i = start; i < end; ++i) {
        abi::ShadePush push{};
        push.surfaceBase = instances[i].second;
        // Binding 3 takes the printf records of defaults that print (not shown).
        used[i]->dispatch(cmd, {dummy_.get(), &params, dummy_.get(), dummy_.get()}, &push, 1);
      }
      vk::Context::computeBarrier(cmd);
    });
    for (auto* p : used) p->resetDescriptors();
  }
}

}  // namespace slvk
