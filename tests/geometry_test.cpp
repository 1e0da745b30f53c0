// Bicubic patches in every basis against closed-form curves written out here, not
// through the basis matrices: Bernstein polynomials, uniform B-spline weights, and
// the interpolation properties of Catmull-Rom, Hermite and power bases.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "geom/surface.h"

namespace {

using slvk::geom::BasisMatrix;
using slvk::geom::BicubicPatch;

// A tensor patch: control point (i, j) = (a[i] one[j], one[i] b[j], a[i] b[j]), where
// `one` is the constant 1 in the basis, so x follows the u curve of a, y the v curve
// of b, and z their product.
BicubicPatch tensor(const float a[4], const float b[4], const BasisMatrix& basis,
                    const float one[4]) {
  std::array<glm::vec3, 16> p;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) p[j * 4 + i] = glm::vec3(a[i] * one[j], one[i] * b[j], a[i] * b[j]);
  return BicubicPatch(p, basis, basis);
}
const float kOnes[4] = {1, 1, 1, 1};  // bases that sum to one
BicubicPatch tensor(const float a[4], const float b[4], const BasisMatrix& basis) {
  return tensor(a, b, basis, kOnes);
}

void expectCurve(const BicubicPatch& patch, const std::function<float(float)>& fx,
                 const std::function<float(float)>& fy) {
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i) {
      float u = i / 10.f, v = j / 10.f;
      glm::vec3 P = patch.evaluate(u, v).P;
      ASSERT_NEAR(P.x, fx(u), 1e-5f) << u << "," << v;
      ASSERT_NEAR(P.y, fy(v), 1e-5f) << u << "," << v;
      ASSERT_NEAR(P.z, fx(u) * fy(v), 1e-5f) << u << "," << v;
    }
}

TEST(Bicubic, BezierFollowsBernsteinPolynomials) {
  const float a[4] = {0.f, 2.f, -1.f, 3.f}, b[4] = {1.f, 0.f, 0.5f, 2.f};
  auto bern = [](const float c[4]) {
    return [c](float t) {
      float s = 1 - t;
      return s * s * s * c[0] + 3 * s * s * t * c[1] + 3 * s * t * t * c[2] + t * t * t * c[3];
    };
  };
  expectCurve(tensor(a, b, slvk::geom::bezierBasis()), bern(a), bern(b));
}

TEST(Bicubic, BSplineFollowsUniformBSplineWeights) {
  const float a[4] = {0.f, 2.f, -1.f, 3.f}, b[4] = {1.f, 0.f, 0.5f, 2.f};
  auto bspline = [](const float c[4]) {
    return [c](float t) {
      float s = 1 - t;
      return (s * s * s * c[0] + (3 * t * t * t - 6 * t * t + 4) * c[1] +
              (-3 * t * t * t + 3 * t * t + 3 * t + 1) * c[2] + t * t * t * c[3]) /
             6;
    };
  };
  expectCurve(tensor(a, b, slvk::geom::bsplineBasis()), bspline(a), bspline(b));
  // Linear precision: control points on a line give that line.
  const float line[4] = {-1.f, 0.f, 1.f, 2.f};
  expectCurve(
      tensor(line, line, slvk::geom::bsplineBasis()), [](float t) { return t; },
      [](float t) { return t; });
}

TEST(Bicubic, CatmullRomInterpolatesItsInnerPoints) {
  const float a[4] = {0.f, 2.f, -1.f, 3.f};
  BicubicPatch p = tensor(a, a, slvk::geom::catmullRomBasis());
  EXPECT_NEAR(p.evaluate(0, 0).P.x, a[1], 1e-6f);
  EXPECT_NEAR(p.evaluate(1, 1).P.x, a[2], 1e-6f);
  EXPECT_NEAR(p.evaluate(1, 0).P.z, a[2] * a[1], 1e-6f);
  // Tangents: half the difference of the neighbours.
  EXPECT_NEAR(p.evaluate(0, 0).dPdu.x, (a[2] - a[0]) / 2, 1e-5f);
  EXPECT_NEAR(p.evaluate(1, 0).dPdu.x, (a[3] - a[1]) / 2, 1e-5f);
  EXPECT_NEAR(p.evaluate(0, 1).dPdv.y, (a[3] - a[1]) / 2, 1e-5f);
}

TEST(Bicubic, HermiteTakesPointsAndTangents) {
  // Geometry (P0, T0, P1, T1).
  const float a[4] = {1.f, 4.f, 2.f, -3.f};
  const float one[4] = {1, 0, 1, 0};  // P0 = P1 = 1, no tangents
  BicubicPatch p = tensor(a, a, slvk::geom::hermiteBasis(), one);
  EXPECT_NEAR(p.evaluate(0, 0).P.x, 1.f, 1e-6f);
  EXPECT_NEAR(p.evaluate(1, 0).P.x, 2.f, 1e-6f);
  EXPECT_NEAR(p.evaluate(0, 0).dPdu.x, 4.f, 1e-5f);
  EXPECT_NEAR(p.evaluate(1, 0).dPdu.x, -3.f, 1e-5f);
  EXPECT_NEAR(p.evaluate(0, 1).dPdv.y, -3.f, 1e-5f);
  auto hermite = [&a](float t) {
    return (2 * t * t * t - 3 * t * t + 1) * a[0] + (t * t * t - 2 * t * t + t) * a[1] +
           (-2 * t * t * t + 3 * t * t) * a[2] + (t * t * t - t * t) * a[3];
  };
  expectCurve(p, hermite, hermite);
}

TEST(Bicubic, PowerBasisTakesPolynomialCoefficients) {
  // x(u) = 2u^3 - u^2 + 0.5u + 1.
  const float a[4] = {2.f, -1.f, 0.5f, 1.f};
  auto poly = [&a](float t) { return ((a[0] * t + a[1]) * t + a[2]) * t + a[3]; };
  const float one[4] = {0, 0, 0, 1};
  expectCurve(tensor(a, a, slvk::geom::powerBasis(), one), poly, poly);
}

}  // namespace
