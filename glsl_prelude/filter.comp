#version 440
// Pixel filter over one bucket: each pixel of the tile sums the weighted, resolved
// samples within the filter's half widths of its centre (the region holds them, a
// margin around the tile). Empty samples count with colour 0 and alpha 0. Depth is
// the minimum over the pixel's own samples (the "min" depth filter), FLT_MAX when
// nothing covers it.
//
// One kernel per variant of the frame (runtime/render/filter_kernel.cpp defines these):
// SLVK_FILTER_TYPE (the index of core/filters.h), SLVK_FILTER_SX/SY (samples per pixel),
// SLVK_FILTER_HX/HY (half widths), SLVK_FILTER_RX/RY (their pixel reach, ceil(h)),
// SLVK_FILTER_KEY_COLOUR (colour in the key), SLVK_FILTER_DIRECT (no transparent fragments:
// the winners' colours as they are), SLVK_FILTER_AOVS (output variables to filter), and
// SLVK_FILTER_BX/ROWS (the strip an invocation filters) and SLVK_FILTER_ROW, the walk over
// one row of samples: the samples that reach the strip, each with the factors and sums
// of only the pixels it reaches.
// A per-sample branch on a setting costs lavapipe as much as the filter itself.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require  // sample_keys.glsl
layout(local_size_x = 8, local_size_y = 1) in;

// The hider's 64-bit keys as texels of two words (low, high): a texel fetch is a vector
// gather on lavapipe, a storage buffer read a branch per lane (runtime/vk/context.h),
// and its code for 64-bit lanes is twice as long.
layout(set = 0, binding = 0) uniform usamplerBuffer keys;
layout(set = 0, binding = 1) uniform samplerBuffer colors;
layout(set = 0, binding = 3) uniform samplerBuffer aovs;
// Per pixel of the tile: rgba, z, then the output variable channels.
layout(std430, set = 0, binding = 2) writeonly buffer Pixels { float pixels[]; };
// The hider's coverage tiles of the region (SLVK_COVERAGE_TILE_SHIFT).
layout(std430, set = 0, binding = 4) readonly buffer Touched { uint touched[]; };
#include_abi
layout(push_constant) uniform Push { SLVK_FILTER_PUSH_MEMBERS } pc;

#include_sample_pattern
#include_sample_keys

const int SX = SLVK_FILTER_SX, SY = SLVK_FILTER_SY;
const float HX = SLVK_FILTER_HX, HY = SLVK_FILTER_HY;
const int RX = SLVK_FILTER_RX, RY = SLVK_FILTER_RY;
// Each invocation filters a strip of BX columns and ROWS rows, walking the rows of
// samples that reach it from top to bottom: a sample is hashed, read and decoded once
// per strip, not once per pixel it reaches (for a 2x2 filter at 4x4 samples, strips of
// 2x16 pixels read 25.5 samples per pixel where blocks of 2x2 pixels read 36). The sums
// of the 2 RY + 1 rows that the current row of samples reaches are kept, and a row is
// written when no later sample can reach it.
const int BX = SLVK_FILTER_BX, ROWS = SLVK_FILTER_ROWS;
const int TR = 2 * RY + 1;  // the pixel rows a row of samples reaches, py - RY ... py + RY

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
// centre, h the half width), zero at and beyond the half width.
float factor(float d, float h) {
#if SLVK_FILTER_TYPE == 0
  float f = 1.0;
#elif SLVK_FILTER_TYPE == 1
  float f = 1.0 - abs(d) / h;
#elif SLVK_FILTER_TYPE == 2
  float f = catmullRom(d / h * 2.0);
#elif SLVK_FILTER_TYPE == 3
  // exp(-2 x^2) for |x| < 1 as a polynomial in x^2 (Chebyshev, within 1.3e-6; the host's
  // sample_pattern.h has the same): six multiply-adds where lavapipe's exp takes about
  // fifteen operations, three or four times a sample.
  float x = d / h, t = x * x;
  float f = 0.999998748 + t * (-1.99987459 + t * (1.99793911 + t * (-1.32048893 +
            t * (0.627797961 + t * (-0.20392254 + t * 0.0338866822)))));
#else  // windowed sinc: one lobe per unit, a cosine window over the width
  float f = sinc(d) * (0.5 + 0.5 * cos(3.14159265 * d / h));
#endif
  return abs(d) < h ? f : 0.0;
}

// Whether a sample of column offset d, stratum a (or row offset, stratum) can lie
// within h of the centre of block pixel i: its band (d + a / s, d + (a + 1) / s)
// meets (i + 0.5 - h, i + 0.5 + h).
bool reaches(int d, int a, int s, float h, int i) {
  return float(d) + float(a + 1) / float(s) > float(i) + 0.5 - h &&
         float(d) + float(a) / float(s) < float(i) + 0.5 + h;
}

int rx0, ry0, rw, rh;
uint nsamp;
ivec2 gBase;  // the strip's first pixel
// gSum[k * BX + i]: column i of the pixel row gBase.y + e - RY + k, where e is the row
// of samples being walked.
vec4 gSum[TR * BX];
float gWeight[TR * BX];
uint gDepth[BX];  // the walked row's own depths

bool isEmpty(uvec2 key) { return (key.x & key.y) == 0xffffffffu; }

// The depth bits of a key (sample_keys.glsl).
uint keyDepth(uvec2 key) { return SLVK_FILTER_KEY_COLOUR != 0 ? key.y >> 1 : key.y; }

// A sample's premultiplied rgba.
vec4 sampleColor(uint s, uvec2 key) {
#if SLVK_FILTER_DIRECT
#if SLVK_FILTER_KEY_COLOUR
  vec4 c = vec4(slvk_rgb9e5_decode(key.x), (key.y & 1u) != 0u ? 2.0 : 1.0);
#else
  vec4 c = texelFetch(colors, int(s));
#endif
  // Empty samples and matte hits: no colour, no coverage.
  return isEmpty(key) || c.a == 2.0 ? vec4(0.0) : vec4(c.rgb, 1.0);
#else
  // Resolved, but only in the tiles the bucket reached: elsewhere the key is empty.
  return isEmpty(key) ? vec4(0.0) : texelFetch(colors, int(s));
#endif
}

// The sample pattern's hash of stratum (a, b) in the strip's row at offset e: the
// same for every column of the row, so SLVK_FILTER_ROW computes it once.
uint rowHash(int e, int b, int a) {
  return slvk_sample_row_hash(uint(gBase.y + e), uint(a), uint(b), uint(SX), pc.seed);
}

// Sample (a, b) of the pixel at offset (d, e) from the strip: its premultiplied rgba
// when c is ~0u, else output variable channel c (in x); its position from the centre
// of the strip's first pixel in the sample's row; 1 if it lies in the region, else 0
// (outside, it weighs nothing); its depth bits. `row` is rowHash(e, b, a).
struct Sample {
  vec4 v;
  vec2 p;
  float inside;
  uint z;
};
Sample fetchSample(int e, int b, int d, int a, uint c, uint row) {
  Sample q;
  int qx = gBase.x + d, qy = gBase.y + e;
  bool inside = qx >= rx0 && qx < rx0 + rw && qy >= ry0 && qy < ry0 + rh;
  uint s = inside ? (uint((qy - ry0) * rw + (qx - rx0)) * uint(SY) + uint(b)) * uint(SX) + uint(a)
                  : 0u;
  uvec2 key = texelFetch(keys, int(s)).xy;
  // (An empty key, or one of fragments alone: SLVK_RESOLVED_KEY. No hit's key has its
  // high word all ones.)
  q.z = key.y == 0xffffffffu ? 0xffffffffu : keyDepth(key);
  if (c == ~0u) {
    q.v = sampleColor(s, key);
  } else {
    q.v = vec4(isEmpty(key) ? 0.0 : texelFetch(aovs, int(c * nsamp + s)).x);
  }
  // slvk_sample_pos_from's position, from the centre of pixel (gBase.x, qy): the
  // jitter scaled and a constant added.
  uint h = slvk_mix32(uint(qx) * 0x9E3779B1u ^ row);
  vec2 j = vec2(float(h & 0xffffu), float(h >> 16)) * (1.0 / 65536.0);
  q.p = (vec2(float(a), float(b)) + j) * vec2(1.0 / float(SX), 1.0 / float(SY)) +
        vec2(float(d) - 0.5, -0.5);
  q.inside = inside ? 1.0 : 0.0;
  return q;
}

// Adds a sample's value v, weighed w, to the sums of slot k * BX + i.
void add(int slot, float w, vec4 v) {
  gSum[slot] += w * v;
  gWeight[slot] += w;
}

// The sums of the strip's columns for the pixel row above or below the walked one
// (SLVK_FILTER_ROW with an even count of strata rows and a reach of one row): the
// samples of each half of a pixel's strata reach only the row on their side.
vec4 gSideSum[BX];
float gSideWeight[BX];
void addSide(int i, float w, vec4 v) {
  gSideSum[i] += w * v;
  gSideWeight[i] += w;
}
// Adds them to sum row k (0: the row above, 2: below) and starts again.
void endSide(int k) {
  for (int i = 0; i < BX; ++i) {
    gSum[k * BX + i] += gSideSum[i], gWeight[k * BX + i] += gSideWeight[i];
    gSideSum[i] = vec4(0.0), gSideWeight[i] = 0.0;
  }
}

// Writes channel c (~0u: rgba) of the pixels in sum row k, the strip's row y, where
// they lie in the tile (its first `rows` rows): each pass normalises by its own weights,
// which are the same.
void emit(int k, int y, uint c, int rows, uint tw, uvec2 t0, uint stride) {
  if (y < 0 || y >= rows) return;
  for (int i = 0; i < BX; ++i) {
    uvec2 t = t0 + uvec2(i, y);
    if (t.x >= tw) continue;
    float w = gWeight[k * BX + i];
    float norm = w != 0.0 ? 1.0 / w : 0.0;
    uint o = (t.y * tw + t.x) * stride;
    if (c == ~0u) {
      for (uint ch = 0u; ch < 4u; ++ch) pixels[o + ch] = gSum[k * BX + i][ch] * norm;
    } else {
      pixels[o + 5u + c] = gSum[k * BX + i].x * norm;
    }
  }
}

// Whether the row of strata b at row offset e reaches any of the strip's rows.
bool rowReaches(int e, int b, int rows) {
  bool any = false;
  for (int k = 0; k < TR; ++k)
    any = any || (e + k - RY >= 0 && e + k - RY < rows && reaches(0, b, SY, HY, k - RY));
  return any;
}

// The strip's rows of samples, top to bottom, each as SLVK_FILTER_ROW lists it (its rows
// of strata in a loop: unrolled, they took Mesa's front end 0.4 s to compile, for 10%
// less time here). Row e's samples reach the pixel rows e - RY ... e + RY; once they are
// summed, row e - RY is complete.
void walk(uint c, uint tw, uint th, uvec2 t0, uint stride) {
  for (int k = 0; k < TR * BX; ++k) gSum[k] = vec4(0.0), gWeight[k] = 0.0;
  for (int i = 0; i < BX; ++i) gSideSum[i] = vec4(0.0), gSideWeight[i] = 0.0;
  // The rows of the strip inside the tile; a bound that is not a constant also keeps
  // Mesa from unrolling this loop (18 copies of the row took it 0.3 s to compile).
  int rows = min(ROWS, int(th - t0.y));
  for (int e = -RY; e < rows + RY; ++e) {
    for (int i = 0; i < BX; ++i) gDepth[i] = 0xffffffffu;
    SLVK_FILTER_ROW
    if (c == ~0u && e >= 0 && e < rows)
      for (int i = 0; i < BX; ++i) {
        uvec2 t = t0 + uvec2(i, e);
        if (t.x < tw)
          pixels[(t.y * tw + t.x) * stride + 4u] =
              gDepth[i] == 0xffffffffu ? 3.402823466e38 : uintBitsToFloat(gDepth[i]);
      }
    emit(0, e - RY, c, rows, tw, t0, stride);
    for (int k = 0; k + 1 < TR; ++k)
      for (int i = 0; i < BX; ++i)
        gSum[k * BX + i] = gSum[(k + 1) * BX + i], gWeight[k * BX + i] = gWeight[(k + 1) * BX + i];
    for (int i = 0; i < BX; ++i) gSum[(TR - 1) * BX + i] = vec4(0.0), gWeight[(TR - 1) * BX + i] = 0.0;
  }
}

// Whether any coverage tile within the filter's reach of this workgroup's pixels was
// marked (the same answer in every invocation of the workgroup).
bool reached() {
  ivec2 first = ivec2(int(pc.tileOrigin & 0xffffu), int(pc.tileOrigin >> 16)) +
                ivec2(gl_WorkGroupID.xy * gl_WorkGroupSize.xy) * ivec2(BX, ROWS);
  ivec2 lo = max(first - ivec2(RX, RY), ivec2(rx0, ry0)) - ivec2(rx0, ry0);
  ivec2 hi = min(first + ivec2(gl_WorkGroupSize.xy) * ivec2(BX, ROWS) - 1 + ivec2(RX, RY),
                 ivec2(rx0 + rw - 1, ry0 + rh - 1)) -
             ivec2(rx0, ry0);
  int tilesX = (rw + (1 << SLVK_COVERAGE_TILE_SHIFT) - 1) >> SLVK_COVERAGE_TILE_SHIFT;
  bool any = false;
  for (int ty = lo.y >> SLVK_COVERAGE_TILE_SHIFT; ty <= hi.y >> SLVK_COVERAGE_TILE_SHIFT; ++ty)
    for (int tx = lo.x >> SLVK_COVERAGE_TILE_SHIFT; tx <= hi.x >> SLVK_COVERAGE_TILE_SHIFT; ++tx)
      any = any || touched[ty * tilesX + tx] != 0u;
  return any;
}

void main() {
  rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);
  rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);
  nsamp = uint(rw * rh * SX * SY);
  uint tw = pc.tileSize & 0xffffu, th = pc.tileSize >> 16;
  uvec2 t0 = gl_GlobalInvocationID.xy * uvec2(BX, ROWS);  // the strip in the tile
  if (t0.x >= tw || t0.y >= th) return;
  gBase = ivec2(int(pc.tileOrigin & 0xffffu), int(pc.tileOrigin >> 16)) + ivec2(t0);
  uint stride = 5u + pc.aovCount;
  // Nothing here: the host filled the pixels as empty (no colour, no coverage, no
  // depth) before the pass, which is cheaper than this pass's stores.
  if (!reached()) return;
  walk(~0u, tw, th, t0, stride);
#if SLVK_FILTER_AOVS
  for (uint c = 0u; c < pc.aovCount; ++c) walk(c, tw, th, t0, stride);
#endif
}
