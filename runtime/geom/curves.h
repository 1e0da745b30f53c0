#pragma once
// RenderMan's Curves (RI spec 3.2, 5.6): each segment of a linear or cubic curve is a
// ribbon. v runs along the curve, u across it, from -width/2 to width/2 about the
// curve; the ribbon faces the eye, or, where the curve has "N", lies across N.
#include <optional>

#include "geom/surface.h"

namespace slvk::geom {

// What a ribbon faces: the eye's position in object space (perspective), or the
// direction to it (orthographic).
struct Facing {
  glm::vec3 eye{0.f};
  bool perspective = true;
};

// A value along a segment: at its two ends (varying), or at its control points
// interpolated by the curve's basis (vertex).
struct CurveValue {
  std::vector<float> values;  // 1, 2 or 4 values of `comps` floats each
  int comps = 1;
  // The value at v into out[0 .. comps): the one value, the two ends' blend, or the
  // four controls weighted by `basis`.
  void at(const BasisMatrix* basis, float v, float* out) const;
};

class CurveSegment : public PositionSurface {
 public:
  // `controls`: 2 points (linear, `basis` null) or 4 (cubic in `basis`). `normal`, when
  // set, orients the ribbon.
  CurveSegment(std::vector<glm::vec3> controls, const BasisMatrix* basis, CurveValue width,
               std::optional<CurveValue> normal, Facing facing);
  glm::vec3 position(float u, float v) const override;
  // A lattice's rows share their cross-section (centre, direction across, width): each
  // row's is found once (and at v -+ 1e-3 for dPdv), not per point.
  void evaluateGrid(const Lattice& l, SurfacePoint* out) const override;
  void positionGrid(const Lattice& l, glm::vec3* out) const override;
  Bound bound() const override;
  void interpolate(const PrimVar& var, float u, float v, float* out) const override;

 private:
  // The ribbon across v: P(u, v) = centre + (u - 0.5) * width * across.
  struct Section {
    glm::vec3 centre, across, tangent;  // tangent: d centre / dv
    float width;
    glm::vec3 at(float u) const { return centre + (u - 0.5f) * width * across; }
  };
  Section section(float v) const;
  glm::vec3 center(float v, glm::vec3* tangent) const;

  std::vector<glm::vec3> p_;
  std::optional<BasisMatrix> basis_;
  CurveValue width_;
  std::optional<CurveValue> normal_;
  Facing facing_;
};

}  // namespace slvk::geom
