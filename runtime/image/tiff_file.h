#pragma once
// Baseline TIFF pictures written by the renderer itself: the common display (8-bit,
// 16-bit or float RGB, RGBA or A, the whole frame, to a .tif or .tiff name) needs no
// image process. Starting that process loads OpenImageIO and its ~300 libraries, about
// half a second of a 2-core machine, longer than rendering the demo frame.
#include <string>

#include "image/image_writer_protocol.h"

namespace slvk::tiff_file {

// Whether `file` is such a picture (else the image process writes it).
bool writesNatively(const ImageFile& file);
// Whether a picture of this name can be (a .tif or .tiff).
bool nativeName(const std::string& path);
// Writes it uncompressed, to a temporary file renamed over `file.path` when complete (a
// failed write leaves what was there); returns an error or "".
std::string write(const ImageFile& file);

}  // namespace slvk::tiff_file
