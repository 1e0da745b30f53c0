#pragma once
// Reads ASCII RIB and drives the Scene with it. Errors name the file and line and
// never stop the rest of the scene from rendering.
#include <string>

#include "scene/scene.h"

namespace slvk {

// Returns the number of errors reported through the scene's message sink.
int readRib(Scene& scene, const std::string& path);
int readRibText(Scene& scene, const std::string& name, const std::string& text);

}  // namespace slvk
