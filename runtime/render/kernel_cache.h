#pragma once
// The shading kernels of a renderer, built on first use: pipelines are specialised by
// the shader, the ordered light shaders and what the grids let the kernel assume
// (uniform Cs and Os, N = Ng, parameters given per point), so new instances and
// parameter values never need a new kernel.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "glsl_emit.h"
#include "string_table.h"
#include "vk/context.h"

namespace slvk {

std::string variantKey(const slc::KernelVariant& v);

// A shading kernel's buffers: grids, parameters, varying planes, printf records, map
// texels and the map table (glsl_prelude/prelude.glsl and maps.glsl).
constexpr uint32_t kShadeBuffers = 6;

class KernelCache {
 public:
  struct Kernel {
    std::unique_ptr<vk::ComputePipeline> pipeline;  // workgroups of kGridMaxPoints
    std::vector<slc::PrintSite> prints;
    uint32_t id = 0;  // tags its printf records
    // Grids of at most `points` points share a workgroup of kGridMaxPoints lanes in
    // slots of this many lanes, a power of two from 4 up (on lavapipe a workgroup costs
    // ~30 us of dispatch, as much as shading 256 points of plastic).
    static uint32_t slotLanes(int points);
    // The pipeline for that packing; the packed ones are built when first asked for.
    vk::ComputePipeline& forPoints(vk::Context& ctx, int points);

   private:
    friend class KernelCache;
    std::string glsl_, what_;
    std::unique_ptr<vk::ComputePipeline> packed_[6];  // slots of 4, 8, ..., 128 lanes
  };
  KernelCache(vk::Context& ctx, slc::StringTable& strings) : ctx_(ctx), strings_(strings) {}
  // Throws when the combination cannot be built (a limitation the message names).
  Kernel& get(const slc::ShaderInterface& shader,
              const std::vector<const slc::ShaderInterface*>& lights,
              const slc::KernelVariant& variant);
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
