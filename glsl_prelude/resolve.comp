#version 440
// Resolves each sample of a bucket's region: the transparent fragments in front of the
// nearest opaque hit are sorted by depth and composited front to back over it
// (Porter-Duff "over" with premultiplied Ci and per-channel Oi), so the result does not
// depend on the order the surfaces were submitted in. Writes premultiplied rgba into
// its colour; samples without an opaque hit get zero output variables.
// Fragments of solids (scene/solids.h) are composited only where they bound their
// solid's result: where crossing the surface changes whether the ray is inside it; the
// nearest opaque one that does, nearer than the opaque hit, gives the sample its depth
// (the key the filter takes z from: depth output and shadow maps see solids).
// Only the coverage tiles the bucket reached are resolved, one workgroup each (a lane per
// pixel), dispatched indirectly from the host's list: elsewhere no sample has a hit or
// a fragment, its key is empty and the filter takes it as empty without its colour. A
// sample of fragments alone gets SLVK_RESOLVED_KEY, so that the filter reads its colour.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 8, local_size_y = 8) in;  // one coverage tile

layout(std430, set = 0, binding = 0) buffer Keys { uint64_t keys[]; };
layout(std430, set = 0, binding = 1) buffer Colors { vec4 colors[]; };
layout(std430, set = 0, binding = 4) buffer Aovs { float aovs[]; };
layout(std430, set = 0, binding = 2) readonly buffer Pool { uint pool[]; };
layout(std430, set = 0, binding = 3) readonly buffer Heads { uint heads[]; };
// The frame's solids: per tree its op count, then its postfix ops (SLVK_SOLID_OP_*).
layout(std430, set = 0, binding = 5) readonly buffer Solids { uint solids[]; };
layout(std430, set = 0, binding = 6) readonly buffer TileList { uint tileList[]; };
#include_abi
layout(push_constant) uniform Push { SLVK_RESOLVE_PUSH_MEMBERS } pc;

#include_sample_keys

// The nearest fragments kept per sample; farther ones are dropped (rare: it takes
// more than this many transparent layers in front of one sample).
const int MAX_LAYERS = 16;
// The sample's nearest fragments in front of its opaque hit, front to back.
uint order[MAX_LAYERS];
int n = 0;

uint lowBits(uint n) { return n >= 32u ? ~0u : (1u << n) - 1u; }

// Whether a point is inside the result of the solid tree at `tree` when `inside` has
// bit i set for each of its primitive solids i that holds it: the postfix program run
// over a stack of one bit per entry (at most SLVK_SOLID_MAX_LEAVES deep).
bool insideSolid(uint tree, uint inside) {
  uint stack = 0u, depth = 0u;
  uint ops = solids[tree];
  for (uint i = 0u; i < ops; ++i) {
    uint op = solids[tree + 1u + i];
    uint kind = op & lowBits(SLVK_SOLID_OP_SHIFT), arg = op >> SLVK_SOLID_OP_SHIFT;
    bool r;
    if (kind == SLVK_SOLID_OP_LEAF) {
      r = ((inside >> arg) & 1u) != 0u;
    } else {
      depth -= arg;
      uint bits = (stack >> depth) & lowBits(arg);
      r = kind == SLVK_SOLID_OP_UNION          ? bits != 0u
          : kind == SLVK_SOLID_OP_INTERSECTION ? bits == lowBits(arg)
                                               : (bits & 1u) != 0u && (bits >> 1) == 0u;
    }
    stack = (stack & lowBits(depth)) | (r ? 1u << depth : 0u);
    ++depth;
  }
  return (stack & 1u) != 0u;
}

uint solidWord(uint f) { return pool[SLVK_POOL_HEADER_WORDS + f * SLVK_FRAGMENT_WORDS + 8u]; }

// Whether sorted fragment i, of a solid, bounds its tree's result. Which primitive
// solids hold the ray just in front of it: for each, its last crossing before says (a
// front face enters), else its next crossing (a back face leaves what held the ray),
// else none; the ray is outside the primitive solids it never crosses.
bool boundsSolid(int i) {
  uint word = solidWord(order[i]);
  uint tree = word >> SLVK_SOLID_TREE_SHIFT;
  uint inside = 0u, known = 0u;
  for (int j = 0; j < n; ++j) {
    uint w = solidWord(order[j]);
    if (w >> SLVK_SOLID_TREE_SHIFT != tree) continue;
    uint bit = 1u << ((w >> SLVK_SOLID_LEAF_SHIFT) & (SLVK_SOLID_MAX_LEAVES - 1u));
    bool enters = (w & 1u) != 0u;
    if (j < i) {
      inside = enters ? inside | bit : inside & ~bit;
      known |= bit;
    } else if ((known & bit) == 0u) {
      inside = enters ? inside & ~bit : inside | bit;
      known |= bit;
    }
  }
  uint bit = 1u << ((word >> SLVK_SOLID_LEAF_SHIFT) & (SLVK_SOLID_MAX_LEAVES - 1u));
  uint after = (word & 1u) != 0u ? inside | bit : inside & ~bit;
  return insideSolid(tree - 1u, inside) != insideSolid(tree - 1u, after);
}

void resolveSample(uint s) {
  n = 0;
  uint64_t key = keys[s];
  bool opaque = key != ~uint64_t(0);
  bool packed = pc.packed != 0u;
  uint zOpaque = opaque ? slvk_key_depth(key, packed) : 0xffffffffu;
  vec4 winner = packed ? vec4(slvk_rgb9e5_decode(uint(key)), (key & (uint64_t(1) << 32)) != 0 ? 2.0 : 1.0)
                       : colors[s];
  uint kind = opaque ? uint(winner.a) : 0u;  // 1 surface, 2 matte

  uint depth[MAX_LAYERS];
  uint capacity = pool[1];
  for (uint f = heads[s]; f != 0xffffffffu && f < capacity; f = pool[SLVK_POOL_HEADER_WORDS + f * SLVK_FRAGMENT_WORDS + 1u]) {
    uint z = pool[SLVK_POOL_HEADER_WORDS + f * SLVK_FRAGMENT_WORDS];
    if (z >= zOpaque) continue;
    // Insertion into the depth-sorted list of the nearest MAX_LAYERS.
    int at = n < MAX_LAYERS ? n : MAX_LAYERS - 1;
    if (n == MAX_LAYERS && z >= depth[at]) continue;
    while (at > 0 && depth[at - 1] > z) {
      depth[at] = depth[at - 1];
      order[at] = order[at - 1];
      --at;
    }
    depth[at] = z;
    order[at] = f;
    n = min(n + 1, MAX_LAYERS);
  }

  vec3 C = vec3(0.0), T = vec3(1.0);
  bool solidDepth = false;
  for (int i = 0; i < n; ++i) {
    uint w = SLVK_POOL_HEADER_WORDS + order[i] * SLVK_FRAGMENT_WORDS;
    bool solid = pool[w + 8u] != 0u;
    if (solid && !boundsSolid(i)) continue;
    vec3 Ci = uintBitsToFloat(uvec3(pool[w + 2u], pool[w + 3u], pool[w + 4u]));
    vec3 Oi = uintBitsToFloat(uvec3(pool[w + 5u], pool[w + 6u], pool[w + 7u]));
    if (solid && !solidDepth && all(greaterThanEqual(Oi, vec3(1.0)))) {
      solidDepth = true;  // the nearest: no colour in the key (resolved colours are read)
      keys[s] = uint64_t(pool[w]) << (packed ? 33 : 32);
    }
    C += T * Ci;
    T *= clamp(vec3(1.0) - Oi, 0.0, 1.0);
  }
  if (kind == 1u) {
    C += T * winner.rgb;
    T = vec3(0.0);
  }
  // A matte hit hides what is behind it and leaves no colour or coverage of its own.
  float alpha = 1.0 - (T.r + T.g + T.b) / 3.0;
  colors[s] = vec4(C, alpha);
  if (!opaque && !solidDepth && n > 0) keys[s] = SLVK_RESOLVED_KEY;
  if (!opaque)
    for (uint c = 0u; c < pc.aovCount; ++c) aovs[c * pc.samples + s] = 0.0;
}

void main() {
  uint rw = pc.regionSize & 0xffffu, rh = pc.regionSize >> 16;
  uint tilesX = (rw + (1u << SLVK_COVERAGE_TILE_SHIFT) - 1u) >> SLVK_COVERAGE_TILE_SHIFT;
  uint t = tileList[SLVK_TILE_LIST_HEADER_WORDS + gl_WorkGroupID.x];
  uvec2 p = (uvec2(t % tilesX, t / tilesX) << SLVK_COVERAGE_TILE_SHIFT) + gl_LocalInvocationID.xy;
  if (p.x >= rw || p.y >= rh) return;
  uint s0 = (p.y * rw + p.x) * pc.samplesPerPixel;
  for (uint k = 0u; k < pc.samplesPerPixel; ++k) resolveSample(s0 + k);
}
