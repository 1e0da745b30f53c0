#pragma once
// The pixel filter's kernels: one per variant of a frame's settings (filter, widths,
// samples per pixel, how colour is stored), so that glsl_prelude/filter.comp sees them
// as constants, and the columns of a row of samples that reach a block as loops with
// constant bounds.
#include <compare>
#include <cstdint>
#include <string>

namespace slvk {

struct HiderSettings;

struct FilterVariant {
  uint32_t type = 3;  // the index of core/filters.h
  int samplesX = 2, samplesY = 2;
  float width[2] = {2, 2};
  bool packed = true;  // the colour is in the sample key
  bool direct = true;  // no transparent fragments: the winners' colours as they are
  bool aovs = false;   // output variables to filter
  auto operator<=>(const FilterVariant&) const = default;
};

// The variant of a frame's settings, with or without a resolve pass before it.
FilterVariant filterVariant(const HiderSettings& s, bool resolved);
// The strip of pixels one invocation of `v`'s kernel filters, columns by rows (the
// kernel's BX, ROWS): 2 x 16 for filters that reach one pixel each way, 1 x 16 for
// wider ones. The kernel's code grows with the columns times the rows a sample reaches,
// and Mesa's front end with the code: 4 columns filtered 15-20% faster than 2 but cost
// every process 0.1 s and 8 MB more (an empty frame, with Mesa's disk cache warm). A
// workgroup is 8 strips side by side.
int filterStripColumns(const FilterVariant& v);
inline constexpr int kFilterStripRows = 16;
// filter.comp's reaches(): whether stratum a (of s) of the pixel at offset d can lie
// within h of the centre of pixel i (0 for the pixel itself); the others weigh 0.
bool filterStratumReaches(int d, int a, int s, float h, int i = 0);
// The pixels a filter of `width` reaches on each side of a pixel (RX, RY): ceil(width / 2),
// at least 1.
int filterReach(float width);
// The kernel's GLSL for `v`.
std::string filterKernelSource(const FilterVariant& v);
// A name for diagnostics, such as "the gaussian 2x2 filter kernel (4x4 samples)".
std::string filterKernelName(const FilterVariant& v);

}  // namespace slvk
