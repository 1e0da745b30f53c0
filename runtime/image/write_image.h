#pragma once
// Writes a rendered image as one display asks (through the image writer process).
#include <string>
#include <vector>

#include "image/image.h"
#include "image/image_writer_protocol.h"
#include "scene/scene.h"

namespace slvk {

// Display types "zfile" and "shadow" write depth maps (with the camera's matrices).
DepthFile depthFileOf(const Options::Display& d);

// One display's channels (by its mode), with exposure and quantisation with dither
// for colour, written by the image writer process (OpenImageIO) to `path`. Returns an error or "".
std::string writeImage(const RenderedImage& img, const Options& opt, const Options::Display& d,
                       const std::string& path);

// Whether writing the displays will need the image process (OpenImageIO): depth maps,
// output variables and depth channels, and names other than .tif. Programs start it
// early when it will (image_io::preload), so that it loads while the frame renders.
bool needsImageProcess(const Options& opt, const std::string& outputPath);

// The output stage: every display of the options; `outputPath`, when not empty,
// replaces the main display's file name (unless that display is a depth map). Errors go to
// `messages`; returns how many displays were not written.
int writeDisplays(const RenderedImage& img, const Options& opt, const std::string& outputPath,
                  std::vector<std::string>& messages);

}  // namespace slvk
