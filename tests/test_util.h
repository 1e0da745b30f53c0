#pragma once
#include <memory>
#include <string>

#include "compiler.h"
#include "vk/context.h"

namespace slvk::test {
// One Vulkan context for the whole test binary (validation on under ctest).
vk::Context& context();
std::string readFile(const std::string& path);
// Compiles a shader from shaders/ or fails the test.
std::shared_ptr<const slc::CompiledShader> standardShader(const std::string& name,
                                                          slc::StringTable& st);
}  // namespace slvk::test
