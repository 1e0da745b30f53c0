// slvk_image_writer: writes the renderer's images through OpenImageIO, in a process
// of its own (image_writer_protocol.h). Reads requests on stdin, answers on stdout
// (both the renderer's socket), exits at end of input.
#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <string>
#include <vector>

#include "image/image_writer_protocol.h"

namespace {

std::string writeFile(const slvk::WriterRequest& q, const std::string& path,
                      const std::vector<std::string>& names, const std::vector<float>& values) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return "cannot write '" + path + "': " + OIIO::geterror();
  OIIO::TypeDesc type = q.format == int(slvk::PixelFormat::Float)   ? OIIO::TypeDesc::FLOAT
                        : q.format == int(slvk::PixelFormat::Uint8) ? OIIO::TypeDesc::UINT8
                                                                    : OIIO::TypeDesc::UINT16;
  OIIO::ImageSpec spec(q.width, q.height, q.channels, type);
  spec.channelnames = names;
  spec.alpha_channel = q.alphaChannel;
  spec.z_channel = q.zChannel;
  spec.x = q.x;
  spec.y = q.y;
  spec.full_width = q.fullWidth;
  spec.full_height = q.fullHeight;
  if (!out->open(path, spec)) return "cannot write '" + path + "': " + out->geterror();
  bool ok = out->write_image(OIIO::TypeDesc::FLOAT, values.data());
  out->close();
  return ok ? "" : "cannot write '" + path + "': " + out->geterror();
}

}  // namespace

int main() {
  // One thread: OIIO's pool spins and yields while it compresses strips, which took
  // 0.45 s for a 1024x768 TIFF beside the renderer's threads (against 0.04 s alone).
  OIIO::attribute("threads", 1);
  for (;;) {
    slvk::WriterRequest q;
    if (!slvk::receiveAll(0, &q, sizeof q)) return 0;  // the renderer is done
    if (q.magic != slvk::WriterRequest::kMagic || q.width <= 0 || q.height <= 0 ||
        q.channels <= 0 || q.channels > 64 || q.pathBytes > 65536 || q.namesBytes > 65536)
      return 2;
    std::string path(q.pathBytes, '\0'), names(q.namesBytes, '\0');
    std::vector<float> values(static_cast<size_t>(q.width) * q.height * q.channels);
    if (!slvk::receiveAll(0, path.data(), path.size()) ||
        !slvk::receiveAll(0, names.data(), names.size()) ||
        !slvk::receiveAll(0, values.data(), values.size() * sizeof(float)))
      return 2;
    std::vector<std::string> channelNames;
    for (size_t at = 0; at < names.size();) {
      size_t end = names.find('\0', at);
      if (end == std::string::npos) end = names.size();
      channelNames.push_back(names.substr(at, end - at));
      at = end + 1;
    }
    channelNames.resize(static_cast<size_t>(q.channels));
    std::string error = writeFile(q, path, channelNames, values);
    int32_t status = error.empty() ? 0 : 1;
    uint32_t len = static_cast<uint32_t>(error.size());
    if (!slvk::sendAll(1, &status, 4) || !slvk::sendAll(1, &len, 4) ||
        !slvk::sendAll(1, error.data(), len))
      return 2;
  }
}
