#pragma once
// RenderMan's Points as particles: each is shaded once, at its centre, and the hider
// draws it as a disc of its width facing the eye (hide.comp), rather than dicing a
// surface per point. A set keeps its particles in an order that puts nearby ones
// together, so that a grid (a run of them) is small on the screen.
#include <cstdint>
#include <vector>

#include "geom/curves.h"
#include "geom/dicer.h"

namespace slvk::geom {

class ParticleSet : public Surface {
 public:
  // Centres and diameters in object space, in the order given (every width > 0). The
  // set's order is its own, or `order` (another set's of as many particles: the times of
  // deforming points must match particle for particle).
  ParticleSet(const std::vector<glm::vec3>& centres, const std::vector<float>& widths,
              const Facing& facing, const std::vector<uint32_t>* order = nullptr);
  size_t size() const { return centre_.size(); }
  // order()[i]: the given index of the set's particle i.
  const std::vector<uint32_t>& order() const { return order_; }
  // Its grids: runs of at most `maxPoints` particles (nu of them, nv 1, u0 the first's
  // index in the set).
  void grids(int maxPoints, std::vector<GridSpec>& out) const;
  float maxRadius() const { return maxRadius_; }
  const ParticleSet* particles() const override { return this; }

  // Particle i = round(u): P its centre, dPdu and dPdv its disc's axes (diameter long,
  // across the direction to the eye), so dPdu x dPdv faces the eye.
  SurfacePoint evaluate(float u, float v) const override;
  glm::vec3 position(float u, float) const override { return centre_[index(u)]; }
  Bound bound() const override;
  // A variable holds a value per particle (in the set's order), or one for all.
  void interpolate(const PrimVar& var, float u, float v, float* out) const override;

 private:
  size_t index(float u) const;

  std::vector<glm::vec3> centre_;
  std::vector<float> radius_;
  std::vector<uint32_t> order_;
  Facing facing_;
  float maxRadius_ = 0;
  Bound bound_;
};

// The particles a surface draws: itself, or the first of the two sets a deforming one
// blends between (MotionBlend); null for other surfaces.
inline const ParticleSet* particlesOf(const Surface& s) { return s.particles(); }

}  // namespace slvk::geom
