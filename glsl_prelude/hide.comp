#version 450
// The hider: one invocation per micropolygon of a shaded grid (one grid per workgroup).
// Each micropolygon is split into two triangles; every covered, jittered sample keeps
// the nearest hit with a 64-bit atomicMin on (depth bits << 32 | packed colour).
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer Grids { uint grids[]; };
layout(std430, set = 0, binding = 1) readonly buffer Varying { float var[]; };
layout(std430, set = 0, binding = 2) buffer Samples { uint64_t samples[]; };
layout(push_constant) uniform Push {
  mat4 toRaster;  // current (camera) space to raster, with perspective
  uint stride;
  uint gridWords;
  uint gridCount;
  uint width;
  uint height;
  uint sx;
  uint sy;
  uint seed;
  float near;
} pc;

#include_sample_pattern

const uint P_PLANE = 0u;
const uint CI_PLANE = 30u;

vec3 load3(uint plane, uint i) {
  return vec3(var[plane * pc.stride + i], var[(plane + 1u) * pc.stride + i],
              var[(plane + 2u) * pc.stride + i]);
}

// 11 bits red, 11 green, 9 blue, and bit 0 for matte samples (they hide what is
// behind them but add neither colour nor coverage).
uint packColor(vec3 c, bool matte) {
  uvec3 q = uvec3(clamp(c, 0.0, 1.0) * vec3(2047.0, 2047.0, 511.0) + 0.5);
  return matte ? 1u : (q.r << 21) | (q.g << 10) | (q.b << 1);
}
bool gMatte = false;

void rasterTriangle(vec3 a, vec3 b, vec3 c, vec3 ca, vec3 cb, vec3 cc) {
  float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (abs(area) < 1e-12) return;
  vec2 lo = min(a.xy, min(b.xy, c.xy));
  vec2 hi = max(a.xy, max(b.xy, c.xy));
  if (hi.x < 0.0 || hi.y < 0.0 || lo.x >= float(pc.width) || lo.y >= float(pc.height)) return;
  int x0 = max(int(floor(lo.x)), 0), y0 = max(int(floor(lo.y)), 0);
  int x1 = min(int(floor(hi.x)), int(pc.width) - 1), y1 = min(int(floor(hi.y)), int(pc.height) - 1);
  float inv = 1.0 / area;
  for (int py = y0; py <= y1; ++py)
    for (int px = x0; px <= x1; ++px)
      for (uint sb = 0u; sb < pc.sy; ++sb)
        for (uint sa = 0u; sa < pc.sx; ++sa) {
          vec2 p = slvk_sample_pos(uint(px), uint(py), sa, sb, pc.sx, pc.sy, pc.seed);
          float w0 = ((b.x - p.x) * (c.y - p.y) - (b.y - p.y) * (c.x - p.x)) * inv;
          float w1 = ((c.x - p.x) * (a.y - p.y) - (c.y - p.y) * (a.x - p.x)) * inv;
          float w2 = 1.0 - w0 - w1;
          if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
          float z = w0 * a.z + w1 * b.z + w2 * c.z;
          vec3 col = w0 * ca + w1 * cb + w2 * cc;
          uint64_t key = (uint64_t(floatBitsToUint(z)) << 32) | uint64_t(packColor(col, gMatte));
          uint idx = (uint(py) * pc.width + uint(px)) * pc.sx * pc.sy + sb * pc.sx + sa;
          atomicMin(samples[idx], key);
        }
}

void main() {
  uint g = gl_WorkGroupID.x;
  if (g >= pc.gridCount) return;
  uint rec = g * pc.gridWords;
  uint first = grids[rec], nu = grids[rec + 2u], nv = grids[rec + 3u];
  uint m = gl_LocalInvocationID.x;
  if (nu < 2u || nv < 2u || m >= (nu - 1u) * (nv - 1u)) return;
  uint i = m % (nu - 1u), j = m / (nu - 1u);
  uint k00 = first + j * nu + i, k10 = k00 + 1u, k01 = k00 + nu, k11 = k01 + 1u;
  vec3 P00 = load3(P_PLANE, k00), P10 = load3(P_PLANE, k10);
  vec3 P01 = load3(P_PLANE, k01), P11 = load3(P_PLANE, k11);
  // No eye splitting yet: micropolygons reaching in front of the near plane are dropped.
  if (min(min(P00.z, P10.z), min(P01.z, P11.z)) < pc.near) return;
  vec3 r[4];
  vec3 Ps[4] = vec3[4](P00, P10, P01, P11);
  for (int q = 0; q < 4; ++q) {
    vec4 h = pc.toRaster * vec4(Ps[q], 1.0);
    r[q] = vec3(h.xy / h.w, Ps[q].z);
  }
  // Sides 1: drop micropolygons that face away. Front faces wind positively in raster
  // space (y down) when dPdu x dPdv points at the eye; a flipped orientation reverses it.
  uint flags = grids[rec + 7u];
  if ((flags & 1u) != 0u) {
    vec2 e1 = r[1].xy - r[0].xy, e2 = r[2].xy - r[0].xy;
    float w = e1.x * e2.y - e1.y * e2.x;
    bool front = (flags & 2u) != 0u ? w < 0.0 : w > 0.0;
    if (!front && abs(w) > 1e-12) return;
  }
  vec3 C00 = load3(CI_PLANE, k00), C10 = load3(CI_PLANE, k10);
  vec3 C01 = load3(CI_PLANE, k01), C11 = load3(CI_PLANE, k11);
  gMatte = (flags & 4u) != 0u;
  if ((flags & 8u) != 0u) C10 = C01 = C11 = C00;  // ShadingInterpolation "constant"
  rasterTriangle(r[0], r[1], r[3], C00, C10, C11);
  rasterTriangle(r[0], r[3], r[2], C00, C11, C01);
}
