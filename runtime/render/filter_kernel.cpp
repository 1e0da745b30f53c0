#include "render/filter_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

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

// filter.comp's walk over one row of samples (SLVK_FILTER_ROW): for each row of strata
// b (a loop) and stratum a, the columns d whose samples can reach the strip, and for
// each sample the factors and sums of the pixels it can reach. Strips of several
// columns list each (a, d) as straight-line code with only the columns it reaches (a
// loop over d computes every column's factor; Mesa's front end takes seconds to fold
// the same code written with "can it reach" tests). Strips of one column, for filters
// that reach further, loop over d so that the code stays small.
std::string rowWalk(const FilterVariant& v) {
  const int bx = filterStripColumns(v);
  float hx = v.width[0] * 0.5f;
  int rx = filterReach(v.width[0]), ry = filterReach(v.width[1]);
  auto num = [](int i) { return std::to_string(i); };
  // With an even count of strata rows, the upper half's samples lie above their row's
  // centre and the lower half's below it.
  const bool sided = ry == 1 && v.samplesY % 2 == 0;
  // One sample's sums, for column offset d (a constant or the loop's variable) and the
  // strip columns it reaches; `reached`, when not empty, is GLSL that zeroes the x factor
  // of a column the loop's d cannot reach.
  auto sample = [&](const std::string& d, int a, const std::vector<int>& columns,
                    const std::string& depth, const std::string& reached) {
    std::string code = " { Sample q = fetchSample(e, b, " + d + ", " + num(a) + ", c, row);";
    code += depth;
    if (sided) {
      // A sample lies within half a pixel of its own row's centre, so only the row on its
      // side can be within a half width of 1 or less (the factors are even): its own
      // row's factor and the side's, whose sums wait in gSide until the rows of strata
      // on that side are done.
      code +=
          " float y1 = reaches(0, b, SY, HY, 0) ? factor(q.p.y, HY) : 0.0;"
          " float ys = factor(abs(q.p.y) - 1.0, HY);";
      for (int i : columns)
        code += " float x" + num(i) + " = " + reached + "q.inside * factor(q.p.x - " + num(i) +
                ".0, HX); add(" + num(bx + i) + ", x" + num(i) + " * y1, q.v); addSide(" + num(i) +
                ", x" + num(i) + " * ys, q.v);";
      return code + " }";
    } else if (ry == 1) {
      // As above, but a row of strata may straddle the centre (an odd count of them):
      // both sides' factors, one of them zero.
      code +=
          " float y1 = reaches(0, b, SY, HY, 0) ? factor(q.p.y, HY) : 0.0;"
          " float yf = factor(abs(q.p.y) - 1.0, HY);"
          " float y0 = q.p.y < 0.0 ? yf : 0.0, y2 = q.p.y > 0.0 ? yf : 0.0;";
    } else {
      for (int t = -ry; t <= ry; ++t)
        code += " float y" + num(t + ry) + " = reaches(0, b, SY, HY, " + num(t) +
                ") ? factor(q.p.y - " + num(t) + ".0, HY) : 0.0;";
    }
    for (int i : columns) {
      code += " float x" + num(i) + " = " + reached + "q.inside * factor(q.p.x - " + num(i) +
              ".0, HX);";
      for (int t = -ry; t <= ry; ++t)
        code +=
            " add(" + num((t + ry) * bx + i) + ", x" + num(i) + " * y" + num(t + ry) + ", q.v);";
    }
    return code + " }";
  };
  std::string code = " for (int b = 0; b < SY; ++b) {";
  code += sided ? " if (b == SY / 2) endSide(0);" : "";
  code += " if (rowReaches(e, b, rows)) {";
  for (int a = 0; a < v.samplesX; ++a) {
    code += " { uint row = rowHash(e, b, " + num(a) + ");";
    if (bx == 1) {
      int lo = 0, hi = 0;
      for (int d = -rx; d <= rx; ++d)
        if (filterStratumReaches(d, a, v.samplesX, hx, 0))
          lo = std::min(lo, d), hi = std::max(hi, d);
      code += " for (int d = " + num(lo) + "; d <= " + num(hi) + "; ++d)" +
              sample("d", a, {0}, " if (d == 0) gDepth[0] = min(gDepth[0], q.z);",
                     "!reaches(d, " + num(a) + ", SX, HX, 0) ? 0.0 : ");
    } else {
      for (int d = -rx; d < bx + rx; ++d) {
        std::vector<int> columns;
        for (int i = 0; i < bx; ++i)
          if (filterStratumReaches(d, a, v.samplesX, hx, i)) columns.push_back(i);
        bool own = d >= 0 && d < bx;
        if (columns.empty() && !own) continue;
        std::string depth =
            own ? " gDepth[" + num(d) + "] = min(gDepth[" + num(d) + "], q.z);" : "";
        code += sample(num(d), a, columns, depth, "");
      }
    }
    code += " }";
  }
  return code + " } }" + (sided ? " endSide(2);" : "");
}

}  // namespace

bool filterStratumReaches(int d, int a, int s, float h, int i) {
  return float(d) + float(a + 1) / float(s) > float(i) + 0.5f - h &&
         float(d) + float(a) / float(s) < float(i) + 0.5f + h;
}

int filterStripColumns(const FilterVariant& v) {
  int reach = std::max(filterReach(v.width[0]), filterReach(v.width[1]));
  return reach <= 1 ? 2 : 1;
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
  defines += "#define SLVK_FILTER_BX " + std::to_string(filterStripColumns(v)) + "\n";
  defines += "#define SLVK_FILTER_ROWS " + std::to_string(kFilterStripRows) + "\n";
  defines += "#define SLVK_FILTER_RX " + std::to_string(filterReach(v.width[0])) + "\n";
  defines += "#define SLVK_FILTER_RY " + std::to_string(filterReach(v.width[1])) + "\n";
  defines += std::string("#define SLVK_FILTER_KEY_COLOUR ") + (v.packed ? "1" : "0") + "\n";
  defines += std::string("#define SLVK_FILTER_DIRECT ") + (v.direct ? "1" : "0") + "\n";
  defines += std::string("#define SLVK_FILTER_AOVS ") + (v.aovs ? "1" : "0") + "\n";
  defines += "#define SLVK_FILTER_ROW" + rowWalk(v) + "\n";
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
