#pragma once
// The host side of the image I/O plugin (image_io_plugin.h): found next to this
// build's libraries (or at $SLVK_IMAGE_IO), loaded once, on a thread of its own when
// preloaded, else at the first use.
#include <string>

#include "image/image_io_plugin.h"

namespace slvk::image_io {

// Starts loading the plugin in the background (programs call it early; it returns
// at once, and a second call does nothing). While it loads, creating a thread or
// loading a library waits for it (the dynamic loader's lock): start other threads
// first.
void preload();
// Writes a file through the plugin; returns an error or "".
std::string write(const SlvkImageFile& file);

}  // namespace slvk::image_io
