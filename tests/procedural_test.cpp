// Procedural primitives from RIB: DelayedReadArchive, RunProgram (a helper program that
// stays running) and DynamicLoad (a library of the tests' own, procedural_dso.cpp),
// each in an attribute block of its own, given the bound's raster area as its detail,
// run when a bucket first reaches the bound with nothing drawn in front of it, and
// never when the bound lies outside the frame or behind what was drawn.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_util.h"

namespace {

namespace fs = std::filesystem;

// A folder of this test's own (ctest runs tests in parallel processes).
fs::path folder() {
  fs::path d =
      fs::temp_directory_path() /
      ("slvk_proc_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
       "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
std::string read(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

slvk::test::RibFrame render(const std::string& body, const std::string& head = "") {
  return slvk::test::renderOrtho64("Surface \"constant\"\n" + body, head);
}
const float* pixel(const slvk::test::RibFrame& f, float x, float y) {
  return slvk::test::orthoPixel(f, x, y);
}
constexpr double kPi = 3.14159265358979;

TEST(Procedural, DelayedReadArchiveKeepsItsAttributesToItself) {
  fs::path d = folder();
  write(d / "red.rib", "Color [1 0 0]\nTranslate 1 0 0\nSphere 0.5 -0.5 0.5 360\n");
  auto f = render("Procedural \"DelayedReadArchive\" [\"" + (d / "red.rib").string() +
                  "\"] [0.5 1.5 -0.5 0.5 -0.5 0.5]\nSphere 0.5 -0.5 0.5 360\n");
  EXPECT_EQ(f.allMessages(), "");
  EXPECT_NEAR(pixel(f, 1, 0)[0], 1, 1e-4);  // the archive's red sphere at x = 1
  EXPECT_NEAR(pixel(f, 1, 0)[1], 0, 1e-4);
  EXPECT_NEAR(pixel(f, 0, 0)[1], 1, 1e-4);  // and after it, white at the origin
  EXPECT_NEAR(f.coverage(), 2 * kPi * 0.25 * 256, 8);
  // Off the frame, it is not read (this file does not exist); on the frame, it is.
  auto off = render("Procedural \"DelayedReadArchive\" [\"" + (d / "none.rib").string() +
                    "\"] [10 11 10 11 -1 1]\n");
  EXPECT_EQ(off.allMessages(), "");
  auto on = render("Procedural \"DelayedReadArchive\" [\"" + (d / "none.rib").string() +
                   "\"] [-1 1 -1 1 -1 1]\n");
  EXPECT_NE(on.allMessages().find("cannot read"), std::string::npos) << on.allMessages();
  fs::remove_all(d);
}

TEST(Procedural, RunProgramAnswersEachRequestAndStaysRunning) {
  fs::path d = folder();
  // Reads "detail radius" lines; answers a sphere of that radius, then the byte 0377.
  write(d / "helper.sh",
        "while read detail data; do\n"
        "  echo \"$$ $detail\" >> \"$1\"\n"
        "  printf 'Sphere %s -%s %s 360\\n' \"$data\" \"$data\" \"$data\"\n"
        "  printf '\\377'\n"
        "done\n");
  std::string program = "sh " + (d / "helper.sh").string() + " " + (d / "log.txt").string();
  auto f = render("Procedural \"RunProgram\" [\"" + program +
                  "\" \"0.5\"] [-0.5 0.5 -0.5 0.5 -0.5 0.5]\n"
                  "Translate 1.2 0 0\nProcedural \"RunProgram\" [\"" +
                  program + "\" \"0.25\"] [-0.25 0.25 -0.25 0.25 -0.25 0.25]\n");
  EXPECT_EQ(f.allMessages(), "");
  EXPECT_NEAR(f.coverage(), kPi * (0.25 + 0.0625) * 256, 8);
  // One process answered both, each with the bound's raster area as its detail.
  std::istringstream log(read(d / "log.txt"));
  std::string pid1, pid2;
  double detail1 = 0, detail2 = 0;
  log >> pid1 >> detail1 >> pid2 >> detail2;
  EXPECT_EQ(pid1, pid2);
  EXPECT_NEAR(detail1, 16 * 16, 1e-3);
  EXPECT_NEAR(detail2, 8 * 8, 1e-3);
  // A program that ends without answering is named, and the rest renders.
  auto dead = render(
      "Procedural \"RunProgram\" [\"true\" \"\"] [-1 1 -1 1 -1 1]\nSphere 0.5 -0.5 0.5 360\n");
  EXPECT_NE(dead.allMessages().find("ended before the end of its answer"), std::string::npos)
      << dead.allMessages();
  EXPECT_NE(dead.allMessages().find("test.rib:"), std::string::npos);
  EXPECT_NEAR(dead.coverage(), kPi * 0.25 * 256, 6);
  fs::remove_all(d);
}

TEST(Procedural, DynamicLoadCallsTheLibrarysRiFunctions) {
  fs::path d = folder();
  setenv("SLVK_TEST_DETAIL_FILE", (d / "detail.txt").c_str(), 1);
  auto f = render(std::string("Procedural \"DynamicLoad\" [\"") + SLVK_TEST_PROCEDURAL +
                  "\" \"0.5 0 1 0\"] [-0.5 0.5 -0.5 0.5 -0.5 0.5]\n"
                  "Translate 1.2 0 0\nSphere 0.25 -0.25 0.25 360\n");
  unsetenv("SLVK_TEST_DETAIL_FILE");
  EXPECT_EQ(f.allMessages(), "");
  EXPECT_NEAR(pixel(f, 0, 0)[1], 1, 1e-4);  // the library's green sphere
  EXPECT_NEAR(pixel(f, 0, 0)[0], 0, 1e-4);
  EXPECT_NEAR(pixel(f, 1.2f, 0)[0], 1, 1e-4);  // and after it, white again
  EXPECT_NEAR(std::stod(read(d / "detail.txt")), 256, 1e-3);
  auto missing = render("Procedural \"DynamicLoad\" [\"" + (d / "none.so").string() +
                        "\" \"\"] [-1 1 -1 1 -1 1]\n");
  EXPECT_NE(missing.allMessages().find("cannot load"), std::string::npos) << missing.allMessages();
  auto unknown = render("Procedural \"Teleport\" [\"x\"] [-1 1 -1 1 -1 1]\n");
  EXPECT_NE(unknown.allMessages().find("unknown type \"Teleport\""), std::string::npos);
  fs::remove_all(d);
}

TEST(Procedural, WaitsForABucketAndNeverRunsBehindAWall) {
  fs::path d = folder();
  write(d / "red.rib", "Color [1 0 0]\nSphere 0.5 -0.5 0.5 360\n");
  // The camera at z = -5: a wall over the whole frame at z = 0; in front of it, a red
  // sphere's archive; behind it, an archive that does not exist, which is never read.
  auto f = render(
      "Polygon \"P\" [-3 -3 0  3 -3 0  3 3 0  -3 3 0]\n"
      "AttributeBegin\nTranslate 0 0 -2\nProcedural \"DelayedReadArchive\" [\"" +
          (d / "red.rib").string() +
          "\"] [-0.5 0.5 -0.5 0.5 -0.5 0.5]\nAttributeEnd\n"
          "AttributeBegin\nTranslate 0 0 2\nProcedural \"DelayedReadArchive\" [\"" +
          (d / "none.rib").string() + "\"] [-1 1 -1 1 -1 1]\nAttributeEnd\n",
      "Option \"limits\" \"bucketsize\" [32 32]\n");
  EXPECT_EQ(f.allMessages(), "");
  EXPECT_EQ(f.stats.buckets, 4);
  // The red one once, in the first bucket (its bound reaches all four), which was then
  // drawn again; the other never.
  EXPECT_EQ(f.stats.proceduralsExpanded, 1);
  EXPECT_EQ(f.stats.proceduralRounds, 1);
  EXPECT_EQ(f.stats.proceduralsWaiting, 1);
  EXPECT_NEAR(pixel(f, 0, 0)[0], 1, 1e-4);
  EXPECT_NEAR(pixel(f, 0, 0)[1], 0, 1e-4);
  EXPECT_NEAR(pixel(f, 1.5f, 1.5f)[1], 1, 1e-4);  // the wall
  EXPECT_EQ(f.stats.byKind["Sphere"].primitives, 1);
  fs::remove_all(d);
}

TEST(Procedural, NestedAcrossBucketsEqualsTheSameRequestsReadAtOnce) {
  fs::path d = folder();
  // An archive that draws a sphere and names another archive, itself a procedural: the
  // second is expanded by the first bucket its bound reaches once the first has run.
  write(d / "inner.rib", "Translate 1 0 0\nColor [0 0 1]\nSphere 0.3 -0.3 0.3 360\n");
  write(d / "outer.rib",
        "Color [0 1 0]\nSphere 0.4 -0.4 0.4 360\n"
        "Procedural \"DelayedReadArchive\" [\"" +
            (d / "inner.rib").string() + "\"] [0.7 1.3 -0.3 0.3 -0.3 0.3]\n");
  const std::string head = "Option \"limits\" \"bucketsize\" [16 16]\n";
  auto later = render("Translate -0.5 -0.5 0\nProcedural \"DelayedReadArchive\" [\"" +
                          (d / "outer.rib").string() +
                          "\"] [-0.4 1.3 -0.4 0.4 -0.4 0.4]\nSphere 0.2 -0.2 0.2 360\n",
                      head);
  auto now = render(
      "Translate -0.5 -0.5 0\nAttributeBegin\nColor [0 1 0]\nSphere 0.4 -0.4 0.4 360\n"
      "AttributeBegin\nTranslate 1 0 0\nColor [0 0 1]\nSphere 0.3 -0.3 0.3 360\nAttributeEnd\n"
      "AttributeEnd\nSphere 0.2 -0.2 0.2 360\n",
      head);
  EXPECT_EQ(later.allMessages(), "");
  EXPECT_EQ(later.stats.buckets, 16);
  EXPECT_EQ(later.stats.proceduralsExpanded, 2);
  EXPECT_EQ(later.stats.proceduralsWaiting, 0);
  EXPECT_EQ(later.stats.byKind["Sphere"].primitives, 3);
  ASSERT_EQ(later.image.rgba.size(), now.image.rgba.size());
  float worst = 0;
  for (size_t i = 0; i < now.image.rgba.size(); ++i)
    worst = std::max(worst, std::abs(later.image.rgba[i] - now.image.rgba[i]));
  EXPECT_LT(worst, 1e-5f);
  // (the last sphere is inside the first)
  EXPECT_NEAR(later.coverage(), kPi * (0.16 + 0.09) * 256, 10);
  fs::remove_all(d);
}

TEST(Procedural, ThatBringsTransparencyRedrawsItsBucketAsIfReadAtOnce) {
  fs::path d = folder();
  // What it makes needs the hider's fragments, which the frame before it did not: the
  // bucket is drawn again from the start with them.
  write(d / "glass.rib", "Opacity [0.5 0.5 0.5]\nColor [0 0 1]\nSphere 0.6 -0.6 0.6 360\n");
  const std::string wall = "Polygon \"P\" [-3 -3 1  3 -3 1  3 3 1  -3 3 1]\n";
  auto later = render(wall + "Procedural \"DelayedReadArchive\" [\"" + (d / "glass.rib").string() +
                      "\"] [-0.6 0.6 -0.6 0.6 -0.6 0.6]\n");
  auto now = render(wall + "ReadArchive \"" + (d / "glass.rib").string() + "\"\n");
  EXPECT_EQ(later.allMessages(), "");
  EXPECT_EQ(later.stats.proceduralsExpanded, 1);
  ASSERT_EQ(later.image.rgba.size(), now.image.rgba.size());
  float worst = 0;
  for (size_t i = 0; i < now.image.rgba.size(); ++i)
    worst = std::max(worst, std::abs(later.image.rgba[i] - now.image.rgba[i]));
  EXPECT_LT(worst, 1e-5f);
  // The white wall through both sides of the glass, a half each.
  EXPECT_NEAR(pixel(later, 0, 0)[0], 0.25, 1e-3);
  EXPECT_NEAR(pixel(later, 0, 0)[2], 1.0, 1e-3);
  fs::remove_all(d);
}

TEST(Procedural, ABoundAroundTheEyeReachesEveryBucket) {
  fs::path d = folder();
  // Perspective, the bound holding the camera: its raster bound is the whole plane,
  // and the sphere it makes in front of the eye is drawn in every bucket it covers.
  write(d / "ahead.rib", "Translate 0 0 3\nSphere 1 -1 1 360\n");
  auto f = slvk::test::renderRib(
      "Format 64 64 1\nProjection \"perspective\" \"fov\" [60]\nPixelSamples 2 2\n"
      "Option \"limits\" \"bucketsize\" [16 16]\nWorldBegin\nSurface \"constant\"\n"
      "Procedural \"DelayedReadArchive\" [\"" +
      (d / "ahead.rib").string() + "\"] [-5 5 -5 5 -5 5]\nWorldEnd\n");
  EXPECT_EQ(f.allMessages(), "");
  EXPECT_EQ(f.stats.proceduralsExpanded, 1);
  // A sphere of radius 1 at distance 3 under a 60 degree field of view: its silhouette's
  // half-angle is asin(1/3), so its disc on the screen has radius tan(asin(1/3)) /
  // tan(30 deg) of the half-width (32 pixels).
  double r = std::tan(std::asin(1.0 / 3)) / std::tan(kPi / 6) * 32;
  EXPECT_NEAR(f.coverage(), kPi * r * r, 0.03 * kPi * r * r);
  fs::remove_all(d);
}

}  // namespace
