// Hostile scenes (issue 11): sizes past the limits are refused before anything is
// allocated, and numbers where integers are meant (1e30, -1e30) saturate instead of
// converting with undefined behaviour (the UBSan build checks that).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "ri/rib_reader.h"
#include "scene/scene.h"
#include "shade/shader_library.h"
#include "test_util.h"

namespace {

TEST(HostileRib, FormatPastTheLimitsIsRefusedBeforeAnyAllocation) {
  auto f = slvk::test::renderRib(
      "Format 32 24 1\nFormat 100000 100000 1\nFormat 30000 30000 1\nWorldBegin\nWorldEnd\n");
  EXPECT_EQ(f.image.width, 32);  // the last Format within the limits
  EXPECT_NE(f.allMessages().find("test.rib:2: error: Format 100000 100000 is past the limits"),
            std::string::npos)
      << f.allMessages();
  EXPECT_NE(f.allMessages().find("test.rib:3: error: Format 30000 30000 is past the limits"),
            std::string::npos)
      << f.allMessages();
}

TEST(HostileRib, ASceneThatOutgrowsTheMemoryLimitStopsWithAnError) {
  // 20,000 polygons under a limit of 1 MB (the process holds far more already): the
  // guard stops the scene at its first look, and nothing renders.
  std::string polygons;
  for (int i = 0; i < 20000; ++i) polygons += "Polygon \"P\" [0 0 0  1 0 0  1 1 0]\n";
  auto f = slvk::test::renderRib("Option \"limits\" \"memory\" [1]\nFormat 32 24 1\nWorldBegin\n" +
                                 polygons + "WorldEnd\n");
  EXPECT_EQ(f.frames, 0);
  EXPECT_NE(f.allMessages().find("past Option \"limits\" \"memory\" (1 MB)"), std::string::npos)
      << f.allMessages();
  EXPECT_NE(f.allMessages().find("test.rib:"), std::string::npos);
  // Under the default (80% of the machine's memory) the same scene renders.
  auto ok = slvk::test::renderRib("Format 32 24 1\nWorldBegin\n" + polygons + "WorldEnd\n");
  EXPECT_EQ(ok.frames, 1);
  EXPECT_TRUE(ok.messages.empty()) << ok.allMessages();
}

TEST(HostileRib, OneHugeArrayStopsAtTheMemoryLimitWhileItIsRead) {
  // Four million numbers in one Points call under a limit of 1 MB: the guard looks
  // inside the array (at its first 2^20 values), so the error names the array's line,
  // and the primitive is never made.
  std::string numbers;
  numbers.reserve(8u << 20);
  for (int i = 0; i < (4 << 20); ++i) numbers += "0 ";
  auto f = slvk::test::renderRib(
      "Option \"limits\" \"memory\" [1]\nFormat 32 24 1\nWorldBegin\n"
      "Translate 0 0 5\nPoints \"P\" [" +
      numbers + "]\nWorldEnd\n");
  EXPECT_EQ(f.frames, 0);
  EXPECT_NE(f.allMessages().find("test.rib:5: error: the scene has reached"), std::string::npos)
      << f.allMessages();
  EXPECT_EQ(f.allMessages().find("Points"), std::string::npos) << f.allMessages();
}

TEST(HostileRib, HugeNumbersWhereIntegersAreMeantSaturate) {
  auto f = slvk::test::renderRib(
      "Format 16 16 1\nPixelSamples 1e30 -1e30\nOption \"limits\" \"bucketsize\" [1e30 -1e30]\n"
      "Option \"limits\" \"gridsize\" [1e30]\nSides 1e30\nBasis \"bezier\" 1e30 \"bezier\" -1e30\n"
      "WorldBegin\nLightSource \"distantlight\" 1e30\nIlluminate -1e30 1\n"
      "ObjectBegin 1e30\nSphere 1 -1 1 360\nObjectEnd\nObjectInstance -1e30\n"
      "Surface \"matte\"\nTranslate 0 0 5\nSphere 1 -1 1 360\nWorldEnd\n");
  ASSERT_EQ(f.image.width, 16) << f.allMessages();
  EXPECT_GT(f.coverage(), 0);  // the sphere still renders
  EXPECT_NE(f.allMessages().find("Illuminate: no light with id"), std::string::npos)
      << f.allMessages();
}

TEST(HostileRib, ArchivesThatReadThemselvesAreSkipped) {
  // A file reading itself twice was read 2^32 times under the depth limit alone, and an
  // inline archive playing itself wrote errors without end.
  auto dir = std::filesystem::temp_directory_path() / "slvk_hostile_rib";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "self.rib") << "ReadArchive \"self.rib\"\nReadArchive \"self.rib\"\n";
  std::string path = (dir / "main.rib").string();
  std::ofstream(path) << "Format 8 8 1\nWorldBegin\nReadArchive \"self.rib\"\n"
                         "ArchiveBegin \"loop\"\nReadArchive \"loop\"\nReadArchive \"loop\"\n"
                         "ArchiveEnd\nReadArchive \"loop\"\nWorldEnd\n";
  std::vector<std::string> messages;
  slvk::ShaderLibrary shaders;
  slvk::Scene scene(shaders, [&](const std::string& m) { messages.push_back(m); });
  int frames = 0;
  scene.setRenderer([&](const slvk::Scene&) { ++frames; });
  slvk::readRib(scene, path);
  EXPECT_EQ(frames, 1);
  std::string all;
  for (const auto& m : messages) all += m + "\n";
  EXPECT_NE(all.find("self.rib' is read inside itself; skipped"), std::string::npos) << all;
  EXPECT_NE(all.find("archive 'loop' is read inside itself; skipped"), std::string::npos) << all;
  EXPECT_LT(messages.size(), 10u) << all;
}

}  // namespace

namespace {

std::string runawayRib(const std::string& options, const std::string& world) {
  return "Option \"searchpath\" \"shader\" [\"" + std::string(SLVK_SOURCE_DIR) +
         "/tests/shaders/runaway:&\"]\n" + options +
         "Format 32 32 1\nProjection \"perspective\"\nTranslate 0 0 4\nWorldBegin\n" + world +
         "WorldEnd\n";
}

TEST(HostileRib, ANeverEndingLoopInEveryShaderClassIsStoppedAndNamed) {
  auto f = slvk::test::renderRib(
      runawayRib("Imager \"spin_imager\"\n",
                 "LightSource \"spin_light\" 1\nAtmosphere \"spin_volume\"\n"
                 "Displacement \"spin_displace\"\nSurface \"spin_surface\"\nColor [0.5 0.5 0.5]\n"
                 "Sphere 1 -1 1 360\n"));
  ASSERT_EQ(f.frames, 1);
  std::string all = f.allMessages();
  for (const char* name : {"spin_surface", "spin_light", "spin_displace", "spin_volume"}) {
    size_t at = all.find("shader '" + std::string(name) + "': a loop");
    EXPECT_NE(at, std::string::npos) << name << " in:\n" << all;
    EXPECT_EQ(all.find("shader '" + std::string(name) + "': a loop", at + 1), std::string::npos)
        << "once per shader";
  }
  EXPECT_NE(all.find("spin_surface.sl:4"), std::string::npos) << all;
  EXPECT_NE(all.find("imager 'spin_imager': a loop"), std::string::npos) << all;
  // The rest of the frame renders: the sphere's colour is there.
  EXPECT_GT(f.coverage(), 30.0);
}

TEST(HostileRib, TheLoopBudgetIsAnOption) {
  // 20 iterations under the default budget; 10 under a budget of 10 (then a message).
  auto whole = slvk::test::renderRib(runawayRib("", "Surface \"count_to\"\nSphere 1 -1 1 360\n"));
  auto cut = slvk::test::renderRib(runawayRib("Option \"limits\" \"shaderloops\" [10]\n",
                                              "Surface \"count_to\"\nSphere 1 -1 1 360\n"));
  const size_t centre = (16 * 32 + 16) * 4;
  EXPECT_NEAR(whole.image.rgba[centre], 0.2f, 1e-3f);  // 8-bit output: packed samples
  EXPECT_EQ(whole.allMessages().find("a loop"), std::string::npos) << whole.allMessages();
  EXPECT_NEAR(cut.image.rgba[centre], 0.1f, 1e-3f);
  EXPECT_NE(cut.allMessages().find("ran past 10 iterations"), std::string::npos)
      << cut.allMessages();
}

}  // namespace

namespace {

TEST(HostileRib, NonFiniteNumbersInTheSceneAreRefusedByName) {
  // Each request with a NaN or an infinity (1e39 overflows a float) is an error with
  // its line, and is left out; the rest renders: one unit sphere, white.
  auto f = slvk::test::renderRib(
      "Format 32 32 1\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\n"
      "Quantize \"rgba\" 0 0 0 0\nShadingRate 1e39\nTranslate 0 0 5\nWorldBegin\n"
      "LightSource \"ambientlight\" 1 \"intensity\" [nan]\nSurface \"constant\"\n"
      "Translate -1e39 0 0\nSphere 1 -1 1 360 \"Cs\" [inf 0 0]\n"
      "Procedural \"DelayedReadArchive\" [\"x.rib\"] [-1 1 -1 1 -1 nan]\n"
      "Sphere 1 -1 1 360\nWorldEnd\n");
  std::string m = f.allMessages();
  EXPECT_NE(m.find("test.rib:5: error: ShadingRate: argument 1 is inf; ignored"), std::string::npos)
      << m;
  EXPECT_NE(m.find("test.rib:8: error: LightSource: parameter \"intensity\" holds nan"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("test.rib:10: error: Translate: argument 1 is -inf"), std::string::npos) << m;
  EXPECT_NE(m.find("test.rib:11: error: Sphere: parameter \"Cs\" holds inf"), std::string::npos)
      << m;
  EXPECT_NE(m.find("test.rib:12: error: Procedural: the bound holds nan"), std::string::npos) << m;
  EXPECT_NEAR(f.coverage(), 3.14159265 * 64, 6);  // the last sphere, at the origin
  size_t centre = (16 * 32 + 16) * 4;
  EXPECT_NEAR(f.image.rgba[centre], 1, 1e-4);
  EXPECT_NEAR(f.image.rgba[centre + 1], 1, 1e-4);
}

TEST(HostileRib, NonFiniteShaderResultsAreCountedAndWrittenAsZero) {
  for (bool floatFile : {true, false}) {
    auto f = slvk::test::renderRib(
        "Option \"searchpath\" \"shader\" [\"" + std::string(SLVK_SOURCE_DIR) +
        "/tests/shaders:&\"]\n" + (floatFile ? "Quantize \"rgba\" 0 0 0 0\n" : "") +
        "Format 32 32 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\n"
        "PixelFilter \"box\" 1 1\nWorldBegin\nSurface \"nonfinite\"\n"
        "Polygon \"P\" [-2 -2 2  2 -2 2  2 2 2  -2 2 2]\nWorldEnd\n");
    ASSERT_EQ(f.frames, 1);
    for (size_t i = 0; i < f.image.rgba.size(); ++i)
      ASSERT_TRUE(std::isfinite(f.image.rgba[i])) << "channel " << i;
    const float* px = &f.image.rgba[(16 * 32 + 16) * 4];
    EXPECT_EQ(px[1], 0.f) << "NaN (or what lavapipe's fast math makes of inf - inf) is 0";
    if (floatFile) {
      EXPECT_EQ(px[0], 0.f) << "infinity is written as 0";
      EXPECT_NEAR(px[2], 0.5f, 1e-6f);
      EXPECT_NE(f.allMessages().find("pixel channels were NaN or infinite"), std::string::npos)
          << f.allMessages();
      EXPECT_GE(f.stats.nonFiniteValues, 32 * 32);
    } else {
      // Packed 8-bit samples: infinity is the largest packed colour (a shared exponent,
      // so the blue beside it rounds away); the 8-bit file saturates it.
      EXPECT_EQ(px[0], 65408.f);
    }
  }
}

}  // namespace
