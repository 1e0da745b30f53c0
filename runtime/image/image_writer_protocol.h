#pragma once
// What the image writer process (slvk_image_writer, the one part of slvk that links
// OpenImageIO) is asked to write. OIIO brings some 250 shared libraries, whose
// loading and static constructors take ~0.45 s and ~110 MB on the project's machines,
// and a library loading in a renderer's thread stalls every other thread that needs
// the dynamic loader (Mesa's JIT links each kernel through it). In a process of its
// own it loads on the other core while a frame renders, and stalls nothing.
//
// The protocol over a socket (image_io.cpp): a WriterRequest, then the path, the
// channel names (each ending in '\0') and width * height * channels floats; the
// answer is an int32 status (0: written) and a uint32 length, then that many bytes
// of error message.
#include <sys/socket.h>
#include <sys/types.h>

#include <cstddef>
#include <cstdint>

namespace slvk {

enum class PixelFormat : int32_t { Float = 0, Uint8 = 1, Uint16 = 2 };

// A file to write: `values` are width * height * channels floats; [0, 1] maps onto the
// integer formats.
struct ImageFile {
  const char* path;
  int width, height, channels;
  int x, y, fullWidth, fullHeight;  // the data window's place in the display window
  PixelFormat format;
  const char* const* channelNames;
  int alphaChannel, zChannel;  // -1 when absent
  const float* values;
};

struct WriterRequest {
  static constexpr uint32_t kMagic = 0x534c5657;  // "SLVW"
  uint32_t magic = kMagic;
  int32_t width, height, channels, x, y, fullWidth, fullHeight, format, alphaChannel, zChannel;
  uint32_t pathBytes, namesBytes;
};

// Whole messages over the socket, for both ends. MSG_NOSIGNAL: a peer that has gone
// is an error returned, not SIGPIPE.
inline bool sendAll(int fd, const void* data, size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w <= 0) return false;
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}
inline bool receiveAll(int fd, void* data, size_t n) {
  auto* p = static_cast<char*>(data);
  while (n > 0) {
    ssize_t r = ::recv(fd, p, n, 0);
    if (r <= 0) return false;
    p += r;
    n -= static_cast<size_t>(r);
  }
  return true;
}

}  // namespace slvk
