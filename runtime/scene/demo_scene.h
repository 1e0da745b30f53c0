#pragma once
#include "scene/scene.h"

namespace slvk {
// The built-in demo: Newell's teapot in plastic on a ground plane, lit by a
// spotlight, a distant light and an ambient light; 640x480, PixelSamples 4 4.
void buildDemoScene(Scene& scene, const std::string& output);
}  // namespace slvk
