// Language semantics run on lavapipe: nested functions with extern, break n /
// continue n, and varying control flow compared point by point with a scalar run.
#include <gtest/gtest.h>

#include <cmath>

#include "globals.h"
#include "shade/kernel_runner.h"
#include "test_util.h"

namespace {

using slc::Global;
int plane(Global g) { return slc::globalInfo(g).plane; }

// Runs a whole shader source over 256 points with u = i/255 and v = (i*37 % 256)/255;
// returns Ci per point.
std::vector<glm::vec3> runShader(const std::string& src) {
  slc::StringTable st;
  auto r = slc::compileSource("lang.sl", src, {}, st);
  EXPECT_TRUE(r.shader) << r.diagnostics;
  if (!r.shader) return {};
  slvk::KernelRunner k(slvk::test::context(), st, *r.shader, {}, 1);
  for (int i = 0; i < 256; ++i) {
    k.plane(plane(Global::u))[i] = i / 255.f;
    k.plane(plane(Global::v))[i] = float(i * 37 % 256) / 255.f;
  }
  k.run();
  std::vector<glm::vec3> out(256);
  for (int i = 0; i < 256; ++i)
    for (int c = 0; c < 3; ++c) out[i][c] = k.plane(plane(Global::Ci) + c)[i];
  return out;
}

TEST(Language, NestedFunctionsReachOuterVariablesThroughExtern) {
  auto ci = runShader(R"(
    surface nest(float Kd = 1;) {
      float total = 0, count = 2;
      void add(float x) { extern float total; extern float Kd; total += x * Kd; }
      void addTwice(float x) { add(x); add(x); }
      float scaled(float y) { extern float count; return y * count; }
      addTwice(1);
      add(scaled(2));
      Ci = total;
      Oi = 1;
    })");
  ASSERT_EQ(ci.size(), 256u);
  EXPECT_FLOAT_EQ(ci[0].x, 6.f);
}

TEST(Language, BreakAndContinueWithLevels) {
  auto ci = runShader(R"(
    surface brk() {
      float i, j, n = 0, m = 0;
      for (i = 0; i < 10; i += 1) {
        for (j = 0; j < 10; j += 1) {
          if (j == 3) continue 2;
          if (i == 5) break 2;
          n += 1;
        }
        m += 100;
      }
      Ci = color(n, m, i);
      Oi = 1;
    })");
  ASSERT_EQ(ci.size(), 256u);
  EXPECT_EQ(ci[0], glm::vec3(15, 0, 5));
}

// A divergent loop with an early break and a varying branch, against the same
// arithmetic in C++ for each point on its own.
TEST(Language, VaryingControlFlowMatchesAScalarRun) {
  auto ci = runShader(R"(
    float collatz(float start) {
      float x = floor(start * 50) + 1, steps = 0;
      while (x != 1) {
        if (mod(x, 2) == 0) x = x / 2; else x = 3 * x + 1;
        steps += 1;
        if (steps > 200) break;
      }
      return steps;
    }
    surface flow() {
      float a = collatz(u), b = 0, k;
      for (k = 0; k < v * 10; k += 1) {
        if (k > 6) continue;
        b += k * u;
      }
      Ci = color(a, b, u > 0.5 ? 1 : (v < 0.25 ? 2 : 3));
      Oi = 1;
    })");
  ASSERT_EQ(ci.size(), 256u);
  for (int i = 0; i < 256; ++i) {
    float u = i / 255.f, v = float(i * 37 % 256) / 255.f;
    float x = std::floor(u * 50) + 1, steps = 0;
    while (x != 1) {
      x = std::fmod(x, 2.f) == 0 ? x / 2 : 3 * x + 1;
      steps += 1;
      if (steps > 200) break;
    }
    float b = 0;
    for (float k = 0; k < v * 10; k += 1) {
      if (k > 6) continue;
      b += k * u;
    }
    float c = u > 0.5f ? 1.f : (v < 0.25f ? 2.f : 3.f);
    EXPECT_EQ(ci[i].x, steps) << "point " << i;
    EXPECT_NEAR(ci[i].y, b, 1e-5f) << "point " << i;
    EXPECT_EQ(ci[i].z, c) << "point " << i;
  }
}

TEST(Language, EarlyReturnFromAFunctionUnderAVaryingCondition) {
  auto ci = runShader(R"(
    float f(float x) { if (x < 0.3) return -1; if (x > 0.7) return 1; return x; }
    surface r() { Ci = f(u); Oi = 1; })");
  ASSERT_EQ(ci.size(), 256u);
  for (int i = 0; i < 256; ++i) {
    float u = i / 255.f;
    EXPECT_FLOAT_EQ(ci[i].x, u < 0.3f ? -1.f : (u > 0.7f ? 1.f : u));
  }
}

}  // namespace
