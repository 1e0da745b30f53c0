#pragma once
// Writes a rendered image through OpenImageIO, as one display asks.
#include <string>

#include "image/image.h"
#include "scene/scene.h"

namespace slvk {

// One display's channels (by its mode), with exposure and quantisation with dither
// for colour, written through OpenImageIO to `path`. Returns an error or "".
std::string writeImage(const RenderedImage& img, const Options& opt, const Options::Display& d,
                       const std::string& path);

}  // namespace slvk
