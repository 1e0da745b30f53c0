#pragma once
// Helpers of the runtime tests: one Vulkan context, RIB renders.
#include <functional>
#include <memory>
#include <string>

#include "compile_util.h"
#include "render/renderer.h"
#include "vk/context.h"

namespace slvk::test {
// One Vulkan context for the whole test binary (validation on under ctest).
vk::Context& context();

// What rendering a RIB text gave: the last frame's image and statistics, every
// message (the scene's and the renderer's), and each frame's width.
struct RibFrame {
  RenderedImage image;
  FrameStats stats;
  std::vector<std::string> messages;
  int frames = 0;
  std::vector<int> widths;
  double coverage() const;          // the sum of the alpha channel
  std::string allMessages() const;  // every message, a line each
};
// Renders RIB text (named "test.rib" in messages); files are written only if asked.
RibFrame renderRib(const std::string& rib, bool writeFiles = false);
// A frame of 64x64 pixels seeing [-2, 2]^2 orthographically (16 pixels a unit), 4x4
// samples box-filtered to float pixels: `head` before it, `body` in its world.
RibFrame renderOrtho64(const std::string& body, const std::string& head = "");
// The same frame through the C binding (ri.h): `options` before WorldBegin, `world` in
// it; the rgba pixels as the file holds them (empty if none was written).
std::vector<float> riOrtho64(const std::function<void()>& options,
                             const std::function<void()>& world);
// The same camera over [-2, 2]^2 at `pixels` square and `samples` x `samples` a pixel.
std::vector<float> riOrthoImage(int pixels, int samples, const std::function<void()>& options,
                                const std::function<void()>& world);
// The rgba of the pixel holding (x, y) in such a frame.
const float* orthoPixel(const RibFrame& f, float x, float y);
// A string parameter value, as a RIB parameter list gives it.
ParamValue stringParam(const std::string& name, const std::string& value);
}  // namespace slvk::test
