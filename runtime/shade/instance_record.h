#pragma once
// The record a kernel reads for one shader instance: shader->current and its inverse,
// the bits of the parameters given, then the given values (points, vectors and
// normals moved from shader space into current space).
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "shader_interface.h"
#include "string_table.h"

namespace slvk {

std::vector<uint32_t> buildInstanceRecord(const slc::ShaderInterface& shader,
                                          const ParamList& params, const glm::mat4& shaderToCurrent,
                                          slc::StringTable& strings,
                                          const std::function<void(const std::string&)>& warn);

}  // namespace slvk
