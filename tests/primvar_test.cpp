// Primitive variables interpolated onto the grids: per-vertex colours, texture
// coordinates, normals and user variables read by shader parameters (varying ones per
// point, uniform ones per primitive), each against its bilinear interpolation.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace {

using Frame = slvk::test::RibFrame;

// The body inside a world of 32x32 orthographic pixels, with tests/shaders searched.
Frame render(const std::string& body, const std::string& display = "") {
  return slvk::test::renderRib("Option \"searchpath\" \"shader\" [\"" +
                               std::string(SLVK_SOURCE_DIR) +
                               "/tests/shaders\"]\nFormat 32 32 1\nProjection \"orthographic\"\n"
                               "PixelSamples 4 4\nPixelFilter \"box\" 1 1\n" +
                               display + "WorldBegin\n" + body + "WorldEnd\n");
}

// Screen [-1, 1]^2; a square from -1.5 to 1.5 with corner values c00 c10 c01 c11 at
// (u, v) = (0,0) top left, (1,0) top right, (0,1), (1,1); the value at a pixel centre.
double bilinear(int px, int py, const double c[4]) {
  double x = 2.0 * (px + 0.5) / 32 - 1, y = 1 - 2.0 * (py + 0.5) / 32;
  double u = (x + 1.5) / 3, v = (1.5 - y) / 3;
  return (1 - v) * ((1 - u) * c[0] + u * c[1]) + v * ((1 - u) * c[2] + u * c[3]);
}

const char* kPatch = "Patch \"bilinear\" \"P\" [-1.5 1.5 2  1.5 1.5 2  -1.5 -1.5 2  1.5 -1.5 2]";

// Pixel values are averages of 16 jittered samples of a bilinear function: within a
// small fraction of its change over one pixel of the one at the centre.
constexpr double kTol = 0.02;

TEST(PrimVars, VaryingColoursInterpolateOverAPatch) {
  Frame f = render(std::string("Surface \"constant\"\n") + kPatch +
                   " \"Cs\" [1 0 0  0 1 0  0 0 1  1 1 1]\n");
  ASSERT_TRUE(f.messages.empty()) << f.messages[0];
  const double r[4] = {1, 0, 0, 1}, g[4] = {0, 1, 0, 1}, b[4] = {0, 0, 1, 1};
  for (int py = 0; py < 32; ++py)
    for (int px = 0; px < 32; ++px) {
      const float* c = &f.image.rgba[(static_cast<size_t>(py) * 32 + px) * 4];
      ASSERT_NEAR(c[0], bilinear(px, py, r), kTol) << px << "," << py;
      ASSERT_NEAR(c[1], bilinear(px, py, g), kTol) << px << "," << py;
      ASSERT_NEAR(c[2], bilinear(px, py, b), kTol) << px << "," << py;
    }
}

TEST(PrimVars, AMeshsFacesKeepTheirOwnVariables) {
  // A PointsPolygons of two quads, left and right of x = 0. Its faces share what shades
  // them unless a variable gives a face a value of its own: a uniform Ka per face
  // (matte under an ambient light of 1: Ci = Ka Cs) makes the left half 0.25 and the
  // right 1; vertex colours, red on the left edge and blue on the right, run across both.
  const std::string mesh =
      "PointsPolygons [4 4] [0 1 4 3  1 2 5 4] \"P\" [-2 2 2  0 2 2  2 2 2  -2 -2 2  0 -2 2  2 "
      "-2 2] ";
  Frame ka = render("LightSource \"ambientlight\" 1 \"intensity\" [1]\nSurface \"matte\"\n" + mesh +
                    "\"uniform float Ka\" [0.25 1]\n");
  ASSERT_TRUE(ka.messages.empty()) << ka.messages[0];
  EXPECT_NEAR(ka.image.rgba[(16 * 32 + 4) * 4], 0.25f, 1e-3f);
  EXPECT_NEAR(ka.image.rgba[(16 * 32 + 27) * 4], 1.f, 1e-3f);
  Frame cs = render("Surface \"constant\"\n" + mesh +
                    "\"Cs\" [1 0 0  0.5 0 0.5  0 0 1  1 0 0  0.5 0 0.5  0 0 1]\n");
  ASSERT_TRUE(cs.messages.empty()) << cs.messages[0];
  for (int px = 0; px < 32; ++px) {
    // Screen x of the pixel centre (the square spans the screen, x from -1 to 1): red
    // falls from 1 at x = -2 to 0 at x = 2.
    double x = 2.0 * (px + 0.5) / 32 - 1, red = (2 - x) / 4;
    const float* c = &cs.image.rgba[(16 * 32 + static_cast<size_t>(px)) * 4];
    ASSERT_NEAR(c[0], red, kTol) << px;
    ASSERT_NEAR(c[2], 1 - red, kTol) << px;
  }
}

TEST(PrimVars, PolygonVertexColoursAndOpacity) {
  // A quad polygon (vertices in order around it) and a triangle fan of a pentagon:
  // with the same colour at every vertex the result is that colour; Os per vertex
  // makes the polygon see-through where it is below one.
  Frame f = render(
      "Surface \"constant\"\nPolygon \"P\" [-2 2 2  2 2 2  2 -2 2  -2 -2 2] "
      "\"Cs\" [0.2 0.4 0.6  0.2 0.4 0.6  0.2 0.4 0.6  0.2 0.4 0.6] "
      "\"Os\" [0.5 0.5 0.5  0.5 0.5 0.5  0.5 0.5 0.5  0.5 0.5 0.5]\n");
  ASSERT_TRUE(f.messages.empty()) << f.messages[0];
  const float* c = &f.image.rgba[(16 * 32 + 16) * 4];
  EXPECT_NEAR(c[0], 0.1f, 1e-3f);
  EXPECT_NEAR(c[1], 0.2f, 1e-3f);
  EXPECT_NEAR(c[2], 0.3f, 1e-3f);
  EXPECT_NEAR(c[3], 0.5f, 1e-3f);
  Frame pent = render(
      "Surface \"constant\"\nPolygon \"P\" [0 2 2  2 0.5 2  1.2 -2 2  -1.2 -2 2  -2 0.5 2] "
      "\"varying color Cs\" [0 0 1  0 0 1  0 0 1  0 0 1  0 0 1]\n");
  ASSERT_TRUE(pent.messages.empty()) << pent.messages[0];
  const float* p = &pent.image.rgba[(16 * 32 + 16) * 4];
  EXPECT_NEAR(p[2], 1.f, 1e-3f);
  EXPECT_NEAR(p[0], 0.f, 1e-3f);
}

TEST(PrimVars, TextureCoordinatesAndNormals) {
  // st given per corner; N given per corner, tilted, and reported in camera space
  // (unit length).
  Frame f = render(std::string("Surface \"constant\"\n") + kPatch +
                       " \"st\" [2 10  4 10  2 20  4 20] \"N\" [0 0 -1  0 0 -1  1 0 -1  1 0 -1]\n",
                   "Display \"+s.tif\" \"file\" \"s\"\nDisplay \"+t.tif\" \"file\" \"t\"\n"
                   "Display \"+n.tif\" \"file\" \"N\"\n");
  ASSERT_TRUE(f.messages.empty()) << f.messages[0];
  const auto *s = f.image.aov("s"), *t = f.image.aov("t"), *n = f.image.aov("N");
  ASSERT_TRUE(s && t && n);
  const double sc[4] = {2, 4, 2, 4}, tc[4] = {10, 10, 20, 20}, nx[4] = {0, 0, 1, 1};
  for (int py = 2; py < 30; ++py)
    for (int px = 2; px < 30; ++px) {
      size_t i = static_cast<size_t>(py) * 32 + px;
      ASSERT_NEAR(s->data[i], bilinear(px, py, sc), 2 * kTol) << px << "," << py;
      ASSERT_NEAR(t->data[i], bilinear(px, py, tc), 10 * kTol) << px << "," << py;
      // The N output variable is unit length: (x, 0, -1) normalised.
      double x = bilinear(px, py, nx), len = std::sqrt(x * x + 1);
      ASSERT_NEAR(n->data[i * 3], x / len, kTol) << px << "," << py;
      ASSERT_NEAR(n->data[i * 3 + 2], -1 / len, kTol) << px << "," << py;
    }
}

TEST(PrimVars, UserVariablesFeedShaderParameters) {
  // "foo" and "tint" are varying parameters of primvar_probe: given per corner they
  // vary over the patch; "gain" is uniform: given as a constant it scales this
  // primitive only.
  Frame f = render(std::string("Surface \"primvar_probe\"\n") + kPatch +
                   " \"varying float foo\" [0 1 1 0] \"constant float gain\" [0.5]"
                   " \"varying color tint\" [1 1 1  1 1 1  1 0 0  1 0 0]\n");
  ASSERT_TRUE(f.messages.empty()) << f.messages[0];
  const double foo[4] = {0, 1, 1, 0}, tintG[4] = {1, 1, 0, 0};
  for (int py = 0; py < 32; ++py)
    for (int px = 0; px < 32; ++px) {
      const float* c = &f.image.rgba[(static_cast<size_t>(py) * 32 + px) * 4];
      ASSERT_NEAR(c[0], 0.5 * bilinear(px, py, foo), kTol) << px << "," << py;
      // foo * tint.g is not bilinear: check it against the product of both.
      double g = 0.5 * bilinear(px, py, foo) * bilinear(px, py, tintG);
      ASSERT_NEAR(c[1], g, kTol) << px << "," << py;
    }
  // Without the variables the defaults apply: foo 0.5, gain 1, tint 1.
  Frame d = render(std::string("Surface \"primvar_probe\"\n") + kPatch + "\n");
  EXPECT_NEAR(d.image.rgba[(16 * 32 + 16) * 4], 0.5f, 1e-3f);
}

TEST(PrimVars, WrongCountsAndUndeclaredNamesAreNamedAndIgnored) {
  Frame f = render(std::string("Surface \"constant\"\n") + kPatch +
                   " \"Cs\" [1 0 0  0 1 0] \"bogus\" [1]\n");
  ASSERT_EQ(f.messages.size(), 2u);
  EXPECT_NE(f.messages[0].find("\"bogus\" has no declaration"), std::string::npos) << f.messages[0];
  EXPECT_NE(f.messages[1].find("\"Cs\" needs 12 values, not 6"), std::string::npos)
      << f.messages[1];
  // The patch still renders, in the default colour.
  EXPECT_NEAR(f.image.rgba[(16 * 32 + 16) * 4], 1.f, 1e-3f);
}

}  // namespace

namespace {

TEST(PrimVars, ShaderOutputParametersAreOutputVariables) {
  // The patch's shader writes height = v; the disk in front of its right half has a
  // shader without that output: its pixels hold zero there.
  Frame f =
      render(std::string("Surface \"aov_probe\"\nColor [0.25 0.5 0.75]\n") + kPatch +
                 "\nAttributeBegin\nSurface \"constant\"\nTranslate 0.75 0 1\n"
                 "Disk 0 0.25 360\nAttributeEnd\n",
             "Display \"+h.tif\" \"file\" \"height\"\nDisplay \"+b.tif\" \"file\" \"base\"\n");
  ASSERT_TRUE(f.messages.empty()) << f.messages[0];
  const auto *h = f.image.aov("height"), *b = f.image.aov("base");
  ASSERT_TRUE(h && b);
  ASSERT_EQ(h->comps, 1);
  ASSERT_EQ(b->comps, 3);
  const double v[4] = {0, 0, 1, 1};
  for (int py = 1; py < 31; ++py)
    for (int px = 1; px < 16; ++px) {
      size_t i = static_cast<size_t>(py) * 32 + px;
      ASSERT_NEAR(h->data[i], bilinear(px, py, v), kTol) << px << "," << py;
      ASSERT_NEAR(b->data[i * 3 + 1], 0.5f, 1e-5f);
    }
  // Pixel (28, 16) is at screen (0.78, -0.03): inside the disk.
  EXPECT_EQ(h->data[16 * 32 + 28], 0.f);
  // A mode naming nothing is reported, and the rest renders.
  Frame g = render(std::string("Surface \"constant\"\n") + kPatch + "\n",
                   "Display \"+x.tif\" \"file\" \"nosuchvariable\"\n");
  ASSERT_EQ(g.messages.size(), 1u);
  EXPECT_NE(g.messages[0].find("'nosuchvariable' is neither a global"), std::string::npos)
      << g.messages[0];
}

}  // namespace

namespace {

TEST(PrimVars, HomogeneousAndHeightPositions) {
  // Pw divides by w: the square from (-1.5, -1.5) to (1.5, 1.5) given with w = 2.
  Frame pw =
      render("Surface \"constant\"\nPolygon \"Pw\" [-3 3 4 2  3 3 4 2  3 -3 4 2  -3 -3 4 2]\n");
  ASSERT_TRUE(pw.messages.empty()) << pw.messages[0];
  EXPECT_NEAR(pw.image.rgba[(1 * 32 + 1) * 4 + 3], 1.f, 1e-6f);
  EXPECT_NEAR(pw.image.z[16 * 32 + 16], 2.f, 1e-5f);
  // Pz: heights over the unit square of (u, v); here x, y in [0, 1] at depth 3.
  Frame pz = render("Surface \"constant\"\nPatch \"bilinear\" \"Pz\" [3 3 3 3]\n");
  ASSERT_TRUE(pz.messages.empty()) << pz.messages[0];
  EXPECT_NEAR(pz.image.rgba[(8 * 32 + 24) * 4 + 3], 1.f, 1e-6f);  // screen (0.53, 0.47)
  EXPECT_EQ(pz.image.rgba[(24 * 32 + 8) * 4 + 3], 0.f);           // screen (-0.47, -0.53)
  EXPECT_NEAR(pz.image.z[8 * 32 + 24], 3.f, 1e-5f);
  // Np: one normal per polygon, reported through N.
  Frame np =
      render(std::string("Surface \"constant\"\nPolygon \"P\" [-2 2 2  2 2 2  2 -2 2  -2 -2 2] "
                         "\"Np\" [0 1 0]\n"),
             "Display \"+n.tif\" \"file\" \"N\"\n");
  ASSERT_TRUE(np.messages.empty()) << np.messages[0];
  const auto* n = np.image.aov("N");
  ASSERT_TRUE(n);
  EXPECT_NEAR(n->data[(16 * 32 + 16) * 3 + 1], 1.f, 1e-5f);
}

}  // namespace

namespace {

TEST(PackedGrids, DerivativesStayInsideEachGridOfAWorkgroup) {
  // Grids of at most 16 points (Option "limits" "gridsize"): sixteen of them share a
  // workgroup, each in its own part of the derivative exchange. Du(x*x) = 2x Du(x)
  // exactly, so red equals green (x) at every pixel; a grid reading another's points
  // would not. At most 50 or 100 points, grids of several sizes are packed best fit at
  // lanes that are no multiple of their size; of 256 points, one to a workgroup.
  const std::string square = std::string("Surface \"dudu\"\n") + kPatch + "\n";
  for (int gridsize : {16, 50, 100, 256}) {
    Frame f = render(square, "Option \"limits\" \"gridsize\" [" + std::to_string(gridsize) + "]\n");
    ASSERT_EQ(f.frames, 1);
    for (size_t p = 0; p < f.image.rgba.size() / 4; ++p) {
      ASSERT_EQ(f.image.rgba[p * 4 + 3], 1.f) << "pixel " << p;        // the square covers it
      ASSERT_NEAR(f.image.rgba[p * 4], f.image.rgba[p * 4 + 1], 1e-2)  // RGB9E5 samples
          << "gridsize " << gridsize << ", pixel " << p;
    }
    // Green is x = xcomp(P) + 2: 1 + 1/32 at the centres of the left column.
    EXPECT_NEAR(f.image.rgba[1], 1 + 1 / 32.f, 1e-3);
  }
}

}  // namespace
