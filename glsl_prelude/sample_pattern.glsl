// Stratified, jittered sample positions shared by the hider and the pixel filter:
// sample (a, b) of pixel (x, y) lies at x + (a + jx) / sx, y + (b + jy) / sy.
#include_hash
vec2 slvk_sample_pos(uint px, uint py, uint a, uint b, uint sx, uint sy, uint seed) {
  uint h = slvk_mix32(px * 0x9E3779B1u ^ slvk_mix32(py * 0x85EBCA77u ^ slvk_mix32((b * sx + a) ^ seed)));
  vec2 j = vec2(float(h & 0xffffu), float(h >> 16)) / 65536.0;
  return vec2(float(px), float(py)) + (vec2(float(a), float(b)) + j) / vec2(float(sx), float(sy));
}
