#pragma once
// A compute pipeline from generated or embedded GLSL (glslang in process). GLSL that
// does not compile is slvk's own fault: the error says "internal" and what it was.
#include <cstdint>
#include <memory>
#include <string>

#include "vk/context.h"

namespace slvk {

std::unique_ptr<vk::ComputePipeline> buildPipeline(vk::Context& ctx, const std::string& glsl,
                                                   const std::string& what, uint32_t buffers,
                                                   uint32_t pushBytes);

}  // namespace slvk
