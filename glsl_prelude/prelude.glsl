// slvk GLSL prelude: the grid and parameter buffers every kernel reads, and the
// builtins that are GLSL rather than RSL. Pasted after the kernel's #version line.
//
// The record layouts, plane numbers and push constants are the ABI's (abi.glsl,
// generated from abi/slvk_abi.h). Buffers (set 0):
//   0 grid records (uint words, SLVK_GRID_*): first point, point count, nu, nv,
//     surface instance base, object record base, light count, flags, then the
//     instance bases of the lights. The kernels take the bases from the push
//     constants (the same for every grid of a dispatch); the hider reads the rest.
//   1 record words: the frame record at 0 (space matrices), then instance records
//     (shader->current, current->shader, "given" bits, values).
//   2 varying planes: plane p of the point at slot i is slvk_var[p * stride + i].
//   3 printf records, 4 and 5 map texels and the map table as texel views (maps.glsl).
//   6, 7 buffers 2 and 0 again as texels, 8 the object records (object->current,
//     current->object, uniform Cs and Os) as texels: the reads whose address differs
//     per lane (below).
//   9 buffer 1 again as a uniform buffer: the reads at addresses the same for every
//     lane (a dispatch's instances, the frame), where the records fit in it.
//   Stores, atomics and the other reads use 0, 1 and 2.

#include_abi

const float SLVK_PI = 3.14159265358979323846;

layout(std430, set = 0, binding = 0) buffer SlvkGrids { uint slvk_grids[]; };
#ifdef SLVK_PARAMS_WRITABLE
// Only the instance-initialisation kernels write parameters (their defaults).
layout(std430, set = 0, binding = 1) buffer SlvkParams { uint slvk_params[]; };
void slvk_put1(uint w, float v) { slvk_params[w] = floatBitsToUint(v); }
void slvk_put1(uint w, uint v) { slvk_params[w] = v; }
void slvk_put3(uint w, vec3 v) {
  slvk_put1(w, v.x);
  slvk_put1(w + 1u, v.y);
  slvk_put1(w + 2u, v.z);
}
void slvk_put16(uint w, mat4 m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) slvk_put1(w + uint(c * 4 + r), m[c][r]);
}
#else
layout(std430, set = 0, binding = 1) readonly buffer SlvkParams { uint slvk_params[]; };
#endif
layout(std430, set = 0, binding = 2) buffer SlvkVarying { float slvk_var[]; };
// The same planes as a uniform texel buffer, for the reads: on lavapipe (Mesa 22) a
// storage-buffer read whose address differs per lane is a loop over the lanes with two
// branches each, a texel fetch one vector gather. Nothing a kernel reads is written by
// the same dispatch for another point (the derivatives trade through shared memory), so
// the two views never disagree.
layout(set = 0, binding = 6) uniform samplerBuffer slvk_var_texels;
#ifdef SLVK_PARAMS_WRITABLE
// Instance initialisation has no grids and writes the parameters: plain reads.
uint slvk_grid(uint w) { return slvk_grids[w]; }
float slvk_opf(uint w) { return uintBitsToFloat(slvk_params[w]); }
#else
// Reads whose address differs per lane, as texels for the same reason: the grid
// records (a lane's grid is its own in packed workgroups) and the object records (grids
// of any objects share a dispatch). Reads at uniform addresses (the instance's
// parameters, the frame record) go to the uniform buffer (slvk_pw, below).
layout(set = 0, binding = 7) uniform usamplerBuffer slvk_grid_texels;
layout(set = 0, binding = 8) uniform usamplerBuffer slvk_object_texels;
uint slvk_grid(uint w) { return texelFetch(slvk_grid_texels, int(w)).x; }
float slvk_opf(uint w) { return uintBitsToFloat(texelFetch(slvk_object_texels, int(w)).x); }
#endif

// Record words (specialisation constant 1: whether the records fit in the uniform
// buffer, ParamRecords::fitsUniform). lavapipe (Mesa 22) reads a storage buffer at an
// address the same for every lane with one scalar load only outside control flow:
// inside an if or a loop (illuminance, a light's body, a guarded loop), each such read is
// a loop over the lanes. A uniform buffer's read at such an address is a scalar load
// anywhere (plastic with 4 lights: 1.7x the points per second), and one at addresses
// that differ (the lights' bases from the grid records) a vector gather.
#ifdef SLVK_PARAMS_WRITABLE
uint slvk_pw(uint w) { return slvk_params[w]; }
#else
layout(constant_id = 1) const uint SLVK_RECORDS_UNIFORM = 0u;
layout(std140, set = 0, binding = 9) uniform SlvkRecords { uvec4 slvk_records[4096]; };
uint slvk_pw(uint w) {
  if (SLVK_RECORDS_UNIFORM != 0u) return slvk_records[w >> 2u][w & 3u];
  return slvk_params[w];
}
#endif
// Push constants carry the instance bases of the grids of one dispatch: values
// derived from push constants are known to be uniform, so lavapipe reads parameters
// with scalar loads instead of per-lane gathers (2.3x faster plastic with 4 lights).
layout(push_constant) uniform SlvkPush { SLVK_SHADE_PUSH_MEMBERS } slvk_pc;

#ifdef SLVK_PRINT
// printf records of SLVK_PRINT_RECORD_WORDS: slot, kernel << 16 | site, sequence, arguments.
// slvk_print_unwritten: the first record of an allocation that did not fit (records are
// allocated in order, so every later one failed too and the records before it hold
// writes: the host reads no stale ones, and never has to mark the buffer's records).
layout(std430, set = 0, binding = 3) buffer SlvkPrint {
  uint slvk_print_count;
  uint slvk_print_unwritten;
  uint slvk_print_words[];
};
uint slvk_print_seq = 0u;
#endif

// How lanes find their grids (specialisation constant 0). 0: a grid per workgroup, the
// push constant's firstGrid on (the kernel runner's, and instance initialisation). 1:
// from the batch's lane table, which the renderer packs grids of any sizes into
// (GridBatch::layOut): a word per lane, from word firstGrid of the grid buffer on,
// gridCount workgroups of them; each holds the lane's grid | its index in the grid << 16.
// A grid's points are lanes in a row; lanes after a workgroup's last grid carry it with
// indices past its points.
layout(constant_id = 0) const uint SLVK_GRID_PACKED = 0u;
uint slvk_rec;    // this grid's record
uint slvk_pt;     // this point's slot
uint slvk_npts;   // points in this grid
uint slvk_lp;     // this point's index in its grid: its lane past the grid's first
uint slvk_xbase;  // the grid's first lane (derivatives.glsl's exchange)
// The lane prints nothing: it repeats a point that another lane shades (past its grid's
// points: it stores the same values), or its grid was culled (slvk_begin).
bool slvk_spare = false;
bool slvk_in_grid = false;  // slvk_begin() found this invocation's grid
uint slvk_sbase;  // the shaded instance's record
uint slvk_obase;  // the primitive's object record
uint slvk_lbase;  // the light instance being evaluated
vec3 slvk_solar_axis = vec3(0.0);  // where light of solar() without a cone arrives from

// Sets up this invocation's grid and point. A grid that occlusion culling flagged is
// shaded all the same, its lanes spare: nothing reads what it would store. A return for
// it would put the whole kernel inside control flow, where lavapipe (Mesa 22) runs every
// store and every storage-buffer read as a loop over the lanes (plastic with 4 lights:
// 1.3-1.45x the points per second without it), and the device culls few grids (the host
// culls most before dicing them: 2 of the teapot's 3241).
void slvk_begin() {
  uint g;
  if (SLVK_GRID_PACKED != 0u) {
    uint e = slvk_grid(slvk_pc.firstGrid + gl_WorkGroupID.x * gl_WorkGroupSize.x +
                       gl_LocalInvocationID.x);
    g = e & 0xffffu;
    slvk_lp = (e >> 16) & 0xffu;
  } else {
    g = slvk_pc.firstGrid + gl_WorkGroupID.x;
    slvk_lp = gl_LocalInvocationID.x;
  }
  slvk_xbase = gl_LocalInvocationID.x - slvk_lp;
  slvk_rec = g * slvk_pc.gridWords;
  bool culled = (slvk_grid(slvk_rec + SLVK_GRID_FLAGS) & SLVK_GRID_FLAG_CULLED) != 0u;
  slvk_npts = max(slvk_grid(slvk_rec + SLVK_GRID_POINT_COUNT), 1u);
  slvk_spare = slvk_lp >= slvk_npts || culled;
  // Lanes past the end repeat the last point (no early return: it costs 25% on lavapipe).
  slvk_pt = slvk_grid(slvk_rec + SLVK_GRID_FIRST_POINT) + min(slvk_lp, slvk_npts - 1u);
  slvk_sbase = slvk_pc.surfaceBase;
  slvk_obase = slvk_grid(slvk_rec + SLVK_GRID_OBJECT_BASE);  // grids of any object share a dispatch
  slvk_lbase = 0u;
  slvk_in_grid = true;
}

// Loop guards (the compiler's, on every loop): the iterations a loop may run per point
// (Option "limits" "shaderloops"), and the mark a loop that ran out of them leaves in
// its grid's record, which the host reports once per shader. Kernels without grids
// (instance initialisation) stop such a loop silently.
uint slvk_loop_budget() {
  uint b = slvk_pw(SLVK_FRAME_LOOP_BUDGET);
  return b == 0u ? SLVK_DEFAULT_LOOP_BUDGET : b;
}
void slvk_loop_stopped() {
  if (slvk_in_grid && !slvk_spare)
    atomicOr(slvk_grids[slvk_rec + SLVK_GRID_FLAGS], SLVK_GRID_FLAG_LOOP_STOPPED);
}

float slvk_load1(uint plane) {
  return texelFetch(slvk_var_texels, int(plane * slvk_pc.stride + slvk_pt)).x;
}
vec3 slvk_load3(uint plane) {
  return vec3(slvk_load1(plane), slvk_load1(plane + 1u), slvk_load1(plane + 2u));
}
// Spare lanes store nothing: they run after the lane of the point they repeat, and an
// atmosphere reads and writes Ci in place (it would be applied twice).
void slvk_store1(uint plane, float x) {
  if (!slvk_spare) slvk_var[plane * slvk_pc.stride + slvk_pt] = x;
}
void slvk_store3(uint plane, vec3 x) {
  slvk_store1(plane, x.x);
  slvk_store1(plane + 1u, x.y);
  slvk_store1(plane + 2u, x.z);
}

float slvk_pf(uint w) { return uintBitsToFloat(slvk_pw(w)); }
vec3 slvk_pv(uint w) { return vec3(slvk_pf(w), slvk_pf(w + 1u), slvk_pf(w + 2u)); }
uint slvk_ps(uint w) { return slvk_pw(w); }
// An object record's values (slvk_obase + ...).
vec3 slvk_opv(uint w) { return vec3(slvk_opf(w), slvk_opf(w + 1u), slvk_opf(w + 2u)); }
mat4 slvk_opm(uint w) {
  return mat4(slvk_opf(w), slvk_opf(w + 1u), slvk_opf(w + 2u), slvk_opf(w + 3u),
              slvk_opf(w + 4u), slvk_opf(w + 5u), slvk_opf(w + 6u), slvk_opf(w + 7u),
              slvk_opf(w + 8u), slvk_opf(w + 9u), slvk_opf(w + 10u), slvk_opf(w + 11u),
              slvk_opf(w + 12u), slvk_opf(w + 13u), slvk_opf(w + 14u), slvk_opf(w + 15u));
}
mat4 slvk_pm(uint w) {
  return mat4(slvk_pf(w), slvk_pf(w + 1u), slvk_pf(w + 2u), slvk_pf(w + 3u),
              slvk_pf(w + 4u), slvk_pf(w + 5u), slvk_pf(w + 6u), slvk_pf(w + 7u),
              slvk_pf(w + 8u), slvk_pf(w + 9u), slvk_pf(w + 10u), slvk_pf(w + 11u),
              slvk_pf(w + 12u), slvk_pf(w + 13u), slvk_pf(w + 14u), slvk_pf(w + 15u));
}
// Was parameter `index` given for the instance at `base` (else its default applies)?
bool slvk_given(uint base, uint index) {
  return (slvk_pw(base + SLVK_INSTANCE_GIVEN_MASK + index / 32u) & (1u << (index % 32u))) != 0u;
}
#ifdef SLVK_LIGHTS_IN_GRID
// More lights than the push constants hold: read the bases from the grid record.
uint slvk_light_base(uint j) { return slvk_grid(slvk_rec + SLVK_GRID_LIGHT_BASES + j); }
#else
uint slvk_light_base(uint j) { return slvk_pc.lightBase[j]; }
#endif

// Spaces: the frame record (SLVK_FRAME_*) holds the camera's space matrices, then the
// named coordinate systems, each (id, system->current, current->system).
mat4 slvk_named_space(uint id, bool toCurrent) {
  uint n = slvk_pw(SLVK_FRAME_COORD_SYS_COUNT);
  for (uint k = 0u; k < n; ++k) {
    uint e = SLVK_FRAME_COORD_SYS_COUNT + 1u + k * SLVK_COORD_SYS_ENTRY_WORDS;
    if (slvk_pw(e) == id) return slvk_pm(e + (toCurrent ? SLVK_COORD_SYS_TO_CURRENT : SLVK_COORD_SYS_FROM_CURRENT));
  }
  return mat4(1.0);
}
// Space ids 1..8: current object shader world camera screen raster NDC.
mat4 slvk_to_cur(uint id, uint ibase) {
  switch (id) {
    case 1u: case 5u: return mat4(1.0);
    case 2u: return slvk_opm(slvk_obase + SLVK_OBJECT_TO_CURRENT);
    case 3u: return slvk_pm(ibase + SLVK_INSTANCE_TO_CURRENT);
    case 4u: return slvk_pm(SLVK_FRAME_WORLD_TO_CURRENT);
    case 6u: return slvk_pm(SLVK_FRAME_SCREEN_TO_CURRENT);
    case 7u: return slvk_pm(SLVK_FRAME_RASTER_TO_CURRENT);
    case 8u: return slvk_pm(SLVK_FRAME_NDC_TO_CURRENT);
    default: return slvk_named_space(id, true);
  }
}
mat4 slvk_from_cur(uint id, uint ibase) {
  switch (id) {
    case 1u: case 5u: return mat4(1.0);
    case 2u: return slvk_opm(slvk_obase + SLVK_OBJECT_FROM_CURRENT);
    case 3u: return slvk_pm(ibase + SLVK_INSTANCE_FROM_CURRENT);
    case 4u: return slvk_pm(SLVK_FRAME_CURRENT_TO_WORLD);
    case 6u: return slvk_pm(SLVK_FRAME_CURRENT_TO_SCREEN);
    case 7u: return slvk_pm(SLVK_FRAME_CURRENT_TO_RASTER);
    case 8u: return slvk_pm(SLVK_FRAME_CURRENT_TO_NDC);
    default: return slvk_named_space(id, false);
  }
}
vec3 slvk_xpt(mat4 m, vec3 p) {
  vec4 r = m * vec4(p, 1.0);
  return r.w == 1.0 || r.w == 0.0 ? r.xyz : r.xyz / r.w;
}
vec3 slvk_xvec(mat4 m, vec3 v) { return mat3(m) * v; }
vec3 slvk_xnrm(mat4 m, vec3 n) { return transpose(inverse(mat3(m))) * n; }

// Math with RSL's definitions where GLSL leaves a case undefined.
// Selects rather than branches: lavapipe runs both sides of a per-point branch.
float slvk_pow(float x, float y) {
  float r = pow(abs(x), y);
  // x < 0: defined for whole y only (odd y keeps the sign).
  bool whole = y == floor(y);
  float neg = mix(0.0, mix(r, -r, mod(y, 2.0) == 1.0), whole);
  r = mix(r, neg, x < 0.0);
  float zero = mix(mix(1.0 / 0.0, 0.0, y > 0.0), 1.0, y == 0.0);
  return mix(r, zero, x == 0.0);
}
// smoothstep(min, max, x): 0 below min, 1 from max on (also when min >= max, where
// GLSL's smoothstep is undefined), Hermite in between.
float slvk_smoothstep(float a, float b, float x) {
  float t = clamp((x - a) / max(b - a, 1e-30), 0.0, 1.0);
  float h = t * t * (3.0 - 2.0 * t);
  return x < a ? 0.0 : (x >= b ? 1.0 : h);
}
vec3 slvk_pow(vec3 x, vec3 y) { return vec3(slvk_pow(x.x, y.x), slvk_pow(x.y, y.y), slvk_pow(x.z, y.z)); }
vec3 slvk_pow(vec3 x, float y) { return slvk_pow(x, vec3(y)); }
float slvk_log(float x) { return log(x); }
float slvk_log(float x, float b) { return log(x) / log(b); }
float slvk_round(float x) { return sign(x) * floor(abs(x) + 0.5); }
vec3 slvk_normalize(vec3 v) {
  float l2 = dot(v, v);
  return l2 > 0.0 ? v * inversesqrt(l2) : vec3(0.0);
}
float slvk_ptlined(vec3 a, vec3 b, vec3 p) {
  vec3 d = b - a;
  float l2 = dot(d, d);
  float t = l2 > 0.0 ? clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
  return distance(p, a + t * d);
}
// Is L inside the cone around axis with the given cosine of its half angle?
bool slvk_in_cone(vec3 L, vec3 axis, float cosAngle) {
  if (cosAngle <= -1.0) return true;
  float l2 = dot(L, L) * dot(axis, axis);
  return l2 > 0.0 ? dot(L, axis) >= cosAngle * sqrt(l2) : true;
}

#include_color
#include_noise
#include_derivs
#include_maps
