#pragma once
// C++ twin of glsl_prelude/noise.glsl, in double precision: the reference the
// noise tests compare the compiled kernels with.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace slvk::ref {

inline uint32_t mix32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}
inline uint32_t latticeHash(const int c[4], uint32_t seed) {
  auto u = [&](int i) { return static_cast<uint32_t>(c[i]); };
  return mix32(
      u(0) * 0x8da6b343u ^
      mix32(u(1) * 0xd8163841u ^ mix32(u(2) * 0xcb1ab31fu ^ mix32(u(3) * 0x165667b1u ^ seed))));
}
inline int wrap(int c, int p) { return p > 0 ? ((c % p) + p) % p : c; }
inline double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
inline double sgn(uint32_t h, uint32_t bit) { return (h & bit) ? -1.0 : 1.0; }

inline double grad(int dim, uint32_t h, const double d[4]) {
  switch (dim) {
    case 1:
      return (double(h & 7u) + 1) / 8 * sgn(h, 8u) * d[0];
    case 2: {
      uint32_t a = h & 7u;
      if (a < 4) return (sgn(a, 1u) * d[0] + sgn(a, 2u) * d[1]) * 0.70710678;
      return a < 6 ? sgn(a, 1u) * d[0] : sgn(a, 1u) * d[1];
    }
    case 3: {
      uint32_t a = h % 12u, axis = a / 4u;
      double s1 = sgn(a, 1u), s2 = sgn(a, 2u);
      if (axis == 0) return s1 * d[1] + s2 * d[2];
      if (axis == 1) return s1 * d[0] + s2 * d[2];
      return s1 * d[0] + s2 * d[1];
    }
    default: {
      uint32_t a = h & 31u, axis = a / 8u;
      double s[3] = {sgn(a, 1u), sgn(a, 2u), sgn(a, 4u)};
      double r = 0;
      for (int i = 0, k = 0; i < 4; ++i)
        if (i != static_cast<int>(axis)) r += s[k++] * d[i];
      return r;
    }
  }
}

// Signed gradient noise of dimension dim (1-4) with periods (0: none).
inline double gnoise(int dim, const double p[4], const int per[4], uint32_t seed) {
  int c[4] = {0, 0, 0, 0};
  double f[4] = {0, 0, 0, 0}, w[4] = {0, 0, 0, 0};
  for (int i = 0; i < dim; ++i) {
    double fl = std::floor(p[i]);
    c[i] = static_cast<int>(fl);
    f[i] = p[i] - fl;
    w[i] = fade(f[i]);
  }
  double v[16];
  int corners = 1 << dim;
  for (int k = 0; k < corners; ++k) {
    int q[4] = {0, 0, 0, 0};
    double d[4] = {0, 0, 0, 0};
    for (int i = 0; i < dim; ++i) {
      int o = (k >> i) & 1;
      q[i] = wrap(c[i] + o, per[i]);
      d[i] = f[i] - o;
    }
    v[k] = grad(dim, latticeHash(q, seed), d);
  }
  // Interpolate along x, then y, ...
  for (int i = 0; i < dim; ++i) {
    int half = corners >> (i + 1);
    for (int k = 0; k < half; ++k) v[k] = v[2 * k] + (v[2 * k + 1] - v[2 * k]) * w[i];
  }
  static const double scale[5] = {0, 2.0, 1.4142136, 1.0, 0.9};
  return v[0] * scale[dim];
}

inline double unit(double n) { return std::clamp(0.5 + 0.5 * n, 0.0, 1.0); }
constexpr uint32_t kSeeds[4] = {0u, 0x51ed270bu, 0x9c39f1a3u, 0x2f6d5b87u};

inline double noise(int dim, const double p[4], uint32_t seed = 0) {
  int per[4] = {0, 0, 0, 0};
  return unit(gnoise(dim, p, per, seed));
}
inline double pnoise(int dim, const double p[4], const double period[4], uint32_t seed = 0) {
  int per[4] = {0, 0, 0, 0};
  for (int i = 0; i < dim; ++i) per[i] = std::max(1, static_cast<int>(std::floor(period[i] + 0.5)));
  return unit(gnoise(dim, p, per, seed));
}
inline double cellnoise(const double p[4], uint32_t seed = 0) {
  int c[4];
  for (int i = 0; i < 4; ++i) c[i] = static_cast<int>(std::floor(p[i]));
  return double(latticeHash(c, seed) >> 8) / 16777216.0;
}

}  // namespace slvk::ref
