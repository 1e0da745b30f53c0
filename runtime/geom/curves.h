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
  std::vector<float> values;  // 2 or 4 (or 2 / 4 vec3s) values
  int comps = 1;
  float scalarAt(const BasisMatrix* basis, float v) const;
  glm::vec3 vectorAt(const BasisMatrix* basis, float v) const;
};

class CurveSegment : public PositionSurface {
 public:
  // `controls`: 2 points (linear, `basis` null) or 4 (cubic in `basis`). `normal`, when
  // set, orients the ribbon.
  CurveSegment(std::vector<glm::vec3> controls, const BasisMatrix* basis, CurveValue width,
               std::optional<CurveValue> normal, Facing facing);
  glm::vec3 position(float u, float v) const override;
  Bound bound() const override;
  void interpolate(const PrimVar& var, float u, float v, float* out) const override;

 private:
  glm::vec3 center(float v, glm::vec3* tangent) const;

  std::vector<glm::vec3> p_;
  std::optional<BasisMatrix> basis_;
  CurveValue width_;
  std::optional<CurveValue> normal_;
  Facing facing_;
};

}  // namespace slvk::geom
