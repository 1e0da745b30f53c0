#pragma once
// The standard bicubic bases of RI spec 3.2 (rows weight the control points), written
// once for both the C binding's RtBasis constants (ri.h) and geom's BasisMatrix.
// clang-format off
#define SLVK_BEZIER_BASIS      {{-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 3, 0, 0}, {1, 0, 0, 0}}
#define SLVK_BSPLINE_BASIS     {{-1.f / 6, 3.f / 6, -3.f / 6, 1.f / 6}, {3.f / 6, -6.f / 6, 3.f / 6, 0}, \
                                {-3.f / 6, 0, 3.f / 6, 0}, {1.f / 6, 4.f / 6, 1.f / 6, 0}}
#define SLVK_CATMULLROM_BASIS  {{-0.5f, 1.5f, -1.5f, 0.5f}, {1, -2.5f, 2, -0.5f}, {-0.5f, 0, 0.5f, 0}, \
                                {0, 1, 0, 0}}
#define SLVK_HERMITE_BASIS     {{2, 1, -2, 1}, {-3, -2, 3, -1}, {0, 1, 0, 0}, {1, 0, 0, 0}}
#define SLVK_POWER_BASIS       {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}
// clang-format on
