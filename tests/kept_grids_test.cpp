// The previewer's re-shading (Renderer::keepGrids): a frame that differs from a kept one
// only in parameter values of surfaces and lights is shaded, hidden and filtered again
// over the kept grids, one of a displacement's from displacement on, and gives exactly
// what a fresh renderer gives for the edited scene; every other change (transparency an
// edit brings, the camera) renders in full, with the same result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "ri/rib_reader.h"
#include "shade/shader_library.h"
#include "test_util.h"

namespace {

using slvk::Instance;
using slvk::ParamValue;
using slvk::RenderedImage;
using slvk::Scene;

const std::string kRib = std::string("Option \"searchpath\" \"shader\" [\"") + SLVK_SOURCE_DIR +
                         "/tests/shaders:&\"]\n"
                         "Format 96 64 1\nPixelSamples 4 4\nProjection \"perspective\" \"fov\" 40\n"
                         "Translate 0 0 6\nWorldBegin\n"
                         "LightSource \"distantlight\" 1 \"intensity\" 0.8 \"from\" [1 1 -1]\n"
                         "LightSource \"pointlight\" 2 \"from\" [-2 2 -3] \"intensity\" 6\n"
                         "AttributeBegin\nTranslate -1.2 0 0\nColor [0.9 0.3 0.2]\n"
                         "Surface \"plastic\" \"Ks\" 0.4\nSphere 1 -1 1 360\nAttributeEnd\n"
                         "AttributeBegin\nTranslate 1.2 0 0\nSurface \"veil\" \"opacity\" 1\n"
                         "Displacement \"inflate\" \"amount\" 0.05\n"
                         "Attribute \"displacementbound\" \"sphere\" [0.1]\n"
                         "Sphere 0.8 -0.8 0.8 360\nAttributeEnd\n"
                         "AttributeBegin\nSurface \"matte\"\nPatch \"bilinear\" \"P\" "
                         "[-4 -1 -3 4 -1 -3 -4 -1 4 4 -1 4]\nAttributeEnd\n"
                         "WorldEnd\n";

// The scene as the previewer keeps it: a copy made at WorldEnd.
struct Kept {
  slvk::ShaderLibrary shaders;
  std::unique_ptr<Scene> scene;
  std::vector<std::string> messages;
  Kept() {
    Scene reader(shaders, [&](const std::string& m) { messages.push_back(m); });
    reader.setRenderer([&](const Scene& s) { scene = std::make_unique<Scene>(s); });
    slvk::readRibText(reader, "kept.rib", kRib);
  }
  // Sets `param` on the instances of shader `name` (or of the light of index `light`).
  int edit(const std::string& name, int light, const std::string& param, std::vector<float> v) {
    ParamValue p = slvk::makeParam(param);
    p.floats = std::move(v);
    return scene->editInstances(
        [&](const Instance& inst, int handle) {
          return light >= 0 ? handle == light : inst.shader->name == name;
        },
        {p});
  }
};

float maxDifference(const RenderedImage& a, const RenderedImage& b) {
  EXPECT_EQ(a.rgba.size(), b.rgba.size());
  float d = 0;
  for (size_t i = 0; i < std::min(a.rgba.size(), b.rgba.size()); ++i)
    d = std::max(d, std::abs(a.rgba[i] - b.rgba[i]));
  return d;
}

// Peak signal to noise ratio of b against a, over rgba clamped to [0, 1].
double psnr(const RenderedImage& a, const RenderedImage& b) {
  double se = 0;
  size_t n = std::min(a.rgba.size(), b.rgba.size());
  for (size_t i = 0; i < n; ++i) {
    double d = std::clamp(a.rgba[i], 0.f, 1.f) - std::clamp(b.rgba[i], 0.f, 1.f);
    se += d * d;
  }
  return se == 0 ? 1e9 : 10 * std::log10(static_cast<double>(n) / se);
}

// What a renderer that keeps nothing gives for the scene as it is now.
RenderedImage fresh(Kept& k) {
  slvk::Renderer r(slvk::test::context(), k.shaders);
  r.writeFiles = false;
  return r.render(*k.scene, "");
}

class KeptGrids : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(kept.scene) << "the RIB has no WorldEnd";
    renderer.writeFiles = false;
    renderer.keepGrids = true;
    first = renderer.render(*kept.scene, "");
    ASSERT_FALSE(renderer.stats().replayed);
    float alpha = 0;
    for (size_t i = 3; i < first.rgba.size(); i += 4) alpha += first.rgba[i];
    ASSERT_GT(alpha, 100.f) << "the spheres and the floor cover the frame";
  }
  // Renders the edited scene with the keeping renderer; it must equal a fresh render.
  void expectSameAsFresh(bool replayed, const char* what, bool redisplaced = false) {
    RenderedImage img = renderer.render(*kept.scene, "");
    EXPECT_EQ(renderer.stats().replayed, replayed) << what;
    EXPECT_EQ(renderer.stats().redisplaced, redisplaced) << what;
    // Each frame's device times are its own (lavapipe has timestamps).
    EXPECT_GT(renderer.stats().device.shade, 0) << what;
    EXPECT_GT(renderer.stats().device.hide, 0) << what;
    EXPECT_GT(renderer.stats().device.filter, 0) << what;
    EXPECT_EQ(maxDifference(img, fresh(kept)), 0.f) << what;
    EXPECT_GT(maxDifference(img, first), 0.01f) << what << ": the edit changed nothing";
    for (const auto& m : renderer.messages) ADD_FAILURE() << what << ": " << m;
  }
  Kept kept;
  slvk::Renderer renderer{slvk::test::context(), kept.shaders};
  RenderedImage first;
};

TEST_F(KeptGrids, ASurfaceEditReshadesTheKeptGrids) {
  ASSERT_EQ(kept.edit("plastic", -1, "Ks", {0.95f}), 1);
  expectSameAsFresh(true, "plastic Ks");
  // Counts are the kept frame's; the dicing did not run.
  EXPECT_GT(renderer.stats().micropolygons, 0);
  EXPECT_EQ(renderer.stats().diceSeconds, 0.0);
  ASSERT_EQ(kept.edit("plastic", -1, "roughness", {0.02f}), 1);
  expectSameAsFresh(true, "plastic roughness, a second edit");
}

TEST_F(KeptGrids, ALightEditReshadesTheKeptGrids) {
  ASSERT_EQ(kept.edit("", 0, "intensity", {0.2f}), 1);
  expectSameAsFresh(true, "distant light intensity");
  ASSERT_EQ(kept.edit("", 1, "lightcolor", {0.2f, 0.4f, 1.f}), 1);
  expectSameAsFresh(true, "point light colour");
}

TEST_F(KeptGrids, AnEditThatBringsTransparencyRendersInFull) {
  // The grids kept were culled behind what was opaque; the replay meets a transparent
  // micropolygon and gives up.
  ASSERT_EQ(kept.edit("veil", -1, "opacity", {0.4f}), 1);
  expectSameAsFresh(false, "veil opacity");
}

TEST_F(KeptGrids, ADisplacementEditReplaysFromDisplacement) {
  // A kept frame that culled nothing (a displacement edit may uncover what it culls).
  kept.scene->options.occlusionCulling = false;
  first = renderer.render(*kept.scene, "");
  ASSERT_EQ(renderer.stats().gridsCulled + renderer.stats().gridsCulledOnDevice, 0);
  ASSERT_EQ(kept.edit("inflate", -1, "amount", {0.1f}), 1);
  expectSameAsFresh(true, "displacement amount", true);
  EXPECT_EQ(renderer.stats().diceSeconds, 0.0);
  ASSERT_EQ(kept.edit("inflate", -1, "amount", {-0.04f}), 1);
  expectSameAsFresh(true, "displacement amount, inwards", true);
  // The planes hold the latest displacement: a surface edit shades over them.
  ASSERT_EQ(kept.edit("plastic", -1, "Kd", {0.2f}), 1);
  expectSameAsFresh(true, "plastic Kd after displacement edits");
}

TEST_F(KeptGrids, ADisplacementEditAfterCullingAndACameraMoveRenderInFull) {
  ASSERT_GT(renderer.stats().gridsCulled + renderer.stats().gridsCulledOnDevice, 0);
  ASSERT_EQ(kept.edit("inflate", -1, "amount", {0.1f}), 1);
  expectSameAsFresh(false, "displacement amount, grids culled");
  glm::mat4 moved = kept.scene->worldToCamera();
  moved[3][0] += 0.3f;
  kept.scene->moveCamera(moved);
  expectSameAsFresh(false, "camera move");
}

// Recoloured edits (Renderer::recolourEdits): the first edit replays and records the
// samples' winners; later ones only shade and sum. Their colours are not rounded to the
// packed samples' RGB9E5 (2^-9 relative), so they match a fresh render within that;
// coverage and depth exactly as the filter gives them.
void expectRecolouredLikeFresh(slvk::Renderer& renderer, Kept& kept, bool recoloured,
                               const char* what) {
  RenderedImage img = renderer.render(*kept.scene, "");
  EXPECT_TRUE(renderer.stats().replayed) << what;
  EXPECT_EQ(renderer.stats().recoloured, recoloured) << what;
  RenderedImage want = fresh(kept);
  ASSERT_EQ(img.rgba.size(), want.rgba.size());
  EXPECT_GE(psnr(want, img), 70.0) << what;
  float colour = 0, alpha = 0;
  for (size_t i = 0; i < img.rgba.size(); ++i)
    (i % 4 == 3 ? alpha : colour) =
        std::max(i % 4 == 3 ? alpha : colour, std::abs(img.rgba[i] - want.rgba[i]));
  EXPECT_LE(colour, recoloured ? 4e-3f : 0.f) << what;
  EXPECT_LE(alpha, recoloured ? 1e-5f : 0.f) << what;
  EXPECT_EQ(img.z, want.z) << what;
  for (const auto& m : renderer.messages) ADD_FAILURE() << what << ": " << m;
}

TEST_F(KeptGrids, EditsAfterTheFirstAreRecolouredFromItsRecord) {
  renderer.recolourEdits = true;
  ASSERT_EQ(kept.edit("plastic", -1, "Ks", {0.95f}), 1);
  expectRecolouredLikeFresh(renderer, kept, false, "plastic Ks, recording");
  ASSERT_EQ(kept.edit("plastic", -1, "roughness", {0.02f}), 1);
  expectRecolouredLikeFresh(renderer, kept, true, "plastic roughness");
  EXPECT_EQ(renderer.stats().device.hide, 0.0) << "nothing hidden";
  EXPECT_EQ(renderer.stats().device.filter, 0.0) << "nothing filtered";
  ASSERT_EQ(kept.edit("", 1, "lightcolor", {0.2f, 0.4f, 1.f}), 1);
  expectRecolouredLikeFresh(renderer, kept, true, "point light colour");
  ASSERT_EQ(kept.edit("", 0, "intensity", {1.5f}), 1);
  expectRecolouredLikeFresh(renderer, kept, true, "distant light intensity, past 1");
}

TEST_F(KeptGrids, RepeatedEditsOfOneParameterReplayItsSplit) {
  // The second edit of a surface parameter records what it does not reach (the split
  // kernels' cuts); the ones after it load that, and still equal a fresh render.
  renderer.recolourEdits = true;
  ASSERT_EQ(kept.edit("plastic", -1, "Ks", {0.95f}), 1);
  expectRecolouredLikeFresh(renderer, kept, false, "plastic Ks, recording the map");
  for (float ks : {0.2f, 0.7f, 0.05f}) {
    ASSERT_EQ(kept.edit("plastic", -1, "Ks", {ks}), 1);
    expectRecolouredLikeFresh(renderer, kept, true, "plastic Ks again");
    EXPECT_EQ(renderer.stats().splitReplayed, ks != 0.2f) << ks;
  }
  // Another parameter records its own; a light edit in between shades whole.
  for (float r : {0.3f, 0.01f}) {
    ASSERT_EQ(kept.edit("plastic", -1, "roughness", {r}), 1);
    expectRecolouredLikeFresh(renderer, kept, true, "plastic roughness");
    EXPECT_EQ(renderer.stats().splitReplayed, r == 0.01f) << r;
  }
  ASSERT_EQ(kept.edit("", 0, "intensity", {1.3f}), 1);
  expectRecolouredLikeFresh(renderer, kept, true, "distant light intensity");
  EXPECT_FALSE(renderer.stats().splitReplayed);
  ASSERT_EQ(kept.edit("plastic", -1, "roughness", {0.2f}), 1);
  expectRecolouredLikeFresh(renderer, kept, true, "plastic roughness after the light");
  EXPECT_FALSE(renderer.stats().splitReplayed) << "the light's edit made the cuts stale";
}

TEST_F(KeptGrids, ARecolouredEditThatBringsTransparencyRendersInFull) {
  renderer.recolourEdits = true;
  ASSERT_EQ(kept.edit("plastic", -1, "Ks", {0.95f}), 1);
  expectRecolouredLikeFresh(renderer, kept, false, "plastic Ks, recording");
  // The veil's winners turn transparent: the map refuses, the replay meets the
  // transparency and gives up, and the frame renders in full.
  ASSERT_EQ(kept.edit("veil", -1, "opacity", {0.4f}), 1);
  RenderedImage img = renderer.render(*kept.scene, "");
  EXPECT_FALSE(renderer.stats().replayed);
  EXPECT_FALSE(renderer.stats().recoloured);
  EXPECT_EQ(maxDifference(img, fresh(kept)), 0.f);
}

TEST_F(KeptGrids, ADisplacementEditRecordsTheWinnersOfTheNewSurfaces) {
  renderer.recolourEdits = true;
  kept.scene->options.occlusionCulling = false;
  first = renderer.render(*kept.scene, "");
  ASSERT_EQ(kept.edit("plastic", -1, "Ks", {0.95f}), 1);
  expectRecolouredLikeFresh(renderer, kept, false, "plastic Ks, recording");
  ASSERT_EQ(kept.edit("inflate", -1, "amount", {0.12f}), 1);
  expectRecolouredLikeFresh(renderer, kept, false, "displacement amount");
  EXPECT_TRUE(renderer.stats().redisplaced);
  ASSERT_EQ(kept.edit("plastic", -1, "Kd", {0.2f}), 1);
  expectRecolouredLikeFresh(renderer, kept, true, "plastic Kd after the displacement edit");
}

TEST_F(KeptGrids, APreviewAndAFinalFrameAreBothKept) {
  slvk::Options final = kept.scene->options;
  kept.scene->options.samplesX = kept.scene->options.samplesY = 1;
  kept.scene->options.shadingRateScale = 4;
  renderer.render(*kept.scene, "");
  EXPECT_FALSE(renderer.stats().replayed) << "a preview dices grids of its own";
  kept.scene->options = final;
  ASSERT_EQ(kept.edit("plastic", -1, "Kd", {0.2f}), 1);
  expectSameAsFresh(true, "final frame after a preview");
}

}  // namespace
