#pragma once
// Motion blur's in-between shape: a primitive given at two times of a MotionBegin block,
// seen at a time between them, is the mix of its two surfaces point by point (RenderMan
// interpolates a deforming primitive's positions linearly between its time samples).
#include <memory>

#include "geom/surface.h"

namespace slvk::geom {

class MotionBlend : public Surface {
 public:
  // (1 - w) a + w b at every (u, v); a and b have the same parameterisation.
  MotionBlend(std::shared_ptr<const Surface> a, std::shared_ptr<const Surface> b, float w)
      : a_(std::move(a)), b_(std::move(b)), w_(w) {}
  SurfacePoint evaluate(float u, float v) const override;
  glm::vec3 position(float u, float v) const override;
  void evaluateGrid(const Lattice& l, SurfacePoint* out) const override;
  void positionGrid(const Lattice& l, glm::vec3* out) const override;
  // Every mix lies in the box of both.
  Bound bound() const override;
  // Texture coordinates and primitive variables are the first time's.
  glm::vec2 st(float u, float v) const override { return a_->st(u, v); }
  void interpolate(const PrimVar& var, float u, float v, float* out) const override {
    a_->interpolate(var, u, v, out);
  }
  bool straightIsolines() const override {
    return a_->straightIsolines() && b_->straightIsolines();
  }
  int minimumSegments() const override;
  bool parameterRange(float r[4]) const override { return a_->parameterRange(r); }
  const Surface& first() const { return *a_; }  // the surface at the earlier time
  // A deforming set of particles draws the first time's (its order is both times').
  const ParticleSet* particles() const override { return a_->particles(); }

 private:
  std::shared_ptr<const Surface> a_, b_;
  float w_;
};

}  // namespace slvk::geom
