#pragma once

namespace slvk::teapot {
inline constexpr int kPatchCount = 32;
inline constexpr int kPointCount = 306;
// Row-major 4x4 control-point indices (one-based) per patch.
extern const int kPatches[kPatchCount][16];
extern const float kPoints[kPointCount][3];
}  // namespace slvk::teapot
