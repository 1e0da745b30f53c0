#version 440
// Occlusion culling of a batch's grids, before they are displaced, shaded or hidden:
// one invocation per grid. A grid whose nearest depth lies behind the farthest opaque
// sample of every coverage tile its raster bound reaches (tile_depth.comp, from the
// batches before it) can win no sample of the bucket, and is flagged culled; the
// shading kernels and the hider then pass it over.
#include_abi
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) buffer Grids { uint grids[]; };
// Per grid (SLVK_CULL_ENTRY_WORDS): first tile x | y << 16, last tile, nearest depth bits.
layout(std430, set = 0, binding = 1) readonly buffer Entries { uint entries[]; };
layout(std430, set = 0, binding = 2) readonly buffer TileDepth { uint tileDepth[]; };
layout(push_constant) uniform Push { SLVK_CULL_PUSH_MEMBERS } pc;

void main() {
  uint g = gl_GlobalInvocationID.x;
  if (g >= pc.gridCount) return;
  uint e = g * SLVK_CULL_ENTRY_WORDS;
  uint lo = entries[e], hi = entries[e + 1u], depth = entries[e + 2u];
  bool hidden = true;
  for (uint ty = lo >> 16; ty <= (hi >> 16) && hidden; ++ty)
    for (uint tx = lo & 0xffffu; tx <= (hi & 0xffffu) && hidden; ++tx)
      hidden = tileDepth[ty * pc.tilesX + tx] < depth;
  if (hidden) grids[g * pc.gridWords + SLVK_GRID_FLAGS] |= SLVK_GRID_FLAG_CULLED;
}
