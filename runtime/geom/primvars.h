#pragma once
// Primitive variables of a geometry call ("Cs", "st", "varying float foo" ...): read
// by storage class, checked against the counts of the primitive, and cut into the
// per-surface corner (or control) values the dicer interpolates.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/declarations.h"
#include "core/params.h"
#include "geom/surface.h"

namespace slvk {

struct VarInput {
  using Class = Declaration::Class;
  std::string name;
  int comps = 1;
  Class cls = Class::Varying;
  std::vector<float> data;
  char space = 0;  // 'p' point, 'v' vector, 'n' normal (object space, to be transformed)
};

// The variables' class and size by their declarations; P, Pw and Pz are the geometry
// and not variables. `warn` reports
// variables without a declaration, and strings (unsupported), which are dropped.
std::vector<VarInput> readPrimVars(const ParamList& params, const DeclarationTable& declarations,
                                   const std::function<void(const std::string&)>& warn);

// How many values of each class a primitive takes.
struct VarCounts {
  size_t uniform = 1, varying = 0, vertex = 0, faceVarying = 0;
  size_t of(Declaration::Class c) const {
    using C = Declaration::Class;
    return c == C::Constant  ? 1
           : c == C::Uniform ? uniform
           : c == C::Varying ? varying
           : c == C::Vertex  ? vertex
                             : faceVarying;
  }
};
// Drops (with a warning naming `what`) the variables whose length does not match.
void checkCounts(std::vector<VarInput>& vars, const VarCounts& counts, const std::string& what,
                 const std::function<void(const std::string&)>& warn);

// Where one surface's corners (u,v) = (0,0), (1,0), (0,1), (1,1) take their values.
struct Corners {
  int uniform = 0;
  std::array<int, 4> varying{0, 0, 0, 0};
  std::array<int, 4> vertex{0, 0, 0, 0};
  std::array<int, 4> faceVarying{0, 0, 0, 0};
  const std::array<int, 16>* vertex16 = nullptr;  // a bicubic patch's control points
  const std::vector<int>* controls = nullptr;     // a NURBS span's (any number)
};
std::shared_ptr<const geom::PrimVars> pickCorners(const std::vector<VarInput>& vars,
                                                  const Corners& c);
// A particle set's variables (geom::ParticleSet::interpolate): a value per particle, in
// the set's order (`kept[order[i]]` is the given point of particle i), or one for all.
std::shared_ptr<const geom::PrimVars> particleVars(const std::vector<VarInput>& vars,
                                                   const std::vector<int>& kept,
                                                   const std::vector<uint32_t>& order);

}  // namespace slvk
