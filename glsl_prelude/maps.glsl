// Map lookups: texture, environment, shadow and bump, filtered over the footprint the
// shader's coordinates cover across the grid (the paper's section 3.8). Maps live in
// two buffers (lavapipe has no dynamic indexing of sampled-image arrays): the
// table of binding 5 turns a map name's string id into a slot and holds each map's
// header (SLVK_MAP_HEAD_*); binding 4 holds the texels of every level as floats. A
// name resolves per point, so a varying map name needs nothing special, and adding a
// map never makes a new kernel.
#ifdef SLVK_MAPS
// Read as texels: on lavapipe (Mesa 22) a storage-buffer read is a loop over the lanes
// wherever the address differs per lane (the texels) or control flow surrounds it (every
// lookup), a texel fetch one vector gather.
layout(set = 0, binding = 4) uniform samplerBuffer slvk_texel_view;
layout(set = 0, binding = 5) uniform usamplerBuffer slvk_map_view;
float slvk_map_texel(uint i) { return texelFetch(slvk_texel_view, int(i)).x; }
uint slvk_map_word(uint i) { return texelFetch(slvk_map_view, int(i)).x; }

// The optional parameters of a lookup ("blur", "width", ...), with their defaults.
struct SlvkMapOpts {
  vec2 blur;   // added to the footprint, in map units (s, t)
  vec2 width;  // multiplies the footprint (s, t)
  float fill;  // channels the map does not have
  float samples;
  float bias;
  uint filterType;  // SLVK_MAP_FILTER_*
};

uint slvk_map_slot(uint name) {
  return name < slvk_map_word(SLVK_MAP_TABLE_IDS) ? slvk_map_word(SLVK_MAP_TABLE_FIRST_ID + name) : 0u;
}
uint slvk_map_head(uint slot) {
  return slvk_map_word(SLVK_MAP_TABLE_HEADERS) + (slot - 1u) * SLVK_MAP_HEADER_WORDS;
}
mat4 slvk_map_matrix(uint w) {
  mat4 m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = uintBitsToFloat(slvk_map_word(w + uint(c * 4 + r)));
  return m;
}
ivec3 slvk_map_level(uint h, uint level) {  // width, height, first texel
  uint li = h + SLVK_MAP_HEAD_LEVEL_INFO + level * SLVK_MAP_LEVEL_WORDS;
  return ivec3(slvk_map_word(li), slvk_map_word(li + 1u), slvk_map_word(li + 2u));
}

// Texel coordinate i of n under a wrap mode; -1 outside a black edge.
int slvk_wrap(int i, int n, uint mode) {
  if (mode == SLVK_MAP_WRAP_PERIODIC) return ((i % n) + n) % n;
  if (mode == SLVK_MAP_WRAP_CLAMP) return clamp(i, 0, n - 1);
  return i < 0 || i >= n ? -1 : i;
}

// `comps` channels from `ch` of a texel (black outside a black edge); channels past
// the map's are left 0 (the caller fills them).
vec3 slvk_texel(ivec3 lv, int x, int y, uint nch, uint ch, uint comps) {
  if (x < 0 || y < 0) return vec3(0.0);
  uint o = uint(lv.z) + (uint(y) * uint(lv.x) + uint(x)) * nch + ch;
  vec3 r = vec3(slvk_map_texel(o), 0.0, 0.0);
  if (comps > 1u && ch + 1u < nch) r.y = slvk_map_texel(o + 1u);
  if (comps > 2u && ch + 2u < nch) r.z = slvk_map_texel(o + 2u);
  return r;
}

// Bilinear at one level; (s, t) = (0, 0) is the top left corner of the picture.
vec3 slvk_bilerp(uint h, uint level, vec2 st, uint ch, uint comps) {
  ivec3 lv = slvk_map_level(h, level);
  uint nch = slvk_map_word(h + SLVK_MAP_HEAD_CHANNELS);
  uint sm = slvk_map_word(h + SLVK_MAP_HEAD_SMODE), tm = slvk_map_word(h + SLVK_MAP_HEAD_TMODE);
  // Far outside, every mode gives what one texel past the edge gives (and the integer
  // conversions stay in range).
  st.x = sm == SLVK_MAP_WRAP_PERIODIC ? fract(st.x) : clamp(st.x, -1.0, 2.0);
  st.y = tm == SLVK_MAP_WRAP_PERIODIC ? fract(st.y) : clamp(st.y, -1.0, 2.0);
  vec2 p = st * vec2(lv.xy) - 0.5;
  vec2 f = floor(p), a = p - f;
  int x0 = int(f.x), y0 = int(f.y);
  int xa = slvk_wrap(x0, lv.x, sm), xb = slvk_wrap(x0 + 1, lv.x, sm);
  int ya = slvk_wrap(y0, lv.y, tm), yb = slvk_wrap(y0 + 1, lv.y, tm);
  vec3 t00 = slvk_texel(lv, xa, ya, nch, ch, comps), t10 = slvk_texel(lv, xb, ya, nch, ch, comps);
  vec3 t01 = slvk_texel(lv, xa, yb, nch, ch, comps), t11 = slvk_texel(lv, xb, yb, nch, ch, comps);
  return mix(mix(t00, t10, a.x), mix(t01, t11, a.x), a.y);
}

// The footprint filter: a parallelogram with axes ax and ay (map units, the extent of
// one micropolygon) grown by blur. The mip level is where its minor axis spans a texel;
// taps along the major axis (at most 16, so anisotropy past 16 blurs) filter the rest,
// trilinear each, weighted by the filter.
vec3 slvk_map_filter(uint h, vec2 st, vec2 ax, vec2 ay, SlvkMapOpts o, uint ch, uint comps) {
  uint levels = slvk_map_word(h + SLVK_MAP_HEAD_LEVELS);
  vec2 size = vec2(slvk_map_level(h, 0u).xy);
  vec2 A = ax * o.width * size, B = ay * o.width * size;
  float la = length(A), lb = length(B);
  vec2 majorDir = la >= lb ? (la > 0.0 ? A / la : vec2(1.0, 0.0)) : B / lb;
  float blur = max(o.blur.x * size.x, o.blur.y * size.y);
  float major = sqrt(max(la, lb) * max(la, lb) + blur * blur);
  float minor = sqrt(min(la, lb) * min(la, lb) + blur * blur);
  minor = max(minor, major / 16.0);
  int n = int(clamp(ceil(major / max(minor, 1e-8)), 1.0, 16.0));
  float lod = clamp(log2(max(minor, 1e-8)), 0.0, float(levels - 1u));
  uint l0 = uint(lod), l1 = min(l0 + 1u, levels - 1u);
  float lf = lod - float(l0);
  vec2 step = majorDir * major / size;  // the major axis in map units
  vec3 sum = vec3(0.0);
  float wsum = 0.0;
  for (int k = 0; k < n; ++k) {
    float x = (float(k) + 0.5) / float(n) - 0.5;
    float w = o.filterType == SLVK_MAP_FILTER_BOX ? 1.0 : exp(-8.0 * x * x);
    vec2 p = st + step * x;
    vec3 c = slvk_bilerp(h, l0, p, ch, comps);
    if (lf > 0.0) c = mix(c, slvk_bilerp(h, l1, p, ch, comps), lf);
    sum += w * c;
    wsum += w;
  }
  vec3 r = sum / wsum;
  uint nch = slvk_map_word(h + SLVK_MAP_HEAD_CHANNELS);
  for (uint c = 0u; c < 3u; ++c)
    if (ch + c >= nch) r[c] = o.fill;
  return r;
}

// texture(): ax, ay are the footprint's axes in (s, t).
vec3 slvk_texture(uint name, uint ch, uint comps, vec2 st, vec2 ax, vec2 ay, SlvkMapOpts o) {
  uint slot = slvk_map_slot(name);
  if (slot == 0u) return vec3(0.0);
  uint h = slvk_map_head(slot);
  if (ch >= slvk_map_word(h + SLVK_MAP_HEAD_CHANNELS)) return vec3(o.fill);
  return slvk_map_filter(h, st, ax, ay, o, ch, comps);
}
// One point: its footprint from its neighbours' (s, t), as Du and Dv take them.
vec3 slvk_texture1(uint name, uint ch, uint comps, float s, float t, SlvkMapOpts o) {
  vec3 a, b;
  slvk_exchange(vec3(s, t, 0.0), 3u, a, b);
  float du = slvk_load1(SLVK_PLANE_DU), dv = slvk_load1(SLVK_PLANE_DV);
  return slvk_texture(name, ch, comps, vec2(s, t), a.xy * du, b.xy * dv, o);
}
// Four corners (s1, t1) ... (s4, t4) in the order of a micropolygon's: (0,0) (1,0) (0,1) (1,1).
vec3 slvk_texture4(uint name, uint ch, uint comps, vec2 c1, vec2 c2, vec2 c3, vec2 c4, SlvkMapOpts o) {
  vec2 st = (c1 + c2 + c3 + c4) * 0.25;
  return slvk_texture(name, ch, comps, st, 0.5 * (c2 - c1 + c4 - c3), 0.5 * (c3 - c1 + c4 - c2), o);
}

// Environments are latitude-longitude maps indexed by a direction taken as it is given
// (shaders transform it into the map's space first: the spec's shinymetal takes
// vtransform("world", R)): the spec's x = cos(lon) cos(lat), y = sin(lon) cos(lat),
// z = sin(lat), longitude 0 at s = 0, the north pole at t = 0.
vec2 slvk_latlong(vec3 d) {
  float l = length(d);
  if (l == 0.0) return vec2(0.0, 0.5);
  d /= l;
  float s = atan(d.y, d.x) / (2.0 * SLVK_PI);
  return vec2(s < 0.0 ? s + 1.0 : s, acos(clamp(d.z, -1.0, 1.0)) / SLVK_PI);
}
vec3 slvk_environment(uint name, uint ch, uint comps, vec3 D, vec3 dDu, vec3 dDv, SlvkMapOpts o) {
  uint slot = slvk_map_slot(name);
  if (slot == 0u) return vec3(0.0);
  uint h = slvk_map_head(slot);
  if (ch >= slvk_map_word(h + SLVK_MAP_HEAD_CHANNELS)) return vec3(o.fill);
  vec2 st = slvk_latlong(D);
  vec2 a = slvk_latlong(D + dDu) - st, b = slvk_latlong(D + dDv) - st;
  a.x -= round(a.x);  // across the seam at longitude 0
  b.x -= round(b.x);
  return slvk_map_filter(h, st, a, b, o, ch, comps);
}
vec3 slvk_environment1(uint name, uint ch, uint comps, vec3 D, SlvkMapOpts o) {
  vec3 a, b;
  slvk_exchange(D, 3u, a, b);
  float du = slvk_load1(SLVK_PLANE_DU), dv = slvk_load1(SLVK_PLANE_DV);
  return slvk_environment(name, ch, comps, D, a * du, b * dv, o);
}
vec3 slvk_environment4(uint name, uint ch, uint comps, vec3 d1, vec3 d2, vec3 d3, vec3 d4, SlvkMapOpts o) {
  vec3 D = (d1 + d2 + d3 + d4) * 0.25;
  return slvk_environment(name, ch, comps, D, 0.5 * (d2 - d1 + d4 - d3), 0.5 * (d3 - d1 + d4 - d2), o);
}

// A point of the map's screen: (s, t) in [0, 1] across it, and its depth in the map's
// camera space (0 behind the camera).
vec3 slvk_shadow_st(uint h, vec3 pw) {
  vec4 c = slvk_map_matrix(h + SLVK_MAP_HEAD_WORLD_TO_CAMERA) * vec4(pw, 1.0);
  vec4 q = slvk_map_matrix(h + SLVK_MAP_HEAD_WORLD_TO_SCREEN) * vec4(pw, 1.0);
  vec2 sc = q.w != 0.0 ? q.xy / q.w : q.xy;
  return vec3((sc.x + 1.0) * 0.5, (1.0 - sc.y) * 0.5, c.w != 0.0 ? c.z / c.w : c.z);
}
// The fraction of a depth map's texel (x, y) nearer than `depth` (outside: lit).
float slvk_shadow_texel(ivec3 lv, int x, int y, float depth) {
  if (x < 0 || y < 0 || x >= lv.x || y >= lv.y) return 0.0;
  return depth > slvk_map_texel(uint(lv.z) + uint(y) * uint(lv.x) + uint(x)) ? 1.0 : 0.0;
}
// Percentage-closer filtering: `samples` jittered, stratified points over the footprint
// (axes du, dv in current space) grown by blur; each compares the receiver's depth at
// that point (its plane, from the footprint) less the bias with the map's, bilinearly
// between the four nearest texels. The receiver's depth slope over one and a half texels
// is added to the bias, so that a lit surface does not shadow itself (acne).
float slvk_shadow(uint name, vec3 P, vec3 du, vec3 dv, SlvkMapOpts o) {
  uint slot = slvk_map_slot(name);
  if (slot == 0u) return 0.0;
  uint h = slvk_map_head(slot);
  if (slvk_map_word(h + SLVK_MAP_HEAD_MATRICES) == 0u) return 0.0;
  mat4 toWorld = slvk_pm(SLVK_FRAME_CURRENT_TO_WORLD);
  vec3 c = slvk_shadow_st(h, slvk_xpt(toWorld, P));
  if (c.z <= 0.0) return 0.0;  // behind the light
  vec3 ca = slvk_shadow_st(h, slvk_xpt(toWorld, P + du)) - c;
  vec3 cb = slvk_shadow_st(h, slvk_xpt(toWorld, P + dv)) - c;
  ivec3 lv = slvk_map_level(h, 0u);
  // The receiver's depth per unit of (s, t).
  mat2 M = mat2(ca.xy, cb.xy);
  float det = determinant(M);
  // A footprint without area (a pole of a sphere, where dPdu is 0): the depth change
  // across it bounds the slope instead.
  bool noArea = abs(det) <= 1e-14;
  vec2 slope = noArea ? vec2(0.0) : transpose(inverse(M)) * vec2(ca.z, cb.z);
  float slopeBias = noArea ? abs(ca.z) + abs(cb.z)
                         : 1.5 * (abs(slope.x) / float(lv.x) + abs(slope.y) / float(lv.y));
  slopeBias = min(slopeBias, 0.05 * c.z);
  float bias = o.bias + uintBitsToFloat(slvk_map_word(SLVK_MAP_TABLE_BIAS)) + slopeBias + 1e-5 * c.z;
  vec2 A = ca.xy * o.width, B = cb.xy * o.width;
  int n = int(clamp(o.samples, 1.0, 256.0));
  int side = int(ceil(sqrt(float(n))));
  uint seed = slvk_mix32(slvk_pt * 0x9e3779b9u + name);
  float hits = 0.0;
  for (int k = 0; k < n; ++k) {
    uint r = slvk_mix32(seed + uint(k));
    vec2 j = vec2(float(r & 0xffffu), float(r >> 16)) / 65536.0;
    vec2 u = (vec2(float(k % side), float(k / side)) + j) / float(side) - 0.5;
    uint r2 = slvk_mix32(r);
    vec2 jb = vec2(float(r2 & 0xffffu), float(r2 >> 16)) / 65536.0 - 0.5;
    vec2 off = u.x * A + u.y * B + jb * o.blur;
    vec2 p = c.xy + off;
    float depth = c.z + dot(slope, off) - bias;
    vec2 q = p * vec2(lv.xy) - 0.5;
    vec2 f = floor(clamp(q, vec2(-2.0), vec2(lv.xy) + 1.0));
    vec2 a = q - f;
    int x = int(f.x), y = int(f.y);
    float s00 = slvk_shadow_texel(lv, x, y, depth), s10 = slvk_shadow_texel(lv, x + 1, y, depth);
    float s01 = slvk_shadow_texel(lv, x, y + 1, depth), s11 = slvk_shadow_texel(lv, x + 1, y + 1, depth);
    hits += mix(mix(s00, s10, a.x), mix(s01, s11, a.x), a.y);
  }
  return hits / float(n);
}
// One point: the footprint of the micropolygon it shades (its surface's dPdu du and
// dPdv dv), so that shadow() needs no neighbours and works inside light statements.
float slvk_shadow1(uint name, vec3 P, SlvkMapOpts o) {
  return slvk_shadow(name, P, slvk_load3(SLVK_PLANE_D_PDU) * slvk_load1(SLVK_PLANE_DU),
                     slvk_load3(SLVK_PLANE_D_PDV) * slvk_load1(SLVK_PLANE_DV), o);
}
float slvk_shadow4(uint name, vec3 p1, vec3 p2, vec3 p3, vec3 p4, SlvkMapOpts o) {
  vec3 P = (p1 + p2 + p3 + p4) * 0.25;
  return slvk_shadow(name, P, 0.5 * (p2 - p1 + p4 - p3), 0.5 * (p3 - p1 + p4 - p2), o);
}

// bump(): the change of the normal N that the map's heights (channel ch) make, by
// Blinn's formula N' = N + (Fs (N x dPdt) - Ft (N x dPds)) / |N|, with the height's
// slopes Fs, Ft taken across the footprint (at least a texel).
vec3 slvk_bump(uint name, uint ch, vec3 N, vec3 dPds, vec3 dPdt, vec2 st, vec2 ax, vec2 ay,
               SlvkMapOpts o) {
  uint slot = slvk_map_slot(name);
  float ln = length(N);
  if (slot == 0u || ln == 0.0) return vec3(0.0);
  uint h = slvk_map_head(slot);
  vec2 size = vec2(slvk_map_level(h, 0u).xy);
  float es = max(abs(ax.x) + abs(ay.x), 1.0 / size.x), et = max(abs(ax.y) + abs(ay.y), 1.0 / size.y);
  float fs = (slvk_texture(name, ch, 1u, st + vec2(0.5 * es, 0.0), ax, ay, o).x -
              slvk_texture(name, ch, 1u, st - vec2(0.5 * es, 0.0), ax, ay, o).x) / es;
  float ft = (slvk_texture(name, ch, 1u, st + vec2(0.0, 0.5 * et), ax, ay, o).x -
              slvk_texture(name, ch, 1u, st - vec2(0.0, 0.5 * et), ax, ay, o).x) / et;
  return (fs * cross(N, dPdt) - ft * cross(N, dPds)) / ln;
}
vec3 slvk_bump1(uint name, uint ch, vec3 N, vec3 dPds, vec3 dPdt, float s, float t, SlvkMapOpts o) {
  vec3 a, b;
  slvk_exchange(vec3(s, t, 0.0), 3u, a, b);
  float du = slvk_load1(SLVK_PLANE_DU), dv = slvk_load1(SLVK_PLANE_DV);
  return slvk_bump(name, ch, N, dPds, dPdt, vec2(s, t), a.xy * du, b.xy * dv, o);
}

vec3 slvk_bump4(uint name, uint ch, vec3 N, vec3 dPds, vec3 dPdt, vec2 c1, vec2 c2, vec2 c3, vec2 c4,
                SlvkMapOpts o) {
  return slvk_bump(name, ch, N, dPds, dPdt, (c1 + c2 + c3 + c4) * 0.25, 0.5 * (c2 - c1 + c4 - c3),
                   0.5 * (c3 - c1 + c4 - c2), o);
}

// textureinfo(): 1 when the map exists and has the datum.
float slvk_textureinfo_resolution(uint name, inout float r[2]) {
  uint slot = slvk_map_slot(name);
  if (slot == 0u) return 0.0;
  ivec3 lv = slvk_map_level(slvk_map_head(slot), 0u);
  r[0] = float(lv.x);
  r[1] = float(lv.y);
  return 1.0;
}
float slvk_textureinfo_channels(uint name, inout float c) {
  uint slot = slvk_map_slot(name);
  if (slot == 0u) return 0.0;
  c = float(slvk_map_word(slvk_map_head(slot) + SLVK_MAP_HEAD_CHANNELS));
  return 1.0;
}
float slvk_textureinfo_type(uint name, uint texture, uint shadow, uint environment, inout uint t) {
  uint slot = slvk_map_slot(name);
  if (slot == 0u) return 0.0;
  uint k = slvk_map_word(slvk_map_head(slot) + SLVK_MAP_HEAD_KIND);
  t = k == SLVK_MAP_KIND_SHADOW ? shadow : k == SLVK_MAP_KIND_LAT_LONG ? environment : texture;
  return 1.0;
}
// Current space to the map's camera ("viewingmatrix") or screen ("projectionmatrix").
float slvk_textureinfo_matrix(uint name, bool projection, inout mat4 m) {
  uint slot = slvk_map_slot(name);
  if (slot == 0u) return 0.0;
  uint h = slvk_map_head(slot);
  if (slvk_map_word(h + SLVK_MAP_HEAD_MATRICES) == 0u) return 0.0;
  uint w = h + (projection ? SLVK_MAP_HEAD_WORLD_TO_SCREEN : SLVK_MAP_HEAD_WORLD_TO_CAMERA);
  m = slvk_map_matrix(w) * slvk_pm(SLVK_FRAME_CURRENT_TO_WORLD);
  return 1.0;
}
#endif
