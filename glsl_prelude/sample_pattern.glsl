// Stratified, jittered sample positions shared by the hider and the pixel filter:
// sample (a, b) of pixel (x, y) lies at x + (a + jx) / sx, y + (b + jy) / sy.
uint slvk_hash(uint x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}
vec2 slvk_sample_pos(uint px, uint py, uint a, uint b, uint sx, uint sy, uint seed) {
  uint h = slvk_hash(px * 0x9E3779B1u ^ slvk_hash(py * 0x85EBCA77u ^ slvk_hash((b * sx + a) ^ seed)));
  vec2 j = vec2(float(h & 0xffffu), float(h >> 16)) / 65536.0;
  return vec2(float(px), float(py)) + (vec2(float(a), float(b)) + j) / vec2(float(sx), float(sy));
}
