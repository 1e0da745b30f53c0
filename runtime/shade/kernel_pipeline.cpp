#include "shade/kernel_pipeline.h"

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "compiler.h"
#include "spirv_cache.h"

namespace slvk {

namespace {
std::mutex statsMutex;
PipelineBuildStats totals;

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

std::unique_ptr<vk::ComputePipeline> buildPipeline(vk::Context& ctx, const std::string& glsl,
                                                   const std::string& what, uint32_t buffers,
                                                   uint32_t pushBytes,
                                                   const std::vector<uint32_t>& specConstants,
                                                   const std::vector<vk::Binding>& bindings) {
  auto t0 = std::chrono::steady_clock::now();
  std::vector<uint32_t> spv;
  if (auto cached = slc::spirv_cache::load(glsl)) {
    spv = std::move(*cached);
  } else {
    std::string log;
    if (!slc::glslToSpirv(glsl, spv, log))
      throw std::runtime_error("internal: " + what + " does not compile:\n" + log);
    slc::spirv_cache::store(glsl, spv);
  }
  double glslang = since(t0);
  t0 = std::chrono::steady_clock::now();
  auto p =
      std::make_unique<vk::ComputePipeline>(ctx, spv, buffers, pushBytes, specConstants, bindings);
  double create = since(t0);
  std::lock_guard<std::mutex> lock(statsMutex);
  ++totals.pipelines;
  totals.glslangSeconds += glslang;
  totals.createSeconds += create;
  return p;
}

std::vector<vk::Binding> shadeBindings() {
  std::vector<vk::Binding> b(kShadeBuffers);
  b[4] = b[6] = VK_FORMAT_R32_SFLOAT;
  b[5] = b[7] = b[8] = VK_FORMAT_R32_UINT;
  b[9] = vk::Binding::uniform();
  return b;
}

std::vector<uint32_t> shadeSpecialisation(bool packedGrids, bool recordsUniform) {
  return {packedGrids ? 1u : 0u, recordsUniform ? 1u : 0u};
}

PipelineBuildStats pipelineBuildStats() {
  std::lock_guard<std::mutex> lock(statsMutex);
  return totals;
}

}  // namespace slvk
