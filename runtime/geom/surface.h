#pragma once
// Parametric surfaces that the dicer samples. Every primitive presents (u, v) in
// [0,1]^2; evaluate() gives object-space P and its derivatives there. NURBS and
// subdivision surfaces will implement the same interface.
#include <array>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

namespace slvk::geom {

class ParticleSet;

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

// A primitive variable on one surface: its values at the four parametric corners
// (u,v) = (0,0), (1,0), (0,1), (1,1), interpolated bilinearly, or 16 control values
// interpolated like P by a bicubic patch ("vertex" variables).
struct PrimVar {
  std::string name;  // "Cs", "Os", "s", "t", "N", or a user variable
  int comps = 1;
  std::vector<float> values;
  char space = 0;  // 'p' point, 'v' vector, 'n' normal: transformed to camera space
};
using PrimVars = std::vector<PrimVar>;

// The points of a grid: nu x nv at (u0 + i du, v0 + j dv), u varying fastest.
struct Lattice {
  float u0, du;
  int nu;
  float v0, dv;
  int nv;
};

class Surface {
 public:
  virtual ~Surface() = default;
  // evaluate() and position() over a lattice, into nu * nv entries. Surfaces whose
  // points share work along rows and columns (patches: their basis weights) override
  // them; a point's value must not depend on the lattice it is in (grids share edges).
  virtual void evaluateGrid(const Lattice& l, SurfacePoint* out) const;
  virtual void positionGrid(const Lattice& l, glm::vec3* out) const;
  // The value of `var` at (u, v) into out[0 .. comps).
  virtual void interpolate(const PrimVar& var, float u, float v, float* out) const;
  virtual SurfacePoint evaluate(float u, float v) const = 0;
  // P alone (for bounds), cheaper than evaluate() where derivatives cost extra.
  virtual glm::vec3 position(float u, float v) const { return evaluate(u, v).P; }
  virtual Bound bound() const = 0;
  // Texture coordinates at (u, v); by default s = u, t = v.
  virtual glm::vec2 st(float u, float v) const { return {u, v}; }
  // A constant normal overrides dPdu x dPdv (planar polygons).
  virtual bool constantNormal(glm::vec3&) const { return false; }
  // Whether every u and every v line is a straight segment (bilinear surfaces).
  virtual bool straightIsolines() const { return false; }
  // The fewest segments a grid of it has along u and along v (a disc needs two).
  virtual int minimumSegments() const { return 1; }
  // Where (u, v) in [0,1]^2 lies in the primitive's own parameters (a NURBS span's
  // knot interval: u0 u1 v0 v1), which trim curves are given in; false for the others.
  virtual bool parameterRange(float[4]) const { return false; }
  // The particles it draws (particles.h's particlesOf): a virtual call, where the
  // dynamic_casts it replaces cost the dicing of a mesh's tiny grids 3%.
  virtual const ParticleSet* particles() const { return nullptr; }
};

// RenderMan quadric: a sphere with zmin, zmax and thetamax sweeps (degrees).
class Sphere : public Surface {
 public:
  Sphere(float radius, float zmin, float zmax, float thetamaxDeg);
  SurfacePoint evaluate(float u, float v) const override;
  void evaluateGrid(const Lattice& l, SurfacePoint* out) const override;
  void positionGrid(const Lattice& l, glm::vec3* out) const override;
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
  bool straightIsolines() const override { return true; }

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
// A basis by its RIB name ("bezier", "b-spline", ...), or null.
const BasisMatrix* basisByName(const std::string& name);
// Weights w[i] of control point i at parameter t: [t^3 t^2 t 1] B, and their derivative.
void basisWeights(const BasisMatrix& b, float t, float w[4], float dw[4]);

class BicubicPatch : public Surface {
 public:
  // 16 control points, u varying fastest.
  BicubicPatch(const std::array<glm::vec3, 16>& p, const BasisMatrix& ubasis,
               const BasisMatrix& vbasis);
  SurfacePoint evaluate(float u, float v) const override;
  glm::vec3 position(float u, float v) const override;
  void evaluateGrid(const Lattice& l, SurfacePoint* out) const override;
  void positionGrid(const Lattice& l, glm::vec3* out) const override;
  Bound bound() const override;
  void interpolate(const PrimVar& var, float u, float v, float* out) const override;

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
  bool straightIsolines() const override { return true; }

 private:
  glm::vec3 a_, b_, c_, n_;
};

}  // namespace slvk::geom

namespace slvk::geom {

// A surface given by its position alone: derivatives by central differences (one-sided
// on the parameter edges), the bound from dense samples, padded.
class PositionSurface : public Surface {
 public:
  SurfacePoint evaluate(float u, float v) const override;
  Bound bound() const override;
  glm::vec3 position(float u, float v) const override = 0;
};

// The other RenderMan quadrics (RI spec 3.2, 5.2), angles in degrees.
class Cylinder : public PositionSurface {
 public:
  Cylinder(float radius, float zmin, float zmax, float thetamax)
      : r_(radius), z0_(zmin), z1_(zmax), tmax_(glm::radians(thetamax)) {}

 protected:
  glm::vec3 position(float u, float v) const override;

 private:
  float r_, z0_, z1_, tmax_;
};

class Cone : public PositionSurface {
 public:
  Cone(float height, float radius, float thetamax)
      : h_(height), r_(radius), tmax_(glm::radians(thetamax)) {}

 protected:
  glm::vec3 position(float u, float v) const override;

 private:
  float h_, r_, tmax_;
};

class Disk : public PositionSurface {
 public:
  Disk(float height, float radius, float thetamax)
      : h_(height), r_(radius), tmax_(glm::radians(thetamax)) {}

 protected:
  glm::vec3 position(float u, float v) const override;

 private:
  float h_, r_, tmax_;
};

class Paraboloid : public PositionSurface {
 public:
  Paraboloid(float rmax, float zmin, float zmax, float thetamax)
      : r_(rmax), z0_(zmin), z1_(zmax), tmax_(glm::radians(thetamax)) {}

 protected:
  glm::vec3 position(float u, float v) const override;

 private:
  float r_, z0_, z1_, tmax_;
};

class Hyperboloid : public PositionSurface {
 public:
  Hyperboloid(glm::vec3 p1, glm::vec3 p2, float thetamax)
      : p1_(p1), p2_(p2), tmax_(glm::radians(thetamax)) {}

 protected:
  glm::vec3 position(float u, float v) const override;

 private:
  glm::vec3 p1_, p2_;
  float tmax_;
};

class Torus : public PositionSurface {
 public:
  Torus(float major, float minor, float phimin, float phimax, float thetamax)
      : R_(major),
        r_(minor),
        p0_(glm::radians(phimin)),
        p1_(glm::radians(phimax)),
        tmax_(glm::radians(thetamax)) {}

 protected:
  glm::vec3 position(float u, float v) const override;

 private:
  float R_, r_, p0_, p1_, tmax_;
};

}  // namespace slvk::geom
