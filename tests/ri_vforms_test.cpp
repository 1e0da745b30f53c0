// Every geometric V form of the C binding honours its parameter list, and RiDeclare
// reaches the scene: each primitive, with colours of its own per vertex, drawn
// through ri.h gives the image the same primitive gives through RIB (both front ends
// run the one request table, but read parameter lists their own way).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ri/ri.h"
#include "test_util.h"

namespace {

const char* kCamera = R"(Format 40 40 1
Projection "orthographic"
ScreenWindow -2 2 -2 2
PixelSamples 2 2
PixelFilter "box" 1 1
Quantize "rgba" 0 0 0 0
Translate 0 0 5
WorldBegin
Surface "constant"
)";

std::vector<float> ribImage(const std::string& geometry) {
  auto f = slvk::test::renderRib(std::string(kCamera) + geometry + "\nWorldEnd\n");
  for (const auto& m : f.messages) ADD_FAILURE() << "RIB: " << m;
  return f.image.rgba;
}

std::vector<float> cImage(const std::function<void()>& geometry) {
  // kCamera's frame through ri.h.
  std::vector<float> px = slvk::test::riOrthoImage(40, 2, {}, [&] {
    RiSurface((RtToken) "constant", RI_NULL);
    geometry();
  });
  if (px.empty()) ADD_FAILURE() << "no image through the C binding";
  return px;
}

// The two images agree, and the primitive covers part of the frame in more than one
// colour (so the colours were read per vertex, not all alike) unless it is of one.
void expectSame(const std::vector<float>& rib, const std::vector<float>& c, bool varied = true) {
  ASSERT_EQ(rib.size(), c.size());
  double coverage = 0, maxDiff = 0;
  float lo = 1e9f, hi = -1e9f;
  for (size_t i = 0; i < rib.size(); ++i) {
    maxDiff = std::max(maxDiff, static_cast<double>(std::fabs(rib[i] - c[i])));
    if (i % 4 == 3) coverage += rib[i];
    if (i % 4 == 0 && rib[i + 3] > 0.99f) lo = std::min(lo, rib[i]), hi = std::max(hi, rib[i]);
  }
  EXPECT_LT(maxDiff, 1e-5);
  EXPECT_GT(coverage, 40.0);
  if (varied) {
    EXPECT_GT(hi - lo, 0.2f) << "the red channel should vary across the primitive";
  }
}

RtToken tok(const char* s) { return const_cast<RtToken>(s); }

// Four corner colours, varying per quadric corner.
RtColor kCs4[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}};
const char* kCs4Rib = "\"Cs\" [1 0 0 0 1 0 0 0 1 1 1 0]";

TEST(RiVForms, Quadrics) {
  struct Q {
    const char* rib;
    std::function<void()> c;
  };
  RtPoint p1 = {1, 0, -1}, p2 = {0, 1, 1};
  std::vector<Q> qs = {
      {"Sphere 1.5 -1.5 1.5 360",
       [] { RiSphere(1.5f, -1.5f, 1.5f, 360, tok("Cs"), kCs4, RI_NULL); }},
      {"Cylinder 1 -1 1 300", [] { RiCylinder(1, -1, 1, 300, tok("Cs"), kCs4, RI_NULL); }},
      {"Cone 1 1.5 360", [] { RiCone(1, 1.5f, 360, tok("Cs"), kCs4, RI_NULL); }},
      {"Disk 0 1.5 360", [] { RiDisk(0, 1.5f, 360, tok("Cs"), kCs4, RI_NULL); }},
      {"Paraboloid 1.5 0 1.5 360",
       [] { RiParaboloid(1.5f, 0, 1.5f, 360, tok("Cs"), kCs4, RI_NULL); }},
      {"Hyperboloid [1 0 -1] [0 1 1] 360",
       [&] { RiHyperboloid(p1, p2, 360, tok("Cs"), kCs4, RI_NULL); }},
      {"Torus 1.2 0.4 0 360 360",
       [] { RiTorus(1.2f, 0.4f, 0, 360, 360, tok("Cs"), kCs4, RI_NULL); }},
  };
  for (const Q& q : qs) {
    SCOPED_TRACE(q.rib);
    expectSame(ribImage(std::string("Rotate 30 1 0 0\n") + q.rib + " " + kCs4Rib), cImage([&] {
                 RiRotate(30, 1, 0, 0);
                 q.c();
               }));
  }
}

RtPoint kQuad[4] = {{-1.5f, -1.5f, 0}, {1.5f, -1.5f, 0}, {1.5f, 1.5f, 0}, {-1.5f, 1.5f, 0}};
const char* kQuadRib = "\"P\" [-1.5 -1.5 0 1.5 -1.5 0 1.5 1.5 0 -1.5 1.5 0]";

TEST(RiVForms, Polygons) {
  RtInt four[1] = {4}, one[2] = {1, 1}, threes[2] = {3, 3}, tris[6] = {0, 1, 2, 0, 2, 3};
  std::string both = std::string(kQuadRib) + " " + kCs4Rib;
  expectSame(ribImage("Polygon " + both),
             cImage([] { RiPolygon(4, tok("P"), kQuad, tok("Cs"), kCs4, RI_NULL); }));
  expectSame(ribImage("GeneralPolygon [4] " + both),
             cImage([&] { RiGeneralPolygon(1, four, tok("P"), kQuad, tok("Cs"), kCs4, RI_NULL); }));
  expectSame(ribImage("PointsPolygons [3 3] [0 1 2 0 2 3] " + both), cImage([&] {
               RiPointsPolygons(2, threes, tris, tok("P"), kQuad, tok("Cs"), kCs4, RI_NULL);
             }));
  expectSame(ribImage("PointsGeneralPolygons [1 1] [3 3] [0 1 2 0 2 3] " + both), cImage([&] {
               RiPointsGeneralPolygons(2, one, threes, tris, tok("P"), kQuad, tok("Cs"), kCs4,
                                       RI_NULL);
             }));
}

TEST(RiVForms, Curves) {
  // Two linear curves of constant width 0.4 and lengths 2 and 1, a colour at each end:
  // 1.2 of the screen's 16 square units (100 pixels each).
  RtInt nvertices[2] = {2, 2};
  RtPoint P[4] = {{-1, 0.6f, 0}, {1, 0.6f, 0}, {-0.5f, -0.6f, 0}, {0.5f, -0.6f, 0}};
  RtFloat width = 0.4f;
  std::vector<float> rib = ribImage(
      "Curves \"linear\" [2 2] \"nonperiodic\" \"P\" [-1 0.6 0  1 0.6 0  -0.5 -0.6 0  "
      "0.5 -0.6 0] \"constantwidth\" [0.4] " +
      std::string(kCs4Rib));
  expectSame(rib, cImage([&] {
               RiCurves(tok("linear"), 2, nvertices, tok("nonperiodic"), tok("P"), P,
                        tok("constantwidth"), &width, tok("Cs"), kCs4, RI_NULL);
             }));
  double coverage = 0;
  for (size_t i = 3; i < rib.size(); i += 4) coverage += rib[i];
  EXPECT_NEAR(coverage / 100.0, 1.2, 0.04);
}

TEST(RiVForms, Points) {
  // Four discs of their own widths and colours.
  RtPoint P[4] = {{-1, 1, 0}, {1, 1, 0}, {-1, -1, 0}, {1, -1, 0}};
  RtFloat widths[4] = {0.8f, 1.f, 1.2f, 1.4f};
  std::vector<float> rib =
      ribImage("Points \"P\" [-1 1 0  1 1 0  -1 -1 0  1 -1 0] \"width\" [0.8 1 1.2 1.4] " +
               std::string(kCs4Rib));
  expectSame(rib, cImage([&] {
               RiPoints(4, tok("P"), P, tok("width"), widths, tok("Cs"), kCs4, RI_NULL);
             }));
  double coverage = 0;
  for (size_t i = 3; i < rib.size(); i += 4) coverage += rib[i];
  EXPECT_NEAR(coverage / 100.0, 3.14159265 / 4 * (0.64 + 1 + 1.44 + 1.96), 0.05);
}

TEST(RiVForms, PatchesReadVaryingAndVertexCountsApart) {
  // A bilinear patch's corners in patch order, and a bicubic one's 16 control points
  // with varying colours on its 4 corners only.
  RtPoint bil[4] = {{-1.5f, -1.5f, 0}, {1.5f, -1.5f, 0}, {-1.5f, 1.5f, 0}, {1.5f, 1.5f, 0}};
  const char* bilRib = "\"P\" [-1.5 -1.5 0 1.5 -1.5 0 -1.5 1.5 0 1.5 1.5 0]";
  expectSame(ribImage(std::string("Patch \"bilinear\" ") + bilRib + " " + kCs4Rib),
             cImage([&] { RiPatch(tok("bilinear"), tok("P"), bil, tok("Cs"), kCs4, RI_NULL); }));
  RtPoint cubic[16];
  std::string cubicRib = "\"P\" [";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      float x = -1.5f + i, y = -1.5f + j, z = (i == 1 || i == 2) && (j == 1 || j == 2) ? 0.5f : 0;
      cubic[j * 4 + i][0] = x, cubic[j * 4 + i][1] = y, cubic[j * 4 + i][2] = z;
      cubicRib += std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + " ";
    }
  cubicRib += "]";
  expectSame(ribImage("Patch \"bicubic\" " + cubicRib + " " + kCs4Rib),
             cImage([&] { RiPatch(tok("bicubic"), tok("P"), cubic, tok("Cs"), kCs4, RI_NULL); }));
  // A 3x2 bilinear mesh: six points, six varying colours.
  RtPoint mesh[6] = {{-1.5f, -1.5f, 0}, {0, -1.5f, 0}, {1.5f, -1.5f, 0},
                     {-1.5f, 1.5f, 0},  {0, 1.5f, 0},  {1.5f, 1.5f, 0}};
  RtColor cs6[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
  expectSame(ribImage("PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\" \"P\" [-1.5 "
                      "-1.5 0 0 -1.5 0 1.5 -1.5 0 -1.5 1.5 0 0 1.5 0 1.5 1.5 0] \"Cs\" [1 0 0 0 "
                      "1 0 0 0 1 1 1 0 0 1 1 1 0 1]"),
             cImage([&] {
               RiPatchMesh(tok("bilinear"), 3, tok("nonperiodic"), 2, tok("nonperiodic"), tok("P"),
                           mesh, tok("Cs"), cs6, RI_NULL);
             }));
}

TEST(RiVForms, DeclareReachesTheScene) {
  // "Cs" declared uniform: one colour for the whole polygon (three values read).
  RtColor red[1] = {{1, 0, 0}};
  auto c = cImage([&] {
    RiDeclare(tok("Cs"), tok("uniform color"));
    RiPolygon(4, tok("P"), kQuad, tok("Cs"), red, RI_NULL);
  });
  auto rib = ribImage(std::string("Declare \"Cs\" \"uniform color\"\nPolygon ") + kQuadRib +
                      " \"Cs\" [1 0 0]");
  ASSERT_EQ(c.size(), rib.size());
  size_t centre = (20 * 40 + 20) * 4;
  EXPECT_NEAR(c[centre], 1.f, 1e-5f);
  EXPECT_NEAR(c[centre + 1], 0.f, 1e-5f);
  EXPECT_NEAR(c[centre + 2], 0.f, 1e-5f);
  for (size_t i = 0; i < c.size(); ++i) EXPECT_NEAR(c[i], rib[i], 1e-5f) << i;
}

}  // namespace

TEST(RiVForms, SubdivisionMesh) {
  // A creased cube turned to show three faces, a colour per vertex; and the same mesh
  // with its tags left out, which RIB allows.
  RtInt nverts[6] = {4, 4, 4, 4, 4, 4};
  RtInt verts[24] = {0, 1, 3, 2, 2, 3, 5, 4, 4, 5, 7, 6, 6, 7, 1, 0, 1, 7, 5, 3, 6, 0, 2, 4};
  RtPoint P[8] = {{-1, -1, 1}, {1, -1, 1}, {-1, 1, 1},   {1, 1, 1},
                  {-1, 1, -1}, {1, 1, -1}, {-1, -1, -1}, {1, -1, -1}};
  RtColor cs[8] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0},
                   {0, 1, 1}, {1, 0, 1}, {1, 1, 1}, {0.2f, 0.4f, 0.6f}};
  RtToken tags[2] = {tok("crease"), tok("corner")};
  RtInt nargs[4] = {5, 1, 1, 1}, intargs[6] = {0, 1, 3, 2, 0, 5};
  RtFloat floatargs[2] = {2.5f, 10};
  const std::string mesh =
      "SubdivisionMesh \"catmull-clark\" [4 4 4 4 4 4] [0 1 3 2 2 3 5 4 4 5 7 6 6 7 1 0 1 7 5 "
      "3 6 0 2 4] ";
  const std::string vars =
      " \"P\" [-1 -1 1 1 -1 1 -1 1 1 1 1 1 -1 1 -1 1 1 -1 -1 -1 -1 1 -1 -1] \"vertex color Cs\" "
      "[1 0 0 0 1 0 0 0 1 1 1 0 0 1 1 1 0 1 1 1 1 0.2 0.4 0.6]";
  const std::string turn = "Rotate 35 1 0 0 Rotate 40 0 1 0 Scale 0.8 0.8 0.8\n";
  std::vector<float> rib =
      ribImage(turn + mesh + "[\"crease\" \"corner\"] [5 1 1 1] [0 1 3 2 0 5] [2.5 10]" + vars);
  expectSame(rib, cImage([&] {
               RiRotate(35, 1, 0, 0), RiRotate(40, 0, 1, 0), RiScale(0.8f, 0.8f, 0.8f);
               RiDeclare("Cs", "vertex color");
               RiSubdivisionMesh(tok("catmull-clark"), 6, nverts, verts, 2, tags, nargs, intargs,
                                 floatargs, tok("P"), P, tok("Cs"), cs, RI_NULL);
             }));
  std::vector<float> untagged = ribImage(turn + mesh + vars);
  expectSame(untagged, cImage([&] {
               RiRotate(35, 1, 0, 0), RiRotate(40, 0, 1, 0), RiScale(0.8f, 0.8f, 0.8f);
               RiDeclare("Cs", "vertex color");
               RiSubdivisionMesh(tok("catmull-clark"), 6, nverts, verts, 0, nullptr, nullptr,
                                 nullptr, nullptr, tok("P"), P, tok("Cs"), cs, RI_NULL);
             }));
  // The crease and the corner change the image.
  double differ = 0;
  for (size_t i = 0; i < rib.size(); ++i) differ += std::abs(rib[i] - untagged[i]);
  EXPECT_GT(differ, 20);
}

TEST(RiVForms, Blobby) {
  // Two ellipsoids and a segment added, a colour per leaf.
  RtInt code[12] = {1001, 0, 1001, 16, 1002, 32, 0, 3, 0, 1, 2};
  RtFloat floats[55] = {1.4f, 0,    0, 0, 0,  1.4f, 0, 0,    0,  0, 1.4f, 0, -0.8f, 0.4f,
                        0,    1,    1, 0, 0,  0,    0, 1.8f, 0,  0, 0,    0, 1,     0,
                        0.7f, 0.3f, 0, 1, -1, -1,   0, 1,    -1, 0, 0.5f, 1, 0,     0,
                        0,    0,    1, 0, 0,  0,    0, 1,    0,  0, 0,    0, 1};
  RtColor cs[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::string floatsRib;
  for (float f : floats) floatsRib += std::to_string(f) + " ";
  std::vector<float> rib = ribImage("Blobby 3 [1001 0 1001 16 1002 32 0 3 0 1 2] [" + floatsRib +
                                    "] [] \"vertex color Cs\" [1 0 0 0 1 0 0 0 1]");
  expectSame(rib, cImage([&] {
               RiDeclare("Cs", "vertex color");
               RiBlobby(3, 11, code, 55, floats, 0, nullptr, tok("Cs"), cs, RI_NULL);
             }));
  double coverage = 0;
  for (size_t i = 3; i < rib.size(); i += 4) coverage += rib[i];
  EXPECT_GT(coverage, 100);
}

int gFreed = 0, gSubdivided = 0;
RtVoid countFree(RtPointer) { ++gFreed; }
RtVoid twoSpheres(RtPointer data, RtFloat) {
  ++gSubdivided;
  RtFloat r = *static_cast<RtFloat*>(data);
  RiSphere(r, -r, r, 360, RI_NULL);
  RiTranslate(1, 0, 0);  // kept inside the procedural's attribute block
  RiSphere(r, -r, r, 360, RI_NULL);
}

TEST(RiVForms, Procedurals) {
  // The standard procedurals through RiProcedural equal the RIB form.
  std::string lib = SLVK_TEST_PROCEDURAL;
  RtString dso[2] = {const_cast<char*>(lib.c_str()), const_cast<char*>("0.6 1 0.5 0")};
  RtBound unit = {-0.6f, 0.6f, -0.6f, 0.6f, -0.6f, 0.6f};
  expectSame(ribImage("Procedural \"DynamicLoad\" [\"" + lib +
                      "\" \"0.6 1 0.5 0\"] [-0.6 0.6 -0.6 0.6 -0.6 0.6]"),
             cImage([&] { RiProcedural(dso, unit, RiProcDynamicLoad, nullptr); }), false);
  // A procedural of the caller's own: drawn in its own attribute block, freed once; off
  // the frame it is freed and never subdivided.
  RtFloat radius = 0.4f;
  RtBound wide = {-1, 2, -1, 1, -1, 1}, away = {10, 11, 10, 11, -1, 1};
  gFreed = gSubdivided = 0;
  std::vector<float> c = cImage([&] {
    RiProcedural(&radius, wide, twoSpheres, countFree);
    RiProcedural(&radius, away, twoSpheres, countFree);
    RiSphere(0.2f, -0.2f, 0.2f, 360, RI_NULL);  // at the origin: the Translate did not leak
  });
  EXPECT_EQ(gSubdivided, 1);
  EXPECT_EQ(gFreed, 2);
  expectSame(ribImage("AttributeBegin Sphere 0.4 -0.4 0.4 360 Translate 1 0 0 Sphere 0.4 -0.4 0.4 "
                      "360 AttributeEnd Sphere 0.2 -0.2 0.2 360"),
             c, false);
}
