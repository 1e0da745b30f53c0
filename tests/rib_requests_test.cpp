// RIB requests that shape a scene without new geometry: inline archives, named
// coordinate systems, texture coordinates, motion blocks, frame aspect ratio.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace {

using Frame = slvk::test::RibFrame;

Frame render(const std::string& rib) { return slvk::test::renderRib(rib); }

// 64x64 pixels over the screen [-2, 2]^2: a pixel is 1/16 by 1/16.
const char* kHead =
    "Format 64 64 1\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\nPixelSamples 4 4\n"
    "PixelFilter \"box\" 1 1\nTranslate 0 0 5\n";
constexpr double kPixelArea = 1.0 / 256;

TEST(RibRequests, InlineArchivesPlayBackWhereTheyAreRead) {
  Frame f = render(std::string(kHead) +
                   "ArchiveBegin \"dot\"\nDisk 0 0.5 360\nArchiveEnd\nWorldBegin\n"
                   "Surface \"constant\"\nTranslate -1 0 0\nReadArchive \"dot\"\nTranslate 2 0 0\n"
                   "ReadArchive \"dot\"\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  EXPECT_TRUE(f.messages.empty()) << f.messages[0];
  double area = 2 * M_PI * 0.25;
  EXPECT_NEAR(f.coverage() * kPixelArea, area, 0.01 * area);
}

TEST(RibRequests, CoordSysTransformReturnsToANamedSpace) {
  // The disk drawn in "left" lands where "left" was made, not at the current place.
  Frame f = render(std::string(kHead) +
                   "WorldBegin\nSurface \"constant\"\nTransformBegin\nTranslate -1.5 0 0\n"
                   "CoordinateSystem \"left\"\nTransformEnd\nTranslate 1 1 0\n"
                   "CoordSysTransform \"left\"\nDisk 0 0.25 360\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  // Pixel (8, 32) is at screen (-1.47, -0.03): inside the disk around (-1.5, 0).
  EXPECT_NEAR(f.image.rgba[(32 * 64 + 8) * 4 + 3], 1.f, 1e-6f);
  EXPECT_NEAR(f.image.rgba[(16 * 64 + 48) * 4 + 3], 0.f, 1e-6f);
}

TEST(RibRequests, TextureCoordinatesMapTheCorners) {
  Frame f = render(std::string(kHead) +
                   "Display \"+s.tif\" \"file\" \"s\"\nWorldBegin\nSurface \"constant\"\n"
                   "TextureCoordinates 10 0 12 0 10 1 12 1\n"
                   "Patch \"bilinear\" \"P\" [-2 2 0  2 2 0  -2 -2 0  2 -2 0]\nWorldEnd\n");
  const auto* s = f.image.aov("s");
  ASSERT_TRUE(s);
  // s runs from 10 at the left edge to 12 at the right: 10 + 2 (x + 0.5) / 64.
  for (int x = 1; x < 63; ++x)
    EXPECT_NEAR(s->data[32 * 64 + static_cast<size_t>(x)], 10 + 2 * (x + 0.5) / 64, 0.01) << x;
}

TEST(RibRequests, MotionBlocksBlurOverTheShutter) {
  // A disc of diameter 0.5 moving 2 units: the centre of its path is covered for a
  // quarter of the shutter everywhere along it (motion_test.cpp checks the profile).
  Frame f = render(std::string(kHead) +
                   "Shutter 0 1\nWorldBegin\nSurface \"constant\"\nMotionBegin [0 1]\n"
                   "Translate -1 0 0\nTranslate 1 0 0\nMotionEnd\nDisk 0 0.25 360\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  ASSERT_TRUE(f.messages.empty()) << f.messages[0];
  for (int x : {24, 32, 40})
    EXPECT_NEAR(f.image.rgba[(32 * 64 + x) * 4 + 3], 0.25f, 1.5f / 16) << x;
}

TEST(RibRequests, FrameAspectRatioWidensTheScreenWindow) {
  // Aspect 2 on a square image: the screen spans x in [-2, 2], y in [-1, 1], so a
  // unit disk covers a quarter of the width and half of the height.
  Frame f = render(
      "Format 64 64 1\nFrameAspectRatio 2\nProjection \"orthographic\"\nPixelSamples 4 4\n"
      "PixelFilter \"box\" 1 1\nTranslate 0 0 5\nWorldBegin\nSurface \"constant\"\n"
      "Disk 0 1 360\nWorldEnd\n");
  double area = M_PI / (4.0 * 2.0) * 64 * 64;  // of pi in an 8 square-unit screen
  EXPECT_NEAR(f.coverage(), area, 0.01 * area);
}

TEST(RibRequests, DetailRangePicksTheRepresentationBySize) {
  // One object in two representations: red below 2000 square pixels of its Detail
  // bound (the transitions switch at their midpoints), green above.
  auto scene = [](float depth, float relative) {
    return std::string(kHead).replace(std::string(kHead).find("Translate 0 0 5"), 15,
                                      "Translate 0 0 " + std::to_string(depth)) +
           "RelativeDetail " + std::to_string(relative) +
           "\nWorldBegin\nSurface \"constant\"\nAttributeBegin\nDetail [-1 1 -1 1 0 0]\n"
           "DetailRange [0 0 1000 3000]\nColor [1 0 0]\nDisk 0 0.5 360\n"
           "DetailRange [1000 3000 1e30 1e30]\nColor [0 1 0]\nDisk 0 0.5 360\n"
           "AttributeEnd\nWorldEnd\n";
  };
  // Orthographic at 16 pixels per unit: the bound [-1, 1]^2 is 32x32 = 1024 pixels.
  Frame lowDetail = render(scene(5, 1));
  const float* c = &lowDetail.image.rgba[(32 * 64 + 32) * 4];
  EXPECT_NEAR(c[0], 1.f, 1e-5f);
  EXPECT_NEAR(c[1], 0.f, 1e-5f);
  // RelativeDetail 4 makes it count as 4096 pixels: the green one.
  Frame highDetail = render(scene(5, 4));
  const float* d = &highDetail.image.rgba[(32 * 64 + 32) * 4];
  EXPECT_NEAR(d[0], 0.f, 1e-5f);
  EXPECT_NEAR(d[1], 1.f, 1e-5f);
}

TEST(RibRequests, NumbersReadInEveryCSpelling) {
  // Signs, bare points, exponents either case; past a float's range is infinite (and
  // refused by the request), "+-" no number.
  Frame f = render(std::string(kHead) +
                   "WorldBegin\nSurface \"constant\"\nColor [+.5 2.5E-1 1.25e-1]\n"
                   "Translate +0. -0 0\nDisk 0 +1 360\nSphere 1e39 -1 1 360\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  const float* c = &f.image.rgba[(32 * 64 + 32) * 4];
  EXPECT_FLOAT_EQ(c[0], 0.5f);
  EXPECT_FLOAT_EQ(c[1], 0.25f);
  EXPECT_FLOAT_EQ(c[2], 0.125f);
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_NE(f.messages[0].find("inf"), std::string::npos) << f.messages[0];
  Frame bad = render(std::string(kHead) + "WorldBegin\nDisk 0 +-1 360\nWorldEnd\n");
  ASSERT_FALSE(bad.messages.empty());
  EXPECT_NE(bad.messages[0].find("unexpected character '+'"), std::string::npos) << bad.messages[0];
}

}  // namespace
