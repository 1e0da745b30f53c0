#pragma once
// The one definition of the data the host and the kernels share: the words of the
// frame, grid, object and instance records, the varying planes of the globals, the flag
// bits and the push-constant structs. The GLSL view (abi.glsl, `#include_abi` in the
// prelude and the hider's kernels) is generated from this file at build time by
// abi/gen_glsl.cpp, so kernels hold no layout literals; tests/abi_test.cpp round-trips
// every struct and constant through a kernel.
//
// Constants are listed once in SLVK_ABI_CONSTANTS as X(Name, value): C++ sees
// slvk::abi::kName, GLSL sees SLVK_NAME in upper snake case (kGridFlagMatte ->
// SLVK_GRID_FLAG_MATTE). Push structs are listed as F(type, member) and
// A(type, member, count) rows.
#include <cstdint>

// clang-format off
#define SLVK_ABI_CONSTANTS(X)                                                                \
  /* Dispatch geometry. */                                                                   \
  X(GridMaxPoints, 256)      /* points per grid and workgroup size */                        \
  X(PushLights, 25)          /* light bases that fit a shading dispatch's push constants */  \
  X(SplitCacheFloats, 9)     /* kept batches' planes for a split shader's cut values     */  \
  /* Coverage tiles: 8x8 pixels of a region, marked by the hider where a micropolygon's  */  \
  /* bound reaches; the filter and the clear pass skip the tiles nothing reached.        */  \
  X(CoverageTileShift, 3)                                                                    \
  /* Occlusion culling: the tiles a batch's hider pass reached first are listed (a       */  \
  /* VkDispatchIndirectCommand, then tile indices) for the pass that keeps each tile's   */  \
  /* farthest opaque depth; a grid behind every tile it reaches is culled.               */  \
  X(TileListHeaderWords, 3)                                                                  \
  X(CullEntryWords, 3)       /* per grid: first tile x | y << 16, last tile, depth bits */  \
  /* The frame record, at word 0 of the parameter buffer: space matrices, clipping. */       \
  X(FrameWorldToCurrent, 0)                                                                  \
  X(FrameCurrentToWorld, 16)                                                                 \
  X(FrameCurrentToScreen, 32)                                                                \
  X(FrameScreenToCurrent, 48)                                                                \
  X(FrameCurrentToRaster, 64)                                                                \
  X(FrameRasterToCurrent, 80)                                                                \
  X(FrameCurrentToNdc, 96)                                                                   \
  X(FrameNdcToCurrent, 112)                                                                  \
  X(FrameNear, 128)                                                                          \
  X(FrameFar, 129)                                                                           \
  X(FramePerspective, 130)   /* 1: perspective camera (I = P - E), 0: orthographic */        \
  X(FrameLoopBudget, 131)    /* iterations a shader loop may run per point (0: default) */ \
  X(FrameFormat, 132)        /* option(): xres, yres, pixel aspect */                      \
  X(FrameAspectRatio, 135)                                                                 \
  X(FrameCropWindow, 136)    /* 4 floats */                                                \
  X(FrameDepthOfField, 140)  /* fstop, focal length, distance */                           \
  X(FrameShutter, 143)       /* 2 floats */                                                \
  X(FrameClipping, 145)      /* near, far */                                               \
  X(FramePixelSamples, 147)  /* 2 floats */                                                \
  X(FrameExposure, 149)      /* gain, gamma */                                             \
  X(FrameCoordSysCount, 152) /* then per named system (id, to current, from current) */      \
  X(CoordSysEntryWords, 33)                                                                  \
  X(CoordSysToCurrent, 1)    /* word offsets inside one entry */                             \
  X(CoordSysFromCurrent, 17)                                                                 \
  /* A grid record: header words, then the instance bases of its lights. */                  \
  X(GridFirstPoint, 0)                                                                       \
  X(GridPointCount, 1)                                                                       \
  X(GridNu, 2)                                                                               \
  X(GridNv, 3)                                                                               \
  X(GridSurfaceBase, 4)                                                                      \
  X(GridObjectBase, 5)                                                                       \
  X(GridLightCount, 6)                                                                       \
  X(GridFlags, 7)                                                                            \
  X(GridTrim, 8)             /* 1 + its trim record in the batch's trims (0: untrimmed) */   \
  /* Motion blur: the part of the shutter a moving grid is seen in (float bits). */         \
  X(GridTimeFrom, 9)                                                                         \
  X(GridTimeTo, 10)                                                                          \
  /* Solid modelling: the grid's solid word (SolidTreeShift below), 0 outside solids. */    \
  X(GridSolid, 11)                                                                           \
  X(GridLightBases, 12)                                                                      \
  X(GridHeaderWords, 12)                                                                     \
  /* Grid flag bits. */                                                                      \
  X(GridFlagOneSided, 1)        /* Sides 1 */                                                \
  X(GridFlagFlipped, 2)         /* orientation reversed */                                   \
  X(GridFlagMatte, 4)                                                                        \
  X(GridFlagConstant, 8)        /* ShadingInterpolation "constant" */                        \
  X(GridFlagQuiet, 16)          /* shaded again (not its first bucket): printf is silent */  \
  X(GridFlagCulled, 32)         /* behind the bucket's opaque samples: not shaded or hidden */ \
  /* A loop of the grid's shaders ran out of its budget (Option "limits" "shaderloops"). */  \
  X(GridFlagLoopStopped, 64)                                                                 \
  X(GridFlagMoving, 128)        /* motion blur: dPdtime holds the points' motion */          \
  /* Particles (Points): each point a disc facing the eye, dPdu across it diameter long. */  \
  X(GridFlagParticles, 256)                                                                  \
  /* A displacement shader moves its points: they may leave the bound the host marked    */ \
  /* the grid's coverage tiles from (Hider::reachTiles), and mark the tiles they reach.  */ \
  X(GridFlagDisplaced, 512)                                                                  \
  /* A trim record (GridTrim): segment count, whether the reference point is kept, the    */ \
  /* reference (u, v), then the segments (u0 v0 u1 v1) that reach into the grid.          */ \
  X(TrimHeaderFloats, 4)                                                                     \
  X(DefaultLoopBudget, 50000)   /* below lavapipe's own 65535 iterations */                  \
  /* An object record: object->current, current->object, the uniform Cs and Os. */          \
  X(ObjectToCurrent, 0)                                                                      \
  X(ObjectFromCurrent, 16)                                                                   \
  X(ObjectCs, 32)                                                                            \
  X(ObjectOs, 35)                                                                            \
  X(ObjectRecordWords, 38)                                                                   \
  /* An instance record: shader->current, current->shader, "given" bits, parameters. */     \
  X(InstanceToCurrent, 0)                                                                    \
  X(InstanceFromCurrent, 16)                                                                 \
  X(InstanceGivenMask, 32)                                                                   \
  X(InstanceMatrixWords, 32)                                                                 \
  /* Varying planes of the globals that are stored per point (triples take three). */       \
  X(PlaneP, 0)                                                                               \
  X(PlaneN, 3)                                                                               \
  X(PlaneNg, 6)                                                                              \
  X(PlaneDPdu, 9)                                                                            \
  X(PlaneDPdv, 12)                                                                           \
  X(PlaneI, 15)                                                                              \
  X(PlaneU, 18)                                                                              \
  X(PlaneV, 19)                                                                              \
  X(PlaneDu, 20)                                                                             \
  X(PlaneDv, 21)                                                                             \
  X(PlaneS, 22)                                                                              \
  X(PlaneT, 23)                                                                              \
  X(PlaneCs, 24)                                                                             \
  X(PlaneOs, 27)                                                                             \
  X(PlaneCi, 30)                                                                             \
  X(PlaneOi, 33)                                                                             \
  X(PlaneDPdtime, 36)                                                                        \
  X(PlaneAlpha, 39)                                                                          \
  X(GlobalPlanes, 40)        /* planes every grid slot carries; user planes follow */        \
  /* printf records: slot, kernel << 16 | site, sequence, then argument words. */            \
  X(PrintRecordWords, 16)                                                                    \
  X(PrintHeaderWords, 3)                                                                     \
  X(PrintContinuation, 0xffffffffu)                                                          \
  /* The hider's fragment pool: [0] appended, [1] capacity, [2] micropolygons the hider */   \
  /* culled, then fragments of depth, next, Ci rgb, Oi rgb, solid (0, or the grid's     */   \
  /* GridSolid | entering: a front face).                                               */   \
  X(PoolHeaderWords, 3)                                                                      \
  X(FragmentWords, 9)                                                                        \
  /* Solids (scene/solids.h): a grid's solid word is 0, or (1 + its tree's first word in */ \
  /* the frame's solid programs) << SolidTreeShift | its leaf << SolidLeafShift. A tree is */ \
  /* its op count, then ops of a kind | argument << SolidOpShift, in postfix order.      */ \
  X(SolidLeafShift, 1)                                                                       \
  X(SolidTreeShift, 6)                                                                       \
  X(SolidMaxLeaves, 32)                                                                      \
  X(SolidOpShift, 2)                                                                         \
  X(SolidOpLeaf, 0)          /* argument: the leaf */                                        \
  X(SolidOpUnion, 1)         /* argument: the child count */                                 \
  X(SolidOpIntersection, 2)                                                                  \
  X(SolidOpDifference, 3)    /* the first child minus the others */                          \
  X(AovMaxChannels, 16)      /* output variable channels (8-bit plane numbers, 4 a word) */  \
  /* The map table (binding 5): string ids to map slots, then a header per map; the */     \
  /* texels (binding 4) are floats, each level rows first, channels interleaved.    */     \
  X(MapTableIds, 0)          /* word 0: how many string ids the table covers */            \
  X(MapTableHeaders, 1)      /* word 1: where the header of slot 1 starts */               \
  X(MapTableBias, 2)         /* word 2: Option "shadow" "bias" (a float) */                \
  X(MapTableFirstId, 3)      /* the slot of string id i (0: no map) is word 3 + i */       \
  X(MapHeaderWords, 88)                                                                    \
  X(MapHeadKind, 0)          /* MapKind* below */                                          \
  X(MapHeadChannels, 1)                                                                    \
  X(MapHeadLevels, 2)                                                                      \
  X(MapHeadSmode, 3)         /* MapWrap* below */                                          \
  X(MapHeadTmode, 4)                                                                       \
  X(MapHeadMatrices, 5)      /* 1: a depth map with its camera */                          \
  X(MapHeadWorldToCamera, 8) /* 16 floats each */                                          \
  X(MapHeadWorldToScreen, 24)                                                              \
  X(MapHeadLevelInfo, 40)    /* per level: width, height, first texel */                   \
  X(MapLevelWords, 3)                                                                      \
  X(MapMaxLevels, 16)                                                                      \
  X(MapKindTexture, 0)                                                                     \
  X(MapKindShadow, 1)                                                                      \
  X(MapKindLatLong, 2)                                                                     \
  X(MapWrapPeriodic, 0)                                                                    \
  X(MapWrapClamp, 1)                                                                       \
  X(MapWrapBlack, 2)                                                                       \
  X(MapFilterBox, 0)         /* the "filter" option of a lookup */                         \
  X(MapFilterGaussian, 1)                                                                  \
  /* HidePush.passTag bits, then the batch tag of the hit ids from bit 2. */                 \
  X(HidePassWrite, 1)        /* the write pass (full-float colour and AOVs) */               \
  X(HidePacked, 2)           /* colour packed into the sample key (RGB9E5) */                \
  X(HideBatchShift, 2)                                                                     \
  /* The record pass's first word (SLVK_HIDE_RECORD): the micropolygon's first point     */ \
  /* (below MicropolygonGridShift bits) | its grid's nu << this | the flags below.       */ \
  X(HideRecordNuShift, 17)                                                                 \
  X(HideRecordTriangleB, 1u << 26) /* the hit is in triangle B (00, 11, 01), else A */     \
  X(HideRecordConstant, 1u << 27)  /* ShadingInterpolation "constant" */                   \
  /* The hider's micropolygon entries: first point | grid << this (points < 2^17). */      \
  X(MicropolygonGridShift, 17)

// The push constants of a shading dispatch (and of instance initialisation).
#define SLVK_ABI_SHADE_PUSH(F, A)                                                            \
  F(u32, stride)       /* floats per plane */                                                \
  F(u32, gridWords)    /* words per grid record */                                           \
  F(u32, gridCount)    /* grids in this dispatch */                                          \
  F(u32, firstGrid)    /* record index of workgroup 0 */                                     \
  F(u32, surfaceBase)  /* instance record of the shaded instance */                          \
  F(u32, lightCount)                                                                         \
  F(u32, kernelId)     /* tags printf records (several kernels share a batch) */             \
  A(u32, lightBase, 25) /* instance records of the bound lights (kPushLights) */

// The hider's rasterisation pass (hide.comp).
#define SLVK_ABI_HIDE_PUSH(F, A)                                                             \
  F(mat4, toRaster)    /* current (camera) space to raster, with perspective */              \
  F(u32, stride)                                                                             \
  F(u32, gridWordsAovs) /* words per grid record | output variable channels << 16 */       \
  F(f32, shutterLength) /* close - open: dPdtime times it is a point's motion; 0: none */   \
  F(u32, regionOrigin) /* x | y << 16: the region's first pixel */                           \
  F(u32, regionSize)   /* w | h << 16 */                                                     \
  F(u32, samplesXY)    /* sx | sy << 16 */                                                   \
  F(u32, seed)                                                                               \
  F(f32, near)                                                                               \
  F(f32, far)          /* Clipping's far plane: hits beyond it are dropped per sample */     \
  F(u32, passTag)      /* HidePassWrite, HidePacked, batch tag << HideBatchShift */          \
  A(u32, aovPlanes, 4) /* their varying planes, 8 bits each */                               \
  F(f32, lensRadius)   /* depth of field: focallength / (2 fstop), 0 for a pinhole */        \
  F(f32, invFocus)     /* 1 / focaldistance */

// Occlusion culling (cull.comp): flags the grids of a batch behind its tiles' depths.
#define SLVK_ABI_CULL_PUSH(F, A)                                                             \
  F(u32, tilesX)       /* coverage tiles per row of the region */                            \
  F(u32, gridCount)                                                                          \
  F(u32, gridWords)

// The tiles' farthest opaque depths (tile_depth.comp), over the tiles a batch reached.
#define SLVK_ABI_TILE_DEPTH_PUSH(F, A)                                                       \
  F(u32, regionSize)   /* w | h << 16 */                                                     \
  F(u32, samplesXY)                                                                          \
  F(u32, packed)       /* keys hold packed colour: depth bits from bit 33 */

// The resolve pass (resolve.comp): sorts and composites transparent fragments.
#define SLVK_ABI_RESOLVE_PUSH(F, A)                                                          \
  F(u32, samples)      /* in the region */                                                   \
  F(u32, aovCount)     /* output variable channels after rgba */                             \
  F(u32, packed)       /* the winner's colour is in its key (sample_keys.glsl) */            \
  F(u32, regionSize)   /* w | h << 16 */                                                     \
  F(u32, samplesPerPixel)

// The pixel filter (filter.comp). The filter, its widths, the samples per pixel and how
// colour is stored are constants of each kernel variant (render/filter_kernel.h).
#define SLVK_ABI_FILTER_PUSH(F, A)                                                           \
  F(u32, regionOrigin) /* x | y << 16 */                                                     \
  F(u32, regionSize)   /* w | h << 16 */                                                     \
  F(u32, tileOrigin)   /* the pixels written, inside the region */                           \
  F(u32, tileSize)                                                                           \
  F(u32, seed)                                                                               \
  F(u32, aovCount)

// Every push struct: X(Name, rows).
#define SLVK_ABI_PUSH_STRUCTS(X)                                                             \
  X(ShadePush, SLVK_ABI_SHADE_PUSH)                                                          \
  X(HidePush, SLVK_ABI_HIDE_PUSH)                                                            \
  X(ResolvePush, SLVK_ABI_RESOLVE_PUSH)                                                      \
  X(CullPush, SLVK_ABI_CULL_PUSH)                                                            \
  X(TileDepthPush, SLVK_ABI_TILE_DEPTH_PUSH)                                                 \
  X(FilterPush, SLVK_ABI_FILTER_PUSH)
// clang-format on

namespace slvk::abi {

using u32 = uint32_t;
using f32 = float;
struct mat4 {
  float m[16];  // column-major, as GLSL's mat4 and glm
};

#define SLVK_ABI_CONSTANT(name, value) constexpr uint32_t k##name = value;
SLVK_ABI_CONSTANTS(SLVK_ABI_CONSTANT)
#undef SLVK_ABI_CONSTANT

#define SLVK_ABI_FIELD(type, member) type member;
#define SLVK_ABI_ARRAY(type, member, count) type member[count];
#define SLVK_ABI_STRUCT(name, rows)      \
  struct name {                          \
    rows(SLVK_ABI_FIELD, SLVK_ABI_ARRAY) \
  };
SLVK_ABI_PUSH_STRUCTS(SLVK_ABI_STRUCT)
#undef SLVK_ABI_STRUCT
#undef SLVK_ABI_ARRAY
#undef SLVK_ABI_FIELD

// lavapipe (and the Vulkan minimum) gives 128 bytes of push constants.
constexpr uint32_t kMaxPushBytes = 128;
static_assert(sizeof(ShadePush) == kMaxPushBytes, "the shading push constants fill 128 bytes");
static_assert(sizeof(HidePush) <= kMaxPushBytes);
// A record's first point takes the bits below nu, and nu (at most a grid's points) those
// below the flags.
static_assert(kHideRecordNuShift == kMicropolygonGridShift &&
              (kGridMaxPoints << kHideRecordNuShift) < kHideRecordTriangleB &&
              kHideRecordTriangleB < kHideRecordConstant);
static_assert(sizeof(ResolvePush) <= kMaxPushBytes);
static_assert(sizeof(FilterPush) <= kMaxPushBytes);
static_assert(sizeof(ShadePush::lightBase) / 4 == kPushLights);
static_assert(sizeof(HidePush::aovPlanes) == kAovMaxChannels);  // a byte per channel
static_assert(kFrameCoordSysCount > kFramePerspective);
static_assert(kObjectOs + 3 == kObjectRecordWords);
static_assert(kPlaneAlpha + 1 == kGlobalPlanes);
static_assert(kGridLightBases == kGridHeaderWords);
static_assert(kSolidMaxLeaves << kSolidLeafShift <= (1u << kSolidTreeShift));

}  // namespace slvk::abi

// The compiler (namespace slc) spells it the same way.
namespace slc {
namespace abi = ::slvk::abi;
}
