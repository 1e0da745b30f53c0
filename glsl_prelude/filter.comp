#version 450
// Pixel filter over one bucket: each pixel of the tile sums the weighted, resolved
// samples of the pixels within the filter's half widths (the region holds them, a
// margin around the tile). Empty samples count with colour 0 and alpha 0. Depth is
// the minimum over the pixel's own samples (the "min" depth filter), FLT_MAX when
// nothing covers it.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, set = 0, binding = 0) readonly buffer Keys { uint64_t keys[]; };
layout(std430, set = 0, binding = 1) readonly buffer Colors { vec4 colors[]; };
layout(std430, set = 0, binding = 3) readonly buffer Aovs { float aovs[]; };
// Per pixel of the tile: rgba, z, then the output variable channels.
layout(std430, set = 0, binding = 2) writeonly buffer Pixels { float pixels[]; };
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

// Filters of RI spec 3.2 (dx, dy from the pixel centre; widths are full widths).
float weight(float dx, float dy) {
  float hx = pc.xwidth * 0.5, hy = pc.ywidth * 0.5;
  if (abs(dx) > hx || abs(dy) > hy) return 0.0;
  switch (pc.filterType) {
    case 0u: return 1.0;
    case 1u: return (1.0 - abs(dx) / hx) * (1.0 - abs(dy) / hy);
    case 2u: return catmullRom(dx / hx * 2.0) * catmullRom(dy / hy * 2.0);
    case 3u: {
      float x = dx / hx, y = dy / hy;
      return exp(-2.0 * (x * x + y * y));
    }
    default: {
      // Windowed sinc: one lobe per unit, a cosine window over the width.
      float wx = 0.5 + 0.5 * cos(3.14159265 * dx / hx);
      float wy = 0.5 + 0.5 * cos(3.14159265 * dy / hy);
      return sinc(dx) * sinc(dy) * wx * wy;
    }
  }
}

bool gPacked, gDirect;

vec4 sampleColor(uint s) {
  if (!gDirect) return colors[s];
  uint64_t key = keys[s];
  if (key == ~uint64_t(0)) return vec4(0.0);
  vec4 c = gPacked ? vec4(slvk_rgb9e5_decode(uint(key)), (key & (uint64_t(1) << 32)) != 0 ? 2.0 : 1.0)
                   : colors[s];
  return c.a == 2.0 ? vec4(0.0) : vec4(c.rgb, 1.0);  // matte: no colour, no coverage
}

float sampleAov(uint c, uint nsamp, uint s) {
  return gDirect && keys[s] == ~uint64_t(0) ? 0.0 : aovs[c * nsamp + s];
}

// The weighted sum of channel `c` (or of rgba, c = ~0u) over the samples in reach.
ivec2 gPix;
vec4 gather(uint c, out float wsum) {
  int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);
  int rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);
  uint sx = pc.samplesXY & 0xffffu, sy = pc.samplesXY >> 16;
  uint nsamp = uint(rw * rh) * sx * sy;
  vec2 centre = vec2(gPix) + 0.5;
  int rx = int(ceil(pc.xwidth * 0.5)), ry = int(ceil(pc.ywidth * 0.5));
  vec4 sum = vec4(0.0);
  wsum = 0.0;
  for (int qy = max(gPix.y - ry, ry0); qy <= min(gPix.y + ry, ry0 + rh - 1); ++qy)
    for (int qx = max(gPix.x - rx, rx0); qx <= min(gPix.x + rx, rx0 + rw - 1); ++qx)
      for (uint b = 0u; b < sy; ++b)
        for (uint a = 0u; a < sx; ++a) {
          vec2 p = slvk_sample_pos(uint(qx), uint(qy), a, b, sx, sy, pc.seed);
          float w = weight(p.x - centre.x, p.y - centre.y);
          if (w == 0.0) continue;
          uint s = (uint((qy - ry0) * rw + (qx - rx0)) * sy + b) * sx + a;
          if (c == ~0u)
            sum += w * sampleColor(s);
          else
            sum.x += w * sampleAov(c, nsamp, s);
          wsum += w;
        }
  return sum;
}

void main() {
  uvec2 t = gl_GlobalInvocationID.xy;
  uint tw = pc.tileSize & 0xffffu, th = pc.tileSize >> 16;
  if (t.x >= tw || t.y >= th) return;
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
  for (uint k = 0u; k < spp; ++k) if (keys[own + k] != ~uint64_t(0)) zmin = min(zmin, slvk_key_depth(keys[own + k], packed));
  pixels[out0 + 4u] = zmin == 0xffffffffu ? 3.402823466e38 : uintBitsToFloat(zmin);
  for (uint c = 0u; c < pc.aovCount; ++c) pixels[out0 + 5u + c] = gather(c, wsum).x * norm;
}
