#pragma once
// Numbers read from scenes, converted without undefined behaviour: a RIB may hold any
// float where an integer is meant (NaN, 1e30).
#include <climits>
#include <cmath>

namespace slvk {

// Truncates toward zero; NaN is 0 and values past int's range saturate.
inline int saturatingInt(double v) {
  if (std::isnan(v)) return 0;
  if (v >= static_cast<double>(INT_MAX)) return INT_MAX;
  if (v <= static_cast<double>(INT_MIN)) return INT_MIN;
  return static_cast<int>(v);
}

}  // namespace slvk
