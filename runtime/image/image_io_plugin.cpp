// The image I/O plugin: files through OpenImageIO (image_io_plugin.h).
#include "image/image_io_plugin.h"

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>

namespace {
int fail(char* error, size_t size, const std::string& what) {
  std::snprintf(error, size, "%s", what.c_str());
  return 1;
}
}  // namespace

extern "C" int slvk_write_image(const SlvkImageFile* f, char* error, size_t errorSize) {
  // One thread: OIIO's pool spins and yields while it compresses strips, which took
  // 0.45 s for a 1024x768 TIFF beside the renderer's threads (against 0.04 s alone).
  OIIO::attribute("threads", 1);
  std::string path = f->path;
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return fail(error, errorSize, "cannot write '" + path + "': " + OIIO::geterror());
  OIIO::TypeDesc type = f->format == kSlvkFloat   ? OIIO::TypeDesc::FLOAT
                        : f->format == kSlvkUint8 ? OIIO::TypeDesc::UINT8
                                                  : OIIO::TypeDesc::UINT16;
  OIIO::ImageSpec spec(f->width, f->height, f->channels, type);
  spec.channelnames.clear();
  for (int c = 0; c < f->channels; ++c) spec.channelnames.push_back(f->channelNames[c]);
  spec.alpha_channel = f->alphaChannel;
  spec.z_channel = f->zChannel;
  spec.x = f->x;
  spec.y = f->y;
  spec.full_width = f->fullWidth;
  spec.full_height = f->fullHeight;
  if (!out->open(path, spec))
    return fail(error, errorSize, "cannot write '" + path + "': " + out->geterror());
  bool ok = out->write_image(OIIO::TypeDesc::FLOAT, f->values);
  out->close();
  return ok ? 0 : fail(error, errorSize, "cannot write '" + path + "': " + out->geterror());
}
