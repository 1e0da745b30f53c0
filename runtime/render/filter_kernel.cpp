#include "render/filter_kernel.h"

#include <cmath>
#include <cstdio>

#include "core/filters.h"
#include "prelude_sources.h"
#include "render/hider.h"

namespace slvk {

namespace {

// Above this many strata in a row of samples the kernel keeps its column loop (wide
// filters at many samples per pixel): listed, its code would grow past what is worth
// compiling.
constexpr int kMaxListedColumns = 64;

// A float as a GLSL literal that reads back as the same float.
std::string glslFloat(float f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", f);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// As filter.comp's reaches(): can stratum a of offset d lie within h of block pixel i?
bool reaches(int d, int a, int s, float h, int i) {
  return float(d) + float(a + 1) / float(s) > float(i) + 0.5f - h &&
         float(d) + float(a) / float(s) < float(i) + 0.5f + h;
}

int reachOf(float width) { return std::max(1, static_cast<int>(std::ceil(width * 0.5f))); }

// The column loop of filter.comp's visitAll() as calls with constant column arguments;
// empty when there are more than kMaxListedColumns.
std::string listedColumns(const FilterVariant& v) {
  const int B = kFilterBlock;
  float hx = v.width[0] * 0.5f;
  int rx = reachOf(v.width[0]);
  std::string list;
  int count = 0;
  for (int d = -rx; d < B + rx; ++d)
    for (int a = 0; a < v.samplesX; ++a)
      if ((d >= 0 && d < B) || reaches(d, a, v.samplesX, hx, 0) ||
          reaches(d, a, v.samplesX, hx, B - 1)) {
        if (++count > kMaxListedColumns) return "";
        list += " visit(e, b, " + std::to_string(d) + ", " + std::to_string(a) + ", c);";
      }
  return list;
}

}  // namespace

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
  defines += "#define SLVK_FILTER_RX " + std::to_string(reachOf(v.width[0])) + "\n";
  defines += "#define SLVK_FILTER_RY " + std::to_string(reachOf(v.width[1])) + "\n";
  defines += std::string("#define SLVK_FILTER_KEY_COLOUR ") + (v.packed ? "1" : "0") + "\n";
  defines += std::string("#define SLVK_FILTER_DIRECT ") + (v.direct ? "1" : "0") + "\n";
  defines += std::string("#define SLVK_FILTER_AOVS ") + (v.aovs ? "1" : "0") + "\n";
  std::string columns = listedColumns(v);
  if (!columns.empty()) defines += "#define SLVK_FILTER_COLUMNS" + columns + "\n";
  std::string glsl = slc::prelude::filterKernel();
  glsl.insert(glsl.find('\n') + 1, defines);
  if (FILE* f = std::fopen("/tmp/filter_dump.comp", "w")) {
    std::fputs(glsl.c_str(), f);
    std::fclose(f);
  }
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
