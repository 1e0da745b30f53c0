#version 450
// Pixel filter over one bucket: each pixel of the tile sums the weighted, resolved
// samples of the pixels within the filter's half widths (the region holds them, a
// margin around the tile). Empty samples count with colour 0 and alpha 0. Depth is
// the minimum over the pixel's own samples (the "min" depth filter), FLT_MAX when
// nothing covers it.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#ifndef SLVK_FILTER_TYPE
#define SLVK_FILTER_TYPE 3
#endif
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, set = 0, binding = 0) readonly buffer Keys { uint64_t keys[]; };
layout(std430, set = 0, binding = 1) readonly buffer Colors { vec4 colors[]; };
layout(std430, set = 0, binding = 3) readonly buffer Aovs { float aovs[]; };
// Per pixel of the tile: rgba, z, then the output variable channels.
layout(std430, set = 0, binding = 2) writeonly buffer Pixels { float pixels[]; };
// The hider's coverage tiles of the region (SLVK_COVERAGE_TILE_SHIFT).
layout(std430, set = 0, binding = 4) readonly buffer Touched { uint touched[]; };
#include_abi
layout(push_constant) uniform Push { SLVK_FILTER_PUSH_MEMBERS } pc;

#include_sample_pattern
#include_sample_keys

float catmullRom(float x) {
  x = abs(x);
  if (x < 1.0) return 1.5 * x * x * x - 2.5 * x * x + 1.0;
  if (x < 2.0) return -0.5 * x * x * x + 2.5 * x * x - 4.0 * x + 2.0;
  return 0.0;
}
float sinc(float x) {
  x = abs(x);
  return x < 1e-5 ? 1.0 : sin(3.14159265 * x) / (3.14159265 * x);
}

// Filters of RI spec 3.2 as products of one-dimensional factors (d from the pixel
// centre, h the half width): each is separable, a sample's weight is fx(dx) fy(dy).
// SLVK_FILTER_TYPE (the index of core/filters.h) is defined when the kernel is built:
// a branch on it per sample costs lavapipe as much as the filter itself.
float factor(float d, float h) {
#if SLVK_FILTER_TYPE == 0
  return 1.0;
#elif SLVK_FILTER_TYPE == 1
  return 1.0 - abs(d) / h;
#elif SLVK_FILTER_TYPE == 2
  return catmullRom(d / h * 2.0);
#elif SLVK_FILTER_TYPE == 3
  float x = d / h;
  return exp(-2.0 * x * x);
#else  // windowed sinc: one lobe per unit, a cosine window over the width
  return sinc(d) * (0.5 + 0.5 * cos(3.14159265 * d / h));
#endif
}
float weight(float dx, float dy, float hx, float hy) {
#if SLVK_FILTER_TYPE == 3  // the gaussian's two factors in one exponential
  float x = dx / hx, y = dy / hy;
  float w = exp(-2.0 * (x * x + y * y));
#else
  float w = factor(dx, hx) * factor(dy, hy);
#endif
  return abs(dx) <= hx && abs(dy) <= hy ? w : 0.0;
}

bool gPacked, gDirect;

// A sample's premultiplied rgba. Selects, not branches, where lanes may differ.
vec4 sampleColor(uint s) {
  if (!gDirect) return colors[s];
  uint64_t key = keys[s];
  vec4 c;
  if (gPacked)
    c = vec4(slvk_rgb9e5_decode(uint(key)), (key & (uint64_t(1) << 32)) != 0 ? 2.0 : 1.0);
  else
    c = colors[s];
  // Empty samples and matte hits: no colour, no coverage.
  return key == ~uint64_t(0) || c.a == 2.0 ? vec4(0.0) : vec4(c.rgb, 1.0);
}

float sampleAov(uint c, uint nsamp, uint s) {
  return gDirect && keys[s] == ~uint64_t(0) ? 0.0 : aovs[c * nsamp + s];
}

// The weighted sum of channel `c` (or of rgba, c = ~0u) over the samples in reach.
// The loops run over offsets from the pixel, so their bounds are the same in every
// lane: only the strata that can lie within the half widths of the centre are visited
// (64 of the 144 samples of a 3x3 block for a 2x2 filter at 4x4), and a stratum's row
// hash (sample_pattern.glsl) is shared by the pixel columns that reach it.
ivec2 gPix;
vec4 gather(uint c, out float wsum) {
  int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);
  int rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);
  uint sx = pc.samplesXY & 0xffffu, sy = pc.samplesXY >> 16;
  uint nsamp = uint(rw * rh) * sx * sy;
  vec2 centre = vec2(gPix) + 0.5;
  float hx = pc.xwidth * 0.5, hy = pc.ywidth * 0.5;
  int rx = int(ceil(hx)), ry = int(ceil(hy));
  vec4 sum = vec4(0.0);
  wsum = 0.0;
  for (int e = -ry; e <= ry; ++e) {
    int qy = gPix.y + e;
    bool rowIn = qy >= ry0 && qy < ry0 + rh;
    // Strata rows b of pixel row qy whose band [b, b + 1) / sy reaches within hy of
    // the centre, which lies 0.5 - e below the row's top.
    int b0 = max(int(floor((0.5 - float(e) - hy) * float(sy))), 0);
    int b1 = min(int(floor((0.5 - float(e) + hy) * float(sy))), int(sy) - 1);
    for (int b = b0; b <= b1; ++b)
      for (int a = 0; a < int(sx); ++a) {
        uint rowHash = slvk_sample_row_hash(uint(qy), uint(a), uint(b), sx, pc.seed);
        // Pixel columns gPix.x + d whose stratum a reaches within hx of the centre.
        int d0 = max(int(ceil(0.5 - hx - (float(a) + 1.0) / float(sx))), -rx);
        int d1 = min(int(floor(0.5 + hx - float(a) / float(sx))), rx);
        for (int d = d0; d <= d1; ++d) {
          int qx = gPix.x + d;
          bool inside = rowIn && qx >= rx0 && qx < rx0 + rw;
          vec2 p = slvk_sample_pos_from(rowHash, uint(qx), uint(qy), uint(a), uint(b), sx, sy);
          float w = inside ? weight(p.x - centre.x, p.y - centre.y, hx, hy) : 0.0;
          uint s = inside ? (uint((qy - ry0) * rw + (qx - rx0)) * sy + uint(b)) * sx + uint(a) : 0u;
          if (c == ~0u)
            sum += w * sampleColor(s);
          else
            sum.x += w * sampleAov(c, nsamp, s);
          wsum += w;
        }
      }
  }
  return sum;
}

// Whether any coverage tile within the filter's reach of this workgroup's pixels was
// marked (the same answer in every invocation of the workgroup).
bool reached() {
  int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);
  int rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);
  ivec2 first = ivec2(int(pc.tileOrigin & 0xffffu), int(pc.tileOrigin >> 16)) +
                ivec2(gl_WorkGroupID.xy * gl_WorkGroupSize.xy);
  ivec2 reach = ivec2(ceil(vec2(pc.xwidth, pc.ywidth) * 0.5));
  ivec2 lo = max(first - reach, ivec2(rx0, ry0)) - ivec2(rx0, ry0);
  ivec2 hi =
      min(first + ivec2(gl_WorkGroupSize.xy) - 1 + reach, ivec2(rx0 + rw - 1, ry0 + rh - 1)) -
      ivec2(rx0, ry0);
  int tilesX = (rw + (1 << SLVK_COVERAGE_TILE_SHIFT) - 1) >> SLVK_COVERAGE_TILE_SHIFT;
  bool any = false;
  for (int ty = lo.y >> SLVK_COVERAGE_TILE_SHIFT; ty <= hi.y >> SLVK_COVERAGE_TILE_SHIFT; ++ty)
    for (int tx = lo.x >> SLVK_COVERAGE_TILE_SHIFT; tx <= hi.x >> SLVK_COVERAGE_TILE_SHIFT; ++tx)
      any = any || touched[ty * tilesX + tx] != 0u;
  return any;
}

void main() {
  uvec2 t = gl_GlobalInvocationID.xy;
  uint tw = pc.tileSize & 0xffffu, th = pc.tileSize >> 16;
  if (t.x >= tw || t.y >= th) return;
  if (!reached()) {  // nothing here: no colour, no coverage, no depth
    uint o = (t.y * tw + t.x) * (5u + pc.aovCount);
    for (uint c = 0u; c < 4u; ++c) pixels[o + c] = 0.0;
    pixels[o + 4u] = 3.402823466e38;
    for (uint c = 0u; c < pc.aovCount; ++c) pixels[o + 5u + c] = 0.0;
    return;
  }
  int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);
  int rw = int(pc.regionSize & 0xffffu);
  uint spp = (pc.samplesXY & 0xffffu) * (pc.samplesXY >> 16);
  gPacked = (pc.packed & SLVK_FILTER_PACKED) != 0u;
  gDirect = (pc.packed & SLVK_FILTER_UNRESOLVED) != 0u;
  gPix = ivec2(int(pc.tileOrigin & 0xffffu), int(pc.tileOrigin >> 16)) + ivec2(t);
  uint out0 = (t.y * tw + t.x) * (5u + pc.aovCount);
  float wsum;
  vec4 rgba = gather(~0u, wsum);
  float norm = wsum != 0.0 ? 1.0 / wsum : 0.0;
  for (uint c = 0u; c < 4u; ++c) pixels[out0 + c] = rgba[c] * norm;
  // Depth: the nearest opaque hit among the pixel's own samples.
  uint zmin = 0xffffffffu;
  bool packed = gPacked;
  uint own = (uint((gPix.y - ry0) * rw + (gPix.x - rx0))) * spp;
  for (uint k = 0u; k < spp; ++k)
    if (keys[own + k] != ~uint64_t(0)) zmin = min(zmin, slvk_key_depth(keys[own + k], packed));
  pixels[out0 + 4u] = zmin == 0xffffffffu ? 3.402823466e38 : uintBitsToFloat(zmin);
  for (uint c = 0u; c < pc.aovCount; ++c) pixels[out0 + 5u + c] = gather(c, wsum).x * norm;
}
