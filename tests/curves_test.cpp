// Curves against analytic coverage: under an orthographic camera a ribbon of width w
// and length l covers w * l of the screen, whatever its basis, taper or wrap.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_util.h"

namespace {

using Frame = slvk::test::RibFrame;

// 64x64 pixels over the screen window [-1, 1]^2: 1024 pixels per square unit.
constexpr double kPixelsPerArea = 32.0 * 32.0;

Frame render(const std::string& geometry) {
  return slvk::test::renderRib(
      "Format 64 64 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\n"
      "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nShadingRate 0.5\nWorldBegin\n"
      "Translate 0 0 5\nSurface \"constant\"\n" +
      geometry + "WorldEnd\n");
}

void expectArea(const std::string& geometry, double area, double tolerance = 0.02) {
  Frame f = render(geometry);
  EXPECT_TRUE(f.messages.empty()) << f.allMessages();
  EXPECT_NEAR(f.coverage() / kPixelsPerArea, area, area * tolerance) << geometry;
}

TEST(Curves, ALinearCurveOfConstantWidthCoversWidthTimesLength) {
  expectArea(
      "Curves \"linear\" [2] \"nonperiodic\" \"P\" [-0.6 0 0  0.6 0 0] "
      "\"constantwidth\" [0.1]\n",
      0.12);
  // Several curves of one call, one of them bent at a right angle (two legs of 0.5).
  expectArea(
      "Curves \"linear\" [2 3] \"nonperiodic\" \"P\" [-0.8 0.5 0  0.8 0.5 0  "
      "-0.5 -0.2 0  0 -0.2 0  0 -0.7 0] \"constantwidth\" [0.05]\n",
      0.05 * (1.6 + 1.0), 0.03);
}

TEST(Curves, CubicCurvesInEveryBasisCoverTheirLength) {
  // Collinear, evenly spaced controls: a straight segment for Bezier (the whole
  // polygon), B-spline (from the 2nd to the 3rd control) and Catmull-Rom (the same).
  expectArea(
      "Basis \"bezier\" 3 \"bezier\" 3\nCurves \"cubic\" [4] \"nonperiodic\" "
      "\"P\" [-0.6 0 0  -0.2 0 0  0.2 0 0  0.6 0 0] \"constantwidth\" [0.1]\n",
      0.12);
  expectArea(
      "Basis \"b-spline\" 1 \"b-spline\" 1\nCurves \"cubic\" [4] \"nonperiodic\" "
      "\"P\" [-1.2 0 0  -0.4 0 0  0.4 0 0  1.2 0 0] \"constantwidth\" [0.1]\n",
      0.08);
  expectArea(
      "Basis \"catmull-rom\" 1 \"catmull-rom\" 1\nCurves \"cubic\" [5] "
      "\"nonperiodic\" \"P\" [-1.2 0 0  -0.6 0 0  0 0 0  0.6 0 0  1.2 0 0] "
      "\"constantwidth\" [0.1]\n",
      0.12);
}

TEST(Curves, AVaryingWidthTapers) {
  // Width 0.2 to 0 along a unit line: a triangle of area 0.1.
  expectArea(
      "Curves \"linear\" [2] \"nonperiodic\" \"P\" [-0.5 0 0  0.5 0 0] "
      "\"width\" [0.2 0]\n",
      0.1, 0.03);
}

TEST(Curves, APeriodicCurveCloses) {
  // A square loop of side 1: four legs, each width 0.04 (corners overlap by w^2).
  expectArea(
      "Curves \"linear\" [4] \"periodic\" \"P\" [-0.5 -0.5 0  0.5 -0.5 0  "
      "0.5 0.5 0  -0.5 0.5 0] \"constantwidth\" [0.04]\n",
      4 * 0.04, 0.04);
}

TEST(Curves, NormalsOrientRibbons) {
  // Across N = -z (towards the eye) the ribbon faces the camera; across N = y it is
  // seen edge on and covers nothing.
  std::string line =
      "Curves \"linear\" [2] \"nonperiodic\" \"P\" [-0.5 0 0  0.5 0 0] "
      "\"constantwidth\" [0.2] \"N\" ";
  expectArea(line + "[0 0 -1  0 0 -1]\n", 0.2);
  Frame edgeOn = render(line + "[0 1 0  0 1 0]\n");
  EXPECT_LT(edgeOn.coverage() / kPixelsPerArea, 0.01);
}

TEST(Curves, VertexColorsFollowTheBasis) {
  // A Bezier curve's vertex colour at its ends is its end controls' (red, blue).
  Frame f = render(
      "Basis \"bezier\" 3 \"bezier\" 3\nCurves \"cubic\" [4] \"nonperiodic\" "
      "\"P\" [-0.9 0 0  -0.3 0 0  0.3 0 0  0.9 0 0] \"constantwidth\" [0.2] "
      "\"vertex color Cs\" [1 0 0  0 1 0  0 1 0  0 0 1]\n");
  auto pixel = [&](int x, int y) { return &f.image.rgba[static_cast<size_t>(y * 64 + x) * 4]; };
  const float* left = pixel(4, 32);
  const float* right = pixel(59, 32);
  EXPECT_GT(left[0], 0.8f);
  EXPECT_LT(left[2], 0.1f);
  EXPECT_GT(right[2], 0.8f);
  EXPECT_LT(right[0], 0.1f);
}

TEST(Curves, BadCountsAreWarnedAbout) {
  Frame f = render("Curves \"linear\" [3] \"nonperiodic\" \"P\" [0 0 0  1 0 0]\n");
  EXPECT_NE(f.allMessages().find("Curves needs 3 points"), std::string::npos) << f.allMessages();
  Frame g = render(
      "Basis \"bezier\" 3 \"bezier\" 3\nCurves \"cubic\" [5] \"nonperiodic\" "
      "\"P\" [0 0 0  1 0 0  2 0 0  3 0 0  4 0 0]\n");
  EXPECT_NE(g.allMessages().find("does not fit the basis step"), std::string::npos)
      << g.allMessages();
  Frame h = render("Curves \"quadratic\" [2] \"nonperiodic\" \"P\" [0 0 0  1 0 0]\n");
  EXPECT_NE(h.allMessages().find("unknown type"), std::string::npos) << h.allMessages();
}

}  // namespace

namespace {

// Points are discs of their width facing the eye: a point of diameter d covers pi d^2 / 4.
TEST(Points, EachPointIsADiscOfItsWidth) {
  const double pi = 3.14159265358979;
  expectArea("Points \"P\" [0 0 0] \"constantwidth\" [1]\n", pi / 4, 0.01);
  // Per-point widths, one call; default width 1 for a point without any.
  expectArea("Points \"P\" [-0.5 0.5 0  0.5 0.5 0  0 -0.4 0] \"width\" [0.3 0.4 0.5]\n",
             pi / 4 * (0.09 + 0.16 + 0.25), 0.02);
  expectArea("Points \"P\" [0 0 0]\n", pi / 4, 0.01);
  // A point a few pixels across is diced no coarser than an octagon (90% of the disc).
  expectArea("Points \"P\" [0 0 0] \"constantwidth\" [0.15]\n", pi / 4 * 0.0225, 0.11);
}

// A lattice of n x n points of diameter w, 0.09 apart (so none overlap), as RIB.
std::string pointLattice(int n, float w) {
  std::string p = "Points \"P\" [";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      p += " " + std::to_string(0.09 * (i - (n - 1) / 2.0)) + " " +
           std::to_string(0.09 * (j - (n - 1) / 2.0)) + " 0";
  return p + "] \"constantwidth\" [" + std::to_string(w) + "]\n";
}

TEST(Points, EachParticleIsShadedOnceAndDrawnAsADisc) {
  // 400 points: 400 shaded points (not a diced disc of a dozen each), a few grids of
  // nearby ones for all of them, and their discs' exact area.
  const double area = 400 * 3.14159265358979 / 4 * 0.06 * 0.06;
  Frame f = render(pointLattice(20, 0.06f));
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  EXPECT_EQ(f.stats.points, 400);
  EXPECT_EQ(f.stats.byKind["Points"].primitives, 1);
  EXPECT_LE(f.stats.byKind["Points"].grids, 4);
  EXPECT_NEAR(f.coverage() / kPixelsPerArea, area, 0.02 * area);
  // Half transparent (fragments) covers half of it.
  Frame glass = render("Opacity [0.5 0.5 0.5]\n" + pointLattice(20, 0.06f));
  EXPECT_NEAR(glass.coverage() / kPixelsPerArea, 0.5 * area, 0.01 * area);
}

TEST(Points, ParticlesBlurThroughTheLens) {
  // Under depth of field the particles stay particles (a point shaded each) and each
  // sample sees its disc where its lens point puts it: out of focus (a circle of
  // confusion of about a pixel's radius), the discs spread over more pixels and keep
  // their total coverage. 25 discs of 1.8 pixels, 7 pixels apart.
  std::string points = "Points \"P\" [";
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i)
      points += " " + std::to_string(0.4 * (i - 2)) + " " + std::to_string(0.4 * (j - 2)) + " 0";
  points += "] \"constantwidth\" [0.1]\n";
  auto frame = [&](const std::string& lens) {
    return slvk::test::renderRib("Format 64 64 1\nProjection \"perspective\" \"fov\" [40]\n" +
                                 lens +
                                 "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nWorldBegin\n"
                                 "Translate 0 0 5\nSurface \"constant\"\n" +
                                 points + "WorldEnd\n");
  };
  Frame sharp = frame(""), blurred = frame("DepthOfField 2.8 0.5 3\n");
  ASSERT_TRUE(blurred.messages.empty()) << blurred.allMessages();
  EXPECT_EQ(blurred.stats.points, 25);
  // 25 discs of radius 0.05 at depth 5, 32 / tan(20 deg) / 5 pixels a unit (sampled
  // with 16 jittered samples a pixel, so a few percent of noise).
  double r = 0.05 * 32 / std::tan(20 * 3.14159265358979 / 180) / 5;
  double area = 25 * 3.14159265358979 * r * r;
  EXPECT_NEAR(sharp.coverage(), area, 0.04 * area);
  EXPECT_NEAR(blurred.coverage(), area, 0.04 * area);
  auto partial = [](const Frame& f) {
    int n = 0;
    for (size_t i = 3; i < f.image.rgba.size(); i += 4)
      n += f.image.rgba[i] > 0.02f && f.image.rgba[i] < 0.98f;
    return n;
  };
  EXPECT_GT(partial(blurred), 2 * partial(sharp));
}

TEST(Points, MovingParticlesSweepAlongTheirMotion) {
  // A moving placement: each particle is still shaded once, and its disc follows the
  // shutter in the hider, keeping its area.
  const double area = 400 * 3.14159265358979 / 4 * 0.06 * 0.06;
  const std::string head =
      "Format 64 64 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\nShutter 0 1\n"
      "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nShadingRate 0.5\nWorldBegin\n"
      "Translate 0 0 5\nSurface \"constant\"\n";
  Frame f = slvk::test::renderRib(head +
                                  "MotionBegin [0 1]\nTranslate -0.05 0 0\n"
                                  "Translate 0.05 0 0\nMotionEnd\n" +
                                  pointLattice(20, 0.06f) + "WorldEnd\n");
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  EXPECT_EQ(f.stats.points, 400);
  EXPECT_NEAR(f.coverage() / kPixelsPerArea, area, 0.04 * area);
  // One disc of radius 0.1 going from x = -0.5 to 0.5: a point of its path is covered
  // for 2r / L = 0.2 of the shutter, and nothing lies past the ends' discs.
  Frame one = slvk::test::renderRib(head +
                                    "MotionBegin [0 1]\nTranslate -0.5 0 0\n"
                                    "Translate 0.5 0 0\nMotionEnd\n"
                                    "Points \"P\" [0 0 0] \"constantwidth\" [0.2]\nWorldEnd\n");
  ASSERT_TRUE(one.messages.empty()) << one.allMessages();
  EXPECT_NEAR(one.coverage() / kPixelsPerArea, 3.14159265 * 0.01, 0.05 * 3.14159265 * 0.01);
  double middle = 0;
  for (int x = 24; x < 40; ++x)  // pixel centres from x = -0.23 to 0.23, on the path
    middle += (one.image.rgba[(31 * 64 + x) * 4 + 3] + one.image.rgba[(32 * 64 + x) * 4 + 3]) / 32;
  EXPECT_NEAR(middle, 0.2, 0.02);
  for (int y = 0; y < 64; ++y)
    for (int x : {0, 1, 2, 61, 62, 63}) EXPECT_EQ(one.image.rgba[(y * 64 + x) * 4 + 3], 0.f);
  // Points that deform (a motion block around Points) are particles too: the same disc
  // from the same start to the same end. Given at times 0 and 2 with the shutter open
  // from 0 to 1, it is seen from -0.5 to 0 (their blend at the close).
  for (const char* times : {"[0 1]", "[0 2]"}) {
    Frame deformed = slvk::test::renderRib(
        head + "MotionBegin " + times +
        "\nPoints \"P\" [-0.5 0 0] \"constantwidth\" [0.2]\n"
        "Points \"P\" [0.5 0 0] \"constantwidth\" [0.2]\nMotionEnd\nWorldEnd\n");
    ASSERT_TRUE(deformed.messages.empty()) << deformed.allMessages();
    EXPECT_EQ(deformed.stats.points, 1);
    EXPECT_NEAR(deformed.coverage() / kPixelsPerArea, 3.14159265 * 0.01, 0.05 * 3.14159265 * 0.01);
    bool half = std::string(times) == "[0 2]";
    double right = 0;  // beyond x = 0.15: reached only when the disc goes past 0
    for (int y = 0; y < 64; ++y)
      for (int x = 37; x < 64; ++x) right += deformed.image.rgba[(y * 64 + x) * 4 + 3];
    if (half)
      EXPECT_EQ(right, 0.0);
    else
      EXPECT_GT(right / kPixelsPerArea, 0.3 * 3.14159265 * 0.01);
  }
  // Times that give different numbers of points do not match: drawn at the first time.
  Frame odd = slvk::test::renderRib(
      head +
      "MotionBegin [0 1]\nPoints \"P\" [-0.5 0 0] \"constantwidth\" [0.2]\n"
      "Points \"P\" [0.5 0 0  0.6 0 0] \"constantwidth\" [0.2]\nMotionEnd\nWorldEnd\n");
  EXPECT_NE(odd.allMessages().find("differ in shape"), std::string::npos) << odd.allMessages();
}

TEST(Points, ADiscFacesTheEyeFromAnyTransform) {
  // Seen edge-on the plane of its points is a line, but each disc still faces the eye.
  expectArea("Rotate 89 0 1 0\nPoints \"P\" [0 0 0  0 0.5 0] \"constantwidth\" [0.5]\n",
             2 * 3.14159265358979 / 4 * 0.25, 0.02);
}

TEST(Points, VariablesArePerPoint) {
  Frame f = render(
      "Points \"P\" [-0.5 0 0  0.5 0 0] \"constantwidth\" [0.4] "
      "\"Cs\" [1 0 0  0 0 1]\n");
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  // Pixel centres at x = -0.5 and 0.5 (columns 16 and 48), row 32.
  const float* left = &f.image.rgba[(32 * 64 + 16) * 4];
  const float* right = &f.image.rgba[(32 * 64 + 48) * 4];
  EXPECT_NEAR(left[0], 1.f, 1e-4f);
  EXPECT_NEAR(left[2], 0.f, 1e-4f);
  EXPECT_NEAR(right[0], 0.f, 1e-4f);
  EXPECT_NEAR(right[2], 1.f, 1e-4f);
  Frame bad = render("Points \"P\" [0 0 0  1 1 1] \"width\" [0.1]\n");
  EXPECT_NE(bad.allMessages().find("Points"), std::string::npos) << bad.allMessages();
}

}  // namespace
