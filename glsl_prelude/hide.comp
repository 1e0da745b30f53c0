#version 440
// The hider: one invocation per micropolygon of a batch of shaded grids (per point of a
// particle grid: a disc), split into two triangles and tested against the stratified,
// jittered samples of the bucket's region (keys: sample_keys.glsl).
//   pass 0 (depth): opaque hits keep the nearest per sample with a 64-bit atomicMin;
//     transparent hits (Oi < 1) and every hit of a solid's surface are appended to the
//     sample's fragment list with their full-float Ci and Oi.
//   pass 1 (write, full-float mode only): the hit whose key won writes its Ci and the
//     output variables (AOV planes) into the sample's channels.
// The resolve kernel then composites each sample's fragments front to back.
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
// Four kernels (the host defines these; each rasteriser is code for Mesa to compile on
// every start): SLVK_HIDE_SAMPLED 1 for depth of field (each sample sees the micropolygon
// where its lens point puts it), with SLVK_HIDE_MOTION 1 for motion blur too (and where
// its time puts it), else a pinhole at the shutter's opening; SLVK_HIDE_OPAQUE 1 for the
// depth pass of packed samples, opaque micropolygons only: it counts any other
// as a fragment that overflowed the pool (whose capacity is then 0), and the host
// renders the bucket again with the general kernel.
#ifndef SLVK_HIDE_SAMPLED
#define SLVK_HIDE_SAMPLED 0
#endif
#ifndef SLVK_HIDE_TRIM
#define SLVK_HIDE_TRIM 0  // the trim test in every hit: only in frames with trim curves
#endif
#ifndef SLVK_HIDE_PARTICLES
#define SLVK_HIDE_PARTICLES 0  // the discs of particles: only in frames with Points
#endif
#ifndef SLVK_HIDE_MOTION
#define SLVK_HIDE_MOTION 0  // with SLVK_HIDE_SAMPLED: the moving rasterisers too
#endif
#ifndef SLVK_HIDE_OPAQUE
#define SLVK_HIDE_OPAQUE 0
#endif
// With SLVK_HIDE_OPAQUE: the record pass of a kept frame instead of the depth pass (the
// previewer's recolouring, runtime/render/recolour_map.h). After a batch's depth pass,
// each micropolygon walks its samples again, and where its key is the one that won, it
// writes which of its corners and weights made the sample's colour.
#ifndef SLVK_HIDE_RECORD
#define SLVK_HIDE_RECORD 0
#endif
#include_abi
layout(local_size_x = 256) in;  // SLVK_GRID_MAX_POINTS

// The inputs are uniform texel buffers: a read that differs per lane is a vector gather
// on lavapipe, where a storage buffer's is a branch per lane (runtime/vk/context.h).
layout(set = 0, binding = 0) uniform usamplerBuffer gridTexels;
layout(set = 0, binding = 1) uniform samplerBuffer varTexels;
layout(std430, set = 0, binding = 2) buffer Keys { uint64_t keys[]; };
// Per sample: rgba (the winner's Ci and its kind, then the resolved colour), and the
// output variables, one plane of samples per channel.
#if SLVK_HIDE_RECORD
// Per sample: k00 | nu << SLVK_HIDE_RECORD_NU_SHIFT | the SLVK_HIDE_RECORD_* flags, the
// batch tag, and the weights of the triangle's second and third corners (as float bits).
layout(std430, set = 0, binding = 3) buffer Records { uvec4 records[]; };
#else
layout(std430, set = 0, binding = 3) buffer Colors { vec4 colors[]; };
#endif
layout(std430, set = 0, binding = 6) buffer Aovs { float aovs[]; };
// The batch's micropolygons, one invocation each (not a workgroup per grid: grids of
// fewer than 256 points would leave lanes idle): its first point | its grid << 17, laid
// out by the host (GridBatch::layOut), and ~0u past the last. A search over the grids'
// first micropolygons took a chain of a dozen reads, and a division, per invocation.
layout(set = 0, binding = 7) uniform usamplerBuffer micropolygonTexels;
uint grids(uint i) { return texelFetch(gridTexels, int(i)).x; }
float var(uint i) { return texelFetch(varTexels, int(i)).x; }
// Coverage tiles of the region (SLVK_COVERAGE_TILE_SHIFT), non-zero where something may
// have been hidden: the host marks them from the grids' bounds (Hider::reachTiles), and
// displaced micropolygons, which may lie outside their grid's bound, mark their own.
layout(std430, set = 0, binding = 8) buffer Touched { uint touched[]; };
// Trim records of the batch's trimmed grids (SLVK_TRIM_HEADER_FLOATS, then segments).
layout(set = 0, binding = 9) uniform samplerBuffer trimTexels;
// The farthest opaque depth of each coverage tile, as float bits (tile_depth.comp).
layout(set = 0, binding = 10) uniform usamplerBuffer tileDepthTexels;
// Fragment pool: [0] fragments appended (may pass the capacity: the host warns),
// [1] capacity, [2] micropolygons culled (behindTiles), then SLVK_FRAGMENT_WORDS per
// fragment: depth, next, Ci rgb, Oi rgb, solid.
layout(std430, set = 0, binding = 4) buffer Pool { uint pool[]; };
layout(std430, set = 0, binding = 5) buffer Heads { uint heads[]; };
layout(push_constant) uniform Push { SLVK_HIDE_PUSH_MEMBERS } pc;

#include_sample_pattern
#include_sample_keys

uint gFlags;
uint gFarBits;  // Clipping's far plane as float bits (positive floats order as their bits)
bool gPacked;  // the colour is packed into the key (sample_keys.glsl): no write pass
// The current triangle's corners: varying slots, Ci and Oi (separate variables, not
// arrays: lavapipe keeps private arrays in memory).
uint gK0, gK1, gK2;
vec3 gCi0, gCi1, gCi2, gOi0, gOi1, gOi2;
bool gOpaque;  // every corner has Oi >= 1 (or the grid is matte), and it bounds no solid
// A solid's surface (SolidBegin): the grid's GridSolid word | 1 where the micropolygon
// faces the eye (the ray enters the solid there), 0 for plain surfaces. Every hit of a
// solid's surface is a fragment: the resolve pass decides which bound the result.
uint gSolid;

vec3 load3(uint plane, uint i) {
  return vec3(var(plane * pc.stride + i), var((plane + 1u) * pc.stride + i),
              var((plane + 2u) * pc.stride + i));
}
float load1(uint plane, uint i) { return var(plane * pc.stride + i); }
uint aovPlane(uint c) { return (pc.aovPlanes[c / 4u] >> (8u * (c % 4u))) & 255u; }

// Trim curves (NuPatch): a trimmed grid's record holds the curve's segments that reach
// into it in the grid's (u, v), and a reference point with whether it is kept; a point
// is kept when the line to it from the reference crosses them an even number of times
// and the reference is, or an odd number and it is not (runtime/render/split.h).
uint gTrim;          // 1 + the grid's trim record, 0 when untrimmed
vec2 gUV0, gUV1, gUV2;  // the current triangle's corners' (u, v), when trimmed
float trimAt(uint i) { return texelFetch(trimTexels, int(i)).x; }
float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }
bool trimKeeps(vec2 p) {
  uint t = gTrim - 1u;
  uint n = uint(trimAt(t));
  bool kept = trimAt(t + 1u) != 0.0;
  vec2 r = vec2(trimAt(t + 2u), trimAt(t + 3u));
  for (uint k = 0u; k < n; ++k) {
    uint o = t + SLVK_TRIM_HEADER_FLOATS + 4u * k;
    vec2 c = vec2(trimAt(o), trimAt(o + 1u)), d = vec2(trimAt(o + 2u), trimAt(o + 3u));
    bool cross = ((cross2(p - r, c - r) > 0.0) != (cross2(p - r, d - r) > 0.0)) &&
                 ((cross2(d - c, r - c) > 0.0) != (cross2(d - c, p - c) > 0.0));
    kept = kept != cross;
  }
  return kept;
}
// At the current triangle's barycentric weights w (all hits are tested through here).
bool trimmedAway(vec3 w) {
#if SLVK_HIDE_TRIM
  return gTrim != 0u && !trimKeeps(w.x * gUV0 + w.y * gUV1 + w.z * gUV2);
#else
  return false;
#endif
}
vec2 loadUV(uint k) { return vec2(load1(SLVK_PLANE_U, k), load1(SLVK_PLANE_V, k)); }

// The corners' colours, loaded once per triangle (ShadingInterpolation "constant"
// gives all three the first corner's).
void loadCorners(uint k0, uint k1, uint k2) {
  if ((gFlags & SLVK_GRID_FLAG_CONSTANT) != 0u) k1 = k2 = k0;
  gK0 = k0, gK1 = k1, gK2 = k2;
  gCi0 = load3(SLVK_PLANE_CI, k0), gCi1 = load3(SLVK_PLANE_CI, k1), gCi2 = load3(SLVK_PLANE_CI, k2);
  gOi0 = load3(SLVK_PLANE_OI, k0), gOi1 = load3(SLVK_PLANE_OI, k1), gOi2 = load3(SLVK_PLANE_OI, k2);
  gOpaque = gSolid == 0u && ((gFlags & SLVK_GRID_FLAG_MATTE) != 0u ||
                             all(greaterThanEqual(min(gOi0, min(gOi1, gOi2)), vec3(1.0))));
#if SLVK_HIDE_TRIM
  if (gTrim != 0u) gUV0 = loadUV(k0), gUV1 = loadUV(k1), gUV2 = loadUV(k2);
#endif
}

uint64_t opaqueKey(uint zbits, vec3 w, uint hitId) {
  if (!gPacked) return (uint64_t(zbits) << 32) | uint64_t(hitId);
  bool matte = (gFlags & SLVK_GRID_FLAG_MATTE) != 0u;
  uint c = matte ? 0u : slvk_rgb9e5(w.x * gCi0 + w.y * gCi1 + w.z * gCi2);
  return (uint64_t(zbits) << 33) | (matte ? (uint64_t(1) << 32) : uint64_t(0)) | uint64_t(c);
}

// Clipping's far plane cuts per sample (the near plane drops whole micropolygons).
void opaqueHit(uint s, float z, vec3 w, uint hitId) {
  if (trimmedAway(w) || z > pc.far) return;
  atomicMin(keys[s], opaqueKey(floatBitsToUint(max(z, 0.0)), w, hitId));
}

void appendFragment(uint s, uint zbits, vec3 Ci, vec3 Oi) {
  uint n = atomicAdd(pool[0], 1u);
  if (n < pool[1]) {
    uint f = SLVK_POOL_HEADER_WORDS + n * SLVK_FRAGMENT_WORDS;
    pool[f] = zbits;
    pool[f + 2u] = floatBitsToUint(Ci.r);
    pool[f + 3u] = floatBitsToUint(Ci.g);
    pool[f + 4u] = floatBitsToUint(Ci.b);
    pool[f + 5u] = floatBitsToUint(Oi.r);
    pool[f + 6u] = floatBitsToUint(Oi.g);
    pool[f + 7u] = floatBitsToUint(Oi.b);
    pool[f + 8u] = gSolid;
    pool[f + 1u] = atomicExchange(heads[s], n);
  }
}

void transparentHit(uint s, float z, vec3 w, uint hitId) {
  if (trimmedAway(w) || z > pc.far) return;
  uint zbits = floatBitsToUint(max(z, 0.0));
  vec3 Oi = w.x * gOi0 + w.y * gOi1 + w.z * gOi2;
  if (gSolid == 0u && all(greaterThanEqual(Oi, vec3(1.0)))) {
    atomicMin(keys[s], opaqueKey(zbits, w, hitId));
  } else if (zbits < slvk_key_depth(keys[s], gPacked)) {  // else behind an opaque hit
    appendFragment(s, zbits, w.x * gCi0 + w.y * gCi1 + w.z * gCi2, Oi);
  }
}

uint gSamples;  // in the region

#if !SLVK_HIDE_RECORD
void writeHit(uint s, float z, vec3 w, uint hitId) {
  if (trimmedAway(w)) return;
  uint64_t key = (uint64_t(floatBitsToUint(max(z, 0.0))) << 32) | uint64_t(hitId);
  if (keys[s] == key) {
    bool matte = (gFlags & SLVK_GRID_FLAG_MATTE) != 0u;
    vec3 Ci = matte ? vec3(0.0) : w.x * gCi0 + w.y * gCi1 + w.z * gCi2;
    colors[s] = vec4(Ci, matte ? 2.0 : 1.0);  // the resolve kernel reads the kind
    for (uint c = 0u; c < (pc.gridWordsAovs >> 16); ++c) {
      uint p = aovPlane(c);
      float v = w.x * load1(p, gK0) + w.y * load1(p, gK1) + w.z * load1(p, gK2);
      aovs[c * gSamples + s] = v;
    }
  }
}
#endif

// Edge function of p against the edge from v0 to v1. `precise`: the neighbouring
// triangle evaluates the same edge reversed and must get exactly the negated value.
float edgeFn(vec2 v0, vec2 v1, vec2 p) {
  precise float e = (v0.x - p.x) * (v1.y - p.y) - (v0.y - p.y) * (v1.x - p.x);
  return e;
}
// A sample exactly on an edge belongs to one triangle only (the other sees the edge
// reversed): the edge's owner is the triangle to which it runs "up", or left when flat.
bool owns(float e, vec2 v0, vec2 v1) {
  return e > 0.0 || (e == 0.0 && (v1.y > v0.y || (v1.y == v0.y && v1.x < v0.x)));
}

#if !SLVK_HIDE_SAMPLED && !SLVK_HIDE_OPAQUE
// The samples of the region inside triangle (a, b, c), each passed to HIT. One loop per
// kind of hit: lavapipe runs both sides of a divergent branch, so a branch inside the
// loop would cost every sample the atomics of the transparent path. Triangles are
// wound one way first, so that shared edges are owned by exactly one of them.
#define RASTER(NAME, HIT)                                                                          \
  void NAME(vec3 a, vec3 b, vec3 c, uint hitId) {                                                  \
    float area = edgeFn(b.xy, c.xy, a.xy);                                                         \
    if (abs(area) < 1e-12) return;                                                                 \
    bool flip = area < 0.0;                                                                        \
    if (flip) {                                                                                    \
      vec3 t = b;                                                                                  \
      b = c;                                                                                       \
      c = t;                                                                                       \
      area = -area;                                                                                \
    }                                                                                              \
    int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);                    \
    int rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);                          \
    uint sx = pc.samplesXY & 0xffffu, sy = pc.samplesXY >> 16;                                     \
    vec2 lo = min(a.xy, min(b.xy, c.xy)), hi = max(a.xy, max(b.xy, c.xy));                         \
    int x0 = max(int(floor(lo.x)), rx0), y0 = max(int(floor(lo.y)), ry0);                          \
    int x1 = min(int(floor(hi.x)), rx0 + rw - 1);                                                  \
    int y1 = min(int(floor(hi.y)), ry0 + rh - 1);                                                  \
    float inv = 1.0 / area;                                                                        \
    for (int py = y0; py <= y1; ++py)                                                              \
      for (int px = x0; px <= x1; ++px)                                                            \
        for (uint sb = 0u; sb < sy; ++sb)                                                          \
          for (uint sa = 0u; sa < sx; ++sa) {                                                      \
            vec2 p = slvk_sample_pos(uint(px), uint(py), sa, sb, sx, sy, pc.seed);                 \
            float e0 = edgeFn(b.xy, c.xy, p), e1 = edgeFn(c.xy, a.xy, p);                          \
            float e2 = edgeFn(a.xy, b.xy, p);                                                      \
            if (!owns(e0, b.xy, c.xy) || !owns(e1, c.xy, a.xy) || !owns(e2, a.xy, b.xy)) continue; \
            float w0 = e0 * inv, w1 = e1 * inv, w2 = e2 * inv;                                     \
            uint s = (uint((py - ry0) * rw + (px - rx0)) * sy + sb) * sx + sa;                     \
            vec3 w = flip ? vec3(w0, w2, w1) : vec3(w0, w1, w2);                                   \
            HIT(s, w0* a.z + w1 * b.z + w2 * c.z, w, hitId);                                       \
          }                                                                                        \
  }
RASTER(rasterOpaque, opaqueHit)
RASTER(rasterTransparent, transparentHit)
RASTER(rasterWrite, writeHit)
#endif  // !SLVK_HIDE_SAMPLED && !SLVK_HIDE_OPAQUE

#if !SLVK_HIDE_SAMPLED

// The opaque path of a micropolygon, both of its triangles in one walk over the
// strata their bound touches: each sample's position is hashed once, tested against
// both triangles, and the one that owns it (shared
// edges belong to one of them) takes the atomicMin. The loops have no early exits:
// lavapipe pays for a divergent branch in every lane. Triangle A is (P00, P10, P11),
// B is (P00, P11, P01); the same edges, owners and weights as rasterOpaque's.
struct Tri {
  vec3 a, b, c;  // wound positively
  float inv;     // 1 / area, 0 when degenerate
  bool flip;
};
Tri setupTri(vec3 a, vec3 b, vec3 c) {
  Tri t;
  float area = edgeFn(b.xy, c.xy, a.xy);
  t.flip = area < 0.0;
  t.a = a;
  t.b = t.flip ? c : b;
  t.c = t.flip ? b : c;
  t.inv = abs(area) < 1e-12 ? 0.0 : 1.0 / abs(area);
  return t;
}
// Barycentric weights of p in t in the order of its given corners, and the depth there
// (summed as rasterWrite sums it: the write pass finds the winner by its exact key);
// x < 0 when p is outside.
vec4 triWeights(Tri t, vec2 p) {
  float e0 = edgeFn(t.b.xy, t.c.xy, p), e1 = edgeFn(t.c.xy, t.a.xy, p);
  float e2 = edgeFn(t.a.xy, t.b.xy, p);
  bool inside = t.inv != 0.0 && owns(e0, t.b.xy, t.c.xy) && owns(e1, t.c.xy, t.a.xy) &&
                owns(e2, t.a.xy, t.b.xy);
  float w0 = e0 * t.inv, w1 = e1 * t.inv, w2 = e2 * t.inv;
  float z = w0 * t.a.z + w1 * t.b.z + w2 * t.c.z;
  return !inside ? vec4(-1.0) : t.flip ? vec4(w0, w2, w1, z) : vec4(w0, w1, w2, z);
}

// The x extent of a micropolygon's part inside a band y0 <= y <= y1: the union of its
// five edges' parts in the band (the diagonal too: a folded micropolygon's triangles
// lie on one side of it), which holds both triangles' parts (exact for a triangle);
// empty (lo > hi) when it misses. An edge's slope dx / dy is taken once per
// micropolygon, not divided out in every band.
struct Edge {
  vec2 p, q;
  float slope;  // dx / dy; 0 when level or upright (its x extent is then p.x to q.x)
};
Edge setupEdge(vec2 p, vec2 q) {
  Edge e;
  e.p = p;
  e.q = q;
  float dy = q.y - p.y;
  e.slope = abs(dy) < 1e-12 ? 0.0 : (q.x - p.x) / dy;
  return e;
}
vec2 edgeSpan(Edge e, float y0, float y1) {
  float lo = max(y0, min(e.p.y, e.q.y)), hi = min(y1, max(e.p.y, e.q.y));
  bool level = e.slope == 0.0;
  float xa = level ? e.p.x : e.p.x + (lo - e.p.y) * e.slope;
  float xb = level ? e.q.x : e.p.x + (hi - e.p.y) * e.slope;
  return lo > hi ? vec2(1e30, -1e30) : vec2(min(xa, xb), max(xa, xb));
}
vec2 quadSpan(Edge e0, Edge e1, Edge e2, Edge e3, Edge e4, float y0, float y1) {
  vec2 a = edgeSpan(e0, y0, y1), b = edgeSpan(e1, y0, y1), c = edgeSpan(e2, y0, y1);
  vec2 d = edgeSpan(e3, y0, y1), e = edgeSpan(e4, y0, y1);
  return vec2(min(min(min(a.x, b.x), min(c.x, d.x)), e.x),
              max(max(max(a.y, b.y), max(c.y, d.y)), e.y));
}

// The quad's corner values, loaded once (ShadingInterpolation "constant": the first
// corner's everywhere): triangle A takes 00, 10, 11 and B 00, 11, 01.
vec3 gQCi00, gQCi10, gQCi11, gQCi01, gQOi00, gQOi10, gQOi11, gQOi01;
void loadQuad(uint k00, uint k10, uint k01, uint k11, bool opacities) {
  bool constant = (gFlags & SLVK_GRID_FLAG_CONSTANT) != 0u;
  if (constant) k10 = k01 = k11 = k00;
  gQCi00 = load3(SLVK_PLANE_CI, k00), gQCi10 = load3(SLVK_PLANE_CI, k10);
  gQCi11 = load3(SLVK_PLANE_CI, k11), gQCi01 = load3(SLVK_PLANE_CI, k01);
  if (!opacities) return;
  gQOi00 = load3(SLVK_PLANE_OI, k00), gQOi10 = load3(SLVK_PLANE_OI, k10);
  gQOi11 = load3(SLVK_PLANE_OI, k11), gQOi01 = load3(SLVK_PLANE_OI, k01);
}
vec3 quadCi(bool inA, vec3 w) {
  return w.x * gQCi00 + w.y * (inA ? gQCi10 : gQCi11) + w.z * (inA ? gQCi11 : gQCi01);
}
vec3 quadOi(bool inA, vec3 w) {
  return w.x * gQOi00 + w.y * (inA ? gQOi10 : gQOi11) + w.z * (inA ? gQOi11 : gQOi01);
}
uint64_t quadKey(uint zbits, bool inA, vec3 w, uint hitId) {
  if (!gPacked) return (uint64_t(zbits) << 32) | uint64_t(inA ? hitId : hitId | 1u);
  bool matte = (gFlags & SLVK_GRID_FLAG_MATTE) != 0u;
  uint c = matte ? 0u : slvk_rgb9e5(quadCi(inA, w));
  return (uint64_t(zbits) << 33) | (matte ? (uint64_t(1) << 32) : uint64_t(0)) | uint64_t(c);
}
#if SLVK_HIDE_RECORD
uint gRecord;  // the record's first word, but for the triangle
// The record pass: where the quad's key won (its batch's depth pass ran before), which
// triangle and weights; a later batch that wins the sample writes its own.
void quadOpaqueHit(uint s, uint zbits, bool inA, vec3 w, uint hitId) {
  if (zbits > gFarBits || keys[s] != quadKey(zbits, inA, w, hitId)) return;
  records[s] = uvec4(gRecord | (inA ? 0u : SLVK_HIDE_RECORD_TRIANGLE_B),
                     pc.passTag >> SLVK_HIDE_BATCH_SHIFT,
                     floatBitsToUint(w.y), floatBitsToUint(w.z));
}
#else
// A hit of an opaque quad: the nearest key per sample.
void quadOpaqueHit(uint s, uint zbits, bool inA, vec3 w, uint hitId) {
  if (zbits > gFarBits) return;
  atomicMin(keys[s], quadKey(zbits, inA, w, hitId));
}
#endif
// A hit of a quad that some opacity below one or a solid makes fragments of.
void quadFragmentHit(uint s, uint zbits, bool inA, vec3 w, uint hitId) {
  if (zbits > gFarBits) return;
  vec3 Oi = quadOi(inA, w);
  if (gSolid == 0u && all(greaterThanEqual(Oi, vec3(1.0))))
    atomicMin(keys[s], quadKey(zbits, inA, w, hitId));
  else if (zbits < slvk_key_depth(keys[s], gPacked))  // else behind an opaque hit
    appendFragment(s, zbits, quadCi(inA, w), Oi);
}

// Both triangles of a micropolygon in one walk over the strata its bound (lo, hi)
// touches; HIT(sample, depth bits, in A, weights, hitId) on each sample one of them owns.
#define RASTER_QUAD(NAME, HIT)                                                                     \
  void NAME(vec3 r0, vec3 r1, vec3 r2, vec3 r3, vec2 lo, vec2 hi, uint hitId) {                    \
    Tri A = setupTri(r0, r1, r3), B = setupTri(r0, r3, r2);                                        \
    Edge e01 = setupEdge(r0.xy, r1.xy), e13 = setupEdge(r1.xy, r3.xy);                             \
    Edge e32 = setupEdge(r3.xy, r2.xy), e20 = setupEdge(r2.xy, r0.xy);                             \
    Edge e03 = setupEdge(r0.xy, r3.xy);                                                            \
    int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);                    \
    int rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);                          \
    uint sx = pc.samplesXY & 0xffffu, sy = pc.samplesXY >> 16;                                     \
    /* The strata (sample cells) that the bound touches, in the region: a sample lies in its  */  \
    /* cell, so no other can be inside.                                                        */  \
    ivec2 s0 = max(ivec2(floor(lo * vec2(sx, sy))), ivec2(rx0 * int(sx), ry0 * int(sy)));          \
    ivec2 s1 = min(ivec2(floor(hi * vec2(sx, sy))),                                                \
                   ivec2((rx0 + rw) * int(sx) - 1, (ry0 + rh) * int(sy) - 1));                     \
    /* Pixel and stratum of the first cell by one division each; the loops step them (a     */   \
    /* vector integer division is a scalar one per lane on lavapipe).                         */   \
    int py = s0.y / int(sy);                                                                       \
    float invSx = 1.0 / float(sx), invSy = 1.0 / float(sy);                                        \
    uint sb = uint(s0.y - py * int(sy));                                                           \
    for (int Y = s0.y; Y <= s1.y; ++Y) {                                                           \
      /* Only the strata of this row that the triangles' extent in its band reaches (with a */   \
      /* margin for rounding; the edge tests below decide).                                  */   \
      float y0 = float(Y) * invSy, y1 = float(Y + 1) * invSy;                                      \
      vec2 span = quadSpan(e01, e13, e32, e20, e03, y0, y1);                                       \
      float xlo = span.x - 1e-3, xhi = span.y + 1e-3;                                              \
      int xs = max(s0.x, int(floor(max(xlo, -1e9) * float(sx))));                                  \
      int xe = min(s1.x, int(floor(min(xhi, 1e9) * float(sx))));                                   \
      int px = int(floor((float(xs) + 0.5) * invSx));                                              \
      uint sa = uint(xs - px * int(sx));                                                           \
      for (int X = xs; X <= xe; ++X) {                                                             \
        uint rowHash = slvk_sample_row_hash(uint(py), sa, sb, sx, pc.seed);                        \
        vec2 p = slvk_sample_pos_from(rowHash, uint(px), uint(py), sa, sb, sx, sy);                \
        vec4 wa = triWeights(A, p), wb = triWeights(B, p);                                         \
        bool inA = wa.x >= 0.0;                                                                    \
        if (inA || wb.x >= 0.0) {                                                                  \
          uint s = (uint((py - ry0) * rw + (px - rx0)) * sy + sb) * sx + sa;                       \
          HIT(s, floatBitsToUint(max(inA ? wa.w : wb.w, 0.0)), inA, inA ? wa.xyz : wb.xyz, hitId); \
        }                                                                                          \
        bool wrap = ++sa == sx;                                                                    \
        sa = wrap ? 0u : sa;                                                                       \
        px += wrap ? 1 : 0;                                                                        \
      }                                                                                            \
      bool wrap = ++sb == sy;                                                                      \
      sb = wrap ? 0u : sb;                                                                         \
      py += wrap ? 1 : 0;                                                                          \
    }                                                                                              \
  }
RASTER_QUAD(rasterQuadOpaque, quadOpaqueHit)
#if !SLVK_HIDE_OPAQUE
RASTER_QUAD(rasterQuadFragments, quadFragmentHit)
#endif

#endif  // !SLVK_HIDE_SAMPLED

// The coverage tiles across the region.
int regionTilesX() {
  int rw = int(pc.regionSize & 0xffffu);
  return (rw + (1 << SLVK_COVERAGE_TILE_SHIFT) - 1) >> SLVK_COVERAGE_TILE_SHIFT;
}
// The coverage tiles of the raster bound lo..hi, clipped to the region; false when it
// lies outside.
bool boundTiles(vec2 lo, vec2 hi, out ivec2 t0, out ivec2 t1) {
  int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);
  int rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);
  ivec2 p0 = max(ivec2(floor(lo)), ivec2(rx0, ry0)) - ivec2(rx0, ry0);
  ivec2 p1 = min(ivec2(floor(hi)), ivec2(rx0 + rw - 1, ry0 + rh - 1)) - ivec2(rx0, ry0);
  t0 = p0 >> SLVK_COVERAGE_TILE_SHIFT;
  t1 = p1 >> SLVK_COVERAGE_TILE_SHIFT;
  return all(lessThanEqual(p0, p1));
}
// Marks the coverage tiles t0..t1 (boundTiles; a plain store: every writer writes 1).
void markTiles(ivec2 t0, ivec2 t1) {
  int tilesX = regionTilesX();
  for (int ty = t0.y; ty <= t1.y; ++ty)
    for (int tx = t0.x; tx <= t1.x; ++tx) touched[ty * tilesX + tx] = 1u;
}

// Occlusion culling of single micropolygons (the cull pass culls whole grids): one whose
// nearest corner lies behind the farthest opaque sample of every coverage tile its bound
// reaches (tile_depth.comp, from the batches before this one) wins no sample, and none
// of its fragments would be kept. The depth a hit takes is interpolated between its
// corners', so it is no nearer than the nearest, but for rounding: the margin.
// t0..t1: the coverage tiles of the bound, clipped to the region.
bool behindTiles(ivec2 t0, ivec2 t1, float nearest) {
  // At most two tiles each way (a micropolygon is mostly a pixel or two), read without a
  // loop: a loop of as many reads as tiles cost more than it saved at ShadingRate 0.25.
  if (any(greaterThan(t1 - t0, ivec2(1)))) return false;
  int tilesX = regionTilesX();
  uint depth = floatBitsToUint(nearest * (1.0 - 1e-5));
  uint far = max(max(texelFetch(tileDepthTexels, t0.y * tilesX + t0.x).x,
                     texelFetch(tileDepthTexels, t0.y * tilesX + t1.x).x),
                 max(texelFetch(tileDepthTexels, t1.y * tilesX + t0.x).x,
                     texelFetch(tileDepthTexels, t1.y * tilesX + t1.x).x));
  return far < depth;
}

// Depth of field (thin lens): seen from lens point L (camera units), a point at depth z
// moves on the screen by L (1/focaldistance - 1/z); in raster units by that times the
// projection's scale. Each sample has its own lens point, so every sample moves the
// triangle's corners by their own amounts and tests the moved triangle.
float lensShift(float z) { return pc.lensRadius * (pc.invFocus - 1.0 / z); }

// Particles (Points): a disc about each point, facing the eye, flat at its depth and of
// its point's colour. Every sample of the strata its square reaches is tested against
// the circle; HIT as for a triangle whose corners are all the point. Under depth of
// field each sample sees the disc moved by its lens point (k: the centre's lensShift).
// `reach`: how far from c the disc reaches through any lens point. Under motion blur
// (`timed`, motion kernels only) a sample sees the disc at its own time, if that lies in
// the grid's stretch of the shutter (window), moved along m (raster x, y and depth) by
// the fraction of the stretch gone by then.
const bool kDiscsMove = SLVK_HIDE_MOTION != 0;
#define RASTER_DISC(NAME, HIT)                                                                 \
  void NAME(vec2 c, float r, float reach, float z, float k, uint hitId, bool timed, vec3 m,    \
            vec2 window) {                                                                     \
    int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);                \
    int rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);                      \
    uint sx = pc.samplesXY & 0xffffu, sy = pc.samplesXY >> 16;                                 \
    vec2 scale = vec2(pc.toRaster[0][0], pc.toRaster[1][1]);                                   \
    timed = kDiscsMove && timed;                                                               \
    vec2 end = timed ? c + m.xy : c;                                                           \
    SlvkTimeStrata strata = slvk_time_strata(timed ? sx * sy : 1u);                            \
    float span = max(window.y - window.x, 1e-6);                                               \
    ivec2 s0 = max(ivec2(floor((min(c, end) - reach) * vec2(sx, sy))),                         \
                   ivec2(rx0 * int(sx), ry0 * int(sy)));                                       \
    ivec2 s1 = min(ivec2(floor((max(c, end) + reach) * vec2(sx, sy))),                         \
                   ivec2((rx0 + rw) * int(sx) - 1, (ry0 + rh) * int(sy) - 1));                 \
    float r2 = r * r;                                                                          \
    int py = s0.y / int(sy);                                                                   \
    uint sb = uint(s0.y - py * int(sy));                                                       \
    for (int Y = s0.y; Y <= s1.y; ++Y) {                                                       \
      int px = s0.x / int(sx);                                                                 \
      uint sa = uint(s0.x - px * int(sx));                                                     \
      for (int X = s0.x; X <= s1.x; ++X) {                                                     \
        uint rowHash = slvk_sample_row_hash(uint(py), sa, sb, sx, pc.seed);                    \
        vec2 p = slvk_sample_pos_from(rowHash, uint(px), uint(py), sa, sb, sx, sy);            \
        vec2 at = c;                                                                           \
        float depth = z, shift = k;                                                            \
        bool seen = true;                                                                      \
        if (timed) {                                                                           \
          float t = slvk_sample_time(strata, uint(px), uint(py), sb * sx + sa, pc.seed);       \
          float f = (t - window.x) / span;                                                     \
          seen = t >= window.x && t < window.y;                                                \
          at += f * m.xy;                                                                      \
          depth += f * m.z;                                                                    \
          shift = k != 0.0 ? lensShift(depth) : 0.0;                                           \
        }                                                                                      \
        vec2 d = p - at;                                                                       \
        if (shift != 0.0)                                                                      \
          d -= shift * slvk_lens_pos(uint(px), uint(py), sa, sb, sx, pc.seed) * scale;         \
        if (seen && dot(d, d) <= r2) {                                                         \
          uint s = (uint((py - ry0) * rw + (px - rx0)) * sy + sb) * sx + sa;                   \
          HIT(s, depth, vec3(1.0, 0.0, 0.0), hitId);                                           \
        }                                                                                      \
        bool wrap = ++sa == sx;                                                                \
        sa = wrap ? 0u : sa;                                                                   \
        px += wrap ? 1 : 0;                                                                    \
      }                                                                                        \
      bool wrap = ++sb == sy;                                                                  \
      sb = wrap ? 0u : sb;                                                                     \
      py += wrap ? 1 : 0;                                                                      \
    }                                                                                          \
  }
#if SLVK_HIDE_PARTICLES
RASTER_DISC(discOpaque, opaqueHit)
#if !SLVK_HIDE_OPAQUE
RASTER_DISC(discTransparent, transparentHit)
RASTER_DISC(discWrite, writeHit)
#endif

// The particle of point k of the grid at record rec: where its disc lies on the screen
// (its dPdu is across it, diameter long), and with motion where it goes over the grid's
// stretch of the shutter (P + dPdtime over it), then the samples it covers.
void hideParticle(uint rec, uint k, uint hitId) {
  vec3 C = load3(SLVK_PLANE_P, k);
  if (C.z < pc.near) return;
  vec4 hc = pc.toRaster * vec4(C, 1.0);
  vec4 he = pc.toRaster * vec4(C + 0.5 * load3(SLVK_PLANE_D_PDU, k), 1.0);
  vec2 c = hc.xy / hc.w;
  float r = length(he.xy / he.w - c);
  bool timed = false;
  vec3 m = vec3(0.0);
  vec2 window = vec2(0.0, 1.0);
  float endZ = C.z;  // the depth at the stretch's end
#if SLVK_HIDE_MOTION
  if ((gFlags & SLVK_GRID_FLAG_MOVING) != 0u && pc.shutterLength > 0.0) {
    window = vec2(uintBitsToFloat(grids(rec + SLVK_GRID_TIME_FROM)),
                  uintBitsToFloat(grids(rec + SLVK_GRID_TIME_TO)));
    vec3 C1 = C + pc.shutterLength * (window.y - window.x) * load3(SLVK_PLANE_D_PDTIME, k);
    if (C1.z < pc.near) return;
    vec4 h1 = pc.toRaster * vec4(C1, 1.0);
    m = vec3(h1.xy / h1.w - c, C1.z - C.z);
    endZ = C1.z;
    timed = true;
  }
#endif
  float shift = SLVK_HIDE_SAMPLED != 0 && pc.lensRadius > 0.0 ? lensShift(C.z) : 0.0;
  float shiftEnd = SLVK_HIDE_SAMPLED != 0 && pc.lensRadius > 0.0 ? lensShift(endZ) : 0.0;
  float reach = r + max(abs(shift), abs(shiftEnd)) *
                        max(abs(pc.toRaster[0][0]), abs(pc.toRaster[1][1]));
  gSolid = 0u;
  loadCorners(k, k, k);
  bool write = (pc.passTag & SLVK_HIDE_PASS_WRITE) != 0u;
#if SLVK_HIDE_OPAQUE
  if (gOpaque)
    discOpaque(c, r, reach, C.z, shift, hitId, timed, m, window);
  else
    atomicAdd(pool[0], 1u);  // the host renders the bucket again with the general kernel
#else
  if (write)
    discWrite(c, r, reach, C.z, shift, hitId, timed, m, window);
  else if (gOpaque)
    discOpaque(c, r, reach, C.z, shift, hitId, timed, m, window);
  else
    discTransparent(c, r, reach, C.z, shift, hitId, timed, m, window);
#endif
}
#endif  // SLVK_HIDE_PARTICLES

#if SLVK_HIDE_SAMPLED
// Motion blur: over the shutter each corner moves along a line in raster space (x, y
// and depth), by gMotion* (zero for grids that do not move); a sample at time t of the
// shutter sees the triangle at its corners then. Shading was done at the start of the
// grid's stretch of the shutter (gWindow).
vec3 gMotion0, gMotion1, gMotion2;
bool gMoving;
vec2 gWindow;  // the shutter times the moving grid is seen in, [from, to)
SlvkTimeStrata gStrata;  // which sample of a pixel has which time (sample_pattern.glsl)

// The triangle (corners at the sample's time) moved by the sample's lens point l (in
// raster units) times each corner's lensShift k, and tested at p; HIT on the samples it
// owns.
#define SAMPLE_TEST(NAME, HIT)                                                       \
  void NAME(vec3 At, vec3 Bt, vec3 Ct, vec3 k, vec2 p, vec2 l, uint s, uint hitId) { \
    vec2 A = At.xy + k.x * l, B = Bt.xy + k.y * l, C = Ct.xy + k.z * l;              \
    float area = edgeFn(B, C, A);                                                    \
    if (abs(area) < 1e-12) return;                                                   \
    bool flip = area < 0.0;                                                          \
    vec2 Bf = flip ? C : B, Cf = flip ? B : C;                                       \
    float e0 = edgeFn(Bf, Cf, p), e1 = edgeFn(Cf, A, p), e2 = edgeFn(A, Bf, p);      \
    if (!owns(e0, Bf, Cf) || !owns(e1, Cf, A) || !owns(e2, A, Bf)) return;           \
    float inv = 1.0 / abs(area);                                                     \
    float w0 = e0 * inv, w1 = e1 * inv, w2 = e2 * inv;                               \
    vec3 w = flip ? vec3(w0, w2, w1) : vec3(w0, w1, w2);                             \
    HIT(s, w.x* At.z + w.y * Bt.z + w.z * Ct.z, w, hitId);                           \
  }
SAMPLE_TEST(testOpaque, opaqueHit)
SAMPLE_TEST(testTransparent, transparentHit)
SAMPLE_TEST(testWrite, writeHit)

// The pixels that triangle (a, b, c) reaches while its corners move from a0.. to a1..
// (and as far as the lens moves them), clipped to the region: x0 y0 x1 y1.
ivec4 sweptPixels(vec3 a0, vec3 b0, vec3 c0, vec3 a1, vec3 b1, vec3 c1) {
  int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);
  int rw = int(pc.regionSize & 0xffffu), rh = int(pc.regionSize >> 16);
  vec2 scale = abs(vec2(pc.toRaster[0][0], pc.toRaster[1][1]));
  float k = max(max(abs(lensShift(a0.z)), max(abs(lensShift(b0.z)), abs(lensShift(c0.z)))),
                max(abs(lensShift(a1.z)), max(abs(lensShift(b1.z)), abs(lensShift(c1.z)))));
  vec2 lo = min(min(a0.xy, min(b0.xy, c0.xy)), min(a1.xy, min(b1.xy, c1.xy))) - k * scale;
  vec2 hi = max(max(a0.xy, max(b0.xy, c0.xy)), max(a1.xy, max(b1.xy, c1.xy))) + k * scale;
  return ivec4(max(int(floor(lo.x)), rx0), max(int(floor(lo.y)), ry0),
               min(int(floor(hi.x)), rx0 + rw - 1), min(int(floor(hi.y)), ry0 + rh - 1));
}

// Each sample of the pixels the triangle reaches, at its lens point and its time. A
// still triangle visits every sample of its bound. A moving one goes through the
// shutter's time strata, one per sample of a pixel: in stratum k it visits the pixels
// its bound over that stretch of time reaches, and in each the one sample whose time
// lies there, so that a long motion costs its length, not the area of its bounding box.
#define RASTER_STILL(NAME, TEST)                                                              \
  void NAME(vec3 a, vec3 b, vec3 c, uint hitId) {                                             \
    int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);               \
    int rw = int(pc.regionSize & 0xffffu);                                                    \
    uint sx = pc.samplesXY & 0xffffu, sy = pc.samplesXY >> 16;                                \
    vec2 scale = vec2(pc.toRaster[0][0], pc.toRaster[1][1]);                                  \
    bool lens = pc.lensRadius > 0.0;                                                          \
    ivec4 r = sweptPixels(a, b, c, a, b, c);                                                  \
    vec3 k = vec3(lensShift(a.z), lensShift(b.z), lensShift(c.z));                            \
    for (int py = r.y; py <= r.w; ++py)                                                       \
      for (int px = r.x; px <= r.z; ++px)                                                     \
        for (uint sb = 0u; sb < sy; ++sb)                                                     \
          for (uint sa = 0u; sa < sx; ++sa) {                                                 \
            vec2 p = slvk_sample_pos(uint(px), uint(py), sa, sb, sx, sy, pc.seed);            \
            vec2 l = lens ? slvk_lens_pos(uint(px), uint(py), sa, sb, sx, pc.seed) * scale    \
                          : vec2(0.0);                                                        \
            uint s = (uint((py - ry0) * rw + (px - rx0)) * sy + sb) * sx + sa;                \
            TEST(a, b, c, k, p, l, s, hitId);                                                 \
          }                                                                                   \
  }
#define RASTER_MOVING(NAME, TEST)                                                             \
  void NAME(vec3 a, vec3 b, vec3 c, uint hitId) {                                             \
    int rx0 = int(pc.regionOrigin & 0xffffu), ry0 = int(pc.regionOrigin >> 16);               \
    int rw = int(pc.regionSize & 0xffffu);                                                    \
    uint sx = pc.samplesXY & 0xffffu, sy = pc.samplesXY >> 16;                                \
    vec2 scale = vec2(pc.toRaster[0][0], pc.toRaster[1][1]);                                  \
    bool lens = pc.lensRadius > 0.0;                                                          \
    float n = float(sx * sy);                                                                 \
    /* Slices of a stratum: a box over a path of (dx, dy) pixels costs about w h + w dy   */ \
    /* + h dx + dx dy for a triangle of w x h; m slices make the last dx dy / m and the     */ \
    /* first m w h, least at m = sqrt(dx dy / (w h)). Diagonal paths get slices, straight  */ \
    /* ones none (lavapipe also stops a loop after 65536 iterations in all).               */ \
    float span = max(gWindow.y - gWindow.x, 1e-6);                                            \
    vec2 travel = max(abs(gMotion0.xy), max(abs(gMotion1.xy), abs(gMotion2.xy))) / (n * span); \
    vec2 size = max(max(a.xy, max(b.xy, c.xy)) - min(a.xy, min(b.xy, c.xy)), vec2(1.0));      \
    uint slices = clamp(uint(ceil(sqrt(travel.x * travel.y / (size.x * size.y)))), 1u, 256u); \
    /* The strata the grid's stretch of the shutter overlaps; times map onto its motion. */   \
    uint first = uint(floor(gWindow.x * n)) * slices;                                         \
    uint last = min(uint(ceil(gWindow.y * n)), sx * sy) * slices;                             \
    for (uint k = first; k < last; ++k) {                                                     \
      uint stratum = k / slices;                                                              \
      float t0 = float(k) / (n * float(slices)), t1 = float(k + 1u) / (n * float(slices));    \
      float f0 = clamp((t0 - gWindow.x) / span, 0.0, 1.0);                                    \
      float f1 = clamp((t1 - gWindow.x) / span, 0.0, 1.0);                                    \
      ivec4 r = sweptPixels(a + f0 * gMotion0, b + f0 * gMotion1, c + f0 * gMotion2,          \
                            a + f1 * gMotion0, b + f1 * gMotion1, c + f1 * gMotion2);         \
      for (int py = r.y; py <= r.w; ++py)                                                     \
        for (int px = r.x; px <= r.z; ++px) {                                                 \
          float t;                                                                            \
          uint i = slvk_sample_in_stratum(gStrata, uint(px), uint(py), stratum, pc.seed, t);  \
          /* The slice the sample's time falls in (each sample in exactly one), and the   */  \
          /* grid's stretch of the shutter.                                                */  \
          uint slice = min(uint(max(t * n - float(stratum), 0.0) * float(slices)), slices - 1u); \
          if (slice != k - stratum * slices || t < gWindow.x || t >= gWindow.y) continue;     \
          float f = (t - gWindow.x) / span;                                                   \
          uint sb = i / sx, sa = i - sb * sx;                                                 \
          vec2 p = slvk_sample_pos(uint(px), uint(py), sa, sb, sx, sy, pc.seed);              \
          vec2 l = lens ? slvk_lens_pos(uint(px), uint(py), sa, sb, sx, pc.seed) * scale      \
                        : vec2(0.0);                                                          \
          uint s = (uint((py - ry0) * rw + (px - rx0)) * sy + sb) * sx + sa;                  \
          vec3 At = a + f * gMotion0, Bt = b + f * gMotion1, Ct = c + f * gMotion2;           \
          vec3 kt = lens ? vec3(lensShift(At.z), lensShift(Bt.z), lensShift(Ct.z)) : vec3(0.0); \
          TEST(At, Bt, Ct, kt, p, l, s, hitId);                                               \
        }                                                                                     \
    }                                                                                         \
  }
RASTER_STILL(stillOpaque, testOpaque)
RASTER_STILL(stillTransparent, testTransparent)
RASTER_STILL(stillWrite, testWrite)
// The moving rasterisers only in the kernel of frames with motion: Mesa compiles what
// a kernel holds, and the lens-only kernel stays as small and fast as before.
#if SLVK_HIDE_MOTION
RASTER_MOVING(movingOpaque, testOpaque)
RASTER_MOVING(movingTransparent, testTransparent)
RASTER_MOVING(movingWrite, testWrite)
#define SAMPLED(KIND, a, b, c, hitId) \
  if (gMoving)                        \
    moving##KIND(a, b, c, hitId);     \
  else                                \
    still##KIND(a, b, c, hitId)
#else
#define SAMPLED(KIND, a, b, c, hitId) still##KIND(a, b, c, hitId)
#endif
#endif  // SLVK_HIDE_SAMPLED

#if !SLVK_HIDE_OPAQUE
void rasterTriangle(vec3 a, vec3 b, vec3 c, uint hitId) {
#if SLVK_HIDE_SAMPLED
  if ((pc.passTag & SLVK_HIDE_PASS_WRITE) != 0u)
    SAMPLED(Write, a, b, c, hitId);
  else if (gOpaque)
    SAMPLED(Opaque, a, b, c, hitId);
  else
    SAMPLED(Transparent, a, b, c, hitId);
#else
  if ((pc.passTag & SLVK_HIDE_PASS_WRITE) != 0u)
    rasterWrite(a, b, c, hitId);
  else if (gOpaque)
    rasterOpaque(a, b, c, hitId);
  else
    rasterTransparent(a, b, c, hitId);
#endif
}
#endif  // !SLVK_HIDE_OPAQUE

void main() {
  uint entry = texelFetch(micropolygonTexels, int(gl_GlobalInvocationID.x)).x;
  if (entry == ~0u) return;
  uint g = entry >> SLVK_MICROPOLYGON_GRID_SHIFT;
  uint k00 = entry & ((1u << SLVK_MICROPOLYGON_GRID_SHIFT) - 1u);
  uint rec = g * (pc.gridWordsAovs & 0xffffu);
  gFlags = grids(rec + SLVK_GRID_FLAGS);
  gFarBits = floatBitsToUint(pc.far);
  if ((gFlags & SLVK_GRID_FLAG_CULLED) != 0u) return;
  gTrim = SLVK_HIDE_TRIM != 0 ? grids(rec + SLVK_GRID_TRIM) : 0u;
  gSamples = (pc.regionSize & 0xffffu) * (pc.regionSize >> 16) * (pc.samplesXY & 0xffffu) *
             (pc.samplesXY >> 16);
  gPacked = (pc.passTag & SLVK_HIDE_PACKED) != 0u;
  // Hit ids: the batch tag, the micropolygon's first point (unique in its batch) and the
  // triangle (a particle's point is its first).
  uint hitId = ((pc.passTag >> SLVK_HIDE_BATCH_SHIFT) << (SLVK_MICROPOLYGON_GRID_SHIFT + 1)) |
               (k00 << 1);
#if SLVK_HIDE_PARTICLES
  if ((gFlags & SLVK_GRID_FLAG_PARTICLES) != 0u) {
    hideParticle(rec, k00, hitId);
    return;
  }
#else
  if ((gFlags & SLVK_GRID_FLAG_PARTICLES) != 0u) return;  // (the host picks the kernel with discs)
#endif
  uint nu = grids(rec + SLVK_GRID_NU);
  uint k10 = k00 + 1u, k01 = k00 + nu, k11 = k01 + 1u;
  vec3 P00 = load3(SLVK_PLANE_P, k00), P10 = load3(SLVK_PLANE_P, k10);
  vec3 P01 = load3(SLVK_PLANE_P, k01), P11 = load3(SLVK_PLANE_P, k11);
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
  // A solid's surfaces are all kept, whichever way they face (the ray's crossings of
  // them say where it is inside), and leave the write pass alone (they are fragments).
  gSolid = grids(rec + SLVK_GRID_SOLID);
  if (gSolid != 0u && (pc.passTag & SLVK_HIDE_PASS_WRITE) != 0u) return;
  // Which way it faces: the cross product of its diagonals, twice its signed area (an
  // edge's would be zero where one collapses, as at a sphere's pole).
  vec2 d1 = r[3].xy - r[0].xy, d2 = r[2].xy - r[1].xy;
  float facing = d1.x * d2.y - d1.y * d2.x;
  bool front = (gFlags & SLVK_GRID_FLAG_FLIPPED) != 0u ? facing < 0.0 : facing > 0.0;
  if (gSolid != 0u)
    gSolid |= front ? 1u : 0u;
  else if ((gFlags & SLVK_GRID_FLAG_ONE_SIDED) != 0u && !front && abs(facing) > 1e-12)
    return;
  // The micropolygon's raster bound (with depth of field, as far as the lens moves its
  // corners; with motion, over its whole path). The host marked the coverage tiles of
  // its grid's bound (Hider::reachTiles); a displaced one marks its own.
  vec2 lo = min(min(r[0].xy, r[1].xy), min(r[2].xy, r[3].xy));
  vec2 hi = max(max(r[0].xy, r[1].xy), max(r[2].xy, r[3].xy));
#if SLVK_HIDE_SAMPLED
  // Where the corners are at the end of the grid's stretch of the shutter: P + dPdtime
  // over it.
  vec3 m[4] = vec3[4](vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0));
  gMoving = SLVK_HIDE_MOTION != 0 && (gFlags & SLVK_GRID_FLAG_MOVING) != 0u &&
            pc.shutterLength > 0.0;
  if (gMoving) {
    // The stretch of the shutter the grid is seen in (a motion of several times is a
    // grid per stretch); dPdtime is its motion over that stretch.
    gWindow = vec2(uintBitsToFloat(grids(rec + SLVK_GRID_TIME_FROM)),
                   uintBitsToFloat(grids(rec + SLVK_GRID_TIME_TO)));
    uint ks[4] = uint[4](k00, k10, k01, k11);
    for (int q = 0; q < 4; ++q) {
      vec3 P1 = Ps[q] + pc.shutterLength * (gWindow.y - gWindow.x) *
                            load3(SLVK_PLANE_D_PDTIME, ks[q]);
      if (P1.z < pc.near) return;
      vec4 h = pc.toRaster * vec4(P1, 1.0);
      m[q] = vec3(h.xy / h.w, P1.z) - r[q];
      lo = min(lo, r[q].xy + m[q].xy);
      hi = max(hi, r[q].xy + m[q].xy);
    }
    gStrata = slvk_time_strata((pc.samplesXY & 0xffffu) * (pc.samplesXY >> 16));
  }
  vec2 scale = abs(vec2(pc.toRaster[0][0], pc.toRaster[1][1]));
  float k = 0.0;
  for (int q = 0; q < 4; ++q)
    k = max(k, max(abs(lensShift(r[q].z)), abs(lensShift(r[q].z + m[q].z))));
  lo -= k * scale;
  hi += k * scale;
#endif
  // (A micropolygon of a grid that reaches into the region in part may lie outside it.)
  ivec2 t0, t1;
  if (!boundTiles(lo, hi, t0, t1)) return;
#if !SLVK_HIDE_SAMPLED
  // (Under depth of field and motion the bound is the corners' reach; not culled there.)
  if (behindTiles(t0, t1, min(min(r[0].z, r[1].z), min(r[2].z, r[3].z)))) {
    if ((pc.passTag & SLVK_HIDE_PASS_WRITE) == 0u && SLVK_HIDE_RECORD == 0) atomicAdd(pool[2], 1u);
    return;
  }
#endif
  if ((gFlags & SLVK_GRID_FLAG_DISPLACED) != 0u && (pc.passTag & SLVK_HIDE_PASS_WRITE) == 0u)
    markTiles(t0, t1);
  bool opaqueGrid =
      gSolid == 0u &&
      ((gFlags & SLVK_GRID_FLAG_MATTE) != 0u ||
       all(greaterThanEqual(min(min(load3(SLVK_PLANE_OI, k00), load3(SLVK_PLANE_OI, k10)),
                                min(load3(SLVK_PLANE_OI, k01), load3(SLVK_PLANE_OI, k11))),
                            vec3(1.0))));
#if SLVK_HIDE_OPAQUE
  // (A trimmed grid takes the general kernel, like transparency: the host picks it for
  // frames with trim curves.)
  if (opaqueGrid && gTrim == 0u) {
    if (gPacked) loadQuad(k00, k10, k01, k11, false);
#if SLVK_HIDE_RECORD
    gRecord = k00 | (nu << SLVK_HIDE_RECORD_NU_SHIFT) |
              ((gFlags & SLVK_GRID_FLAG_CONSTANT) != 0u ? SLVK_HIDE_RECORD_CONSTANT : 0u);
#endif
    rasterQuadOpaque(r[0], r[1], r[2], r[3], lo, hi, hitId);
  } else if (SLVK_HIDE_RECORD == 0)
    atomicAdd(pool[0], 1u);  // the host renders the bucket again with the general kernel
#else
#if !SLVK_HIDE_SAMPLED
  // The depth pass walks both triangles at once; trimmed grids go through the triangles,
  // whose hits test the trim.
  if (gTrim == 0u && (pc.passTag & SLVK_HIDE_PASS_WRITE) == 0u) {
    if (opaqueGrid) {
      if (gPacked) loadQuad(k00, k10, k01, k11, false);
      rasterQuadOpaque(r[0], r[1], r[2], r[3], lo, hi, hitId);
    } else {
      loadQuad(k00, k10, k01, k11, true);
      rasterQuadFragments(r[0], r[1], r[2], r[3], lo, hi, hitId);
    }
    return;
  }
#endif
  // Triangle A (P00, P10, P11), then B (P00, P11, P01), through one call site: the
  // rasterisers are large, and each call site is a copy of them for Mesa to compile.
  for (uint tri = 0u; tri < 2u; ++tri) {
    bool b = tri == 1u;
    loadCorners(k00, b ? k11 : k10, b ? k01 : k11);
#if SLVK_HIDE_SAMPLED
    gMotion0 = m[0], gMotion1 = b ? m[3] : m[1], gMotion2 = b ? m[2] : m[3];
#endif
    rasterTriangle(r[0], b ? r[3] : r[1], b ? r[2] : r[3], hitId | tri);
  }
#endif  // SLVK_HIDE_OPAQUE
}
