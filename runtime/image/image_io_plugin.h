#pragma once
// The interface of the image I/O plugin (libslvk_image_io.so), the one part of slvk
// that links OpenImageIO. OIIO brings some 250 shared libraries whose loading and
// static constructors take ~0.45 s on the project's machines; as a plugin it loads
// on a thread of its own while a frame renders (image_io.h), not before main().
// A C interface, so that host and plugin share no C++ types.
#include <cstddef>

extern "C" {

enum SlvkPixelFormat { kSlvkFloat = 0, kSlvkUint8 = 1, kSlvkUint16 = 2 };

struct SlvkImageFile {
  const char* path;
  int width, height, channels;
  int x, y, fullWidth, fullHeight;  // the data window's place in the display window
  int format;                       // SlvkPixelFormat of the file
  const char* const* channelNames;
  int alphaChannel, zChannel;  // -1 when absent
  const float* values;         // width * height * channels; [0, 1] maps onto integer formats
};

// Writes the file; returns 0, or 1 with a message in `error`.
typedef int (*SlvkWriteImageFn)(const SlvkImageFile* file, char* error, size_t errorSize);
int slvk_write_image(const SlvkImageFile* file, char* error, size_t errorSize);
}
