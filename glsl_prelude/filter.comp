#version 450
// Pixel filter: each pixel sums the weighted samples of the pixels within the
// filter's half widths. Empty samples count with colour 0 and alpha 0.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, set = 0, binding = 0) readonly buffer Samples { uint64_t samples[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Pixels { vec4 pixels[]; };
layout(push_constant) uniform Push {
  uint width;
  uint height;
  uint sx;
  uint sy;
  uint seed;
  uint filterType;  // 0 box, 1 triangle, 2 catmull-rom, 3 gaussian, 4 sinc
  float xwidth;
  float ywidth;
} pc;

#include_sample_pattern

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

vec3 unpackColor(uint c) {
  return vec3(float(c >> 21), float((c >> 10) & 2047u), float((c >> 1) & 511u)) /
         vec3(2047.0, 2047.0, 511.0);
}

void main() {
  uvec2 pix = gl_GlobalInvocationID.xy;
  if (pix.x >= pc.width || pix.y >= pc.height) return;
  vec2 centre = vec2(pix) + 0.5;
  int rx = int(ceil(pc.xwidth * 0.5)), ry = int(ceil(pc.ywidth * 0.5));
  vec4 sum = vec4(0.0);
  float wsum = 0.0;
  for (int qy = int(pix.y) - ry; qy <= int(pix.y) + ry; ++qy) {
    if (qy < 0 || qy >= int(pc.height)) continue;
    for (int qx = int(pix.x) - rx; qx <= int(pix.x) + rx; ++qx) {
      if (qx < 0 || qx >= int(pc.width)) continue;
      for (uint b = 0u; b < pc.sy; ++b)
        for (uint a = 0u; a < pc.sx; ++a) {
          vec2 p = slvk_sample_pos(uint(qx), uint(qy), a, b, pc.sx, pc.sy, pc.seed);
          float w = weight(p.x - centre.x, p.y - centre.y);
          if (w == 0.0) continue;
          uint idx = (uint(qy) * pc.width + uint(qx)) * pc.sx * pc.sy + b * pc.sx + a;
          uint64_t s = samples[idx];
          uint c = uint(s & 0xffffffffUL);
          // Empty and matte samples count with colour 0 and alpha 0.
          if (s != ~uint64_t(0) && (c & 1u) == 0u) sum += w * vec4(unpackColor(c), 1.0);
          wsum += w;
        }
    }
  }
  pixels[pix.y * pc.width + pix.x] = wsum != 0.0 ? sum / wsum : vec4(0.0);
}
