#include "render/filter_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/filters.h"
#include "prelude_sources.h"
#include "render/hider.h"

namespace slvk {

namespace {

// A float as a GLSL literal that reads back as the same float.
std::string glslFloat(float f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", f);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// filter.comp's columns of a row of samples: for each stratum a, a loop over the pixel
// offsets d whose stratum can reach the block, with constant bounds. Listing every
// (d, a) as a call folded "can it reach" per pixel but took Mesa's front end 0.13 s to
// compile at 4x4 samples (this takes 0.035 s) and ran no faster.
std::string columnLoops(const FilterVariant& v) {
  const int B = kFilterBlock;
  float hx = v.width[0] * 0.5f;
  int rx = filterReach(v.width[0]);
  std::string loops;
  for (int a = 0; a < v.samplesX; ++a) {
    int lo = B, hi = -1;
    for (int d = -rx; d < B + rx; ++d)
      if ((d >= 0 && d < B) || filterStratumReaches(d, a, v.samplesX, hx, 0) ||
          filterStratumReaches(d, a, v.samplesX, hx, B - 1))
        lo = std::min(lo, d), hi = std::max(hi, d);
    std::string sa = std::to_string(a);
    loops += " { uint row = rowHash(e, b, " + sa + "); for (int d = " + std::to_string(lo) +
             "; d <= " + std::to_string(hi) + "; ++d) visit(e, b, d, " + sa + ", c, row); }";
  }
  return loops;
}

}  // namespace

bool filterStratumReaches(int d, int a, int s, float h, int i) {
  return float(d) + float(a + 1) / float(s) > float(i) + 0.5f - h &&
         float(d) + float(a) / float(s) < float(i) + 0.5f + h;
}

int filterReach(float width) { return std::max(1, static_cast<int>(std::ceil(width * 0.5f))); }

FilterVariant filterVariant(const HiderSettings& s, bool resolved) {
  FilterVariant v;
  v.type = std::min(s.filterType, kPixelFilterCount - 1);
  v.samplesX = s.samplesX;
  v.samplesY = s.samplesY;
  v.width[0] = s.filterWidth[0];
  v.width[1] = s.filterWidth[1];
  v.packed = !s.fullFloat;
  v.direct = !resolved;
  v.aovs = !s.aovPlanes.empty();
  return v;
}

std::string filterKernelSource(const FilterVariant& v) {
  std::string defines = "#define SLVK_FILTER_TYPE " + std::to_string(v.type) + "\n";
  defines += "#define SLVK_FILTER_SX " + std::to_string(v.samplesX) + "\n";
  defines += "#define SLVK_FILTER_SY " + std::to_string(v.samplesY) + "\n";
  defines += "#define SLVK_FILTER_HX " + glslFloat(v.width[0] * 0.5f) + "\n";
  defines += "#define SLVK_FILTER_HY " + glslFloat(v.width[1] * 0.5f) + "\n";
  defines += "#define SLVK_FILTER_RX " + std::to_string(filterReach(v.width[0])) + "\n";
  defines += "#define SLVK_FILTER_RY " + std::to_string(filterReach(v.width[1])) + "\n";
  defines += std::string("#define SLVK_FILTER_KEY_COLOUR ") + (v.packed ? "1" : "0") + "\n";
  defines += std::string("#define SLVK_FILTER_DIRECT ") + (v.direct ? "1" : "0") + "\n";
  defines += std::string("#define SLVK_FILTER_AOVS ") + (v.aovs ? "1" : "0") + "\n";
  defines += "#define SLVK_FILTER_COLUMNS" + columnLoops(v) + "\n";
  std::string glsl = slc::prelude::filterKernel();
  glsl.insert(glsl.find('\n') + 1, defines);
  return glsl;
}

std::string filterKernelName(const FilterVariant& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "the %s %gx%g filter kernel (%dx%d samples%s)",
                kPixelFilters[v.type], v.width[0], v.width[1], v.samplesX, v.samplesY,
                v.direct ? "" : ", resolved");
  return buf;
}

}  // namespace slvk
