#pragma once
// Parametric surfaces that the dicer samples. Every primitive presents (u, v) in
// [0,1]^2; evaluate() gives object-space P and its derivatives there. NURBS and
// subdivision surfaces will implement the same interface.
#include <array>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace slvk::geom {

struct SurfacePoint {
  glm::vec3 P;
  glm::vec3 dPdu;
  glm::vec3 dPdv;
};

struct Bound {
  glm::vec3 lo{1e30f};
  glm::vec3 hi{-1e30f};
  void add(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
};

class Surface {
 public:
  virtual ~Surface() = default;
  virtual SurfacePoint evaluate(float u, float v) const = 0;
  virtual Bound bound() const = 0;
  // Texture coordinates at (u, v); by default s = u, t = v.
  virtual glm::vec2 st(float u, float v) const { return {u, v}; }
  // A constant normal overrides dPdu x dPdv (planar polygons).
  virtual bool constantNormal(glm::vec3&) const { return false; }
};

// RenderMan quadric: a sphere with zmin, zmax and thetamax sweeps (degrees).
class Sphere : public Surface {
 public:
  Sphere(float radius, float zmin, float zmax, float thetamaxDeg);
  SurfacePoint evaluate(float u, float v) const override;
  Bound bound() const override;

 private:
  float r_, phiMin_, phiMax_, thetaMax_;
};

// Corners in RenderMan order: (u,v) = (0,0), (1,0), (0,1), (1,1).
class BilinearPatch : public Surface {
 public:
  explicit BilinearPatch(const std::array<glm::vec3, 4>& p) : p_(p) {}
  SurfacePoint evaluate(float u, float v) const override;
  Bound bound() const override;

 private:
  std::array<glm::vec3, 4> p_;
};

// A bicubic patch with basis matrices for u and v (RI convention: the basis's rows
// weight the control points; geometry vector G, P(u) = [u^3 u^2 u 1] B G).
using BasisMatrix = std::array<float, 16>;
const BasisMatrix& bezierBasis();
const BasisMatrix& bsplineBasis();
const BasisMatrix& catmullRomBasis();
const BasisMatrix& hermiteBasis();
const BasisMatrix& powerBasis();

class BicubicPatch : public Surface {
 public:
  // 16 control points, u varying fastest.
  BicubicPatch(const std::array<glm::vec3, 16>& p, const BasisMatrix& ubasis,
               const BasisMatrix& vbasis);
  SurfacePoint evaluate(float u, float v) const override;
  Bound bound() const override;

 private:
  std::array<glm::vec3, 16> p_;
  BasisMatrix ub_, vb_;
};

// A planar convex polygon cut into a fan; each triangle is a degenerate bilinear patch.
class PolygonTriangle : public Surface {
 public:
  PolygonTriangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 normal)
      : a_(a), b_(b), c_(c), n_(normal) {}
  SurfacePoint evaluate(float u, float v) const override;
  Bound bound() const override;
  bool constantNormal(glm::vec3& n) const override {
    n = n_;
    return true;
  }

 private:
  glm::vec3 a_, b_, c_, n_;
};

}  // namespace slvk::geom
