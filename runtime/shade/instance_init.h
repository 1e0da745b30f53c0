#pragma once
// Runs the instance-initialisation kernels: each instance record in the parameter
// buffer gets the defaults of its parameters that were not given, evaluated once
// (the paper's elaboration of an instance), so shading kernels only load them.
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "shader_interface.h"
#include "string_table.h"
#include "vk/context.h"

namespace slvk {

class InstanceInitializer {
 public:
  InstanceInitializer(vk::Context& ctx, slc::StringTable& strings);
  ~InstanceInitializer();
  // Fills the records at the given word offsets of `params` (one submit).
  void run(vk::Buffer& params,
           const std::vector<std::pair<const slc::ShaderInterface*, uint32_t>>& instances);
  int kernelsBuilt() const { return built_; }

 private:
  vk::ComputePipeline& pipeline(const slc::ShaderInterface& s);
  vk::Context& ctx_;
  slc::StringTable& strings_;
  std::map<const slc::ShaderInterface*, std::unique_ptr<vk::ComputePipeline>> pipelines_;
  std::unique_ptr<vk::Buffer> dummy_;
  int built_ = 0;
};

}  // namespace slvk
