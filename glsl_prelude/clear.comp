#version 450
// Clears a bucket's samples for the next bucket: every key to "no hit" and every
// fragment list to empty, pixel by pixel, over the coverage tiles the hider marked
// (one workgroup per tile; the others were not written). A compute pass, because
// vkCmdFillBuffer is one thread's memset on lavapipe; this one runs on all of them,
// in the submit of the filter.
#include_abi
layout(local_size_x = 8, local_size_y = 8) in;  // one coverage tile
layout(std430, set = 0, binding = 0) writeonly buffer Keys { uvec2 keys[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Heads { uint heads[]; };
layout(std430, set = 0, binding = 2) readonly buffer Touched { uint touched[]; };
layout(push_constant) uniform Push { SLVK_CLEAR_PUSH_MEMBERS } pc;

void main() {
  uint rw = pc.regionSize & 0xffffu, rh = pc.regionSize >> 16;
  uint tilesX = (rw + (1u << SLVK_COVERAGE_TILE_SHIFT) - 1u) >> SLVK_COVERAGE_TILE_SHIFT;
  if (pc.everyTile == 0u && touched[gl_WorkGroupID.y * tilesX + gl_WorkGroupID.x] == 0u) return;
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= rw || p.y >= rh) return;
  uint spp = (pc.samplesXY & 0xffffu) * (pc.samplesXY >> 16);
  uint s0 = (p.y * rw + p.x) * spp;
  for (uint k = 0u; k < spp; ++k) {
    keys[s0 + k] = uvec2(0xffffffffu);
    heads[s0 + k] = 0xffffffffu;
  }
}
