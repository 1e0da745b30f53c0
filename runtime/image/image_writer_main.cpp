// slvk_image_writer: the renderer's image process (image_writer_protocol.h). It writes
// images, makes maps and reads them through OpenImageIO; it reads requests on stdin,
// answers on stdout (both the renderer's socket) and exits at end of input.
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "image/image_writer_protocol.h"
#include "image/map_files.h"

namespace {

using slvk::receiveAll;
using slvk::sendAll;

std::string writeFile(const slvk::WriterRequest& q, const std::string& path,
                      const std::vector<std::string>& names, const std::vector<float>& values) {
  bool depth = q.depthFile != slvk::DepthFile::None;
  // Depth files are float TIFFs whatever their name says (".z" would pick IFF).
  auto out = depth ? OIIO::ImageOutput::create("tiff") : OIIO::ImageOutput::create(path);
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
  if (depth) {
    spec.attribute("worldtocamera", OIIO::TypeMatrix, q.worldToCamera);
    spec.attribute("worldtoscreen", OIIO::TypeMatrix, q.worldToScreen);
    if (q.depthFile == slvk::DepthFile::Shadow) spec.attribute("textureformat", "Shadow");
  }
  // Written beside the picture under a temporary name that keeps its extension (the
  // format comes from it), then renamed over it: a failed write leaves what was there.
  std::filesystem::path p(path);
  std::string temp = (p.parent_path() / (p.stem().string() + ".partial-" +
                                         std::to_string(::getpid()) + p.extension().string()))
                         .string();
  if (!out->open(temp, spec)) return "cannot write '" + path + "': " + out->geterror();
  bool ok = out->write_image(OIIO::TypeDesc::FLOAT, values.data());
  ok = out->close() && ok;
  std::string error = ok ? "" : "cannot write '" + path + "': " + out->geterror();
  std::error_code ec;
  if (ok) std::filesystem::rename(temp, path, ec);
  if (ok && ec) error = "cannot write '" + path + "': " + ec.message();
  if (!error.empty()) std::filesystem::remove(temp, ec);
  return error;
}

bool reply(const std::string& error) {
  int32_t status = error.empty() ? 0 : 1;
  uint32_t len = static_cast<uint32_t>(error.size());
  return sendAll(1, &status, 4) && sendAll(1, &len, 4) && sendAll(1, error.data(), len);
}

bool receiveString(uint32_t bytes, std::string& s) {
  if (bytes > 65536) return false;
  s.assign(bytes, '\0');
  return receiveAll(0, s.data(), bytes);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> parts;
  for (size_t at = 0; at < s.size();) {
    size_t end = s.find('\0', at);
    if (end == std::string::npos) end = s.size();
    parts.push_back(s.substr(at, end - at));
    at = end + 1;
  }
  return parts;
}

bool serveWrite() {
  slvk::WriterRequest q;
  if (!receiveAll(0, &q, sizeof q)) return false;
  if (q.width <= 0 || q.height <= 0 || q.channels <= 0 || q.channels > 64) return false;
  std::string path, names;
  std::vector<float> values(static_cast<size_t>(q.width) * q.height * q.channels);
  if (!receiveString(q.pathBytes, path) || !receiveString(q.namesBytes, names) ||
      !receiveAll(0, values.data(), values.size() * sizeof(float)))
    return false;
  std::vector<std::string> channelNames = split(names);
  channelNames.resize(static_cast<size_t>(q.channels));
  return reply(writeFile(q, path, channelNames, values));
}

bool serveMakeMap() {
  slvk::MakeMapHead h;
  if (!receiveAll(0, &h, sizeof h)) return false;
  slvk::MakeMapRequest q;
  std::string inputs;
  if (!receiveString(h.inputsBytes, inputs) || !receiveString(h.outputBytes, q.output) ||
      !receiveString(h.filterBytes, q.filter) || !receiveString(h.formatBytes, q.format))
    return false;
  q.inputs = split(inputs);
  q.kind = static_cast<slvk::MakeMapRequest::Kind>(h.kind);
  q.smode = static_cast<slvk::MapWrap>(h.smode);
  q.tmode = static_cast<slvk::MapWrap>(h.tmode);
  q.swidth = h.swidth, q.twidth = h.twidth, q.fov = h.fov;
  return reply(slvk::map_files::make(q));
}

bool serveReadMap() {
  uint32_t len = 0;
  std::string path;
  if (!receiveAll(0, &len, 4) || !receiveString(len, path)) return false;
  slvk::MapImage m;
  std::string error = slvk::map_files::read(path, m);
  if (!reply(error)) return false;
  if (!error.empty()) return true;
  slvk::MapHead h{};
  h.kind = static_cast<int32_t>(m.kind);
  h.channels = m.channels;
  h.smode = static_cast<int32_t>(m.smode);
  h.tmode = static_cast<int32_t>(m.tmode);
  h.hasMatrices = m.hasMatrices;
  h.levels = static_cast<int32_t>(m.levels.size());
  std::copy(m.worldToCamera, m.worldToCamera + 16, h.worldToCamera);
  std::copy(m.worldToScreen, m.worldToScreen + 16, h.worldToScreen);
  h.formatBytes = static_cast<uint32_t>(m.format.size());
  if (!sendAll(1, &h, sizeof h) || !sendAll(1, m.format.data(), m.format.size())) return false;
  for (const auto& l : m.levels) {
    int32_t wh[2] = {l.width, l.height};
    if (!sendAll(1, wh, sizeof wh) || !sendAll(1, l.texels.data(), l.texels.size() * sizeof(float)))
      return false;
  }
  return true;
}

}  // namespace

int main() {
  // One thread: OIIO's pool spins and yields while it compresses strips, which took
  // 0.45 s for a 1024x768 TIFF beside the renderer's threads (against 0.04 s alone).
  OIIO::attribute("threads", 1);
  for (;;) {
    slvk::RequestHead head;
    if (!receiveAll(0, &head, sizeof head)) return 0;  // the renderer is done
    if (head.magic != slvk::RequestHead::kMagic) return 2;
    bool ok = head.op == slvk::ImageOp::Write     ? serveWrite()
              : head.op == slvk::ImageOp::MakeMap ? serveMakeMap()
              : head.op == slvk::ImageOp::ReadMap ? serveReadMap()
                                                  : false;
    if (!ok) return 2;
  }
}
