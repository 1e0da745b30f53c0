#include "shade/kernel_pipeline.h"

#include <stdexcept>
#include <vector>

#include "compiler.h"

namespace slvk {

std::unique_ptr<vk::ComputePipeline> buildPipeline(vk::Context& ctx, const std::string& glsl,
                                                   const std::string& what, uint32_t buffers,
                                                   uint32_t pushBytes) {
  std::vector<uint32_t> spv;
  std::string log;
  if (!slc::glslToSpirv(glsl, spv, log))
    throw std::runtime_error("internal: " + what + " does not compile:\n" + log);
  return std::make_unique<vk::ComputePipeline>(ctx, spv, buffers, pushBytes);
}

}  // namespace slvk
