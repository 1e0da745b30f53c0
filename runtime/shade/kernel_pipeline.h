#pragma once
// A compute pipeline from generated or embedded GLSL (glslang in process). GLSL that
// does not compile is slvk's own fault: the error says "internal" and what it was.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vk/context.h"

namespace slvk {

// `gridSlot`, when not 0, specialises how a shading kernel's lanes find their grids
// (constant 0, prelude.glsl's SLVK_GRID_PACKED);
// `texelFormats` makes bindings uniform texel buffers (vk::ComputePipeline).
std::unique_ptr<vk::ComputePipeline> buildPipeline(vk::Context& ctx, const std::string& glsl,
                                                   const std::string& what, uint32_t buffers,
                                                   uint32_t pushBytes, uint32_t gridSlot = 0,
                                                   const std::vector<VkFormat>& texelFormats = {});

// A shading kernel's buffers: grids, parameters, varying planes, printf records, map
// texels, the map table (glsl_prelude/prelude.glsl and maps.glsl), then as texels
// (what the kernel reads where the address differs per lane) the varying planes, the
// grids and the parameters.
inline constexpr uint32_t kShadeBuffers = 9;
// Their formats for buildPipeline: storage buffers, then the texels'.
std::vector<VkFormat> shadeBufferFormats();

// The cold-start cost of every pipeline built in this process so far: GLSL to SPIR-V
// (glslang), and pipeline creation (SPIR-V to NIR to LLVM on lavapipe, or a hit in
// Mesa's disk cache). Safe to read while pipelines build on other threads.
struct PipelineBuildStats {
  int pipelines = 0;
  double glslangSeconds = 0, createSeconds = 0;
};
PipelineBuildStats pipelineBuildStats();

}  // namespace slvk
