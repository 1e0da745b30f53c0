#pragma once
// Arbitrary output variables: a display mode that names a global variable ("N", "P",
// "s", "Oi", ...) samples its varying planes after shading, like Ci.
#include <string>
#include <utility>

#include "globals.h"

namespace slvk {

// Modes made of the colour, alpha and depth channels.
inline bool isColorMode(const std::string& mode) {
  static const char* modes[] = {"rgb", "rgba", "rgbz", "rgbaz", "z", "a", "az"};
  for (const char* m : modes)
    if (mode == m) return true;
  return false;
}

// The first varying plane and the channel count of the global `mode` names, or {-1, 0}.
inline std::pair<int, int> aovPlanes(const std::string& mode) {
  int g = slc::findGlobal(mode);
  if (g < 0) return {-1, 0};
  const slc::GlobalInfo& info = slc::globalInfo(static_cast<slc::Global>(g));
  if (info.plane < 0) return {-1, 0};
  return {info.plane, info.type == slc::Base::Float ? 1 : 3};
}

}  // namespace slvk
