// Occlusion culling: grids behind what a bucket has drawn are not diced, shaded or
// hidden. The oracle is the same frame with culling off (Option "hider" "occlusion"
// [0]): every pixel must be the same, and the culls must be counted.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_util.h"

namespace {

using Frame = slvk::test::RibFrame;

// A wall at depth 4 (with `wallAttrs`) in front of a row of spheres at depth 8 that
// it hides, and two larger spheres that cut into each other at its edge, which it
// hides in part, all cutting into a floor seen at a grazing angle (depths that vary
// across a tile, so that a cull too eager shows). Small grids, so that the
// wall's are hidden in the first batch and the spheres' come in later ones.
std::string scene(const std::string& options, const std::string& wallAttrs) {
  std::string s =
      "Format 96 64 1\nPixelSamples 4 4\nPixelFilter \"gaussian\" 2 2\n"
      "Option \"limits\" \"gridsize\" [16]\n" +
      options +
      "Projection \"perspective\" \"fov\" [40]\nWorldBegin\n"
      "LightSource \"distantlight\" 1 \"from\" [0 1 -1] \"to\" [0 0 0]\n"
      "Surface \"plastic\"\n";
  for (int i = 0; i < 5; ++i)
    s += "AttributeBegin\nTranslate " + std::to_string(-1.2 + 0.6 * i) +
         " 0 8\nColor [0.2 0.8 0.4]\nSphere 0.5 -0.5 0.5 360\nAttributeEnd\n";
  s += "AttributeBegin\nTranslate 2.6 0 8\nSphere 1 -1 1 360\nAttributeEnd\n";
  s += "AttributeBegin\nTranslate 3.3 0.3 8.4\nSphere 1 -1 1 360\nAttributeEnd\n";
  s += "Polygon \"P\" [-10 -0.3 4  -10 -0.3 30  10 -0.3 30  10 -0.3 4]\n";
  s += "AttributeBegin\n" + wallAttrs +
       "Polygon \"P\" [-1.2 -0.8 4  1.2 -0.8 4  1.2 0.8 4  -1.2 0.8 4]\nAttributeEnd\n";
  return s + "WorldEnd\n";
}

double maxDifference(const Frame& a, const Frame& b) {
  EXPECT_EQ(a.image.rgba.size(), b.image.rgba.size());
  double d = 0;
  for (size_t i = 0; i < a.image.rgba.size() && i < b.image.rgba.size(); ++i)
    d = std::max(d, static_cast<double>(std::fabs(a.image.rgba[i] - b.image.rgba[i])));
  return d;
}

long long culls(const Frame& f) { return f.stats.gridsCulled + f.stats.gridsCulledOnDevice; }

// Renders with culling on and off; returns the culls of the frame with culling on.
long long expectSameImage(const std::string& options, const std::string& wall,
                          double minCoverage = 500) {
  Frame on = slvk::test::renderRib(scene(options, wall));
  Frame off = slvk::test::renderRib(scene(options + "Option \"hider\" \"occlusion\" [0]\n", wall));
  EXPECT_TRUE(on.messages.empty()) << on.allMessages();
  EXPECT_EQ(culls(off), 0);
  EXPECT_EQ(off.stats.micropolygonsCulledInHider, 0);
  EXPECT_EQ(maxDifference(on, off), 0.0);
  EXPECT_GT(on.coverage(), minCoverage);
  return culls(on);
}

TEST(Occlusion, AnOpaqueWallCullsWhatItHidesAndChangesNoPixel) {
  Frame on = slvk::test::renderRib(scene("", "Color [0.9 0.9 0.9]\n"));
  EXPECT_GT(on.stats.gridsCulled + on.stats.gridsCulledOnDevice, 0);
  EXPECT_GT(expectSameImage("", "Color [0.9 0.9 0.9]\n"), 0);
  // Fewer micropolygons shaded than with culling off.
  Frame off =
      slvk::test::renderRib(scene("Option \"hider\" \"occlusion\" [0]\n", "Color [0.9 0.9 0.9]\n"));
  EXPECT_LT(on.stats.micropolygons, off.stats.micropolygons * 3 / 4)
      << on.stats.micropolygons << " of " << off.stats.micropolygons;
  // The spheres' grids that reach out past the wall's edge are shaded, and their
  // micropolygons behind it culled one by one in the hider.
  EXPECT_GT(on.stats.micropolygonsCulledInHider, 0);
}

TEST(Occlusion, SmallBucketsCullPerBucket) {
  EXPECT_GT(expectSameImage("Option \"limits\" \"bucketsize\" [16 16]\n", ""), 0);
}

// The spheres' far sides may still be culled behind their near ones, but nothing
// behind the wall.
long long opaqueWallCulls() { return expectSameImage("", ""); }

TEST(Occlusion, ATransparentWallHidesNothing) {
  EXPECT_LT(expectSameImage("", "Opacity [0.5 0.5 0.5]\n"), opaqueWallCulls() / 2);
}

TEST(Occlusion, AMatteWallCullsAsAnOpaqueOne) {
  EXPECT_GT(expectSameImage("", "Matte 1\n", 50), 0);
}

// Micropolygons of several pixels, each across a range of depths, where the spheres cut
// into the floor and pass behind the wall: the hider culls some of them one by one.
TEST(Occlusion, MicropolygonsCulledInTheHiderChangeNoPixel) {
  for (const char* rate : {"ShadingRate 16\n", "ShadingRate 64\n"}) {
    Frame on = slvk::test::renderRib(scene(rate, ""));
    EXPECT_GT(on.stats.micropolygonsCulledInHider, 0) << rate;
    expectSameImage(rate, "", 100);
  }
}

// Two planes that cross, sloped opposite ways, in micropolygons of 8x8 pixels (a grid
// each), after 32 small squares that fill the first batch. Where the later plane's
// micropolygons cross the earlier's farthest depth in a tile, their near corners are
// seen: a micropolygon is culled only when its nearest corner lies behind the tiles
// (culling it when its farthest did loses them).
std::string crossingPlanes(const std::string& options) {
  std::string s =
      "Format 64 64 1\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\n"
      "Projection \"orthographic\"\nScreenWindow -2 2 -2 2\n"
      "Option \"limits\" \"gridsize\" [1]\nShadingRate 64\n" +
      options + "WorldBegin\nSurface \"constant\"\nColor [0 0 1]\n";
  for (int i = 0; i < 32; ++i) {
    std::string x0 = std::to_string(1.8 + 0.004 * i), x1 = std::to_string(1.803 + 0.004 * i);
    s += "Polygon \"P\" [" + x0 + " 1.8 1  " + x1 + " 1.8 1  " + x1 + " 1.9 1  " + x0 + " 1.9 1]\n";
  }
  s += "Color [1 0 0]\nPatch \"bilinear\" \"P\" [-2 -2 2  2 -2 6  -2 2 2  2 2 6]\n";
  s += "Color [0 1 0]\nPatch \"bilinear\" \"P\" [-2 -2 5.1  2 -2 3.1  -2 2 5.1  2 2 3.1]\n";
  return s + "WorldEnd\n";
}

TEST(Occlusion, AMicropolygonIsCulledOnlyWhenItsNearestCornerIsBehind) {
  Frame on = slvk::test::renderRib(crossingPlanes(""));
  Frame off = slvk::test::renderRib(crossingPlanes("Option \"hider\" \"occlusion\" [0]\n"));
  EXPECT_TRUE(on.messages.empty()) << on.allMessages();
  EXPECT_GT(on.stats.micropolygonsCulledInHider, 0);
  EXPECT_EQ(maxDifference(on, off), 0.0);
}

TEST(Occlusion, DepthOfFieldBoundsStaySafe) { expectSameImage("DepthOfField 2.8 0.5 6\n", ""); }

TEST(Occlusion, DisplacedGridsAreCulledByTheirDisplacementBound) {
  // Everything rippled within its bound, and the wall moved along its normal by its
  // bound (towards the eye or away: either way its bound must cover it).
  std::string ripples = "Option \"searchpath\" \"shader\" [\"" + std::string(SLVK_SOURCE_DIR) +
                        "/tests/shaders:&\"]\nAttribute \"displacementbound\" \"sphere\" [0.1]\n"
                        "Displacement \"ripple\" \"amplitude\" [0.1] \"wavelength\" [0.3]\n";
  for (const char* amount : {"0.5", "-0.5"})
    EXPECT_GT(expectSameImage(ripples,
                              "Attribute \"displacementbound\" \"sphere\" [0.5]\n"
                              "Displacement \"inflate\" \"amount\" [" +
                                  std::string(amount) + "]\n"),
              0);
}

TEST(Occlusion, ABackFacingWallHidesNothing) {
  // Sides 1 and facing away: the hider drops it, so it must not occlude.
  EXPECT_LT(expectSameImage("", "Sides 1\n", 100), opaqueWallCulls() / 2);
}

}  // namespace
