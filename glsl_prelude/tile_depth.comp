#version 440
// The farthest opaque depth of each coverage tile a batch's hider pass reached (the
// tiles it listed), as float bits: a sample without an opaque hit counts as infinitely
// far. Depths only come nearer as batches are hidden, so a value read before the last
// batch finished is still a safe bound for culling (cull.comp, and the host's check).
// One workgroup per listed tile, a lane per pixel; dispatched indirectly from the list.
#include_abi
layout(local_size_x = 8, local_size_y = 8) in;  // one coverage tile
// The sample keys as texels of two words (low, high; sample_keys.glsl): a vector gather
// on lavapipe, where a storage buffer read branches per lane (runtime/vk/context.h).
layout(set = 0, binding = 0) uniform usamplerBuffer keys;
layout(std430, set = 0, binding = 1) readonly buffer TileList { uint tileList[]; };
layout(std430, set = 0, binding = 2) buffer TileDepth { uint tileDepth[]; };
layout(push_constant) uniform Push { SLVK_TILE_DEPTH_PUSH_MEMBERS } pc;

shared uint farthest;

void main() {
  uint rw = pc.regionSize & 0xffffu, rh = pc.regionSize >> 16;
  uint tilesX = (rw + (1u << SLVK_COVERAGE_TILE_SHIFT) - 1u) >> SLVK_COVERAGE_TILE_SHIFT;
  uint t = tileList[SLVK_TILE_LIST_HEADER_WORDS + gl_WorkGroupID.x];
  uvec2 p = (uvec2(t % tilesX, t / tilesX) << SLVK_COVERAGE_TILE_SHIFT) + gl_LocalInvocationID.xy;
  if (gl_LocalInvocationIndex == 0u) farthest = 0u;
  barrier();
  uint depth = 0u;
  if (p.x < rw && p.y < rh) {
    uint spp = (pc.samplesXY & 0xffffu) * (pc.samplesXY >> 16);
    uint s0 = (p.y * rw + p.x) * spp;
    uint shift = pc.packed != 0u ? 1u : 0u;  // the depth bits start at bit 33 or 32
    for (uint k = 0u; k < spp; ++k) depth = max(depth, texelFetch(keys, int(s0 + k)).y >> shift);
  }
  atomicMax(farthest, depth);
  barrier();
  if (gl_LocalInvocationIndex == 0u) tileDepth[t] = farthest;
}
