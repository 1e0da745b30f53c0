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
  return vec2(float(px), float(py)) + (vec2(float(a), float(b)) + j) / vec2(float(sx), float(sy));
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
