#pragma once
// A compute pipeline from generated or embedded GLSL (glslang in process). GLSL that
// does not compile is slvk's own fault: the error says "internal" and what it was.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vk/context.h"

namespace slvk {

// `specConstants` and `bindings` as vk::ComputePipeline takes them.
std::unique_ptr<vk::ComputePipeline> buildPipeline(vk::Context& ctx, const std::string& glsl,
                                                   const std::string& what, uint32_t buffers,
                                                   uint32_t pushBytes,
                                                   const std::vector<uint32_t>& specConstants = {},
                                                   const std::vector<vk::Binding>& bindings = {});

// A shading kernel's buffers: grids, records (the frame's and the instances'), varying
// planes, printf records, then as texels the map texels and the map table
// (glsl_prelude/prelude.glsl and maps.glsl); as texels again (what the kernel reads where
// the address differs per lane) the varying planes, the grids and the object records;
// then the records again as a uniform buffer (its reads at addresses the same for every
// lane).
inline constexpr uint32_t kShadeBuffers = 10;
// Their bindings for buildPipeline.
std::vector<vk::Binding> shadeBindings();
// The specialisation of a shading kernel (prelude.glsl's constants): whether its lanes
// find their grids in a lane table (SLVK_GRID_PACKED), and whether the records lie within
// the uniform buffer's reach (SLVK_RECORDS_UNIFORM: ParamRecords::fitsUniform).
std::vector<uint32_t> shadeSpecialisation(bool packedGrids, bool recordsUniform);

// The cold-start cost of every pipeline built in this process so far: GLSL to SPIR-V
// (glslang), and pipeline creation (SPIR-V to NIR to LLVM on lavapipe, or a hit in
// Mesa's disk cache). Safe to read while pipelines build on other threads.
struct PipelineBuildStats {
  int pipelines = 0;
  double glslangSeconds = 0, createSeconds = 0;
};
PipelineBuildStats pipelineBuildStats();

}  // namespace slvk
