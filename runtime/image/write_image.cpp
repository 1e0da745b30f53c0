// A display's channels: exposure and quantisation (with dither) for colour and alpha,
// depth and output variables in float; written by the renderer (tiff_file.h) or the
// image writer process.
#include "image/write_image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "image/image_io.h"
#include "image/tiff_file.h"
#include "scene/aov.h"

namespace slvk {

namespace {

// The channels of a mode, as (source, component): 'c' colour, 'a' alpha, 'z' depth,
// 'v' the output variable named by the mode.
std::vector<std::pair<char, int>> channelsOf(const RenderedImage& img, const std::string& mode,
                                             bool depthFile) {
  std::vector<std::pair<char, int>> ch;
  if (depthFile) return {{'z', 0}};  // a depth map holds depth alone, whatever the mode
  if (const RenderedImage::Channel* aov = img.aov(mode)) {
    for (int k = 0; k < aov->comps; ++k) ch.emplace_back('v', k);
    return ch;
  }
  if (mode.rfind("rgb", 0) == 0)
    for (int k = 0; k < 3; ++k) ch.emplace_back('c', k);
  if (mode.find('a') != std::string::npos) ch.emplace_back('a', 3);
  if (mode.find('z') != std::string::npos) ch.emplace_back('z', 0);
  if (ch.empty())
    for (int k = 0; k < 4; ++k) ch.emplace_back(k < 3 ? 'c' : 'a', k);
  return ch;
}

std::string channelName(const std::string& mode, char src, int k, int comps) {
  if (src == 'c') return std::string(1, "RGB"[k]);
  if (src == 'a') return "A";
  if (src == 'z') return "Z";
  if (comps == 1) return mode;
  bool colour = mode == "Cs" || mode == "Os" || mode == "Ci" || mode == "Oi";
  return mode + "." + (colour ? "rgb" : "xyz")[k];
}

}  // namespace

DepthFile depthFileOf(const Options::Display& d) {
  if (d.type == "zfile") return DepthFile::Zfile;
  if (d.type == "shadow") return DepthFile::Shadow;
  return DepthFile::None;
}

std::string writeImage(const RenderedImage& img, const Options& opt, const Options::Display& d,
                       const std::string& path) {
  DepthFile depth = depthFileOf(d);
  auto channels = channelsOf(img, d.mode, depth != DepthFile::None);
  const RenderedImage::Channel* aov = img.aov(d.mode);
  // Colour and alpha follow the display's quantisation, else Quantize's; depth and
  // output variables stay float.
  const float qZero = d.ownQuantize ? d.quantZero : 0.f;
  const float qOne = d.ownQuantize ? d.quantOne : opt.quantOne;
  const float qMin = d.ownQuantize ? d.quantMin : opt.quantMin;
  const float qMax = d.ownQuantize ? d.quantMax : opt.quantMax;
  const float dither = d.dither >= 0 ? d.dither : opt.dither;
  bool quantized =
      qOne > 0 && !aov &&
      std::none_of(channels.begin(), channels.end(), [](const auto& c) { return c.first == 'z'; });
  bool eight = quantized && qMax <= 255;
  const size_t nc = channels.size(), width = static_cast<size_t>(img.width);
  // Each channel's values: where its first pixel's is, and the step between pixels.
  struct Source {
    const float* first;
    size_t step;
    bool colour;
  };
  std::vector<Source> sources;
  for (const auto& [src, k] : channels) {
    auto kk = static_cast<size_t>(k);
    if (src == 'z')
      sources.push_back({img.z.data(), 1, false});
    else if (src == 'v')
      sources.push_back({aov->data.data() + kk, static_cast<size_t>(aov->comps), false});
    else
      sources.push_back({img.rgba.data() + kk, 4, src == 'c'});
  }
  uint32_t rng = 0x12345678u;
  auto random = [&] {
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return (rng & 0xffffff) / 16777216.0f;
  };
  // Exposure (RI spec: gain, then gamma); pow(x, 1) is x, and the common case.
  const bool identity = opt.gain == 1.f && opt.gamma == 1.f;
  auto exposed = [&](float v) {
    return identity ? std::max(0.f, v) : std::pow(std::max(0.f, v * opt.gain), 1.f / opt.gamma);
  };
  // The writer maps [0, 1] onto the integer type: the file then holds the quantised values.
  const float scale = !quantized ? 1.f : eight ? 1.f / 255.f : 1.f / 65535.f;
  // Row y in order (the dither's sequence runs through the rows).
  auto fillRow = [&](int y, float* row) {
    const size_t first = static_cast<size_t>(y) * width;
    for (size_t x = 0; x < width; ++x)
      for (size_t c = 0; c < nc; ++c) {
        const Source& src = sources[c];
        float v = src.first[(first + x) * src.step];
        if (src.colour) v = exposed(v);
        if (quantized) {
          // RI spec: value = round(one * v + dither * random(-1, 1)), clamped to [min, max]
          // (with a display's own "quantize", zero + (one - zero) * v).
          float q = std::round(qZero + (qOne - qZero) * v + dither * (2.f * random() - 1.f));
          v = std::clamp(q, qMin, qMax) * scale;
        }
        row[x * nc + c] = v;
      }
  };
  std::vector<std::string> names;
  std::vector<const char*> namePtrs;
  for (const auto& [src, k] : channels)
    names.push_back(channelName(d.mode, src, k, aov ? aov->comps : 0));
  for (const auto& nm : names) namePtrs.push_back(nm.c_str());
  ImageFile file{};
  file.path = path.c_str();
  file.width = img.width;
  file.height = img.height;
  file.channels = static_cast<int>(nc);
  // The crop window's place in the frame.
  file.x = img.originX;
  file.y = img.originY;
  file.fullWidth = opt.xres;
  file.fullHeight = opt.yres;
  file.format = !quantized ? PixelFormat::Float : eight ? PixelFormat::Uint8 : PixelFormat::Uint16;
  file.channelNames = namePtrs.data();
  file.alphaChannel = file.zChannel = -1;
  for (size_t c = 0; c < nc; ++c) {
    if (channels[c].first == 'a') file.alphaChannel = static_cast<int>(c);
    if (channels[c].first == 'z') file.zChannel = static_cast<int>(c);
  }
  file.depthFile = depth;
  file.worldToCamera = img.worldToCamera;
  file.worldToScreen = img.worldToScreen;
  if (tiff_file::writesNatively(file)) return tiff_file::write(file, fillRow);
  std::vector<float> values(width * static_cast<size_t>(img.height) * nc);
  for (int y = 0; y < img.height; ++y)
    fillRow(y, values.data() + static_cast<size_t>(y) * width * nc);
  file.values = values.data();
  return image_io::write(file);
}

namespace {
// Display d's file: -o names the frame's picture; a depth pass keeps its own name.
std::string displayPath(const Options& opt, size_t d, const std::string& outputPath) {
  bool picture = depthFileOf(opt.displays[d]) == DepthFile::None;
  return d == 0 && picture && !outputPath.empty() ? outputPath : opt.displays[d].name;
}
}  // namespace

bool needsImageProcess(const Options& opt, const std::string& outputPath) {
  for (size_t d = 0; d < opt.displays.size(); ++d) {
    const Options::Display& disp = opt.displays[d];
    std::string path = displayPath(opt, d, outputPath);
    if (path.empty()) continue;
    bool colourOnly = disp.mode.find_first_not_of("rgba") == std::string::npos;
    if (depthFileOf(disp) != DepthFile::None || !colourOnly || !tiff_file::nativeName(path))
      return true;
  }
  return false;
}

int writeDisplays(const RenderedImage& img, const Options& opt, const std::string& outputPath,
                  std::vector<std::string>& messages) {
  int failed = 0;
  for (size_t d = 0; d < opt.displays.size(); ++d) {
    std::string path = displayPath(opt, d, outputPath);
    if (path.empty()) continue;
    // An output variable no shader of the frame gave (the plan said so) has no file.
    const Options::Display& disp = opt.displays[d];
    if (depthFileOf(disp) == DepthFile::None && !isColorMode(disp.mode) && !img.aov(disp.mode))
      continue;
    std::string e = writeImage(img, opt, opt.displays[d], path);
    if (!e.empty()) messages.push_back(e), ++failed;
  }
  return failed;
}

}  // namespace slvk
