#pragma once
// Helpers of the compiler-only tests (no Vulkan).
#include <memory>
#include <string>

#include "compiler.h"

namespace slvk::test {
std::string readFile(const std::string& path);
// Compiles a shader from shaders/ or fails the test.
std::shared_ptr<const slc::ShaderInterface> standardShader(const std::string& name,
                                                           slc::StringTable& st);
}  // namespace slvk::test
