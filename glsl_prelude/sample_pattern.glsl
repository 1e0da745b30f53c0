// Stratified, jittered sample positions shared by the hider and the pixel filter:
// sample (a, b) of pixel (x, y) lies at x + (a + jx) / sx, y + (b + jy) / sy.
#include_hash
// The hash is built in steps, stratum then row then column, so that loops over
// the pixels of one row can share the first two.
uint slvk_sample_row_hash(uint py, uint a, uint b, uint sx, uint seed) {
  return slvk_mix32(py * 0x85EBCA77u ^ slvk_mix32((b * sx + a) ^ seed));
}
vec2 slvk_sample_pos_from(uint rowHash, uint px, uint py, uint a, uint b, uint sx, uint sy) {
  uint h = slvk_mix32(px * 0x9E3779B1u ^ rowHash);
  vec2 j = vec2(float(h & 0xffffu), float(h >> 16)) / 65536.0;
  // Times the strata's widths (filter.comp's factors): a division per sample would cost
  // the hider two vector divisions in its innermost loop, out of which the width's
  // reciprocal is hoisted.
  return vec2(float(px), float(py)) +
         (vec2(float(a), float(b)) + j) * vec2(1.0 / float(sx), 1.0 / float(sy));
}
vec2 slvk_sample_pos(uint px, uint py, uint a, uint b, uint sx, uint sy, uint seed) {
  return slvk_sample_pos_from(slvk_sample_row_hash(py, a, b, sx, seed), px, py, a, b, sx, sy);
}

// The lens position of the same sample, on the unit disk (Shirley's concentric map),
// from a hash independent of the position's.
vec2 slvk_lens_pos(uint px, uint py, uint a, uint b, uint sx, uint seed) {
  uint h = slvk_mix32(px * 0x27D4EB2Fu ^ slvk_mix32(py * 0x165667B1u ^ slvk_mix32((b * sx + a) ^ seed ^ 0x9E3779B9u)));
  vec2 r = vec2(float(h & 0xffffu), float(h >> 16)) / 32768.0 - 1.0;
  if (r.x == 0.0 && r.y == 0.0) return r;
  float rad, phi;
  if (abs(r.x) > abs(r.y)) {
    rad = r.x;
    phi = 0.78539816 * (r.y / r.x);
  } else {
    rad = r.y;
    phi = 1.57079633 - 0.78539816 * (r.x / r.y);
  }
  return rad * vec2(cos(phi), sin(phi));
}

// Motion blur's sample times, in [0, 1) of the shutter. The n = sx * sy samples of a
// pixel take one stratum of time each: sample i's is (i * stride + o) mod n, with stride
// coprime with n (so that neither a row nor a column of samples shares nearby times)
// and o an offset of the pixel's, jittered inside the stratum. The hider goes through
// the strata and asks which sample of a pixel has stratum k: i = (k - o) / stride mod n.
struct SlvkTimeStrata {
  uint n, inverse, stride;  // the samples per pixel, 1 / stride (mod n), and stride
};
SlvkTimeStrata slvk_time_strata(uint n) {
  SlvkTimeStrata st;
  st.n = max(n, 1u);
  st.inverse = 1u;
  st.stride = 1u;
  uint s = max(uint(float(st.n) * 0.381966 + 0.5), 1u);
  for (uint tries = 0u; tries < 64u; ++tries, ++s) {
    // Extended Euclid: gcd(s, n) and s's inverse modulo n.
    int r0 = int(st.n), r1 = int(s % st.n), t0 = 0, t1 = 1;
    while (r1 != 0) {
      int q = r0 / r1, r2 = r0 - q * r1, t2 = t0 - q * t1;
      r0 = r1, r1 = r2, t0 = t1, t1 = t2;
    }
    if (r0 == 1 || st.n == 1u) {
      st.inverse = uint((t0 % int(st.n) + int(st.n)) % int(st.n));
      st.stride = s % st.n;
      return st;
    }
  }
  return st;
}
// x mod n for x < 2^24 (here x < n * n, n <= 256: PixelSamples 16 16 at most) by a float
// quotient, corrected by one step either way (a vector integer division is a scalar one
// per lane on lavapipe).
uint slvk_mod(uint x, uint n) {
  int r = int(x) - int(float(x) / float(n)) * int(n);
  r += r < 0 ? int(n) : 0;
  r -= r >= int(n) ? int(n) : 0;
  return uint(r);
}
uint slvk_pixel_time_hash(uint px, uint py, uint seed) {
  return slvk_mix32(px * 0x7FEB352Du ^ slvk_mix32(py * 0x846CA68Bu ^ seed ^ 0x51ED270Bu));
}
// The sample of pixel (px, py) whose time lies in stratum k, and that time (k jittered by
// a hash of the pixel and the sample).
uint slvk_sample_in_stratum(SlvkTimeStrata st, uint px, uint py, uint k, uint seed,
                            out float t) {
  uint h = slvk_pixel_time_hash(px, py, seed);
  uint d = k + st.n - slvk_mod(h >> 8, st.n);
  d -= d >= st.n ? st.n : 0u;
  uint i = slvk_mod(d * st.inverse, st.n);
  t = (float(k) + float(slvk_mix32(h ^ (i * 0x9E3779B9u)) >> 8) / 16777216.0) / float(st.n);
  return i;
}

// The time of sample i of pixel (px, py): slvk_sample_in_stratum the other way round
// (its stratum k = i * stride + o mod n, jittered the same).
float slvk_sample_time(SlvkTimeStrata st, uint px, uint py, uint i, uint seed) {
  uint h = slvk_pixel_time_hash(px, py, seed);
  uint k = slvk_mod(i * st.stride + slvk_mod(h >> 8, st.n), st.n);
  return (float(k) + float(slvk_mix32(h ^ (i * 0x9E3779B9u)) >> 8) / 16777216.0) / float(st.n);
}
