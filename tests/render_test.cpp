// Whole renders against analytic results, and the RIB reader's error handling.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "image/write_image.h"
#include "render/renderer.h"
#include "ri/rib_reader.h"
#include "scene/demo_scene.h"
#include "shade/shader_library.h"
#include "test_util.h"

namespace {

struct Render {
  slvk::ShaderLibrary shaders;
  std::vector<std::string> messages;
  slvk::RenderedImage image;
  int frames = 0;
  int ribErrors = 0;
  slvk::FrameStats stats;
  void rib(const std::string& file) {
    slvk::Renderer r(slvk::test::context(), shaders);
    r.writeFiles = false;
    slvk::Scene scene(shaders, [&](const std::string& m) { messages.push_back(m); });
    scene.setRenderer([&](const slvk::Scene& s) {
      image = r.render(s, "");
      stats = r.stats();
      ++frames;
    });
    ribErrors = slvk::readRib(scene, std::string(SLVK_SOURCE_DIR) + "/tests/scenes/" + file);
  }
  std::string allMessages() const {
    std::string s;
    for (auto& m : messages) s += m + "\n";
    return s;
  }
};

TEST(Render, MatteSphereFollowsLambertsLaw) {
  auto& ctx = slvk::test::context();
  int before = ctx.validationErrors();
  Render r;
  r.rib("matte_sphere.rib");
  ASSERT_EQ(r.frames, 1) << r.allMessages();
  EXPECT_TRUE(r.messages.empty()) << r.allMessages();
  ASSERT_EQ(r.image.width, 200);
  int inside = 0;
  double worst = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      double sx = -1.25 + 2.5 * (x + 0.5) / 200, sy = 1.25 - 2.5 * (y + 0.5) / 200;
      double rr = std::sqrt(sx * sx + sy * sy);
      const float* px = &r.image.rgba[(static_cast<size_t>(y) * 200 + x) * 4];
      if (rr < 0.97) {
        double want = 0.9 * std::sqrt(1 - rr * rr);
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(px[c] - want));
        EXPECT_NEAR(px[3], 1.0, 1e-6);
        ++inside;
      } else if (rr > 1.02) {
        EXPECT_EQ(px[3], 0.f) << x << "," << y;
        EXPECT_EQ(px[0], 0.f);
      }
    }
  EXPECT_GT(inside, 18500);
  EXPECT_LT(worst, 2.0 / 255) << "worst error " << worst * 255 << "/255";
  EXPECT_EQ(ctx.validationErrors(), before);
}

TEST(Render, RibErrorsAreNamedAndTheRestRenders) {
  Render r;
  r.rib("errors.rib");
  ASSERT_EQ(r.frames, 1);
  std::string m = r.allMessages();
  EXPECT_NE(m.find("errors.rib:4: error: unknown RIB request 'Bogus'"), std::string::npos) << m;
  EXPECT_NE(m.find("errors.rib:7: warning: shader 'no_such_shader' not found"), std::string::npos)
      << m;
  EXPECT_NE(m.find("errors.rib:9: error: Color expects 3 numbers"), std::string::npos) << m;
  EXPECT_NE(m.find("errors.rib:10: warning: parameter 'Kd' of 'plastic' is float and needs 1"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("has no parameter 'nonexistent'"), std::string::npos) << m;
  EXPECT_NE(m.find("errors.rib:8: error: Sphere expects a number as argument 4"), std::string::npos)
      << m;
  // The well-formed sphere still renders, with plastic.
  float centre = r.image.rgba[(24 * 64 + 32) * 4 + 3];
  EXPECT_EQ(centre, 1.f);
  EXPECT_EQ(r.stats.kernelsBuilt, 1);
}

TEST(Render, TruncatedRibStillRendersWhatItHas) {
  slvk::ShaderLibrary shaders;
  std::vector<std::string> msgs;
  slvk::Scene scene(shaders, [&](const std::string& m) { msgs.push_back(m); });
  int frames = 0;
  scene.setRenderer([&](const slvk::Scene&) { ++frames; });
  int errors = slvk::readRibText(scene, "cut.rib", "WorldBegin\nSphere 1 -1 1 360\nSurface \"pla");
  EXPECT_GE(errors, 1);
  EXPECT_EQ(frames, 0);
  ASSERT_FALSE(msgs.empty());
  EXPECT_NE(msgs[0].find("cut.rib:3: error: unterminated string"), std::string::npos) << msgs[0];
}

TEST(Render, DemoSceneRendersTheTeapot) {
  slvk::ShaderLibrary shaders;
  slvk::Renderer renderer(slvk::test::context(), shaders);
  renderer.writeFiles = false;
  slvk::Scene scene(shaders, nullptr);
  slvk::RenderedImage img;
  scene.setRenderer([&](const slvk::Scene& s) {
    slvk::Scene& m = const_cast<slvk::Scene&>(s);
    m.options.xres = 160;
    m.options.yres = 120;
    m.options.samplesX = m.options.samplesY = 2;
    img = renderer.render(s, "");
  });
  slvk::buildDemoScene(scene, "");
  ASSERT_EQ(img.width, 160);
  // The teapot's body (centre) is red-orange; the lit ground is grey; the sky is empty.
  const float* body = &img.rgba[(60 * 160 + 75) * 4];
  EXPECT_GT(body[0], body[1] * 1.5f);
  EXPECT_GT(body[0], 0.05f);
  const float* sky = &img.rgba[(3 * 160 + 150) * 4];
  EXPECT_EQ(sky[3], 0.f);
  EXPECT_EQ(renderer.stats().kernelsBuilt, 2);
  EXPECT_GT(renderer.stats().micropolygons, 10000);
}

}  // namespace

namespace {

TEST(Render, DisplacementGrowsTheSilhouette) {
  Render r;
  r.shaders.addSearchDir(std::string(SLVK_SOURCE_DIR) + "/tests/shaders");
  r.rib("displaced_sphere.rib");
  ASSERT_EQ(r.frames, 1) << r.allMessages();
  EXPECT_TRUE(r.messages.empty()) << r.allMessages();
  double covered = 0;
  for (int i = 0; i < 200 * 200; ++i) covered += r.image.rgba[static_cast<size_t>(i) * 4 + 3];
  double pixelArea = (3.0 / 200) * (3.0 / 200);
  double expected = M_PI * 1.25 * 1.25 / pixelArea;
  EXPECT_NEAR(covered, expected, 0.01 * expected);
  EXPECT_EQ(r.stats.kernelsBuilt, 2);  // the surface and the displacement
}

}  // namespace

namespace {

TEST(Render, AtmosphereAndImager) {
  Render r;
  r.rib("fog_background.rib");
  ASSERT_EQ(r.frames, 1) << r.allMessages();
  EXPECT_TRUE(r.messages.empty()) << r.allMessages();
  // Centre pixel: the sphere's nearest point at z = 4; orthographic I = (0, 0, z).
  const float* c = &r.image.rgba[(32 * 64 + 32) * 4];
  double d = 1 - std::exp(-4.0 / 5);
  EXPECT_NEAR(c[0], 1.0, 0.02);    // white mixed with red fog: red stays 1
  EXPECT_NEAR(c[1], 1 - d, 0.02);  // green fades by the fog
  EXPECT_NEAR(c[3], 1.0, 1e-6);
  // A corner pixel: nothing there, the background imager fills it with blue.
  const float* k = &r.image.rgba[0];
  EXPECT_NEAR(k[0], 0.0, 1e-6);
  EXPECT_NEAR(k[2], 1.0, 1e-6);
  EXPECT_NEAR(k[3], 1.0, 1e-6);
}

TEST(Render, AnAtmosphereIsAppliedOncePerPoint) {
  // Fog over a plane at depth 5, seen orthographically: every point is 5 from the eye,
  // so every pixel is exp(-5/5) of white. The grids' point counts are no multiples of
  // the lanes a workgroup runs at once; lanes past a grid's points that wrote the point
  // they repeat applied the fog to it a second time.
  auto f = slvk::test::renderRib(
      "Format 61 47 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\n"
      "PixelSamples 2 2\nPixelFilter \"box\" 1 1\nQuantize \"rgba\" 0 0 0 0\n"
      "Translate 0 0 5\nWorldBegin\nColor [1 1 1]\nSurface \"constant\"\n"
      "Atmosphere \"fog\" \"distance\" [5] \"background\" [0 0 0]\n"
      "Patch \"bilinear\" \"P\" [-2 -2 0  2 -2 0  -2 2 0  2 2 0]\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1) << f.allMessages();
  double worst = 0;
  for (size_t i = 0; i < f.image.rgba.size(); i += 4)
    worst = std::max(worst, std::abs(f.image.rgba[i + 1] - std::exp(-1.0)));
  EXPECT_LT(worst, 1e-4);
}

}  // namespace

namespace {

// Renders RIB text; the messages it caused go to msgs.
slvk::RenderedImage renderRibText(const std::string& rib, std::vector<std::string>& msgs) {
  slvk::test::RibFrame f = slvk::test::renderRib(rib);
  msgs.insert(msgs.end(), f.messages.begin(), f.messages.end());
  return f.image;
}

// Covered area (in screen units) of one primitive seen orthographically from -z.
double coverage(const std::string& primitive, const std::string& transform = "") {
  std::vector<std::string> msgs;
  slvk::RenderedImage img = renderRibText(
      "Format 256 256 1\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\n"
      "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nTranslate 0 0 5\nWorldBegin\n" +
          transform + "\nSurface \"constant\"\n" + primitive + "\nWorldEnd\n",
      msgs);
  EXPECT_TRUE(msgs.empty()) << msgs.front();
  double sum = 0;
  for (size_t i = 0; i < img.rgba.size(); i += 4) sum += img.rgba[i + 3];
  return sum * (4.0 / 256) * (4.0 / 256);
}

TEST(Render, QuadricCoverageMatchesAnalyticAreas) {
  EXPECT_NEAR(coverage("Disk 0 1 360"), M_PI, 0.01 * M_PI);
  EXPECT_NEAR(coverage("Disk 0 1.5 90"), M_PI * 2.25 / 4, 0.01 * M_PI * 2.25 / 4);
  EXPECT_NEAR(coverage("Sphere 1 -1 1 180"), M_PI / 2, 0.01 * M_PI / 2);
  // A cylinder seen from its side is a 2r x height rectangle.
  EXPECT_NEAR(coverage("Cylinder 0.5 -1 1 360", "Rotate 90 1 0 0"), 2.0, 0.02);
  // A torus seen along its axis is an annulus.
  double annulus = M_PI * (1.5 * 1.5 - 0.5 * 0.5);
  EXPECT_NEAR(coverage("Torus 1 0.5 0 360 360"), annulus, 0.01 * annulus);
  // A cone and a paraboloid along their axes cover their base disks.
  EXPECT_NEAR(coverage("Cone 1 1 360"), M_PI, 0.01 * M_PI);
  EXPECT_NEAR(coverage("Paraboloid 1 0 1 360"), M_PI, 0.01 * M_PI);
  // A hyperboloid between two circles of radius 1 (a cylinder) from its side.
  EXPECT_NEAR(coverage("Hyperboloid 1 0 -0.5 1 0 0.5 360", "Rotate 90 1 0 0"), 2.0, 0.02);
}

TEST(Render, BicubicPatchesCoverTheirAnalyticSquares) {
  // Control points on a 4x4 lattice of spacing 1 around the origin. A B-spline patch
  // spans the middle cell only: the unit square. A Bezier patch spans the whole
  // lattice (its corners are control points): a 3x3 square. Catmull-Rom passes through
  // the inner points: the unit square again. With step 1, a 5x5 B-spline mesh gives
  // 2x2 patches spanning the middle 2x2.
  std::string lattice = "\"P\" [";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      lattice += std::to_string(i - 1.5) + " " + std::to_string(1.5 - j) + " 0 ";
  lattice += "]";
  EXPECT_NEAR(coverage("Basis \"b-spline\" 1 \"b-spline\" 1\nPatch \"bicubic\" " + lattice), 1.0,
              0.01);
  EXPECT_NEAR(coverage("Patch \"bicubic\" " + lattice), 9.0, 0.05);
  EXPECT_NEAR(coverage("Basis \"catmull-rom\" 1 \"catmull-rom\" 1\nPatch \"bicubic\" " + lattice),
              1.0, 0.01);
  std::string mesh = "\"P\" [";
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) mesh += std::to_string(i - 2) + " " + std::to_string(2 - j) + " 0 ";
  mesh += "]";
  EXPECT_NEAR(
      coverage("Basis \"b-spline\" 1 \"b-spline\" 1\nPatchMesh \"bicubic\" 5 \"nonperiodic\" "
               "5 \"nonperiodic\" " +
               mesh),
      4.0, 0.04);
}

}  // namespace

namespace {

TEST(Render, SidesOneCullsBackFaces) {
  // The disk's normal (+z) points away from the eye: one-sided, it disappears; with
  // its orientation reversed it faces the eye again.
  EXPECT_NEAR(coverage("Disk 0 1 360", "Sides 2"), M_PI, 0.01 * M_PI);
  EXPECT_NEAR(coverage("Disk 0 1 360", "Sides 1"), 0.0, 1e-9);
  EXPECT_NEAR(coverage("Disk 0 1 360", "Sides 1 ReverseOrientation"), M_PI, 0.01 * M_PI);
  EXPECT_NEAR(coverage("Disk 0 1 360", "Sides 1 Orientation \"inside\""), M_PI, 0.01 * M_PI);
  // A closed sphere shows its outside either way.
  EXPECT_NEAR(coverage("Sphere 1 -1 1 360", "Sides 1"), M_PI, 0.01 * M_PI);
}

}  // namespace

namespace {

TEST(Render, PointsPolygonsAndObjectInstances) {
  // Two triangles sharing an edge make a 2 x 2 square.
  EXPECT_NEAR(coverage("PointsPolygons [3 3] [0 1 2 0 2 3] \"P\" [-1 -1 0 1 -1 0 1 1 0 -1 1 0]"),
              4.0, 0.04);
  // An object defined once (a unit disk) placed twice.
  EXPECT_NEAR(coverage("ObjectBegin 7 Disk 0 0.5 360 ObjectEnd "
                       "TransformBegin Translate -1 0 0 ObjectInstance 7 TransformEnd "
                       "TransformBegin Translate 1 0 0 ObjectInstance 7 TransformEnd"),
              2 * M_PI * 0.25, 0.02 * M_PI);
}

TEST(Render, ReadArchiveAndGzippedRib) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "slvk_archive_test";
  fs::create_directories(dir);
  {
    std::ofstream part(dir / "part.rib");
    part << "Surface \"constant\"\nDisk 0 1 360\n";
  }
  std::string main =
      "Format 64 64 1\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\nTranslate 0 0 5\n"
      "WorldBegin\nReadArchive \"part.rib\"\nWorldEnd\n";
  std::string gz = (dir / "scene.rib.gz").string();
  gzFile f = gzopen(gz.c_str(), "wb");
  ASSERT_TRUE(f);
  gzwrite(f, main.data(), static_cast<unsigned>(main.size()));
  gzclose(f);
  slvk::ShaderLibrary shaders;
  slvk::Renderer renderer(slvk::test::context(), shaders);
  renderer.writeFiles = false;
  std::vector<std::string> msgs;
  slvk::Scene scene(shaders, [&](const std::string& m) { msgs.push_back(m); });
  slvk::RenderedImage img;
  scene.setRenderer([&](const slvk::Scene& s) { img = renderer.render(s, ""); });
  EXPECT_EQ(slvk::readRib(scene, gz), 0);
  EXPECT_TRUE(msgs.empty()) << msgs.front();
  ASSERT_EQ(img.width, 64);
  EXPECT_EQ(img.rgba[(32 * 64 + 32) * 4 + 3], 1.f);  // the archived disk is there
}

}  // namespace

namespace {

TEST(Render, GeneralPolygonsAreConcaveAndHaveHoles) {
  // A 2 x 2 square with a 1 x 1 square hole: area 3.
  EXPECT_NEAR(coverage("GeneralPolygon [4 4] \"P\" [-1 -1 0 1 -1 0 1 1 0 -1 1 0 "
                       "-0.5 -0.5 0 -0.5 0.5 0 0.5 0.5 0 0.5 -0.5 0]"),
              3.0, 0.03);
  // A concave L of three unit squares.
  EXPECT_NEAR(coverage("GeneralPolygon [6] \"P\" [0 0 0 2 0 0 2 1 0 1 1 0 1 2 0 0 2 0]"), 3.0,
              0.03);
  // The same L through PointsGeneralPolygons, and two holes in one outline.
  EXPECT_NEAR(coverage("PointsGeneralPolygons [1] [6] [0 1 2 3 4 5] "
                       "\"P\" [0 0 0 2 0 0 2 1 0 1 1 0 1 2 0 0 2 0]"),
              3.0, 0.03);
  EXPECT_NEAR(coverage("GeneralPolygon [4 4 4] \"P\" [-1.5 -1 0 1.5 -1 0 1.5 1 0 -1.5 1 0 "
                       "-1 -0.5 0 -1 0.5 0 -0.2 0.5 0 -0.2 -0.5 0 "
                       "0.2 -0.5 0 0.2 0.5 0 1 0.5 0 1 -0.5 0]"),
              6.0 - 0.8 - 0.8, 0.05);
}

}  // namespace

namespace {

TEST(Render, MatteObjectsHideWithoutShowing) {
  // A matte disk in front of half of a visible disk: the covered area is what the
  // matte disk leaves of the one behind.
  std::string behind = "AttributeBegin Translate 0 0 1 Disk 0 1 360 AttributeEnd";
  EXPECT_NEAR(coverage(behind), M_PI, 0.01 * M_PI);
  double left = coverage("AttributeBegin Matte 1 Disk 0 1 180 AttributeEnd " + behind);
  EXPECT_NEAR(left, M_PI / 2, 0.01 * M_PI);
}

TEST(Render, ConstantShadingInterpolationIsFlatPerMicropolygon) {
  // With ShadingRate 400 each micropolygon spans about 20 pixels: constant shading
  // makes many neighbouring pixels identical, smooth shading does not.
  auto distinct = [](const std::string& mode) {
    std::vector<std::string> msgs;
    slvk::RenderedImage img = renderRibText(
        "Format 128 128 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\n"
        "PixelSamples 1 1\nPixelFilter \"box\" 1 1\nQuantize \"rgba\" 0 0 0 0\n"
        "Translate 0 0 5\nWorldBegin\nShadingRate 400\nShadingInterpolation \"" +
            mode + "\"\nSurface \"defaultsurface\"\nSphere 1.5 -1.5 1.5 360\nWorldEnd\n",
        msgs);
    EXPECT_TRUE(msgs.empty()) << msgs.front();
    std::set<float> values;
    for (int x = 0; x < 128; ++x) values.insert(img.rgba[(64 * 128 + x) * 4]);
    return values.size();
  };
  size_t flat = distinct("constant"), smooth = distinct("smooth");
  EXPECT_LT(flat * 3, smooth) << flat << " vs " << smooth;
}

}  // namespace

namespace {

TEST(Render, ExposureQuantizeAndFileFormats) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "slvk_output_test";
  fs::create_directories(dir);
  // A constant 0.25 grey filling the frame, exposed with gain 2 and gamma 1: 0.5.
  slvk::RenderedImage img;
  img.width = 8;
  img.height = 4;
  img.rgba.assign(8 * 4 * 4, 0.25f);
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 1;
  slvk::Options opt;
  opt.gain = 2;
  std::string png = (dir / "grey.png").string(), tif = (dir / "grey.tif").string();
  EXPECT_EQ(slvk::writeImage(img, opt, opt.displays[0], png), "");
  auto in = OIIO::ImageInput::open(png);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT8);
  std::vector<uint8_t> bytes(8 * 4 * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, bytes.data()));
  in->close();
  for (size_t i = 0; i < bytes.size(); i += 4) {
    EXPECT_NEAR(bytes[i], 128, 1);  // 0.5 * 255 with dither of half a step
    EXPECT_EQ(bytes[i + 3], 255);
  }
  // Quantize "rgba" 0 0 0 0: float output, no dither; gamma 2 gives sqrt.
  opt.quantOne = 0;
  opt.gain = 1;
  opt.gamma = 2;
  EXPECT_EQ(slvk::writeImage(img, opt, opt.displays[0], tif), "");
  auto tin = OIIO::ImageInput::open(tif);
  ASSERT_TRUE(tin);
  EXPECT_EQ(tin->spec().format, OIIO::TypeDesc::FLOAT);
  std::vector<float> f(8 * 4 * 4);
  ASSERT_TRUE(tin->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, f.data()));
  tin->close();
  EXPECT_FLOAT_EQ(f[0], 0.5f);
  EXPECT_FLOAT_EQ(f[3], 1.f);
  // A file that cannot be written is a clear message, not a crash.
  EXPECT_NE(slvk::writeImage(img, opt, opt.displays[0], "/nonexistent/dir/x.png"), "");
}

}  // namespace

namespace {

// An imager given a parameter its shader lacks: a warning, as on a Surface, and the
// frame still renders.
TEST(Render, AnUnknownImagerParameterIsAWarning) {
  auto f = slvk::test::renderRib(
      "Format 16 16 1\nImager \"background\" \"background\" [0.2 0.4 0.6] \"nosuch\" [1]\n"
      "Projection \"perspective\" \"fov\" 20\nTranslate 0 0 10\n"
      "WorldBegin\nSphere 1 -1 1 360\nWorldEnd\n");
  EXPECT_EQ(f.frames, 1);
  std::string all = f.allMessages();
  EXPECT_NE(all.find("no parameter 'nosuch'"), std::string::npos) << all;
  EXPECT_NEAR(f.image.rgba[0], 0.2f, 1e-3);  // a corner: the background
}

// The compiler's warnings (here a ray-tracing call's fallback) reach the render's log,
// once per shader.
TEST(Render, CompilerWarningsReachTheRenderLog) {
  auto dir = std::filesystem::temp_directory_path() / "slvk_render_warnings";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "tracer.sl") << "surface tracer() { Ci = trace(P, N); Oi = 1; }\n";
  auto f = slvk::test::renderRib("Option \"searchpath\" \"shader\" \"" + dir.string() +
                                 "\"\nFormat 16 16 1\nWorldBegin\nSurface \"tracer\"\n"
                                 "Sphere 1 -1 1 360\nTranslate 0 0 1\nSurface \"tracer\"\n"
                                 "Sphere 1 -1 1 360\nWorldEnd\n");
  int warned = 0;
  for (auto& m : f.messages) warned += m.find("ray tracing") != std::string::npos;
  EXPECT_EQ(warned, 1);
}

// Geometry "teapot" (the BMRT and Aqsis extension) draws Newell's teapot; an unknown
// Geometry is a warning.
TEST(Render, GeometryTeapotDrawsTheTeapot) {
  auto f = slvk::test::renderRib(
      "Format 64 48 1\nProjection \"perspective\" \"fov\" 40\nTranslate 0 -1 12\n"
      "Rotate -90 1 0 0\nWorldBegin\nSurface \"constant\"\nBasis \"catmull-rom\" 1 "
      "\"catmull-rom\" 1\nGeometry \"teapot\"\nGeometry \"cow\"\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  EXPECT_GT(f.coverage(), 64 * 48 * 0.05);  // a teapot's worth of the frame
  EXPECT_LT(f.coverage(), 64 * 48 * 0.6);
  EXPECT_GE(f.stats.grids, 32);  // every patch
  std::string all = f.allMessages();
  EXPECT_NE(all.find("Geometry \"cow\" is not known"), std::string::npos) << all;
}

}  // namespace

namespace {

// option() answers the spec's table from the frame: arrays and floats.
TEST(Render, OptionAnswersTheSpecsTable) {
  auto f = slvk::test::renderRib(
      "Option \"searchpath\" \"shader\" \"" + std::string(SLVK_SOURCE_DIR) +
      "/tests/shaders\"\n"
      "Format 40 30 1\nPixelSamples 3 2\nPixelFilter \"box\" 1 1\nClipping 0.5 70\n"
      "Exposure 1 1\nQuantize \"rgba\" 0 0 0 0\nProjection \"perspective\" \"fov\" 60\n"
      "WorldBegin\nAttributeBegin\n"
      "Surface \"opt\"\nTranslate 0 0 5\nPolygon \"P\" [-9 -9 0 9 -9 0 9 9 0 -9 9 0]\n"
      "AttributeEnd\nWorldEnd\n");
  ASSERT_EQ(f.frames, 1);
  for (auto& m : f.messages) ADD_FAILURE() << m;
  const float* px = &f.image.rgba[(15 * 40 + 20) * 4];
  EXPECT_NEAR(px[0], 40 + 30 * 0.001f, 1e-3);      // Format: xres + yres / 1000
  EXPECT_NEAR(px[1], 0.5f + 70 * 0.001f, 1e-4);    // Clipping
  EXPECT_NEAR(px[2], 3 * 10 + 2 + 4.f / 3, 1e-3);  // PixelSamples, FrameAspectRatio
}

// The previewer's edits of a kept scene: two lights with the same values share one
// instance (the scene's cache), and an edit of one leaves the other as it was.
// A thousand instances' records pass the uniform buffer's reach: the kernels read them
// as a storage buffer, and each square still shows its own instance's colour. Those
// behind come first, so the visible squares' records lie past the reach.
TEST(Render, InstancesPastTheUniformBuffersReachKeepTheirOwnParameters) {
  auto dir = std::filesystem::temp_directory_path() / "slvk_records_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "tinted.sl") << "surface tinted(color tint = 1) { Ci = tint; Oi = 1; }\n";
  auto squares = [&](int hidden) {
    std::string body;
    for (int i = 0; i < hidden; ++i)
      body += "AttributeBegin\nSurface \"tinted\" \"tint\" [" + std::to_string(i) +
              " 1 1]\nPolygon \"P\" [-2 -2 2  2 -2 2  2 2 2  -2 2 2]\nAttributeEnd\n";
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        float x0 = -2.f + static_cast<float>(x), y0 = -2.f + static_cast<float>(y);
        auto c = [](float v) { return std::to_string(v); };
        body += "AttributeBegin\nSurface \"tinted\" \"tint\" [" + c(0.25f * x) + " " +
                c(0.25f * y) + " 0.5]\nPolygon \"P\" [" + c(x0) + " " + c(y0) + " 0  " + c(x0 + 1) +
                " " + c(y0) + " 0  " + c(x0 + 1) + " " + c(y0 + 1) + " 0  " + c(x0) + " " +
                c(y0 + 1) + " 0]\nAttributeEnd\n";
      }
    return slvk::test::renderOrtho64(
        body, "Option \"searchpath\" \"shader\" \"" + dir.string() + ":&\"\n");
  };
  for (int hidden : {0, 1000}) {
    auto f = squares(hidden);
    ASSERT_EQ(f.frames, 1) << f.allMessages();
    EXPECT_EQ(f.stats.recordsUniform, hidden == 0) << f.stats.recordWords;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const float* px = slvk::test::orthoPixel(f, -1.5f + x, -1.5f + y);
        EXPECT_NEAR(px[0], 0.25f * x, 1e-6) << hidden << " hidden, square " << x << "," << y;
        EXPECT_NEAR(px[1], 0.25f * y, 1e-6) << hidden << " hidden, square " << x << "," << y;
        EXPECT_NEAR(px[2], 0.5f, 1e-6) << hidden << " hidden, square " << x << "," << y;
      }
  }
}

TEST(Render, AnEditOfOneOfTwoAlikeLightsLeavesTheOther) {
  slvk::ShaderLibrary shaders;
  std::unique_ptr<slvk::Scene> kept;
  slvk::Scene scene(shaders, [](const std::string& m) { ADD_FAILURE() << m; });
  scene.setRenderer([&](const slvk::Scene& s) { kept = std::make_unique<slvk::Scene>(s); });
  slvk::readRibText(scene, "two.rib",
                    "WorldBegin\nLightSource \"pointlight\" 1 \"intensity\" 2\n"
                    "LightSource \"pointlight\" 2 \"intensity\" 2\nSphere 1 -1 1 360\nWorldEnd\n");
  ASSERT_TRUE(kept);
  ASSERT_EQ(kept->lights().size(), 2u);
  EXPECT_EQ(kept->lights()[0].instance, kept->lights()[1].instance);
  slvk::ParamValue p = slvk::makeParam("intensity");
  p.floats = {5};
  int changed = kept->editInstances(
      [&](const slvk::Instance&, int light) { return light >= 0 && kept->lights()[light].id == 2; },
      {p});
  EXPECT_EQ(changed, 1);
  auto intensity = [](const slvk::Instance& i) {
    return slvk::findParam(i.params, "intensity")->floats[0];
  };
  EXPECT_EQ(intensity(*kept->lights()[0].instance), 2.f);
  EXPECT_EQ(intensity(*kept->lights()[1].instance), 5.f);
}

}  // namespace
