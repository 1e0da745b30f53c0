// Compiled kernels against C++ references on random inputs, on lavapipe.
#include <gtest/gtest.h>

#include <random>

#include "globals.h"
#include "plastic_reference.h"
#include "shade/kernel_runner.h"
#include "test_util.h"

namespace {

using slc::Global;
int plane(Global g) { return slc::globalInfo(g).plane; }

slvk::ParamValue num(const std::string& n, std::vector<float> v) {
  slvk::ParamValue p = slvk::makeParam(n);
  p.floats = std::move(v);
  return p;
}

void checkPlastic(int nlights) {
  slc::StringTable st;
  auto plastic = slvk::test::standardShader("plastic", st);
  auto amb = slvk::test::standardShader("ambientlight", st);
  auto pt = slvk::test::standardShader("pointlight", st);
  std::vector<const slc::CompiledShader*> lights{amb.get()};
  for (int i = 0; i < nlights; ++i) lights.push_back(pt.get());
  auto& ctx = slvk::test::context();
  slvk::KernelRunner run(ctx, st, *plastic, lights, 8);
  std::mt19937 rng(42 + nlights);
  std::uniform_real_distribution<float> U(-1, 1), C(0, 1);
  std::vector<slvk::ref::PointLight> refLights;
  std::vector<slvk::ParamList> lightParams{
      {num("intensity", {0.2f}), num("lightcolor", {0.3f, 0.5f, 0.7f})}};
  for (int i = 0; i < nlights; ++i) {
    slvk::ref::V3 from{U(rng) * 4, U(rng) * 4, U(rng) * 2};
    slvk::ref::V3 col{C(rng), C(rng), C(rng)};
    float inten = 1 + 5 * C(rng);
    refLights.push_back({inten, col, from});
    lightParams.push_back({num("intensity", {inten}),
                           num("lightcolor", {float(col.x), float(col.y), float(col.z)}),
                           num("from", {float(from.x), float(from.y), float(from.z)})});
  }
  slvk::ref::PlasticParams pp;
  pp.Kd = 0.7;
  pp.roughness = 0.25;
  run.setInstances({num("Kd", {0.7f}), num("roughness", {0.25f})}, lightParams);
  uint32_t n = run.points();
  std::vector<slvk::ref::V3> P(n), N(n), Cs(n), Os(n);
  for (uint32_t i = 0; i < n; ++i) {
    P[i] = {U(rng), U(rng), 3 + U(rng)};
    N[i] = {U(rng), U(rng), U(rng)};
    Cs[i] = {C(rng), C(rng), C(rng)};
    Os[i] = {0.5 + 0.5 * C(rng), 1, C(rng)};
    auto put = [&](Global g, const slvk::ref::V3& v) {
      run.plane(plane(g))[i] = float(v.x);
      run.plane(plane(g) + 1)[i] = float(v.y);
      run.plane(plane(g) + 2)[i] = float(v.z);
    };
    put(Global::P, P[i]);
    put(Global::N, N[i]);
    put(Global::Ng, N[i]);
    put(Global::Cs, Cs[i]);
    put(Global::Os, Os[i]);
  }
  int errorsBefore = ctx.validationErrors();
  run.run();
  EXPECT_EQ(ctx.validationErrors(), errorsBefore);
  slvk::ref::V3 ambient{0.2 * 0.3, 0.2 * 0.5, 0.2 * 0.7};
  double worst = 0;
  for (uint32_t i = 0; i < n; ++i) {
    auto want = slvk::ref::plastic(P[i], N[i], N[i], Cs[i], Os[i], pp, ambient, refLights);
    double w[3] = {want.x, want.y, want.z};
    for (int c = 0; c < 3; ++c) {
      double got = run.plane(plane(Global::Ci) + c)[i];
      double rel = std::abs(got - w[c]) / std::max(std::abs(w[c]), 1e-2);
      worst = std::max(worst, rel);
      ASSERT_LT(rel, 1e-5) << "point " << i << " channel " << c << ": " << got << " vs " << w[c];
    }
    EXPECT_FLOAT_EQ(run.plane(plane(Global::Oi))[i], float(Os[i].x));
  }
  testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(PlasticKernel, MatchesReferenceWithOnePointLight) { checkPlastic(1); }
TEST(PlasticKernel, MatchesReferenceWithFourPointLights) { checkPlastic(4); }

TEST(LightKernel, SpotlightConeAndFalloff) {
  // The light alone: Cl at P, against the spotlight formula.
  slc::StringTable st;
  auto spot = slvk::test::standardShader("spotlight", st);
  auto& ctx = slvk::test::context();
  slvk::KernelRunner run(ctx, st, *spot, {}, 1);
  run.setInstances({num("intensity", {10}), num("from", {0, 0, 0}), num("to", {0, 0, 1}),
                    num("coneangle", {0.5f}), num("conedeltaangle", {0.1f})},
                   {});
  for (uint32_t i = 0; i < run.points(); ++i) {
    float a = 0.8f * i / run.points();  // angle off the axis
    run.plane(plane(Global::P))[i] = 2 * std::sin(a);
    run.plane(plane(Global::P) + 1)[i] = 0;
    run.plane(plane(Global::P) + 2)[i] = 2 * std::cos(a);
  }
  run.run();
  for (uint32_t i = 0; i < run.points(); ++i) {
    double a = 0.8 * i / run.points();
    double c = std::cos(a);
    double lo = std::cos(0.5), hi = std::cos(0.4);
    double t = std::clamp((c - lo) / (hi - lo), 0.0, 1.0);
    double want = a > 0.5 ? 0 : 10 * c * c / 4 * (t * t * (3 - 2 * t));
    EXPECT_NEAR(run.plane(plane(Global::Ci))[i], want, 1e-4 * std::max(1.0, want)) << a;
  }
}

}  // namespace
