#pragma once
// GLSL compute kernels from checked shaders. One workgroup shades one grid; the
// lights bound to a surface are compiled into its kernel, the light loop unrolled.
#include <algorithm>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "shader_interface.h"
#include "slvk_abi.h"
#include "string_table.h"

namespace slc {

// A printf call in a kernel: its format and the types of its arguments, which the
// host needs to print the records the kernel writes.
struct PrintSite {
  std::string format;
  std::vector<Type> args;
};
// The words of a site's arguments in its print records (a matrix 16, a triple 3).
inline uint32_t printWords(const PrintSite& site) {
  uint32_t words = 0;
  for (const Type& t : site.args)
    words += t.base == Base::Matrix                                                    ? 16u
             : t.base == Base::Float || t.base == Base::Bool || t.base == Base::String ? 1u
                                                                                       : 3u;
  return words;
}
// The print records a site's call takes: its words run on through continuations.
inline uint32_t printRecords(const PrintSite& site) {
  const uint32_t perRecord = abi::kPrintRecordWords - abi::kPrintHeaderWords;
  return std::max(1u, (printWords(site) + perRecord - 1) / perRecord);
}

struct KernelSource {
  std::string glsl;
  std::vector<std::string> warnings;
  std::vector<PrintSite> prints;  // site i writes records tagged i; binding 3 holds them
  bool usesMaps = false;          // reads the map table and texels (bindings 5 and 4)
};

// The kernel of `shader`; for surfaces and volumes `lights` are the light shaders in
// the order their instances appear in each grid record (a light shader may repeat).
// A light shader alone compiles to a kernel that evaluates it at P (Cl to Ci, Ol to
// Oi, L to I's planes), for tests and offline use.
// What a kernel may assume about the grids it shades (part of the pipeline key): the
// paper's point that values uniform over a primitive need not travel per point.
struct KernelVariant {
  bool uniformColors = false;  // Cs and Os come from the object record, not from planes
  bool ngIsN = false;          // the diced N is the geometric normal: read one plane for both
  // Varying parameters bound to primitive variables: (parameter, its varying plane).
  std::vector<std::pair<std::string, int>> paramPlanes;
  // Output parameters stored per point for the hider (arbitrary output variables).
  std::vector<std::pair<std::string, int>> outputPlanes;
  // The previewer's split by one surface parameter (split.h): Record computes the
  // values the parameter does not reach and stores them from varying plane splitPlane
  // on; Replay loads them instead of computing them.
  enum class Split { None, Record, Replay } split = Split::None;
  std::string splitParam;
  int splitPlane = 0;
  bool operator<(const KernelVariant& o) const {
    return std::tie(uniformColors, ngIsN, paramPlanes, outputPlanes, split, splitParam,
                    splitPlane) < std::tie(o.uniformColors, o.ngIsN, o.paramPlanes, o.outputPlanes,
                                           o.split, o.splitParam, o.splitPlane);
  }
};

// Kernels are built from a shader's source: a shader interface without it (one
// loaded from its info alone) throws.
KernelSource emitKernel(const ShaderInterface& shader,
                        const std::vector<const ShaderInterface*>& lights, StringTable& strings,
                        const KernelVariant& variant = {});

// The floats per point that splitting `shader`'s kernel with these lights by `param`
// caches (KernelVariant::split), at most maxFloats; 0 when nothing is worth it (or a
// light reads the surface's parameters).
int splitFloats(const ShaderInterface& shader, const std::vector<const ShaderInterface*>& lights,
                const std::string& param, int maxFloats);

// A one-invocation kernel that evaluates the defaults of the parameters not given
// (those the same for every point) into the instance record at push surfaceBase.
// It runs when instances are made, so shading kernels only load parameters.
KernelSource emitInstanceInitKernel(const ShaderInterface& shader, StringTable& strings);

// Plane layout of the light-alone kernel's outputs.
int lightKernelLPlane();

}  // namespace slc
