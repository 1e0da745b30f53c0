// Classic shaders' idioms that other renderers accept, run on lavapipe and checked by
// the values they compute: gather loops (no ray hits anything here), match() of an
// instance's string parameters, printf of wide values, Ns in lights, and the fallbacks
// of the ray tracing and point cloud calls.
#include <gtest/gtest.h>

#include <cstdio>

#include "globals.h"
#include "shade/kernel_runner.h"
#include "test_util.h"

namespace {

using slc::Global;
int plane(Global g) { return slc::globalInfo(g).plane; }

struct Compiled {
  std::shared_ptr<const slc::ShaderInterface> shader;
  std::string diagnostics;
};

Compiled compile(const std::string& src, slc::StringTable& st) {
  auto r = slc::compileSource("classic.sl", src, {}, st);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  return {r.interface, r.diagnostics};
}

glm::vec3 ci(slvk::KernelRunner& k, int point) {
  return {k.plane(plane(Global::Ci))[point], k.plane(plane(Global::Ci) + 1)[point],
          k.plane(plane(Global::Ci) + 2)[point]};
}

using slvk::test::stringParam;

TEST(ClassicIdioms, GatherRunsItsElseStatementOncePerRayThatMisses) {
  slc::StringTable st;
  auto c = compile(R"(
    surface ao(float samples = 8;) {
      float hits = 0, misses = 0;
      color seen = 0;
      gather("illuminance", P, N, PI / 2, samples, "surface:Ci", seen) {
        hits += 1;
      } else {
        misses += 1;
      }
      gather("illuminance", P, N, PI / 2, 4) hits += 100;
      Ci = color(hits, misses, 1 - misses / samples);
      Oi = 1;
    })",
                   st);
  ASSERT_TRUE(c.shader);
  EXPECT_NE(c.diagnostics.find("'gather' needs ray tracing"), std::string::npos) << c.diagnostics;
  EXPECT_EQ(c.diagnostics.find("gather' needs", c.diagnostics.find("gather' needs") + 1),
            std::string::npos)
      << "warned once per shader: " << c.diagnostics;
  slvk::KernelRunner k(slvk::test::context(), st, *c.shader, {}, 1);
  k.run();
  EXPECT_EQ(ci(k, 7), glm::vec3(0, 8, 0));  // every ray missed: fully unoccluded
}

TEST(ClassicIdioms, AFunctionCalledGatherIsStillAFunction) {
  slc::StringTable st;
  auto c = compile(R"(
    float gather(float x) { return 2 * x; }
    surface g() { float y = 0; y = gather(3); gather(1); Ci = y; Oi = 1; })",
                   st);
  ASSERT_TRUE(c.shader);
  slvk::KernelRunner k(slvk::test::context(), st, *c.shader, {}, 1);
  k.run();
  EXPECT_EQ(ci(k, 0).x, 6.f);
}

TEST(ClassicIdioms, MatchOfAnInstancesStringParameters) {
  slc::StringTable st;
  auto c = compile(R"(
    surface pick(string base = "wood_grain"; string pattern = "stone";) {
      uniform float isWood = match("^wood", base);
      Ci = color(isWood, match(pattern, base), match("gr[a-z]+n$", base));
      Oi = 1;
    })",
                   st);
  ASSERT_TRUE(c.shader);
  slvk::KernelRunner k(slvk::test::context(), st, *c.shader, {}, 1);
  k.run();
  EXPECT_EQ(ci(k, 0), glm::vec3(1, 0, 1));
  k.setInstances({stringParam("base", "stone_wall")}, {});
  k.run();
  EXPECT_EQ(ci(k, 0), glm::vec3(0, 1, 0));
  k.setInstances({stringParam("base", "oak"), stringParam("pattern", "a?k$")}, {});
  k.run();
  EXPECT_EQ(ci(k, 0), glm::vec3(0, 1, 0));
}

TEST(ClassicIdioms, MatchOfAStringThatVariesIsAClearError) {
  slc::StringTable st;
  auto r = slc::compileSource("classic.sl", R"(
    surface bad() { string n = "a"; if (s > 0.5) n = "b"; Ci = match("a", n); })",
                              {}, st);
  EXPECT_FALSE(r.interface);
  EXPECT_NE(r.diagnostics.find("classic.sl:2:"), std::string::npos) << r.diagnostics;
  EXPECT_NE(r.diagnostics.find("match() of values that vary"), std::string::npos) << r.diagnostics;
}

TEST(ClassicIdioms, PrintfOfAMatrixAndManyPoints) {
  slc::StringTable st;
  // 16 + 4 * 3 + 6 = 34 words: three print records.
  auto c = compile(R"(
    surface wide() {
      if (u > 0.99) {
        matrix m = matrix(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
        printf("%m|%p|%p|%p|%p|%.1f %.1f %.1f %.1f %.1f %s\n", m, point(1, 2, 3),
               point(4, 5, 6), point(7, 8, 9), point(10, 11, 12), 1, 2, 3, 4, 5, "end");
      }
      Ci = 0;
      Oi = 1;
    })",
                   st);
  ASSERT_TRUE(c.shader);
  slvk::KernelRunner k(slvk::test::context(), st, *c.shader, {}, 1);
  for (int i = 0; i < 256; ++i) k.plane(plane(Global::u))[i] = i / 255.f;
  k.run();
  std::string line;
  for (int i = 1; i <= 16; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%f", i > 1 ? " " : "", static_cast<double>(i));
    line += buf;
  }
  for (int p = 0; p < 4; ++p) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "|%f %f %f", 3.0 * p + 1, 3.0 * p + 2, 3.0 * p + 3);
    line += buf;
  }
  line += "|1.0 2.0 3.0 4.0 5.0 end\n";
  // Points 253..255 have u > 0.99, one line each.
  EXPECT_EQ(k.printed(), line + line + line);
}

TEST(ClassicIdioms, ALightReadsNsAsTheLitSurfacesNormal) {
  slc::StringTable st;
  auto light = compile(R"(
    light normals() {
      solar(vector(0, 0, 1), 0) Cl = color(xcomp(Ns), ycomp(Ns), zcomp(Ns));
    })",
                       st);
  ASSERT_TRUE(light.shader);
  EXPECT_NE(light.diagnostics.find("'Ns' in a light shader is an extension"), std::string::npos)
      << light.diagnostics;
  auto surf = compile(R"(
    surface sum() {
      color c = 0;
      illuminance(P) c += Cl;
      Ci = c;
      Oi = 1;
    })",
                      st);
  ASSERT_TRUE(surf.shader);
  slvk::KernelRunner k(slvk::test::context(), st, *surf.shader, {light.shader.get()}, 1);
  for (int i = 0; i < 256; ++i) {
    k.plane(plane(Global::N))[i] = 0.5f;
    k.plane(plane(Global::N) + 1)[i] = i / 255.f;
    k.plane(plane(Global::N) + 2)[i] = -1.f;
  }
  k.setInstances({}, {{}});
  k.run();
  EXPECT_EQ(ci(k, 51), glm::vec3(0.5f, 51 / 255.f, -1.f));
}

TEST(ClassicIdioms, RayTracingAndPointCloudCallsFallBack) {
  slc::StringTable st;
  auto c = compile(R"(
    surface calls() {
      float kept = 0.25;
      float read = texture3d("cloud.ptc", P, N, "radiance", kept);
      float baked = bake3d("cloud.ptc", "", P, N, "radiance", kept);
      float seen = visibility(P, P + N);
      Ci = color(seen, kept + read, baked + bake("a.bake", s, t, kept));
      Oi = 1;
    })",
                   st);
  ASSERT_TRUE(c.shader);
  EXPECT_NE(c.diagnostics.find("'visibility' needs ray tracing"), std::string::npos)
      << c.diagnostics;
  EXPECT_NE(c.diagnostics.find("'texture3d' needs point clouds"), std::string::npos)
      << c.diagnostics;
  slvk::KernelRunner k(slvk::test::context(), st, *c.shader, {}, 1);
  k.run();
  EXPECT_EQ(ci(k, 3), glm::vec3(1.f, 0.25f, 0.f));
}

}  // namespace
