// The hider against analytic results: transparency composited in depth order, depth
// of a tilted plane, output variables, float and 16-bit files, crop windows, buckets,
// and the RIB requests that steer them (ErrorHandler, FrameBegin).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/glm.hpp>

#include "test_util.h"

namespace {

using Frame = slvk::test::RibFrame;

Frame render(const std::string& rib, bool writeFiles = false) {
  return slvk::test::renderRib(rib, writeFiles);
}

const char* kOrtho =
    "Format 32 32 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\n"
    "PixelSamples 4 4\nPixelFilter \"box\" 1 1\n";

std::string square(float z, const std::string& color, float opacity) {
  std::string o = std::to_string(opacity);
  std::string zs = std::to_string(z);
  return "AttributeBegin\nColor [" + color + "]\nOpacity [" + o + " " + o + " " + o +
         "]\nPolygon \"P\" [-2 -2 " + zs + " 2 -2 " + zs + " 2 2 " + zs + " -2 2 " + zs +
         "]\nAttributeEnd\n";
}

void expectEverywhere(const slvk::RenderedImage& img, float r, float g, float b, float a,
                      float tol) {
  ASSERT_GT(img.width, 0);
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    ASSERT_NEAR(img.rgba[i], r, tol) << "pixel " << i / 4;
    ASSERT_NEAR(img.rgba[i + 1], g, tol) << "pixel " << i / 4;
    ASSERT_NEAR(img.rgba[i + 2], b, tol) << "pixel " << i / 4;
    ASSERT_NEAR(img.rgba[i + 3], a, tol) << "pixel " << i / 4;
  }
}

TEST(Hider, TheFarClippingPlaneCutsPerSample) {
  // A plane whose depth runs from 1 to 9 across the frame under Clipping 0.1 5: what lies
  // beyond 5 is cut, sample by sample, at the frame's middle column (opaque, and half
  // transparent through the fragments' path). Orthographic: [-2, 2] over 64 pixels.
  std::string plane = "Polygon \"P\" [-2 -2 -4  2 -2 4  2 2 4  -2 2 -4]\n";
  for (const char* opacity : {"", "Opacity [0.5 0.5 0.5]\n"}) {
    slvk::test::RibFrame f = slvk::test::renderOrtho64(
        std::string("Surface \"constant\"\n") + opacity + plane, "Clipping 0.1 5\n");
    ASSERT_TRUE(f.messages.empty()) << f.allMessages();
    double expected = 32.0 * 64 * (opacity[0] ? 0.5 : 1.0);
    EXPECT_NEAR(f.coverage(), expected, 0.01 * expected) << opacity;
    EXPECT_GT(slvk::test::orthoPixel(f, -1.f, 0.f)[3], 0.f);
    EXPECT_EQ(slvk::test::orthoPixel(f, 1.f, 0.f)[3], 0.f);
  }
}

TEST(Hider, HalfTransparentPlanesCompositeInEitherOrder) {
  // Red over blue, both with opacity 0.5 (Ci = Os * Cs): Porter-Duff "over" gives
  // 0.5 red + 0.25 blue with alpha 0.75, whichever plane comes first in the file.
  std::string red = square(2, "1 0 0", 0.5f), blue = square(3, "0 0 1", 0.5f);
  for (const std::string& body : {red + blue, blue + red}) {
    Frame f =
        render(std::string(kOrtho) + "WorldBegin\nSurface \"constant\"\n" + body + "WorldEnd\n");
    ASSERT_EQ(f.frames, 1);
    expectEverywhere(f.image, 0.5f, 0.f, 0.25f, 0.75f, 1e-5f);
  }
  // An opaque white plane behind both shows through the remaining quarter.
  std::string white = square(4, "1 1 1", 1.f);
  for (const std::string& body : {white + red + blue, blue + white + red}) {
    Frame f =
        render(std::string(kOrtho) + "WorldBegin\nSurface \"constant\"\n" + body + "WorldEnd\n");
    expectEverywhere(f.image, 0.75f, 0.25f, 0.5f, 1.f, 1e-3f);
  }
  // In front of the opaque plane nothing behind it counts.
  Frame f = render(std::string(kOrtho) + "WorldBegin\nSurface \"constant\"\n" + blue +
                   square(2.5f, "0 1 0", 1.f) + red + "WorldEnd\n");
  expectEverywhere(f.image, 0.5f, 0.5f, 0.f, 1.f, 1e-3f);
}

TEST(Hider, OnlyTheTilesFragmentsReachAreResolved) {
  // Buckets of 8x8 pixels, a half-transparent square over nothing in one corner and an
  // opaque one in the other: the resolve pass covers the coverage tiles the buckets
  // reached, and every sample elsewhere (colours left from other buckets, never
  // resolved) must filter as empty.
  std::string rib = std::string(kOrtho) +
                    "Option \"limits\" \"bucketsize\" [8 8]\nWorldBegin\nSurface \"constant\"\n"
                    "AttributeBegin\nColor [1 0 0]\nOpacity [0.5 0.5 0.5]\n"
                    "Polygon \"P\" [-1 -1 2  -0.5 -1 2  -0.5 -0.5 2  -1 -0.5 2]\nAttributeEnd\n"
                    "Color [0 0 1]\nPolygon \"P\" [0.5 0.5 2  1 0.5 2  1 1 2  0.5 1 2]\nWorldEnd\n";
  Frame f = render(rib);
  ASSERT_EQ(f.frames, 1);
  const slvk::RenderedImage& img = f.image;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* p = &img.rgba[static_cast<size_t>(y * img.width + x) * 4];
      bool transparent = x < 8 && y >= 24, opaque = x >= 24 && y < 8;  // (y down)
      float r = transparent ? 0.5f : 0.f, b = opaque ? 1.f : 0.f;
      float a = transparent ? 0.5f : opaque ? 1.f : 0.f;
      EXPECT_NEAR(p[0], r, 1e-5f) << x << ", " << y;
      EXPECT_NEAR(p[2], b, 1e-5f) << x << ", " << y;
      EXPECT_NEAR(p[3], a, 1e-5f) << x << ", " << y;
    }
}

TEST(Hider, ManyLayersGrowTheFragmentPool) {
  // Twelve planes of opacity 0.1 over every sample: 196608 fragments, three times the
  // first pool. The bucket is redone with a larger pool and composites all twelve.
  std::string body;
  for (int k = 0; k < 12; ++k) body += square(2.f + 0.1f * static_cast<float>(k), "1 1 1", 0.1f);
  Frame f =
      render(std::string(kOrtho) + "WorldBegin\nSurface \"constant\"\n" + body + "WorldEnd\n");
  EXPECT_GE(f.stats.bucketRetries, 1);
  EXPECT_EQ(f.stats.fragmentsDropped, 0u);
  float a = 1.f - std::pow(0.9f, 12.f);
  expectEverywhere(f.image, a, a, a, a, 1e-4f);
}

TEST(Hider, TransparencyFromAShaderAloneIsComposited) {
  // No Opacity attribute below one: the hider starts with no fragment pool (and no list
  // heads), the veil's fragments overflow it, and the bucket is redone with one. Red at
  // opacity 0.5 over opaque white: 0.5 red + 0.5 white.
  std::string rib = std::string(kOrtho) + "Option \"searchpath\" \"shader\" [\"" + SLVK_SOURCE_DIR +
                    "/tests/shaders:&\"]\nWorldBegin\n" + "AttributeBegin\nSurface \"veil\"\n" +
                    square(2, "1 0 0", 1.f) + "AttributeEnd\nSurface \"constant\"\n" +
                    square(3, "1 1 1", 1.f) + "WorldEnd\n";
  Frame f = render(rib);
  ASSERT_EQ(f.frames, 1);
  EXPECT_GE(f.stats.bucketRetries, 1);
  expectEverywhere(f.image, 1.f, 0.5f, 0.5f, 1.f, 1e-4f);
}

// Whether p lies in triangle (a, b, c), either winding.
bool inTriangle(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  auto edge = [&](glm::dvec2 u, glm::dvec2 v) {
    return (v.x - u.x) * (p.y - u.y) - (v.y - u.y) * (p.x - u.x);
  };
  double e0 = edge(a, b), e1 = edge(b, c), e2 = edge(c, a);
  return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

TEST(Hider, AFoldedMicropolygonCoversBothItsTriangles) {
  // One micropolygon (a bilinear patch at a shading rate that dices it 1x1) whose
  // triangles (P00, P10, P11) and (P00, P11, P01) lie on the same side of their shared
  // diagonal, as a micropolygon folded over a silhouette does: the diagonal is the left
  // boundary of both, and the hider's walk over each row's span must reach it. Its
  // coverage is the area of the triangles' union (16 pixels a unit, so 256 per unit of
  // area), in the packed 8-bit path and the full-float one.
  const glm::dvec2 p00(0, -1), p10(1, 0.5), p01(1.5, -0.5), p11(0, 1);
  const int n = 1000;
  int in = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      glm::dvec2 p(-0.25 + 2.0 * (i + 0.5) / n, -1 + 2.0 * (j + 0.5) / n);
      in += inTriangle(p, p00, p10, p11) || inTriangle(p, p00, p11, p01);
    }
  double area = 4.0 * in / (double(n) * n);
  ASSERT_GT(area, 1.6);  // the union (1 and 1.5 with their overlap)
  for (bool packed : {true, false}) {
    // 8-bit output takes the packed keys; float output the keys and a write pass.
    Frame f = render(std::string("Format 64 64 1\nProjection \"orthographic\"\n") +
                     "ScreenWindow -2 2 -2 2\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\n" +
                     (packed ? "" : "Quantize \"rgba\" 0 0 0 0\n") +
                     "Translate 0 0 5\nWorldBegin\nShadingRate 1e6\nSurface \"constant\"\n"
                     "Patch \"bilinear\" \"P\" [0 -1 0  1 0.5 0  1.5 -0.5 0  0 1 0]\nWorldEnd\n");
    ASSERT_TRUE(f.messages.empty()) << f.allMessages();
    EXPECT_EQ(f.stats.micropolygons, 1);
    EXPECT_NEAR(f.coverage() / 256.0, area, 0.02 * area) << (packed ? "8-bit" : "float");
  }
}

TEST(Hider, DepthOfATiltedPlaneFollowsItsEquation) {
  // The plane z = 3 + x/2 seen in perspective (fov 90): along the ray through screen
  // x = X, z = 3 / (1 - X/2). The "min" depth of a pixel lies between the values at
  // its left and right edges.
  Frame f = render(
      "Format 64 64 1\nProjection \"perspective\" \"fov\" [90]\nPixelSamples 3 3\n"
      "Display \"z.tif\" \"file\" \"z\"\nWorldBegin\nSurface \"constant\"\n"
      "Polygon \"P\" [-3 -3 1.5  3 -3 4.5  3 3 4.5  -3 3 1.5]\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  int checked = 0;
  for (int py = 0; py < 64; ++py)
    for (int px = 0; px < 64; ++px) {
      double X0 = 2.0 * px / 64 - 1, X1 = 2.0 * (px + 1) / 64 - 1;
      double Y = 1 - 2.0 * (py + 0.5) / 64;
      if (X1 > 0.6 || std::abs(Y) > 0.6) continue;
      double z0 = 3 / (1 - X0 / 2), z1 = 3 / (1 - X1 / 2);
      float z = f.image.z[static_cast<size_t>(py) * 64 + px];
      ASSERT_GE(z, z0 * (1 - 1e-4)) << px << "," << py;
      ASSERT_LE(z, z1 * (1 + 1e-4)) << px << "," << py;
      ++checked;
    }
  EXPECT_GT(checked, 1500);
  // Where nothing is hit the depth is the largest float.
  Frame empty = render("Format 8 8 1\nWorldBegin\nWorldEnd\n");
  EXPECT_EQ(empty.image.z[0], 3.402823466e38f);
}

TEST(Hider, OutputVariablesSampleTheShadedGlobals) {
  // A bilinear patch filling the frame: s = u rises left to right, and N faces the eye.
  Frame f = render(std::string(kOrtho) +
                   "Display \"+s.tif\" \"file\" \"s\"\nDisplay \"+n.tif\" \"file\" \"N\"\n"
                   "WorldBegin\nSurface \"constant\"\n"
                   "Patch \"bilinear\" \"P\" [-1.5 1.5 2  1.5 1.5 2  -1.5 -1.5 2  1.5 -1.5 2]\n"
                   "WorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  const auto* s = f.image.aov("s");
  const auto* n = f.image.aov("N");
  ASSERT_TRUE(s && n);
  ASSERT_EQ(s->comps, 1);
  ASSERT_EQ(n->comps, 3);
  for (int py = 0; py < 32; ++py)
    for (int px = 0; px < 32; ++px) {
      size_t i = static_cast<size_t>(py) * 32 + px;
      // x = 2 (px + 0.5) / 32 - 1 covers u = (x + 1.5) / 3; a quarter pixel of jitter.
      double x = 2.0 * (px + 0.5) / 32 - 1;
      EXPECT_NEAR(s->data[i], (x + 1.5) / 3, 0.25 * 2.0 / 32 / 3) << px << "," << py;
      const float* N = &n->data[i * 3];
      float len = std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
      ASSERT_GT(len, 0);
      EXPECT_NEAR(N[2] / len, -1.f, 1e-5f);
    }
}

TEST(Hider, FloatAndSixteenBitFilesKeepTheirRange) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "slvk_hider_test";
  fs::create_directories(dir);
  std::string exr = (dir / "hdr.exr").string(), tif16 = (dir / "sixteen.tif").string();
  // Colours above one survive a float file exactly (full-float samples).
  render(std::string(kOrtho) + "Display \"" + exr +
             "\" \"file\" \"rgba\"\nQuantize \"rgba\" 0 0 0 0\nWorldBegin\n"
             "Surface \"constant\"\nColor [4 2 0.5]\nPolygon \"P\" [-2 -2 2 2 -2 2 2 2 2 -2 2 2]\n"
             "WorldEnd\n",
         true);
  auto in = OIIO::ImageInput::open(exr);
  ASSERT_TRUE(in) << OIIO::geterror();
  std::vector<float> px(32 * 32 * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  in->close();
  EXPECT_NEAR(px[0], 4.f, 4e-3f);  // EXR stores half floats
  EXPECT_NEAR(px[1], 2.f, 2e-3f);
  EXPECT_NEAR(px[2], 0.5f, 1e-3f);
  EXPECT_NEAR(px[3], 1.f, 1e-3f);
  // Quantize "rgba" 65535: a 16-bit file holding round(65535 v).
  render(
      std::string(kOrtho) + "Display \"" + tif16 +
          "\" \"file\" \"rgb\"\nQuantize \"rgba\" 65535 0 65535 0\nWorldBegin\n"
          "Surface \"constant\"\nColor [0.5 0.25 1]\nPolygon \"P\" [-2 -2 2 2 -2 2 2 2 2 -2 2 2]\n"
          "WorldEnd\n",
      true);
  auto in16 = OIIO::ImageInput::open(tif16);
  ASSERT_TRUE(in16);
  EXPECT_EQ(in16->spec().format, OIIO::TypeDesc::UINT16);
  EXPECT_EQ(in16->spec().nchannels, 3);
  std::vector<uint16_t> v(32 * 32 * 3);
  ASSERT_TRUE(in16->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT16, v.data()));
  in16->close();
  EXPECT_EQ(v[0], 32768);
  EXPECT_EQ(v[1], 16384);
  EXPECT_EQ(v[2], 65535);
}

TEST(Hider, DisplaysAsClassicScenesWriteThem) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "slvk_display_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string main = (dir / "main.tif").string(), sixteen = (dir / "own16.tif").string();
  std::string missing = (dir / "nosuch.tif").string();
  // A sphere of radius 1.4 before an orthographic camera: N is as long as dPdu x dPdv
  // when diced; Cs is the Color; the second display quantises on its own to 16 bits; an
  // inline declaration names the output variable; a mode no shader gives writes nothing.
  Frame f = render(
      std::string(kOrtho) + "Display \"" + main + "\" \"file\" \"rgb\"\nDisplay \"+" + sixteen +
          "\" \"file\" \"rgb\" \"quantize\" [0 65535 0 65535] \"dither\" [0]\n"
          "Display \"+" +
          (dir / "cs.tif").string() + "\" \"file\" \"Cs\"\n" + "Display \"+" +
          (dir / "n.tif").string() + "\" \"file\" \"N\"\n" + "Display \"+" + missing +
          "\" \"file\" \"float nosuchvar\"\n" + "Display \"+" + (dir / "v.tif").string() +
          "\" \"file\" \"varying float s\"\n"
          "WorldBegin\nSurface \"constant\"\nColor [0.5 0.25 1]\n"
          "Sphere 1.4 -1.4 1.4 360\nWorldEnd\n",
      true);
  ASSERT_EQ(f.frames, 1);
  const auto* cs = f.image.aov("Cs");
  const auto* n = f.image.aov("N");
  ASSERT_TRUE(cs && n);
  EXPECT_TRUE(f.image.aov("s")) << "\"varying float s\" is the output variable s";
  size_t centre = static_cast<size_t>(16) * 32 + 16;
  EXPECT_NEAR(cs->data[centre * 3], 0.5f, 1e-6f);
  EXPECT_NEAR(cs->data[centre * 3 + 1], 0.25f, 1e-6f);
  EXPECT_NEAR(cs->data[centre * 3 + 2], 1.f, 1e-6f);
  for (size_t i = 0; i < 32 * 32; ++i) {
    const float* N = &n->data[i * 3];
    float len = std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    if (f.image.rgba[i * 4 + 3] > 0.99f) {
      EXPECT_NEAR(len, 1.f, 1e-4f) << "pixel " << i;
    }
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_NE(f.allMessages().find("'nosuchvar' is neither a global variable"), std::string::npos)
      << f.allMessages();
  auto in16 = OIIO::ImageInput::open(sixteen);
  ASSERT_TRUE(in16) << OIIO::geterror();
  EXPECT_EQ(in16->spec().format, OIIO::TypeDesc::UINT16);
  std::vector<uint16_t> v(32 * 32 * 3);
  ASSERT_TRUE(in16->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT16, v.data()));
  in16->close();
  EXPECT_EQ(v[centre * 3], 32768);
  EXPECT_EQ(v[centre * 3 + 1], 16384);
  auto in8 = OIIO::ImageInput::open(main);
  ASSERT_TRUE(in8);
  EXPECT_EQ(in8->spec().format, OIIO::TypeDesc::UINT8) << "Quantize \"rgba\" stays 8-bit";
  in8->close();
}

const char* kLitSphere =
    "Format 48 48 1\nProjection \"perspective\" \"fov\" [40]\nPixelSamples 2 2\n"
    "Translate 0 0 4\nWorldBegin\nLightSource \"distantlight\" 1 \"from\" [-1 1 -1] "
    "\"to\" [0 0 0]\nLightSource \"ambientlight\" 2 \"intensity\" [0.1]\n"
    "Surface \"plastic\"\nColor [0.8 0.5 0.2]\nSphere 1 -1 1 360\n"
    "AttributeBegin\nTranslate 0 -1 0\nRotate 90 1 0 0\nDisk 0 3 360\nAttributeEnd\nWorldEnd\n";

TEST(Hider, CropWindowRendersThatPartOfTheFrame) {
  Frame full = render(kLitSphere);
  Frame crop = render(std::string("CropWindow 0.25 0.75 0.5 1\n") + kLitSphere);
  ASSERT_EQ(crop.image.width, 24);
  ASSERT_EQ(crop.image.height, 24);
  EXPECT_EQ(crop.image.originX, 12);
  EXPECT_EQ(crop.image.originY, 24);
  double worst = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      for (int c = 0; c < 4; ++c)
        worst = std::max(
            worst, std::abs(static_cast<double>(
                       crop.image.rgba[(static_cast<size_t>(y) * 24 + x) * 4 + c] -
                       full.image.rgba[(static_cast<size_t>(y + 24) * 48 + x + 12) * 4 + c])));
  EXPECT_LT(worst, 1e-5);
}

TEST(Hider, BucketsGiveTheImageOfOneBucket) {
  // Without occlusion culling, which culls per bucket, so that every grid is shaded
  // whatever the buckets.
  std::string noCulls = "Option \"hider\" \"occlusion\" [0]\n";
  Frame one = render(noCulls + kLitSphere);
  Frame many = render(noCulls + "Option \"limits\" \"bucketsize\" [16 16]\n" + kLitSphere);
  EXPECT_EQ(one.stats.buckets, 1);
  EXPECT_EQ(many.stats.buckets, 9);
  EXPECT_GT(many.stats.gridsReshaded, 0);  // grids reaching into several buckets
  EXPECT_EQ(many.stats.grids, one.stats.grids);
  ASSERT_EQ(many.image.rgba.size(), one.image.rgba.size());
  double worst = 0, sum = 0;
  for (size_t i = 0; i < one.image.rgba.size(); ++i) {
    double d = std::abs(static_cast<double>(many.image.rgba[i] - one.image.rgba[i]));
    worst = std::max(worst, d);
    sum += d;
  }
  // Only samples on an edge shared by two micropolygons may pick the other one.
  EXPECT_LT(sum / static_cast<double>(one.image.rgba.size()), 1e-4);
  EXPECT_LT(worst, 0.05);
}

TEST(Hider, ErrorHandlerPolicies) {
  Frame ignored = render("ErrorHandler \"ignore\"\nBogus 1\nFormat 8 8 1\nWorldBegin\nWorldEnd\n");
  EXPECT_EQ(ignored.frames, 1);
  for (auto& m : ignored.messages) EXPECT_EQ(m.find("Bogus"), std::string::npos) << m;
  Frame printed = render("Bogus 1\nFormat 8 8 1\nWorldBegin\nWorldEnd\n");
  ASSERT_FALSE(printed.messages.empty());
  EXPECT_NE(printed.messages[0].find("test.rib:1: error: unknown RIB request 'Bogus'"),
            std::string::npos)
      << printed.messages[0];
  Frame aborted = render(
      "ErrorHandler \"abort\"\nFormat 8 8 1\nWorldBegin\nBogus 1\nSphere 1 -1 1 360\nWorldEnd\n");
  EXPECT_EQ(aborted.frames, 0);
}

TEST(Hider, FrameBlocksRestoreTheirOptions) {
  Frame f = render(
      "Format 20 10 1\nFrameBegin 1\nFormat 16 16 1\nWorldBegin\nWorldEnd\nFrameEnd\n"
      "FrameBegin 2\nWorldBegin\nWorldEnd\nFrameEnd\n");
  ASSERT_EQ(f.frames, 2);
  EXPECT_EQ(f.widths[0], 16);
  EXPECT_EQ(f.widths[1], 20);  // the option set before the frames
}

}  // namespace

namespace {

TEST(Hider, DepthOfFieldBlursByTheCircleOfConfusion) {
  // A white square of half-width 0.5 at depth 5, fov 40 on 64x64: 8.79 pixels wide
  // on each side of the centre (raster scale 87.9 per screen unit). Focused at 2.5
  // with a lens of radius 0.5 / (2 * 2) = 0.125, a point at depth 5 blurs over a
  // circle of 0.125 * (1/2.5 - 1/5) * 87.9 = 2.2 pixels.
  auto scene = [](const std::string& dof) {
    return "Format 64 64 1\nProjection \"perspective\" \"fov\" [40]\nPixelSamples 6 6\n"
           "PixelFilter \"box\" 1 1\n" +
           dof +
           "WorldBegin\nSurface \"constant\"\n"
           "Polygon \"P\" [-0.5 -0.5 5  0.5 -0.5 5  0.5 0.5 5  -0.5 0.5 5]\nWorldEnd\n";
  };
  Frame sharp = render(scene(""));
  Frame focused = render(scene("DepthOfField 2 0.5 5\n"));
  Frame blurred = render(scene("DepthOfField 2 0.5 2.5\n"));
  ASSERT_TRUE(blurred.messages.empty()) << blurred.messages[0];
  double f = 1 / std::tan(20 * M_PI / 180) * 32, half = 0.5 / 5 * f, coc = 0.125 * 0.2 * f;
  auto alpha = [](const Frame& fr, int x, int y) { return fr.image.rgba[(y * 64 + x) * 4 + 3]; };
  double sumSharp = 0, sumBlur = 0, sumFocused = 0;
  int ring = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      double d = std::max(std::abs(x + 0.5 - 32), std::abs(y + 0.5 - 32));
      sumSharp += alpha(sharp, x, y);
      sumBlur += alpha(blurred, x, y);
      sumFocused += alpha(focused, x, y);
      // In focus the lens changes nothing.
      ASSERT_NEAR(alpha(focused, x, y), alpha(sharp, x, y), 0.2) << x << "," << y;
      if (d < half - coc - 1) {
        ASSERT_NEAR(alpha(blurred, x, y), 1.f, 1e-6f) << x << "," << y;
      }
      if (d > half + coc + 1) {
        ASSERT_EQ(alpha(blurred, x, y), 0.f) << x << "," << y;
      }
      // Outside the pinhole image but within the blur: some of the lens sees the square.
      if (d > half + 0.5 && d < half + coc - 0.5 && alpha(sharp, x, y) == 0.f) {
        ASSERT_GT(alpha(blurred, x, y), 0.f) << x << "," << y;
        ++ring;
      }
    }
  EXPECT_GT(ring, 20);
  // Blur moves coverage around but keeps it: the square's area in pixels.
  double area = 4 * half * half;
  EXPECT_NEAR(sumSharp, area, 0.01 * area);
  EXPECT_NEAR(sumFocused, area, 0.01 * area);
  EXPECT_NEAR(sumBlur, area, 0.02 * area);
}

}  // namespace

namespace {

TEST(Hider, GeometryThroughTheEyePlaneIsSplitAndBounded) {
  // A wavy bicubic patch six units wide whose middle passes through the camera: the
  // parts crossing the eye plane are split and dropped at the limit, the rest diced by
  // what lies on the screen. It renders in a bounded number of grids and fills the frame.
  Frame f = render(
      "Format 64 64 1\nProjection \"perspective\" \"fov\" [30]\nPixelSamples 2 2\n"
      "Translate 0 0 1\nWorldBegin\nSurface \"constant\"\nScale 3 3 3\n"
      "Patch \"bicubic\" \"P\" [-3 -3 0  -1 -3 1  1 -3 -1  3 -3 0  -3 -1 1  -1 -1 -2  1 -1 2  "
      "3 -1 1  -3 1 0  -1 1 2  1 1 -2  3 1 0  -3 3 0  -1 3 1  1 3 -1  3 3 0]\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  EXPECT_LT(f.stats.grids, 20000);
  double covered = 0;
  for (size_t i = 3; i < f.image.rgba.size(); i += 4) covered += f.image.rgba[i];
  EXPECT_GT(covered, 0.5 * 64 * 64);
}

}  // namespace
