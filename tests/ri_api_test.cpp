// The Ri C binding: a scene built with RiBegin ... RiEnd renders what the RIB does.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "ri/ri.h"

namespace {

TEST(RiApi, MatteSphereThroughTheCBinding) {
  std::string out = (std::filesystem::temp_directory_path() / "slvk_ri_sphere.tif").string();
  std::filesystem::remove(out);
  RiBegin(RI_NULL);
  RiFormat(100, 100, 1);
  RiProjection((RtToken) "orthographic", RI_NULL);
  RiScreenWindow(-1.25f, 1.25f, -1.25f, 1.25f);
  RiPixelSamples(4, 4);
  RiPixelFilter(RiBoxFilter, 1, 1);
  RiQuantize((RtToken) "rgba", 0, 0, 0, 0);
  RiDisplay(out.c_str(), (RtToken) "file", (RtToken) "rgba", RI_NULL);
  RiTranslate(0, 0, 5);
  RiWorldBegin();
  RtPoint from = {0, 0, -5}, to = {0, 0, 0};
  RtFloat intensity = 0.8f;
  RtLightHandle light =
      RiLightSource((RtToken) "distantlight", (RtToken) "from", from, (RtToken) "to", to,
                    (RtToken) "intensity", &intensity, RI_NULL);
  EXPECT_NE(light, nullptr);
  RtColor white = {1, 1, 1};
  RiColor(white);
  RtFloat ka = 0, kd = 1;
  RiSurface((RtToken) "matte", (RtToken) "Ka", &ka, (RtToken) "uniform float Kd", &kd, RI_NULL);
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiWorldEnd();
  RiEnd();

  auto in = OIIO::ImageInput::open(out);
  ASSERT_TRUE(in) << "no image at " << out;
  const OIIO::ImageSpec& spec = in->spec();
  ASSERT_EQ(spec.width, 100);
  ASSERT_EQ(spec.nchannels, 4);
  std::vector<float> px(100 * 100 * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  in->close();
  for (int y = 0; y < 100; y += 7)
    for (int x = 0; x < 100; x += 7) {
      double sx = -1.25 + 2.5 * (x + 0.5) / 100, sy = 1.25 - 2.5 * (y + 0.5) / 100;
      double r2 = sx * sx + sy * sy;
      if (r2 > 0.9) continue;
      EXPECT_NEAR(px[(y * 100 + x) * 4], 0.8 * std::sqrt(1 - r2), 2.0 / 255) << x << "," << y;
    }
}

TEST(RiApi, CallsOutsideBeginAreIgnored) {
  RiWorldBegin();  // warns, does not crash
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiEnd();
  SUCCEED();
}

}  // namespace

namespace {

TEST(RiApi, TransformPointsBetweenNamedSpaces) {
  RiBegin(RI_NULL);
  RiTranslate(0, 0, 5);  // world -> camera
  RiWorldBegin();
  RiTranslate(1, 2, 3);
  RiCoordinateSystem((RtToken) "here");
  RtPoint p[2] = {{0, 0, 0}, {1, 0, 0}};
  // "here" origin in world space: (1, 2, 3); in camera space (1, 2, 8).
  ASSERT_NE(RiTransformPoints((RtToken) "here", (RtToken) "world", 2, p), nullptr);
  EXPECT_NEAR(p[0][0], 1.f, 1e-6f);
  EXPECT_NEAR(p[0][1], 2.f, 1e-6f);
  EXPECT_NEAR(p[0][2], 3.f, 1e-6f);
  EXPECT_NEAR(p[1][0], 2.f, 1e-6f);
  RtPoint q[1] = {{0, 0, 0}};
  ASSERT_NE(RiTransformPoints((RtToken) "object", (RtToken) "camera", 1, q), nullptr);
  EXPECT_NEAR(q[0][2], 8.f, 1e-6f);
  EXPECT_EQ(RiTransformPoints((RtToken) "nowhere", (RtToken) "world", 1, q), nullptr);
  RiWorldEnd();
  RiEnd();
}

}  // namespace
