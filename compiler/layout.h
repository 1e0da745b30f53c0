#pragma once
// Word offsets shared by the kernels (glsl_prelude/prelude.glsl) and the runtime.
#include <cstdint>

namespace slc::layout {

// Frame record at word 0 of the parameter buffer.
constexpr uint32_t kWorldToCurrent = 0;
constexpr uint32_t kCurrentToWorld = 16;
constexpr uint32_t kCurrentToScreen = 32;
constexpr uint32_t kScreenToCurrent = 48;
constexpr uint32_t kCurrentToRaster = 64;
constexpr uint32_t kRasterToCurrent = 80;
constexpr uint32_t kCurrentToNdc = 96;
constexpr uint32_t kNdcToCurrent = 112;
constexpr uint32_t kNear = 128;
constexpr uint32_t kFar = 129;
constexpr uint32_t kPerspective = 130;    // 1: perspective camera (I = P - E), 0: orthographic
constexpr uint32_t kCoordSysCount = 132;  // then (id, to current, from current) entries
constexpr uint32_t kCoordSysEntryWords = 33;

// Grid record words.
constexpr uint32_t kGridFirstPoint = 0;
constexpr uint32_t kGridPointCount = 1;
constexpr uint32_t kGridNu = 2;
constexpr uint32_t kGridNv = 3;
constexpr uint32_t kGridSurfaceBase = 4;
constexpr uint32_t kGridObjectBase = 5;
constexpr uint32_t kGridLightCount = 6;
// bit 0: one-sided (Sides 1), 1: orientation flipped, 2: Matte, 3: constant shading,
constexpr uint32_t kGridFlags = 7;
// Flag bit 4: the grid is being shaded again (its bucket is not its first): printf is silent.
constexpr uint32_t kGridQuiet = 16;
constexpr uint32_t kGridLightBases = 8;

// An object record: object->current, current->object, then the primitive's uniform
// Cs and Os (read from here instead of per-point planes when the kernel variant says so).
constexpr uint32_t kObjectCs = 32;
constexpr uint32_t kObjectOs = 35;
constexpr uint32_t kObjectRecordWords = 38;

}  // namespace slc::layout
