#pragma once
// The host side of the image writer process (image_writer_protocol.h): found in this
// build (or at $SLVK_IMAGE_WRITER), started once, early when asked, else at the
// first write.
#include <string>

#include "image/image_writer_protocol.h"

namespace slvk::image_io {

// Starts the writer process now, so that OpenImageIO loads on another core while
// the scene is read and rendered (programs call it early; a second call does nothing).
void preload();
// Writes a file through the writer; returns an error or "".
std::string write(const ImageFile& file);

}  // namespace slvk::image_io
