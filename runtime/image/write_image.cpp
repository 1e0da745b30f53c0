// A display's channels: exposure and quantisation (with dither) for colour and alpha,
// depth and output variables in float; written through OpenImageIO.
#include "image/write_image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace slvk {

namespace {

// The channels of a mode, as (source, component): 'c' colour, 'a' alpha, 'z' depth,
// 'v' the output variable named by the mode.
std::vector<std::pair<char, int>> channelsOf(const RenderedImage& img, const std::string& mode) {
  std::vector<std::pair<char, int>> ch;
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

std::string writeImage(const RenderedImage& img, const Options& opt, const Options::Display& d,
                       const std::string& path) {
  auto channels = channelsOf(img, d.mode);
  const RenderedImage::Channel* aov = img.aov(d.mode);
  // Colour and alpha follow Quantize; depth and output variables stay float.
  bool quantized =
      opt.quantOne > 0 && !aov &&
      std::none_of(channels.begin(), channels.end(), [](const auto& c) { return c.first == 'z'; });
  bool eight = quantized && opt.quantMax <= 255;
  size_t n = static_cast<size_t>(img.width) * img.height;
  size_t nc = channels.size();
  std::vector<float> values(n * nc);
  uint32_t rng = 0x12345678u;
  auto random = [&] {
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return (rng & 0xffffff) / 16777216.0f;
  };
  for (size_t i = 0; i < n; ++i)
    for (size_t c = 0; c < nc; ++c) {
      auto [src, k] = channels[c];
      float v = src == 'z'   ? img.z[i]
                : src == 'v' ? aov->data[i * static_cast<size_t>(aov->comps) + k]
                             : img.rgba[i * 4 + static_cast<size_t>(k)];
      if (src == 'c') v = std::pow(std::max(0.f, v * opt.gain), 1.f / opt.gamma);
      if (quantized) {
        // RI spec: value = round(one * v + dither * random(-1, 1)), clamped to [min, max].
        float q = std::round(opt.quantOne * v + opt.dither * (2.f * random() - 1.f));
        v = std::clamp(q, opt.quantMin, opt.quantMax);
      }
      values[i * nc + c] = v;
    }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return "cannot write '" + path + "': " + OIIO::geterror();
  OIIO::TypeDesc type = !quantized ? OIIO::TypeDesc::FLOAT
                        : eight    ? OIIO::TypeDesc::UINT8
                                   : OIIO::TypeDesc::UINT16;
  OIIO::ImageSpec spec(img.width, img.height, static_cast<int>(nc), type);
  spec.channelnames.clear();
  for (const auto& [src, k] : channels)
    spec.channelnames.push_back(channelName(d.mode, src, k, aov ? aov->comps : 0));
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  for (size_t c = 0; c < nc; ++c) {
    if (channels[c].first == 'a') spec.alpha_channel = static_cast<int>(c);
    if (channels[c].first == 'z') spec.z_channel = static_cast<int>(c);
  }
  // The crop window's place in the frame.
  spec.x = img.originX;
  spec.y = img.originY;
  spec.full_width = opt.xres;
  spec.full_height = opt.yres;
  if (!out->open(path, spec)) return "cannot write '" + path + "': " + out->geterror();
  if (quantized) {
    // OIIO maps [0, 1] onto the integer type: the file then holds the quantised values.
    float scale = eight ? 1.f / 255.f : 1.f / 65535.f;
    for (float& v : values) v *= scale;
  }
  bool ok = out->write_image(OIIO::TypeDesc::FLOAT, values.data());
  out->close();
  return ok ? "" : "cannot write '" + path + "': " + out->geterror();
}

void writeDisplays(const RenderedImage& img, const Options& opt, const std::string& outputPath,
                   std::vector<std::string>& messages) {
  for (size_t d = 0; d < opt.displays.size(); ++d) {
    std::string path = d == 0 && !outputPath.empty() ? outputPath : opt.displays[d].name;
    if (path.empty()) continue;
    std::string e = writeImage(img, opt, opt.displays[d], path);
    if (!e.empty()) messages.push_back(e);
  }
}

}  // namespace slvk
