// Compiled kernels against C++ references on random inputs, on lavapipe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "globals.h"
#include "plastic_reference.h"
#include "shade/kernel_runner.h"
#include "shader.h"
#include "test_util.h"

namespace {

using slc::Global;
int plane(Global g) { return slc::globalInfo(g).plane; }

slvk::ParamValue num(const std::string& n, std::vector<float> v) {
  slvk::ParamValue p = slvk::makeParam(n);
  p.floats = std::move(v);
  return p;
}

// `recordsUniform`: the kernel reads the records as a uniform buffer (the renderer's
// choice while they fit in it) or as the storage buffer.
void checkPlastic(int nlights, bool recordsUniform = true) {
  slc::StringTable st;
  auto plastic = slvk::test::standardShader("plastic", st);
  auto amb = slvk::test::standardShader("ambientlight", st);
  auto pt = slvk::test::standardShader("pointlight", st);
  std::vector<const slc::ShaderInterface*> lights{amb.get()};
  for (int i = 0; i < nlights; ++i) lights.push_back(pt.get());
  auto& ctx = slvk::test::context();
  slvk::KernelRunner run(ctx, st, *plastic, lights, 8);
  if (!recordsUniform) run.setRecordsUniform(false);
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
TEST(PlasticKernel, MatchesReferenceReadingTheRecordsAsAStorageBuffer) { checkPlastic(4, false); }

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

namespace {

// Runs `expr` (of s and t) per point through a one-line surface; returns Ci's red.
std::vector<float> evalFloat(const std::string& expr, const std::vector<float>& s,
                             const std::vector<float>& t) {
  slc::StringTable st;
  auto r =
      slc::compileSource("expr.sl", "surface e() { Ci = color(" + expr + "); Oi = 1; }", {}, st);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  if (!r.interface) return {};
  slvk::KernelRunner run(slvk::test::context(), st, *r.interface, {}, 1);
  for (size_t i = 0; i < s.size(); ++i) {
    run.plane(plane(Global::s))[i] = s[i];
    run.plane(plane(Global::t))[i] = t[i];
  }
  run.run();
  return std::vector<float>(run.plane(plane(Global::Ci)), run.plane(plane(Global::Ci)) + s.size());
}

TEST(Builtins, PowFollowsRslForNegativeAndZeroBases) {
  std::vector<float> x{2, 0.5f, -2, -2, -2, 0, 0, 0, 9};
  std::vector<float> y{3, 2, 3, 2, 0.5f, 2, 0, -1, 0.5f};
  auto got = evalFloat("pow(s, t)", x, y);
  ASSERT_EQ(got.size(), x.size());
  std::vector<float> want{8, 0.25f, -8, 4, 0, 0, 1, INFINITY, 3};
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isinf(want[i])) {
      EXPECT_EQ(got[i], want[i]) << "pow(" << x[i] << ", " << y[i] << ")";
      continue;
    }
    EXPECT_NEAR(got[i], want[i], 1e-5f * std::max(1.f, std::abs(want[i])))
        << "pow(" << x[i] << ", " << y[i] << ")";
  }
}

TEST(Builtins, MathAgainstLibm) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(-3, 3), P(0.01f, 4);
  std::vector<float> s(256), t(256);
  for (int i = 0; i < 256; ++i) s[i] = U(rng), t[i] = P(rng);
  struct Case {
    const char* expr;
    double (*ref)(double, double);
    double tol;
  } cases[] = {
      {"sin(s)", [](double a, double) { return std::sin(a); }, 2e-6},
      // lavapipe's atan is a polynomial: about 3e-6 absolute at worst.
      {"atan(s, t)", [](double a, double b) { return std::atan2(a, b); }, 5e-6},
      {"sqrt(t)", [](double, double b) { return std::sqrt(b); }, 2e-6},
      {"log(t, 2)", [](double, double b) { return std::log2(b); }, 5e-6},
      {"mod(s, t)", [](double a, double b) { return a - b * std::floor(a / b); }, 2e-6},
      {"smoothstep(-1, 1, s)",
       [](double a, double) {
         double x = std::clamp((a + 1) / 2, 0.0, 1.0);
         return x * x * (3 - 2 * x);
       },
       2e-6},
      {"clamp(s, -1, t)", [](double a, double b) { return std::clamp(a, -1.0, b); }, 0},
      {"max(s, t, 1.5)",
       [](double a, double b) {
         return std::max({a, b, 1.5});
       },
       0},
      {"radians(s) + degrees(t)",
       [](double a, double b) { return a * M_PI / 180 + b * 180 / M_PI; }, 4e-6},
  };
  for (const auto& c : cases) {
    auto got = evalFloat(c.expr, s, t);
    ASSERT_EQ(got.size(), s.size()) << c.expr;
    for (int i = 0; i < 256; ++i) {
      double want = c.ref(s[i], t[i]);
      EXPECT_NEAR(got[i], want, c.tol * std::max(1.0, std::abs(want)) + 1e-7)
          << c.expr << " at s=" << s[i] << " t=" << t[i];
    }
  }
}

}  // namespace

namespace {

TEST(KernelVariant, UniformColorsAndNgFromNMatchThePlanes) {
  // The renderer's variant must shade exactly as the general kernel does when the
  // planes hold the same uniform colours and Ng equals N.
  slc::StringTable st;
  auto plastic = slvk::test::standardShader("plastic", st);
  auto pt = slvk::test::standardShader("pointlight", st);
  auto& ctx = slvk::test::context();
  slc::KernelVariant v;
  v.uniformColors = v.ngIsN = true;
  slvk::KernelRunner general(ctx, st, *plastic, {pt.get()}, 2);
  slvk::KernelRunner uniform(ctx, st, *plastic, {pt.get()}, 2, true, v);
  std::vector<slvk::ParamList> lights{{num("from", {1, 2, -1}), num("intensity", {4})}};
  general.setInstances({}, lights);
  uniform.setInstances({}, lights);
  glm::vec3 Cs(0.7f, 0.4f, 0.2f), Os(0.9f, 1.f, 0.5f);
  uniform.setUniformColors(Cs, Os);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-1, 1);
  for (uint32_t i = 0; i < general.points(); ++i)
    for (int c = 0; c < 3; ++c) {
      float p = c == 2 ? 3 + U(rng) : U(rng), n = U(rng);
      for (auto* r : {&general, &uniform}) {
        r->plane(plane(Global::P) + c)[i] = p;
        r->plane(plane(Global::N) + c)[i] = n;
      }
      general.plane(plane(Global::Ng) + c)[i] = n;
      general.plane(plane(Global::Cs) + c)[i] = Cs[c];
      general.plane(plane(Global::Os) + c)[i] = Os[c];
    }
  general.run();
  uniform.run();
  for (uint32_t i = 0; i < general.points(); ++i)
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(general.plane(plane(Global::Ci) + c)[i], uniform.plane(plane(Global::Ci) + c)[i]);
      ASSERT_EQ(general.plane(plane(Global::Oi) + c)[i], uniform.plane(plane(Global::Oi) + c)[i]);
    }
}

}  // namespace

namespace {

// Ci of a one-statement surface at one point with P = (1, 2, 3), N = (0, 0, -1), I = P.
glm::vec3 evalColor(const std::string& body) {
  slc::StringTable st;
  auto r = slc::compileSource("c.sl", "surface c() { " + body + " Oi = 1; }", {}, st);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  if (!r.interface) return glm::vec3(-1e9f);
  slvk::KernelRunner run(slvk::test::context(), st, *r.interface, {}, 1);
  glm::vec3 P(1, 2, 3), N(0, 0, -1);
  for (int c = 0; c < 3; ++c) {
    run.plane(plane(Global::P) + c)[0] = P[c];
    run.plane(plane(Global::N) + c)[0] = N[c];
    run.plane(plane(Global::Ng) + c)[0] = N[c];
  }
  // Every other point repeats point 0.
  for (int p = 1; p < 256; ++p)
    for (int k = 0; k < slc::globalPlaneCount(); ++k) run.plane(k)[p] = run.plane(k)[0];
  run.run();
  return {run.plane(plane(Global::Ci))[0], run.plane(plane(Global::Ci) + 1)[0],
          run.plane(plane(Global::Ci) + 2)[0]};
}

void expectColor(const std::string& body, glm::vec3 want, float tol = 1e-5f) {
  glm::vec3 got = evalColor(body);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tol) << body << " channel " << c;
}

TEST(Builtins, ColourSpaces) {
  expectColor("Ci = color \"hsv\" (0.5, 1, 1);", {0, 1, 1});
  expectColor("Ci = color \"hsv\" (0, 0.5, 0.8);", {0.8f, 0.4f, 0.4f});
  expectColor("Ci = color \"hsl\" (0, 1, 0.5);", {1, 0, 0});
  expectColor("Ci = color \"hsl\" (0.6666667, 1, 0.75);", {0.5f, 0.5f, 1});
  // Round trips through every space.
  for (const char* sp : {"hsv", "hsl", "xyz", "xyY", "YIQ"})
    expectColor(std::string("Ci = ctransform(\"") + sp + "\", \"rgb\", ctransform(\"" + sp +
                    "\", color(0.2, 0.5, 0.7)));",
                {0.2f, 0.5f, 0.7f}, 2e-4f);
  // White in CIE XYZ (D65, Rec. 709 primaries) and in YIQ.
  expectColor("Ci = ctransform(\"xyz\", color 1);", {0.95047f, 1.0f, 1.08883f}, 2e-4f);
  expectColor("Ci = ctransform(\"YIQ\", color 1);", {1, 0, 0}, 2e-3f);
}

TEST(Builtins, ComponentsAndMatrices) {
  expectColor("point q = P; setxcomp(q, 7); setzcomp(q, -1); Ci = color(q);", {7, 2, -1});
  expectColor("color k = 0; setcomp(k, 1, 0.5); Ci = k + comp(color(1, 2, 3), 2);", {3, 3.5f, 3});
  // translate/scale/rotate concatenate like Ri calls: the last one applies first.
  expectColor("Ci = color(transform(translate(matrix 1, vector(1, 2, 3)), point(1, 1, 1)));",
              {2, 3, 4});
  expectColor(
      "Ci = color(transform(scale(translate(matrix 1, vector(1, 0, 0)), point(2, 2, 2)), "
      "point(1, 1, 1)));",
      {3, 2, 2});
  expectColor("Ci = color(transform(rotate(matrix 1, PI / 2, vector(0, 0, 1)), point(1, 0, 0)));",
              {0, 1, 0});
  expectColor(
      "matrix m = (1,2,3,4, 5,6,7,8, 9,10,11,12, 13,14,15,16); setcomp(m, 2, 3, 99);"
      "Ci = color(comp(m, 0, 1), comp(m, 2, 3), comp(m, 3, 0));",
      {2, 99, 13});
  expectColor(
      "matrix m = translate(matrix 1, vector(1, 2, 3)); matrix k = m * (1 / m);"
      "Ci = color(comp(k, 3, 0), comp(k, 0, 0), determinant(m));",
      {0, 1, 1});
  expectColor("Ci = color(rotate(point(1, 0, 0), PI / 2, point(0, 0, 0), point(0, 1, 0)));",
              {0, 0, -1});
}

TEST(Builtins, FresnelAtNormalIncidence) {
  // Glass seen head on: Kr = ((1 - 1.5) / (1 + 1.5))^2 = 0.04, Kt = 0.96.
  expectColor(
      "float Kr, Kt; vector R, T; fresnel(vector(0, 0, 1), normal(0, 0, -1), 1 / 1.5, Kr, Kt, R, "
      "T);"
      "Ci = color(Kr, Kt, zcomp(R));",
      {0.04f, 0.96f, -1});
  // Total internal reflection from inside glass at 60 degrees.
  expectColor(
      "float Kr, Kt; fresnel(vector(sin(radians(60)), 0, cos(radians(60))), normal(0, 0, -1), "
      "1.5, Kr, Kt); Ci = color(Kr, Kt, 0);",
      {1, 0, 0});
}

}  // namespace

namespace {

TEST(Builtins, SplinesInterpolateTheirKnots) {
  // Catmull-rom and linear pass through the interior knots at segment ends.
  const char* vals = "0, 1, 4, 2, 8, 3";  // 3 segments between knots 1 4 2 8
  for (const char* basis : {"", "\"catmull-rom\", ", "\"linear\", "}) {
    for (int k = 0; k <= 3; ++k) {
      float knots[] = {1, 4, 2, 8};
      std::string body =
          "Ci = color spline(" + std::string(basis) + std::to_string(k / 3.0) + ", " + vals + ");";
      expectColor(body, glm::vec3(knots[k]), 2e-5f);
    }
  }
  // Linear halfway between knots.
  expectColor("Ci = color spline(\"linear\", 0.5, 0, 1, 4, 2, 8, 3);", glm::vec3(3), 1e-5f);
  // Bezier: the ends are the first and last values; the midpoint of one segment.
  expectColor("Ci = color spline(\"bezier\", 0, 2, 5, 7, 9);", glm::vec3(2));
  expectColor("Ci = color spline(\"bezier\", 1, 2, 5, 7, 9);", glm::vec3(9));
  expectColor("Ci = color spline(\"bezier\", 0.5, 0, 1, 1, 0);", glm::vec3(0.75f));
  // B-spline of constant values is that constant; hermite with zero tangents.
  expectColor("Ci = color spline(\"bspline\", 0.37, 5, 5, 5, 5, 5);", glm::vec3(5));
  expectColor("Ci = color spline(\"hermite\", 0.5, 1, 0, 3, 0);", glm::vec3(2));
  // Colours, points and arrays.
  expectColor("Ci = spline(1, color(0), color(1, 2, 3), color(4, 5, 6), color(0));", {4, 5, 6});
  expectColor("float a[5] = {0, 10, 20, 30, 0}; Ci = color spline(0.5, a);", glm::vec3(20), 1e-4f);
}

}  // namespace

namespace {

TEST(Optimiser, HoistedUniformsGiveTheSameResult) {
  const char* src = R"(
    float work(float x) { float a = 0, i; for (i = 0; i < 16; i += 1) a += sin(x * i); return a; }
    surface h(float seed = 3; point center = point "shader" (1, 2, 3);) {
      uniform float k = work(seed);
      uniform vector d = normalize(center - point(0, 0, 0));
      float notHoisted = u * k;
      Ci = color(k, xcomp(d), notHoisted);
      Oi = 1;
    })";
  slc::StringTable st;
  float got[2][3];
  for (int hoist = 0; hoist < 2; ++hoist) {
    slc::CompileOptions o;
    o.hoistUniforms = hoist == 1;
    auto r = slc::compileSource("h.sl", src, o, st);
    ASSERT_TRUE(r.interface) << r.diagnostics;
    EXPECT_EQ(r.shader->hoisted.size(), hoist ? 2u : 0u);
    slvk::KernelRunner k(slvk::test::context(), st, *r.interface, {}, 1);
    k.plane(plane(Global::u))[0] = 0.5f;
    k.run();
    for (int c = 0; c < 3; ++c) got[hoist][c] = k.plane(plane(Global::Ci) + c)[0];
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[1][c], got[0][c], 1e-5f) << c;
  float k = 0;
  for (int i = 0; i < 16; ++i) k += std::sin(3.f * i);
  EXPECT_NEAR(got[1][0], k, 1e-4f);
  EXPECT_NEAR(got[1][1], 1 / std::sqrt(14.f), 1e-5f);
}

TEST(Optimiser, ConstantFoldingAndDeadCodeKeepTheResult) {
  // Constants through arithmetic, builtins, PI and a never-reassigned local; a branch
  // that can never run, holding a derivative, disappears with its barrier.
  const char* src = R"(
    surface f(float Kd = 0.5;) {
      float a = sin(PI / 2) * 2 + 1;          /* 3 */
      float b = pow(2, 3) - sqrt(16) + a;     /* 7 */
      float c = b > 5 ? mix(0, 10, 0.25) : 1; /* 2.5 */
      Ci = color(a, b, c) * Kd + u;
      if (a > 5) {
        Ci = Du(u);
      }
      while (0 > 1) { Ci = 0; }
      Oi = 1;
    })";
  slc::StringTable st;
  float got[2][3];
  std::string glsl[2];
  for (int opt = 0; opt < 2; ++opt) {
    slc::CompileOptions o;
    o.fold = opt == 1;
    auto r = slc::compileSource("f.sl", src, o, st);
    ASSERT_TRUE(r.interface) << r.diagnostics;
    if (opt) {
      EXPECT_GE(r.shader->constantsFolded, 8);
      EXPECT_EQ(r.shader->branchesRemoved, 6);  // ?:, if, while, and locals a, b, c
    } else {
      EXPECT_EQ(r.shader->constantsFolded, 0);
    }
    glsl[opt] = slc::emitKernel(*r.interface, {}, st).glsl;
    slvk::KernelRunner k(slvk::test::context(), st, *r.interface, {}, 1);
    k.plane(plane(Global::u))[0] = 0.25f;
    k.run();
    for (int c = 0; c < 3; ++c) got[opt][c] = k.plane(plane(Global::Ci) + c)[0];
  }
  const float want[3] = {3 * 0.5f + 0.25f, 7 * 0.5f + 0.25f, 2.5f * 0.5f + 0.25f};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(got[0][c], want[c], 1e-5f) << c;
    EXPECT_NEAR(got[1][c], want[c], 1e-5f) << c;
  }
  // The derivative is no longer called in the optimised kernel (the library function
  // stays defined, unused), and the folded locals take no record slots.
  auto body = [](const std::string& text) { return text.substr(text.find("void slvk_body()")); };
  EXPECT_NE(body(glsl[0]).find("slvk_Du("), std::string::npos);
  EXPECT_EQ(body(glsl[1]).find("slvk_Du("), std::string::npos);
  EXPECT_EQ(body(glsl[1]).find("g_v_a_"), std::string::npos);
}

}  // namespace
