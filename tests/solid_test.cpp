// Solid modelling (SolidBegin/SolidEnd): set operations resolved per hider sample. The
// oracles are areas an orthographic camera sees (a bore through a sphere leaves an
// annulus, two spheres intersect in the lens of their discs) and which surface a
// sample sees (the cutter's inside in a difference, the deeper entry in an
// intersection), and that a union of glass spheres has no inner surfaces.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ri/ri.h"
#include "test_util.h"

namespace {

using slvk::test::orthoPixel;
using slvk::test::renderOrtho64;
using slvk::test::RibFrame;

constexpr double kPixelsPerUnit = 16;

double disc(double r) { return M_PI * r * r * kPixelsPerUnit * kPixelsPerUnit; }

// A sphere of radius 1.5 with a bore of radius 0.75 along the view (z): a cylinder closed
// by caps whose normals point out of it.
const char* kBore =
    "SolidBegin \"difference\"\n"
    "  SolidBegin \"primitive\"\n    Color [1 0 0]\n    Sphere 1.5 -1.5 1.5 360\n  SolidEnd\n"
    "  SolidBegin \"primitive\"\n    Color [0 0 1]\n    Disk 2 0.75 360\n"
    "    Cylinder 0.75 -2 2 360\n    Disk -2 0.75 -360\n  SolidEnd\n"
    "SolidEnd\n";

TEST(Solid, ABoreThroughASphereLeavesAnAnnulus) {
  RibFrame f = renderOrtho64(std::string("Surface \"constant\"\n") + kBore);
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  double area = disc(1.5) - disc(0.75);
  EXPECT_NEAR(f.coverage(), area, 0.01 * area);
  EXPECT_EQ(orthoPixel(f, 0, 0)[3], 0.f);  // through the bore
  const float* ring = orthoPixel(f, 1.1f, 0.1f);
  EXPECT_FLOAT_EQ(ring[3], 1.f);
  EXPECT_FLOAT_EQ(ring[0], 1.f);  // the sphere's own surface
  EXPECT_FLOAT_EQ(ring[2], 0.f);
  // The same surfaces outside a solid: the cap hides the bore.
  RibFrame plain = renderOrtho64(
      "Surface \"constant\"\nSphere 1.5 -1.5 1.5 360\nDisk 2 0.75 360\nCylinder 0.75 -2 2 360\n"
      "Disk -2 0.75 -360\n");
  EXPECT_NEAR(plain.coverage(), disc(1.5), 0.01 * disc(1.5));
  // Sides 1 culls no face of a solid: the ray's way out of the cutter counts.
  RibFrame oneSided = renderOrtho64(std::string("Surface \"constant\"\nSides 1\n") + kBore);
  EXPECT_NEAR(oneSided.coverage(), area, 0.01 * area);
}

TEST(Solid, ASolidsSurfaceGivesTheDepth) {
  // Depth output (and so shadow maps) sees the surfaces that bound the result: the
  // sphere's front at the ring, nothing through the bore.
  RibFrame f = renderOrtho64(std::string("Surface \"constant\"\n") + kBore,
                             "Display \"solid.tif\" \"file\" \"rgbaz\"\n");
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  ASSERT_EQ(f.image.z.size(), 64u * 64u);
  // The pixel of (1.1, 0.1) spans x 1.0625..1.125, y 0.0625..0.125: the sphere's front
  // (5 - sqrt(2.25 - x^2 - y^2) from the eye) lies between 3.94 and 4.02 there.
  float ring = f.image.z[30 * 64 + 49];
  EXPECT_GT(ring, 3.94f);
  EXPECT_LT(ring, 4.02f);
  EXPECT_EQ(f.image.z[32 * 64 + 32], 3.402823466e38f);  // through the bore
}

TEST(Solid, AnIntersectionIsTheLensOfItsDiscsAndShowsTheDeeperEntry) {
  RibFrame f = renderOrtho64(
      "Surface \"constant\"\nSolidBegin \"intersection\"\n"
      "SolidBegin \"primitive\"\nAttributeBegin\nColor [1 0 0]\nTranslate -0.5 0 0\nSphere 1 -1 1 "
      "360\nAttributeEnd\nSolidEnd\n"
      "SolidBegin \"primitive\"\nAttributeBegin\nColor [0 1 0]\nTranslate 0.5 0 0\nSphere 1 -1 1 "
      "360\nAttributeEnd\nSolidEnd\n"
      "SolidEnd\n");
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  // Two unit discs a unit apart meet in a lens of 2 acos(1/2) - sqrt(3)/2.
  double lens = (2 * std::acos(0.5) - std::sqrt(3.0) / 2) * kPixelsPerUnit * kPixelsPerUnit;
  EXPECT_NEAR(f.coverage(), lens, 0.015 * lens);
  // Right of the middle the left sphere's surface is the deeper one, and bounds the lens.
  const float* right = orthoPixel(f, 0.3f, 0.05f);
  EXPECT_FLOAT_EQ(right[3], 1.f);
  EXPECT_FLOAT_EQ(right[0], 1.f);
  EXPECT_FLOAT_EQ(orthoPixel(f, -0.3f, 0.05f)[1], 1.f);
  EXPECT_EQ(orthoPixel(f, 1.0f, 0.05f)[3], 0.f);  // in the right disc only
}

TEST(Solid, ADifferenceShowsTheCutterFromInside) {
  // A sphere of radius 1 whose centre lies on the near side of one of 1.5: its far half
  // is a bowl cut into the big one.
  std::string bowl =
      "Surface \"constant\"\nSolidBegin \"difference\"\n"
      "SolidBegin \"primitive\"\nColor [1 0 0]\nSphere 1.5 -1.5 1.5 360\nSolidEnd\n"
      "SolidBegin \"primitive\"\nColor [0 1 0]\nTranslate 0 0 -1.5\nSphere 1 -1 1 360\nSolidEnd\n"
      "SolidEnd\n";
  RibFrame f = renderOrtho64(bowl);
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  EXPECT_NEAR(f.coverage(), disc(1.5), 0.01 * disc(1.5));
  const float* centre = orthoPixel(f, 0.05f, 0.05f);
  EXPECT_NEAR(centre[1], 1.f, 1e-6f);  // the cutter's far side
  EXPECT_NEAR(centre[0], 0.f, 1e-6f);
  EXPECT_FLOAT_EQ(orthoPixel(f, 1.3f, 0.05f)[0], 1.f);  // beyond the cutter's reach
  // A cutter holding the whole sphere leaves nothing.
  RibFrame none = renderOrtho64(
      "SolidBegin \"difference\"\nSolidBegin \"primitive\"\nSphere 1 -1 1 360\nSolidEnd\n"
      "SolidBegin \"primitive\"\nSphere 1.8 -1.8 1.8 360\nSolidEnd\nSolidEnd\n");
  EXPECT_EQ(none.coverage(), 0.0);
}

TEST(Solid, AUnionOfGlassHasNoInnerSurfaces) {
  // Two overlapping half-transparent spheres: every ray through the union crosses its
  // boundary twice, so alpha is 1 - 0.5^2 everywhere inside its outline (plain surfaces
  // give four layers where the spheres overlap).
  std::string spheres =
      "SolidBegin \"primitive\"\nAttributeBegin\nTranslate -0.5 0 0\nSphere 1 -1 1 360\n"
      "AttributeEnd\nSolidEnd\nSolidBegin \"primitive\"\nAttributeBegin\nTranslate 0.5 0 0\n"
      "Sphere 1 -1 1 360\nAttributeEnd\nSolidEnd\n";
  std::string glass = "Surface \"constant\"\nOpacity [0.5 0.5 0.5]\n";
  RibFrame u = renderOrtho64(glass + "SolidBegin \"union\"\n" + spheres + "SolidEnd\n");
  ASSERT_TRUE(u.messages.empty()) << u.allMessages();
  EXPECT_NEAR(orthoPixel(u, 0.05f, 0.05f)[3], 0.75f, 1e-5f);
  EXPECT_NEAR(orthoPixel(u, -1.0f, 0.05f)[3], 0.75f, 1e-5f);
  RibFrame plain = renderOrtho64(glass + spheres);  // not in a solid: four layers
  EXPECT_NEAR(orthoPixel(plain, 0.05f, 0.05f)[3], 1 - 0.0625f, 1e-5f);
}

TEST(Solid, ATreeOfOperationsNestsAndMoves) {
  // (the bore's sphere and a second sphere) minus the bore: the union keeps the second
  // sphere's part outside the first, and the bore cuts through both.
  std::string tree =
      "Surface \"constant\"\nSolidBegin \"difference\"\nSolidBegin \"union\"\n"
      "SolidBegin \"primitive\"\nSphere 1.5 -1.5 1.5 360\nSolidEnd\n"
      "SolidBegin \"primitive\"\nTransformBegin\nTranslate 0 0 1\nSphere 1.5 -1.5 1.5 360\n"
      "TransformEnd\nSolidEnd\nSolidEnd\n"
      "SolidBegin \"primitive\"\nDisk 3 0.75 360\nCylinder 0.75 -3 3 360\nDisk -3 0.75 -360\n"
      "SolidEnd\nSolidEnd\n";
  RibFrame f = renderOrtho64(tree);
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  double area = disc(1.5) - disc(0.75);
  EXPECT_NEAR(f.coverage(), area, 0.01 * area);
  EXPECT_EQ(orthoPixel(f, 0, 0)[3], 0.f);
  // Moving across the frame (motion blur's hider): the same area, spread over the path.
  RibFrame moving = renderOrtho64(
      "MotionBegin [0 1]\nTranslate -0.25 0 0\nTranslate 0.25 0 0\nMotionEnd\n" + tree,
      "Shutter 0 1\n");
  ASSERT_TRUE(moving.messages.empty()) << moving.allMessages();
  EXPECT_NEAR(moving.coverage(), area, 0.01 * area);
  EXPECT_EQ(orthoPixel(moving, 0, 0)[3], 0.f);
}

TEST(Solid, ACameraInsideASolidStartsInsideIt) {
  // The eye (5 units from the origin) lies inside a sphere of radius 8: its near side is
  // behind the eye, so each ray's first crossing of it leaves it. Intersected with it, a
  // small sphere in view stays whole.
  RibFrame f = renderOrtho64(
      "Surface \"constant\"\nSolidBegin \"intersection\"\n"
      "SolidBegin \"primitive\"\nSphere 8 -8 8 360\nSolidEnd\n"
      "SolidBegin \"primitive\"\nSphere 1 -1 1 360\nSolidEnd\nSolidEnd\n");
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  EXPECT_NEAR(f.coverage(), disc(1), 0.01 * disc(1));
}

TEST(Solid, ObjectInstancesBoundSolids) {
  RibFrame f = renderOrtho64(
      "ObjectBegin 1\nDisk 2 0.75 360\nCylinder 0.75 -2 2 360\nDisk -2 0.75 -360\nObjectEnd\n"
      "Surface \"constant\"\nSolidBegin \"difference\"\n"
      "SolidBegin \"primitive\"\nSphere 1.5 -1.5 1.5 360\nSolidEnd\n"
      "SolidBegin \"primitive\"\nObjectInstance 1\nSolidEnd\nSolidEnd\n");
  ASSERT_TRUE(f.messages.empty()) << f.allMessages();
  double area = disc(1.5) - disc(0.75);
  EXPECT_NEAR(f.coverage(), area, 0.01 * area);
}

TEST(Solid, MisusedBlocksAreNamedAndDrawnSensibly) {
  // Geometry straight inside a set operation: a primitive solid of its own.
  RibFrame loose = renderOrtho64(
      "SolidBegin \"difference\"\nSphere 1.5 -1.5 1.5 360\nSolidBegin \"primitive\"\n"
      "Sphere 1.8 -1.8 1.8 360\nSolidEnd\nSolidEnd\n");
  EXPECT_NE(loose.allMessages().find("test.rib:"), std::string::npos) << loose.allMessages();
  EXPECT_NE(loose.allMessages().find("taken as a primitive solid of its own"), std::string::npos)
      << loose.allMessages();
  EXPECT_EQ(loose.coverage(), 0.0);
  RibFrame bad = renderOrtho64(
      "SolidEnd\nSolidBegin \"xor\"\nSolidBegin \"primitive\"\nSphere 1 -1 1 360\nSolidEnd\n");
  EXPECT_NE(bad.allMessages().find("SolidEnd without SolidBegin"), std::string::npos)
      << bad.allMessages();
  EXPECT_NE(bad.allMessages().find("unknown operation \"xor\""), std::string::npos);
  EXPECT_NE(bad.allMessages().find("SolidBegin without SolidEnd at WorldEnd"), std::string::npos);
  EXPECT_NEAR(bad.coverage(), disc(1), 0.01 * disc(1));  // a union of one sphere
}

TEST(Solid, TheCBindingMakesTheSameSolid) {
  std::vector<float> px = slvk::test::riOrtho64({}, [] {
    RiSurface((RtToken) "constant", RI_NULL);
    RiSolidBegin((RtToken) "difference");
    RiSolidBegin((RtToken) "primitive");
    RtColor red = {1, 0, 0}, blue = {0, 0, 1};
    RiColor(red);
    RiSphere(1.5f, -1.5f, 1.5f, 360, RI_NULL);
    RiSolidEnd();
    RiSolidBegin((RtToken) "primitive");
    RiColor(blue);
    RiDisk(2, 0.75f, 360, RI_NULL);
    RiCylinder(0.75f, -2, 2, 360, RI_NULL);
    RiDisk(-2, 0.75f, -360, RI_NULL);
    RiSolidEnd();
    RiSolidEnd();
  });
  RibFrame rib = renderOrtho64(std::string("Surface \"constant\"\n") + kBore);
  ASSERT_EQ(px.size(), rib.image.rgba.size());
  for (size_t i = 0; i < px.size(); ++i) ASSERT_NEAR(px[i], rib.image.rgba[i], 1e-6f) << i;
}

}  // namespace
