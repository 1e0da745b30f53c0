#pragma once
// The GLSL prelude and the RSL standard library, embedded at build time
// (generated from glsl_prelude/ by cmake/embed.cmake).
namespace slc::prelude {
const char* glsl();
const char* stdlibSl();
// The hider and pixel-filter kernels of the runtime.
const char* hideKernel();
const char* filterKernel();
const char* resolveKernel();
// Occlusion culling: flags hidden grids, and keeps the tiles' farthest depths.
const char* cullKernel();
const char* tileDepthKernel();
// The GLSL view of the host-kernel ABI (abi/slvk_abi.h), for tests that check it.
const char* abiGlsl();
}  // namespace slc::prelude
