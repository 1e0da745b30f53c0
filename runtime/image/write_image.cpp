// Exposure, quantisation (with dither) and file output through OpenImageIO.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/renderer.h"

namespace slvk {

std::string writeImage(const RenderedImage& img, const Options& opt, const std::string& path) {
  int channels = opt.displayMode == "rgb" ? 3 : 4;
  bool eight = opt.quantOne > 0 && opt.quantMax <= 255;
  std::vector<uint8_t> bytes;
  std::vector<float> floats;
  size_t n = static_cast<size_t>(img.width) * img.height;
  uint32_t rng = 0x12345678u;
  auto random = [&] {
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return (rng & 0xffffff) / 16777216.0f;
  };
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < channels; ++c) {
      float v = img.rgba[i * 4 + static_cast<size_t>(c)];
      if (c < 3) v = std::pow(std::max(0.f, v * opt.gain), 1.f / opt.gamma);
      if (opt.quantOne <= 0) {
        floats.push_back(v);
        continue;
      }
      // RI spec: value = round(one * v + dither * random(-1, 1)), clamped to [min, max].
      float q = std::round(opt.quantOne * v + opt.dither * (2.f * random() - 1.f));
      q = std::clamp(q, opt.quantMin, opt.quantMax);
      if (eight)
        bytes.push_back(static_cast<uint8_t>(q));
      else
        floats.push_back(q / opt.quantOne);
    }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return "cannot write '" + path + "': " + OIIO::geterror();
  OIIO::TypeDesc type = eight               ? OIIO::TypeDesc::UINT8
                        : opt.quantOne <= 0 ? OIIO::TypeDesc::FLOAT
                                            : OIIO::TypeDesc::UINT16;
  OIIO::ImageSpec spec(img.width, img.height, channels, type);
  if (!out->open(path, spec)) return "cannot write '" + path + "': " + out->geterror();
  bool ok = eight ? out->write_image(OIIO::TypeDesc::UINT8, bytes.data())
                  : out->write_image(OIIO::TypeDesc::FLOAT, floats.data());
  out->close();
  return ok ? "" : "cannot write '" + path + "': " + out->geterror();
}

}  // namespace slvk
