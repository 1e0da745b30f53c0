// The noise family compiled and run on lavapipe, against the C++ twin, and its
// properties: range, continuity, periodicity, cells.
#include <gtest/gtest.h>

#include <random>

#include "globals.h"
#include "noise_reference.h"
#include "shade/kernel_runner.h"
#include "test_util.h"

namespace {

using slc::Global;
int plane(Global g) { return slc::globalInfo(g).plane; }

// Evaluates `expr` of P (and t) at each given point; returns Ci (3 channels per point).
std::vector<float> run(const std::string& expr, const std::vector<std::array<float, 4>>& pts) {
  slc::StringTable st;
  auto r = slc::compileSource("noise.sl", "surface n() { Ci = " + expr + "; Oi = 1; }", {}, st);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  if (!r.interface) return {};
  uint32_t grids = static_cast<uint32_t>((pts.size() + 255) / 256);
  slvk::KernelRunner k(slvk::test::context(), st, *r.interface, {}, grids);
  for (size_t i = 0; i < pts.size(); ++i) {
    for (int c = 0; c < 3; ++c) k.plane(plane(Global::P) + c)[i] = pts[i][c];
    k.plane(plane(Global::t))[i] = pts[i][3];
  }
  k.run();
  std::vector<float> out(pts.size() * 3);
  for (size_t i = 0; i < pts.size(); ++i)
    for (int c = 0; c < 3; ++c) out[i * 3 + c] = k.plane(plane(Global::Ci) + c)[i];
  return out;
}

std::vector<std::array<float, 4>> randomPoints(int n, float range, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(-range, range);
  std::vector<std::array<float, 4>> v(static_cast<size_t>(n));
  for (auto& p : v) p = {U(rng), U(rng), U(rng), U(rng)};
  return v;
}

struct Form {
  const char* expr;
  int dim;
};
const Form kForms[] = {{"color(float noise(xcomp(P)))", 1},
                       {"color(float noise(xcomp(P), ycomp(P)))", 2},
                       {"color(float noise(P))", 3},
                       {"color(float noise(P, t))", 4}};

TEST(Noise, FloatNoiseMatchesReferenceInEveryDimension) {
  auto pts = randomPoints(1024, 20, 1);
  for (const Form& f : kForms) {
    auto got = run(f.expr, pts);
    ASSERT_EQ(got.size(), pts.size() * 3) << f.expr;
    double worst = 0, lo = 1, hi = 0, sum = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      double p[4] = {pts[i][0], pts[i][1], pts[i][2], pts[i][3]};
      double want = slvk::ref::noise(f.dim, p);
      worst = std::max(worst, std::abs(got[i * 3] - want));
      lo = std::min<double>(lo, got[i * 3]);
      hi = std::max<double>(hi, got[i * 3]);
      sum += got[i * 3];
    }
    EXPECT_LT(worst, 2e-5) << f.expr;  // float kernel against the double twin
    EXPECT_GE(lo, 0.0) << f.expr;
    EXPECT_LE(hi, 1.0) << f.expr;
    EXPECT_LT(lo, 0.3) << f.expr << ": noise should spread around 0.5";
    EXPECT_GT(hi, 0.7) << f.expr;
    EXPECT_NEAR(sum / pts.size(), 0.5, 0.05) << f.expr;
  }
}

TEST(Noise, ColorNoiseHasIndependentChannels) {
  auto pts = randomPoints(512, 10, 2);
  auto got = run("color noise(P)", pts);
  ASSERT_EQ(got.size(), pts.size() * 3);
  int same = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    double p[4] = {pts[i][0], pts[i][1], pts[i][2], 0};
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[i * 3 + c], slvk::ref::noise(3, p, slvk::ref::kSeeds[c + 1]), 2e-5);
    same += got[i * 3] == got[i * 3 + 1];
  }
  EXPECT_LT(same, 5);
}

TEST(Noise, IsContinuous) {
  // Gradient noise with a quintic fade has a bounded slope: small steps, small changes.
  auto base = randomPoints(512, 8, 3);
  std::vector<std::array<float, 4>> moved = base;
  for (auto& p : moved) p[0] += 1e-3f, p[1] -= 1e-3f, p[3] += 1e-3f;
  for (const Form& f : kForms) {
    auto a = run(f.expr, base), b = run(f.expr, moved);
    ASSERT_EQ(a.size(), b.size());
    double worst = 0;
    for (size_t i = 0; i < a.size(); i += 3) worst = std::max<double>(worst, std::abs(a[i] - b[i]));
    EXPECT_LT(worst, 0.01) << f.expr;
  }
}

TEST(Noise, PnoiseIsPeriodic) {
  auto pts = randomPoints(512, 6, 4);
  std::vector<std::array<float, 4>> shifted = pts;
  for (auto& p : shifted) p[0] += 3, p[1] += 5, p[2] -= 2, p[3] += 4;
  const char* expr = "color(float pnoise(P, t, point(3, 5, 2), 4))";
  auto a = run(expr, pts), b = run(expr, shifted);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); i += 3) {
    EXPECT_NEAR(a[i], b[i], 1e-4) << "point " << i / 3;
    double p[4] = {pts[i / 3][0], pts[i / 3][1], pts[i / 3][2], pts[i / 3][3]};
    double per[4] = {3, 5, 2, 4};
    EXPECT_NEAR(a[i], slvk::ref::pnoise(4, p, per), 2e-5);
  }
}

TEST(Noise, CellnoiseIsConstantOnCellsAndMatches) {
  std::vector<std::array<float, 4>> pts;
  for (int cell = 0; cell < 64; ++cell)
    for (int k = 0; k < 4; ++k) {
      float base = static_cast<float>(cell) - 32;
      float off = 0.1f + 0.25f * k;
      pts.push_back({base + off, 2.5f + off * 0.5f, -1.2f, 0});
    }
  auto got = run("color(float cellnoise(P))", pts);
  ASSERT_EQ(got.size(), pts.size() * 3);
  for (int cell = 0; cell < 64; ++cell) {
    float v = got[static_cast<size_t>(cell * 4) * 3];
    for (int k = 1; k < 4; ++k) EXPECT_EQ(got[static_cast<size_t>(cell * 4 + k) * 3], v);
    double p[4] = {pts[static_cast<size_t>(cell * 4)][0], pts[static_cast<size_t>(cell * 4)][1],
                   pts[static_cast<size_t>(cell * 4)][2], 0};
    EXPECT_NEAR(v, slvk::ref::cellnoise(p), 1e-7);
    EXPECT_GE(v, 0.f);
    EXPECT_LT(v, 1.f);
  }
}

TEST(Noise, RandomDiffersPerPointAndPerCall) {
  auto pts = randomPoints(1024, 1, 5);
  auto got = run("color(random(), random(), random())", pts);
  ASSERT_EQ(got.size(), pts.size() * 3);
  double sum = 0;
  int equalCalls = 0, equalPoints = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(got[i * 3 + c], 0.f);
      EXPECT_LT(got[i * 3 + c], 1.f);
      sum += got[i * 3 + c];
    }
    equalCalls += got[i * 3] == got[i * 3 + 1];
    if (i) equalPoints += got[i * 3] == got[(i - 1) * 3];
  }
  EXPECT_NEAR(sum / (pts.size() * 3), 0.5, 0.03);
  EXPECT_LT(equalCalls, 3);
  EXPECT_LT(equalPoints, 3);
}

TEST(Noise, ResultTypeFollowsTheContext) {
  slc::StringTable st;
  auto r = slc::compileSource("ctx.sl",
                              "surface c() { float f = noise(P); color k = noise(P);\n"
                              "  point p = point noise(s, t); Ci = k * f + color(p); }",
                              {}, st);
  ASSERT_TRUE(r.interface) << r.diagnostics;
  auto k = slc::emitKernel(*r.interface, {}, st);
  EXPECT_NE(k.glsl.find("float g_v_f_0 = slvk_noise("), std::string::npos);
  EXPECT_NE(k.glsl.find("vec3 g_v_k_1 = slvk_vnoise("), std::string::npos);
  EXPECT_NE(k.glsl.find("vec3 g_v_p_2 = slvk_vnoise("), std::string::npos);
}

}  // namespace
