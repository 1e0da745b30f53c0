// The noise family: gradient noise in 1-4 dimensions (Perlin's construction with an
// integer hash instead of a permutation table: no gathers on lavapipe), periodic
// noise, cell noise and random. Values lie in [0,1] around 0.5, as RSL defines.
// tests/noise_reference.h is the C++ twin the tests compare against.

#include_hash
uint slvk_lattice_hash(ivec4 c, uint seed) {
  uvec4 u = uvec4(c);
  return slvk_mix32(u.x * 0x8da6b343u ^ slvk_mix32(u.y * 0xd8163841u ^
                    slvk_mix32(u.z * 0xcb1ab31fu ^ slvk_mix32(u.w * 0x165667b1u ^ seed))));
}
// Lattice coordinate c wrapped to period p (p <= 0: no period).
int slvk_wrap(int c, int p) { return p > 0 ? ((c % p) + p) % p : c; }

float slvk_fade(float t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
float slvk_sgn(uint h, uint bit) { return (h & bit) != 0u ? -1.0 : 1.0; }

// Gradients: 1D 16 slopes in [-1,1]; 2D 8 directions; 3D the 12 cube edges; 4D the 32
// hypercube edges (one axis zero, the others +-1).
float slvk_grad1(uint h, float d) { return (float(h & 7u) + 1.0) / 8.0 * slvk_sgn(h, 8u) * d; }
float slvk_grad2(uint h, vec2 d) {
  uint a = h & 7u;
  vec2 g = a < 4u ? vec2(slvk_sgn(a, 1u), slvk_sgn(a, 2u)) * 0.70710678
                  : (a < 6u ? vec2(slvk_sgn(a, 1u), 0.0) : vec2(0.0, slvk_sgn(a, 1u)));
  return dot(g, d);
}
float slvk_grad3(uint h, vec3 d) {
  uint a = h % 12u, axis = a / 4u;
  float s1 = slvk_sgn(a, 1u), s2 = slvk_sgn(a, 2u);
  vec3 g = axis == 0u ? vec3(0.0, s1, s2) : (axis == 1u ? vec3(s1, 0.0, s2) : vec3(s1, s2, 0.0));
  return dot(g, d);
}
float slvk_grad4(uint h, vec4 d) {
  uint a = h & 31u, axis = a / 8u;
  float s1 = slvk_sgn(a, 1u), s2 = slvk_sgn(a, 2u), s3 = slvk_sgn(a, 4u);
  vec4 g = axis == 0u   ? vec4(0.0, s1, s2, s3)
           : axis == 1u ? vec4(s1, 0.0, s2, s3)
           : axis == 2u ? vec4(s1, s2, 0.0, s3)
                        : vec4(s1, s2, s3, 0.0);
  return dot(g, d);
}

// Signed gradient noise in n dimensions with optional integer periods.
float slvk_gnoise1(float x, int px, uint seed) {
  float i = floor(x), f = x - i;
  int c = int(i);
  float a = slvk_grad1(slvk_lattice_hash(ivec4(slvk_wrap(c, px), 0, 0, 0), seed), f);
  float b = slvk_grad1(slvk_lattice_hash(ivec4(slvk_wrap(c + 1, px), 0, 0, 0), seed), f - 1.0);
  return mix(a, b, slvk_fade(f)) * 2.0;
}
float slvk_gnoise2(vec2 p, ivec2 per, uint seed) {
  vec2 i = floor(p), f = p - i;
  ivec2 c = ivec2(i);
  float v[4];
  for (int k = 0; k < 4; ++k) {
    ivec2 o = ivec2(k & 1, k >> 1);
    ivec2 q = ivec2(slvk_wrap(c.x + o.x, per.x), slvk_wrap(c.y + o.y, per.y));
    v[k] = slvk_grad2(slvk_lattice_hash(ivec4(q, 0, 0), seed), f - vec2(o));
  }
  vec2 w = vec2(slvk_fade(f.x), slvk_fade(f.y));
  return mix(mix(v[0], v[1], w.x), mix(v[2], v[3], w.x), w.y) * 1.4142136;
}
float slvk_gnoise3(vec3 p, ivec3 per, uint seed) {
  vec3 i = floor(p), f = p - i;
  ivec3 c = ivec3(i);
  float v[8];
  for (int k = 0; k < 8; ++k) {
    ivec3 o = ivec3(k & 1, (k >> 1) & 1, k >> 2);
    ivec3 q = ivec3(slvk_wrap(c.x + o.x, per.x), slvk_wrap(c.y + o.y, per.y),
                    slvk_wrap(c.z + o.z, per.z));
    v[k] = slvk_grad3(slvk_lattice_hash(ivec4(q, 0), seed), f - vec3(o));
  }
  vec3 w = vec3(slvk_fade(f.x), slvk_fade(f.y), slvk_fade(f.z));
  float x0 = mix(mix(v[0], v[1], w.x), mix(v[2], v[3], w.x), w.y);
  float x1 = mix(mix(v[4], v[5], w.x), mix(v[6], v[7], w.x), w.y);
  return mix(x0, x1, w.z);
}
float slvk_gnoise4(vec4 p, ivec4 per, uint seed) {
  vec4 i = floor(p), f = p - i;
  ivec4 c = ivec4(i);
  float v[16];
  for (int k = 0; k < 16; ++k) {
    ivec4 o = ivec4(k & 1, (k >> 1) & 1, (k >> 2) & 1, k >> 3);
    ivec4 q = ivec4(slvk_wrap(c.x + o.x, per.x), slvk_wrap(c.y + o.y, per.y),
                    slvk_wrap(c.z + o.z, per.z), slvk_wrap(c.w + o.w, per.w));
    v[k] = slvk_grad4(slvk_lattice_hash(q, seed), f - vec4(o));
  }
  vec4 w = vec4(slvk_fade(f.x), slvk_fade(f.y), slvk_fade(f.z), slvk_fade(f.w));
  float r[2];
  for (int h = 0; h < 2; ++h) {
    int b = h * 8;
    float x0 = mix(mix(v[b], v[b + 1], w.x), mix(v[b + 2], v[b + 3], w.x), w.y);
    float x1 = mix(mix(v[b + 4], v[b + 5], w.x), mix(v[b + 6], v[b + 7], w.x), w.y);
    r[h] = mix(x0, x1, w.z);
  }
  return mix(r[0], r[1], w.w) * 0.9;
}

float slvk_unit(float n) { return clamp(0.5 + 0.5 * n, 0.0, 1.0); }
// Seeds of the three components of colour- and point-valued noise.
const uint SLVK_SEED[4] = uint[4](0u, 0x51ed270bu, 0x9c39f1a3u, 0x2f6d5b87u);

float slvk_noise(float x) { return slvk_unit(slvk_gnoise1(x, 0, 0u)); }
float slvk_noise(float x, float y) { return slvk_unit(slvk_gnoise2(vec2(x, y), ivec2(0), 0u)); }
float slvk_noise(vec3 p) { return slvk_unit(slvk_gnoise3(p, ivec3(0), 0u)); }
float slvk_noise(vec3 p, float t) { return slvk_unit(slvk_gnoise4(vec4(p, t), ivec4(0), 0u)); }
vec3 slvk_vnoise(float x) {
  return vec3(slvk_unit(slvk_gnoise1(x, 0, SLVK_SEED[1])), slvk_unit(slvk_gnoise1(x, 0, SLVK_SEED[2])),
              slvk_unit(slvk_gnoise1(x, 0, SLVK_SEED[3])));
}
vec3 slvk_vnoise(float x, float y) {
  vec2 p = vec2(x, y);
  return vec3(slvk_unit(slvk_gnoise2(p, ivec2(0), SLVK_SEED[1])),
              slvk_unit(slvk_gnoise2(p, ivec2(0), SLVK_SEED[2])),
              slvk_unit(slvk_gnoise2(p, ivec2(0), SLVK_SEED[3])));
}
vec3 slvk_vnoise(vec3 p) {
  return vec3(slvk_unit(slvk_gnoise3(p, ivec3(0), SLVK_SEED[1])),
              slvk_unit(slvk_gnoise3(p, ivec3(0), SLVK_SEED[2])),
              slvk_unit(slvk_gnoise3(p, ivec3(0), SLVK_SEED[3])));
}
vec3 slvk_vnoise(vec3 p, float t) {
  vec4 q = vec4(p, t);
  return vec3(slvk_unit(slvk_gnoise4(q, ivec4(0), SLVK_SEED[1])),
              slvk_unit(slvk_gnoise4(q, ivec4(0), SLVK_SEED[2])),
              slvk_unit(slvk_gnoise4(q, ivec4(0), SLVK_SEED[3])));
}

// Periodic noise: periods round to whole lattice cells (at least 1).
int slvk_period(float p) { return max(1, int(floor(p + 0.5))); }
ivec3 slvk_period(vec3 p) { return ivec3(slvk_period(p.x), slvk_period(p.y), slvk_period(p.z)); }
float slvk_pnoise(float x, float px) { return slvk_unit(slvk_gnoise1(x, slvk_period(px), 0u)); }
float slvk_pnoise(float x, float y, float px, float py) {
  return slvk_unit(slvk_gnoise2(vec2(x, y), ivec2(slvk_period(px), slvk_period(py)), 0u));
}
float slvk_pnoise(vec3 p, vec3 per) { return slvk_unit(slvk_gnoise3(p, slvk_period(per), 0u)); }
float slvk_pnoise(vec3 p, float t, vec3 per, float pt) {
  return slvk_unit(slvk_gnoise4(vec4(p, t), ivec4(slvk_period(per), slvk_period(pt)), 0u));
}
vec3 slvk_vpnoise(float x, float px) {
  int q = slvk_period(px);
  return vec3(slvk_unit(slvk_gnoise1(x, q, SLVK_SEED[1])), slvk_unit(slvk_gnoise1(x, q, SLVK_SEED[2])),
              slvk_unit(slvk_gnoise1(x, q, SLVK_SEED[3])));
}
vec3 slvk_vpnoise(float x, float y, float px, float py) {
  ivec2 q = ivec2(slvk_period(px), slvk_period(py));
  vec2 p = vec2(x, y);
  return vec3(slvk_unit(slvk_gnoise2(p, q, SLVK_SEED[1])), slvk_unit(slvk_gnoise2(p, q, SLVK_SEED[2])),
              slvk_unit(slvk_gnoise2(p, q, SLVK_SEED[3])));
}
vec3 slvk_vpnoise(vec3 p, vec3 per) {
  ivec3 q = slvk_period(per);
  return vec3(slvk_unit(slvk_gnoise3(p, q, SLVK_SEED[1])), slvk_unit(slvk_gnoise3(p, q, SLVK_SEED[2])),
              slvk_unit(slvk_gnoise3(p, q, SLVK_SEED[3])));
}
vec3 slvk_vpnoise(vec3 p, float t, vec3 per, float pt) {
  ivec4 q = ivec4(slvk_period(per), slvk_period(pt));
  vec4 v = vec4(p, t);
  return vec3(slvk_unit(slvk_gnoise4(v, q, SLVK_SEED[1])), slvk_unit(slvk_gnoise4(v, q, SLVK_SEED[2])),
              slvk_unit(slvk_gnoise4(v, q, SLVK_SEED[3])));
}

// Cell noise: one value in [0,1) per integer cell.
float slvk_cell(ivec4 c, uint seed) { return float(slvk_lattice_hash(c, seed) >> 8) / 16777216.0; }
ivec4 slvk_cellof(vec4 p) { return ivec4(floor(p)); }
float slvk_cellnoise(float x) { return slvk_cell(slvk_cellof(vec4(x, 0.0, 0.0, 0.0)), 0u); }
float slvk_cellnoise(float x, float y) { return slvk_cell(slvk_cellof(vec4(x, y, 0.0, 0.0)), 0u); }
float slvk_cellnoise(vec3 p) { return slvk_cell(slvk_cellof(vec4(p, 0.0)), 0u); }
float slvk_cellnoise(vec3 p, float t) { return slvk_cell(slvk_cellof(vec4(p, t)), 0u); }
vec3 slvk_vcell(vec4 p) {
  ivec4 c = slvk_cellof(p);
  return vec3(slvk_cell(c, SLVK_SEED[1]), slvk_cell(c, SLVK_SEED[2]), slvk_cell(c, SLVK_SEED[3]));
}
vec3 slvk_vcellnoise(float x) { return slvk_vcell(vec4(x, 0.0, 0.0, 0.0)); }
vec3 slvk_vcellnoise(float x, float y) { return slvk_vcell(vec4(x, y, 0.0, 0.0)); }
vec3 slvk_vcellnoise(vec3 p) { return slvk_vcell(vec4(p, 0.0)); }
vec3 slvk_vcellnoise(vec3 p, float t) { return slvk_vcell(vec4(p, t)); }

// random(): a new value in [0,1) at each call, different at every point.
uint slvk_rng = 0u;
float slvk_random() {
  if (slvk_rng == 0u) slvk_rng = slvk_mix32(slvk_pt * 0x9E3779B1u + slvk_rec + 1u) | 1u;
  slvk_rng = slvk_mix32(slvk_rng + 0x6D2B79F5u);
  return float(slvk_rng >> 8) / 16777216.0;
}
vec3 slvk_vrandom() { return vec3(slvk_random(), slvk_random(), slvk_random()); }
// random() assigned to a uniform variable: a sequence of the grid, the same at every
// point (all of them call it together: the assignment is in uniform code).
uint slvk_urng = 0u;
float slvk_urandom() {
  if (slvk_urng == 0u) slvk_urng = slvk_mix32(slvk_rec * 0x85EBCA77u + 0x27D4EB2Fu) | 1u;
  slvk_urng = slvk_mix32(slvk_urng + 0x6D2B79F5u);
  return float(slvk_urng >> 8) / 16777216.0;
}
vec3 slvk_vurandom() { return vec3(slvk_urandom(), slvk_urandom(), slvk_urandom()); }
