// NuPatch against independent oracles: uniform knots give the uniform B-spline patch and
// clamped ones the Bezier patch of the same points; a rational quadratic arc swept
// along a line is a quarter cylinder to float precision, with derivatives that match
// differences; rendered, umin..umax clips the surface, s and t are the knot parameters
// and vertex colours follow the basis.
#include "geom/nurbs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_util.h"

namespace {

using slvk::geom::nurbsPieces;

float height(int i, int j) {
  return 0.4f * std::sin(1.3f * i + 0.2f) * std::cos(0.9f * j) + 0.1f * i;
}

// Checks every drawn span of a cubic NuPatch of 4 + extra points per side against the
// bicubic patch of `basis` over the same 16 points, at 5x5 points.
double worstAgainst(const std::vector<float>& knots, int n, const slvk::geom::BasisMatrix& basis) {
  std::vector<glm::vec4> pts;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) pts.emplace_back(float(i), float(j), height(i, j), 1.f);
  std::string error;
  auto pieces = nurbsPieces(n, 4, knots, knots[3], knots[static_cast<size_t>(n)], n, 4, knots,
                            knots[3], knots[static_cast<size_t>(n)], pts, error);
  EXPECT_EQ(error, "");
  double worst = 0;
  int drawn = 0;
  for (const auto& p : pieces) {
    if (!p.surface) continue;
    ++drawn;
    std::array<glm::vec3, 16> cp;
    for (size_t k = 0; k < 16; ++k) cp[k] = glm::vec3(pts[static_cast<size_t>(p.controls[k])]);
    slvk::geom::BicubicPatch patch(cp, basis, basis);
    for (int y = 0; y <= 4; ++y)
      for (int x = 0; x <= 4; ++x) {
        auto a = p.surface->evaluate(x / 4.f, y / 4.f);
        auto b = patch.evaluate(x / 4.f, y / 4.f);
        worst =
            std::max({worst, double(glm::length(a.P - b.P)), double(glm::length(a.dPdu - b.dPdu)),
                      double(glm::length(a.dPdv - b.dPdv))});
      }
  }
  EXPECT_EQ(drawn, (n - 3) * (n - 3));
  return worst;
}

TEST(Nurbs, UniformKnotsAreTheUniformBSplineAndClampedOnesTheBezier) {
  EXPECT_LT(worstAgainst({0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, 6, slvk::geom::bsplineBasis()), 2e-5);
  EXPECT_LT(worstAgainst({0, 0, 0, 0, 1, 1, 1, 1}, 4, slvk::geom::bezierBasis()), 2e-5);
}

TEST(Nurbs, ARationalArcSweptIsAQuarterCylinder) {
  // u: the quadratic rational quarter circle (1,0) (1,1) (0,1), middle weight 1/sqrt(2),
  // as homogeneous points; v: a line from z = 0 to 2.
  float w = std::sqrt(0.5f);
  std::vector<glm::vec4> pts;
  for (float z : {0.f, 2.f}) {
    pts.emplace_back(1, 0, z, 1);
    pts.emplace_back(w, w, z * w, w);
    pts.emplace_back(0, 1, z, 1);
  }
  std::string error;
  // Knots of span 2 in u (derivatives must carry the span's length).
  auto pieces = nurbsPieces(3, 3, {0, 0, 0, 2, 2, 2}, 0, 2, 2, 2, {0, 0, 1, 1}, 0, 1, pts, error);
  ASSERT_EQ(error, "");
  ASSERT_EQ(pieces.size(), 1u);
  const auto& s = *pieces[0].surface;
  double radius = 0, derivative = 0;
  for (int y = 0; y <= 8; ++y)
    for (int x = 0; x <= 8; ++x) {
      float u = x / 8.f, v = y / 8.f;
      auto p = s.evaluate(u, v);
      radius = std::max(radius, std::abs(double(glm::length(glm::vec2(p.P))) - 1));
      EXPECT_NEAR(p.P.z, 2 * v, 1e-5);
      const float h = 1e-3f;
      float ua = std::max(0.f, u - h), ub = std::min(1.f, u + h);
      glm::vec3 du = (s.position(ub, v) - s.position(ua, v)) / (ub - ua);
      derivative = std::max(derivative, double(glm::length(du - p.dPdu)));
    }
  EXPECT_LT(radius, 2e-6);
  EXPECT_LT(derivative, 2e-3);
  // Bad knots are named.
  auto bad = nurbsPieces(3, 3, {0, 0, 1, 0.5f, 1, 1}, 0, 1, 2, 2, {0, 0, 1, 1}, 0, 1, pts, error);
  EXPECT_TRUE(bad.empty());
  EXPECT_NE(error.find("uknot decreases at knot 3"), std::string::npos) << error;
}

// With tests/shaders searched (st_probe).
slvk::test::RibFrame render(const std::string& body) {
  return slvk::test::renderOrtho64(
      body, "Option \"searchpath\" \"shader\" [\"" SLVK_SOURCE_DIR "/tests/shaders\"]\n");
}
const float* pixel(const slvk::test::RibFrame& f, float x, float y) {
  return slvk::test::orthoPixel(f, x, y);
}

TEST(Nurbs, ClippedByTheParameterRangeWithKnotTextureCoordinates) {
  // A bilinear square over [-1, 1]^2 with knots 0..2 in u and v: s and t run 0 to 2
  // across it; umin 0.5, umax 1.5 keep its middle half in x.
  const std::string square =
      "NuPatch 2 2 [0 0 2 2] %U 2 2 [0 0 2 2] 0 2 \"P\" [-1 -1 0 1 -1 0 -1 1 0 1 1 0]";
  auto with = [&](const std::string& u) {
    std::string s = square;
    s.replace(s.find("%U"), 2, u);
    return s;
  };
  auto whole = render("Surface \"st_probe\"\n" + with("0 2"));
  EXPECT_EQ(whole.allMessages(), "");
  EXPECT_NEAR(whole.coverage(), 4 * 256, 4);
  for (float x : {-0.7f, 0.1f, 0.8f})
    for (float y : {-0.6f, 0.3f}) {
      const float* c = pixel(whole, x, y);
      int px = static_cast<int>((x + 2) * 16), py = static_cast<int>((2 - y) * 16);
      double cx = (px + 0.5) / 16 - 2, cy = 2 - (py + 0.5) / 16;
      EXPECT_NEAR(c[0], cx + 1, 0.04) << x << "," << y;  // s = u from 0 to 2
      EXPECT_NEAR(c[1], cy + 1, 0.04) << x << "," << y;
    }
  auto half = render("Surface \"constant\"\n" + with("0.5 1.5"));
  EXPECT_NEAR(half.coverage(), 2 * 256, 4);
  EXPECT_EQ(pixel(half, -0.8f, 0)[3], 0);
  EXPECT_EQ(pixel(half, 0, 0)[3], 1);
  // Vertex colours on a cubic Bezier NuPatch follow its basis: red along u is the
  // control values' Bernstein blend, 0 0 1 1 -> 3u^2 - 2u^3 at u.
  std::string P = "\"P\" [", cs = "\"vertex color Cs\" [";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      P += std::to_string(-1 + 2 * i / 3.0) + " " + std::to_string(-1 + 2 * j / 3.0) + " 0 ";
      cs += std::string(i >= 2 ? "1" : "0") + " 0 0 ";
    }
  auto colours = render(
      "Surface \"constant\"\nShadingInterpolation \"smooth\"\n"
      "NuPatch 4 4 [0 0 0 0 1 1 1 1] 0 1 4 4 [0 0 0 0 1 1 1 1] 0 1 " +
      P + "] " + cs + "]");
  for (float x : {-0.6f, 0.f, 0.5f}) {
    int px = static_cast<int>((x + 2) * 16);
    double u = ((px + 0.5) / 16 - 2 + 1) / 2;
    EXPECT_NEAR(pixel(colours, x, 0)[0], 3 * u * u - 2 * u * u * u, 5e-3) << x;
  }
  // (TrimCurve: trim_test.cpp.)
}

TEST(Nurbs, AQuadraticRationalCircleCoversTheDiscsArea) {
  // u: the full circle of radius 1.5 as four rational quadratic arcs (9 points, corners
  // of weight 1/sqrt(2), knots doubled at each quarter); v: a line from the centre to
  // the rim. Rendered, it covers pi r^2 within 1%.
  const float w = std::sqrt(0.5f), r = 1.5f;
  const float ring[9][3] = {{1, 0, 1},   {1, 1, w},  {0, 1, 1},  {-1, 1, w}, {-1, 0, 1},
                            {-1, -1, w}, {0, -1, 1}, {1, -1, w}, {1, 0, 1}};
  std::string pw;
  for (int v = 0; v < 2; ++v)
    for (const auto& c : ring) {
      float k = v == 0 ? 0.f : r;  // the centre row, then the rim
      pw += std::to_string(c[0] * k * c[2]) + " " + std::to_string(c[1] * k * c[2]) + " 0 " +
            std::to_string(c[2]) + " ";
    }
  auto f = render(
      "Surface \"constant\"\nNuPatch 9 3 [0 0 0 0.25 0.25 0.5 0.5 0.75 0.75 1 1 1] 0 1 "
      "2 2 [0 0 1 1] 0 1 \"Pw\" [" +
      pw + "]\n");
  EXPECT_EQ(f.allMessages(), "");
  const double disc = 3.14159265358979 * r * r * 256;  // 16 pixels a unit
  EXPECT_NEAR(f.coverage(), disc, 0.01 * disc);
}

}  // namespace
