#pragma once
// The pixel filters of RI spec 3.2 by name, in the order the filter kernel
// (glsl_prelude/filter.comp) numbers them.
#include <cstdint>
#include <iterator>
#include <string>

namespace slvk {

inline constexpr const char* kPixelFilters[] = {"box", "triangle", "catmull-rom", "gaussian",
                                                "sinc"};
inline constexpr uint32_t kPixelFilterCount = std::size(kPixelFilters);
inline constexpr uint32_t kDefaultPixelFilter = 3;  // gaussian

// The filter kernel's number for `name`, or -1 when it is not one of them.
inline int pixelFilterIndex(const std::string& name) {
  for (int i = 0; i < static_cast<int>(std::size(kPixelFilters)); ++i)
    if (name == kPixelFilters[i]) return i;
  return -1;
}

}  // namespace slvk
