#pragma once
// The host's copy of what the hider and the filter kernels compute per sample: the
// stratified, jittered positions of glsl_prelude/sample_pattern.glsl and the 1-D factors
// of filter.comp's pixel filters, in the same float arithmetic.
#include <cmath>
#include <cstdint>

namespace slvk::sample_pattern {

inline uint32_t mix32(uint32_t x) {  // glsl_prelude/hash.glsl
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Sample (a, b) of pixel (px, py) at sx x sy samples per pixel, in raster units.
inline void position(uint32_t px, uint32_t py, uint32_t a, uint32_t b, uint32_t sx, uint32_t sy,
                     uint32_t seed, float& x, float& y) {
  uint32_t row = mix32(py * 0x85EBCA77u ^ mix32((b * sx + a) ^ seed));
  uint32_t h = mix32(px * 0x9E3779B1u ^ row);
  float jx = static_cast<float>(h & 0xffffu) / 65536.f, jy = static_cast<float>(h >> 16) / 65536.f;
  x = static_cast<float>(px) + (static_cast<float>(a) + jx) * (1.f / static_cast<float>(sx));
  y = static_cast<float>(py) + (static_cast<float>(b) + jy) * (1.f / static_cast<float>(sy));
}

// Filter `type` (core/filters.h's index) at distance d from the pixel centre, half width
// h: filter.comp's factor().
inline float filterFactor(uint32_t type, float d, float h) {
  if (!(std::abs(d) < h)) return 0.f;
  const float pi = 3.14159265f;
  switch (type) {
    case 0:
      return 1.f;
    case 1:
      return 1.f - std::abs(d) / h;
    case 2: {
      float x = std::abs(d / h * 2.f);
      return x < 1.f   ? 1.5f * x * x * x - 2.5f * x * x + 1.f
             : x < 2.f ? -0.5f * x * x * x + 2.5f * x * x - 4.f * x + 2.f
                       : 0.f;
    }
    case 3: {  // filter.comp's polynomial for exp(-2 x^2)
      float x = d / h, t = x * x;
      return 0.999998748f +
             t * (-1.99987459f +
                  t * (1.99793911f +
                       t * (-1.32048893f +
                            t * (0.627797961f + t * (-0.20392254f + t * 0.0338866822f)))));
    }
    default: {
      float x = std::abs(d);
      float sinc = x < 1e-5f ? 1.f : std::sin(pi * x) / (pi * x);
      return sinc * (0.5f + 0.5f * std::cos(pi * d / h));
    }
  }
}

}  // namespace slvk::sample_pattern
