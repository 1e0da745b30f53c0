#pragma once
#include <memory>
#include <string>

#include "compiler.h"
#include "render/renderer.h"
#include "vk/context.h"

namespace slvk::test {
// One Vulkan context for the whole test binary (validation on under ctest).
vk::Context& context();
std::string readFile(const std::string& path);
// Compiles a shader from shaders/ or fails the test.
std::shared_ptr<const slc::CompiledShader> standardShader(const std::string& name,
                                                          slc::StringTable& st);

// What rendering a RIB text gave: the last frame's image and statistics, every
// message (the scene's and the renderer's), and each frame's width.
struct RibFrame {
  RenderedImage image;
  FrameStats stats;
  std::vector<std::string> messages;
  int frames = 0;
  std::vector<int> widths;
  double coverage() const;  // the sum of the alpha channel
};
// Renders RIB text (named "test.rib" in messages); files are written only if asked.
RibFrame renderRib(const std::string& rib, bool writeFiles = false);
}  // namespace slvk::test
