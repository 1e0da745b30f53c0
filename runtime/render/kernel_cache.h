#pragma once
// The shading kernels of a renderer, built on first use: pipelines are specialised by
// the shader, the ordered light shaders and what the grids let the kernel assume
// (uniform Cs and Os, N = Ng, parameters given per point), so new instances and
// parameter values never need a new kernel; and by whether the frame's records fit the
// uniform buffer (ParamRecords::fitsUniform, a specialisation of the same code).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "glsl_emit.h"
#include "string_table.h"
#include "vk/context.h"

namespace slvk {

std::string variantKey(const slc::KernelVariant& v);

class KernelCache {
 public:
  struct Kernel {
    // Workgroups of kGridMaxPoints lanes, which find their grids in a batch's lane table
    // (prelude.glsl's SLVK_GRID_PACKED: grids of any sizes share workgroups).
    std::unique_ptr<vk::ComputePipeline> pipeline;
    std::vector<slc::PrintSite> prints;
    uint32_t id = 0;  // tags its printf records
  };
  KernelCache(vk::Context& ctx, slc::StringTable& strings) : ctx_(ctx), strings_(strings) {}
  // Throws when the combination cannot be built (a limitation the message names).
  Kernel& get(const slc::ShaderInterface& shader,
              const std::vector<const slc::ShaderInterface*>& lights,
              const slc::KernelVariant& variant, bool recordsUniform);
  // The printf sites of every kernel, by kernel id.
  std::vector<const std::vector<slc::PrintSite>*> printSites() const;
  int probes = 0, built = 0;
  double compileSeconds = 0;

 private:
  vk::Context& ctx_;
  slc::StringTable& strings_;
  std::map<std::string, std::unique_ptr<Kernel>> kernels_;
};

}  // namespace slvk
