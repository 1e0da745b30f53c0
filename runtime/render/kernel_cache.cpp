#include "render/kernel_cache.h"

#include <chrono>
#include <cstdint>
#include <stdexcept>

#include "compiler.h"
#include "shade/kernel_pipeline.h"

namespace slvk {

std::string variantKey(const slc::KernelVariant& v) {
  std::string key = std::to_string(v.uniformColors) + std::to_string(v.ngIsN);
  for (const auto& [name, plane] : v.paramPlanes) key += "/" + name + "@" + std::to_string(plane);
  for (const auto& [name, plane] : v.outputPlanes) key += "/>" + name + "@" + std::to_string(plane);
  if (v.split != slc::KernelVariant::Split::None)
    key += std::string(v.split == slc::KernelVariant::Split::Record ? "/record:" : "/replay:") +
           v.splitParam + "@" + std::to_string(v.splitPlane);
  return key;
}

KernelCache::Kernel& KernelCache::get(const slc::ShaderInterface& shader,
                                      const std::vector<const slc::ShaderInterface*>& lights,
                                      const slc::KernelVariant& variant, bool recordsUniform) {
  std::string key = std::to_string(reinterpret_cast<uintptr_t>(&shader)) + ":" +
                    variantKey(variant) + (recordsUniform ? "/u" : "/s");
  for (auto* l : lights) key += "," + std::to_string(reinterpret_cast<uintptr_t>(l));
  ++probes;
  auto it = kernels_.find(key);
  if (it != kernels_.end()) return *it->second;
  auto t0 = std::chrono::steady_clock::now();
  slc::KernelSource src = slc::emitKernel(shader, lights, strings_, variant);
  auto k = std::make_unique<Kernel>();
  k->pipeline = buildPipeline(
      ctx_, src.glsl, "the " + shader.name + " kernel", kShadeBuffers, sizeof(abi::ShadePush),
      shadeSpecialisation(/*packed grids*/ true, recordsUniform), shadeBindings());
  k->prints = src.prints;
  k->id = static_cast<uint32_t>(kernels_.size());
  compileSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++built;
  return *(kernels_[key] = std::move(k));
}

std::vector<const std::vector<slc::PrintSite>*> KernelCache::printSites() const {
  std::vector<const std::vector<slc::PrintSite>*> sites(kernels_.size(), nullptr);
  for (const auto& [key, k] : kernels_) sites[k->id] = &k->prints;
  return sites;
}

}  // namespace slvk
