// Derivatives over grids: exact for quadratics (centred inside, second-order one-sided
// on the edges), and calculatenormal of a diced sphere against its analytic normal.
#include <gtest/gtest.h>

#include <cmath>

#include "geom/dicer.h"
#include "globals.h"
#include "shade/kernel_runner.h"
#include "test_util.h"

namespace {

using slc::Global;
int plane(Global g) { return slc::globalInfo(g).plane; }

std::shared_ptr<const slc::ShaderInterface> shader(const std::string& body, slc::StringTable& st) {
  auto r = slc::compileSource("d.sl", "surface d() { " + body + " }", {}, st);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  return r.interface;
}

// Fills u, v, du, dv of a 16x16 grid over [0.2, 0.8]^2.
void fillParams(slvk::KernelRunner& k) {
  float du = 0.6f / 15, dv = 0.6f / 15;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      int p = j * 16 + i;
      k.plane(plane(Global::u))[p] = 0.2f + du * i;
      k.plane(plane(Global::v))[p] = 0.2f + dv * j;
      k.plane(plane(Global::du))[p] = du;
      k.plane(plane(Global::dv))[p] = dv;
    }
}

TEST(Derivatives, DuOfUSquaredIsTwoUEverywhere) {
  slc::StringTable st;
  auto s = shader("Ci = color(Du(u * u), Dv(v * v * 3 + u), Deriv(u * u * v, u)); Oi = 1;", st);
  ASSERT_TRUE(s);
  slvk::KernelRunner k(slvk::test::context(), st, *s, {}, 1);
  fillParams(k);
  k.run();
  for (int p = 0; p < 256; ++p) {
    float u = k.plane(plane(Global::u))[p], v = k.plane(plane(Global::v))[p];
    EXPECT_NEAR(k.plane(plane(Global::Ci))[p], 2 * u, 2e-4) << "point " << p;
    EXPECT_NEAR(k.plane(plane(Global::Ci) + 1)[p], 6 * v, 4e-4) << "point " << p;
    // Deriv(u*u*v, u) = d/du(u^2 v)/1 + d/dv(u^2 v)/0 (the second term is dropped).
    EXPECT_NEAR(k.plane(plane(Global::Ci) + 2)[p], 2 * u * v, 2e-4) << "point " << p;
  }
}

TEST(Derivatives, CalculatenormalOfADicedSphereIsRadial) {
  slc::StringTable st;
  auto s = shader(
      "normal n = normalize(calculatenormal(P));"
      "Ci = color(xcomp(n), ycomp(n), zcomp(n)); Oi = color(area(P), 0, 0);",
      st);
  ASSERT_TRUE(s);
  slvk::KernelRunner k(slvk::test::context(), st, *s, {}, 1);
  slvk::geom::Sphere sphere(2, -2, 2, 360);
  slvk::geom::GridSpec g{0.1f, 0.3f, 0.3f, 0.6f, 16, 16};
  glm::mat4 m(1.f);
  slvk::geom::dice(sphere, g, m, {}, slvk::geom::PlaneWriter{k.plane(0), k.points(), 0});
  k.run();
  double worstAngle = 0, areaSum = 0;
  for (int p = 0; p < 256; ++p) {
    glm::vec3 P(k.plane(0)[p], k.plane(1)[p], k.plane(2)[p]);
    glm::vec3 n(k.plane(plane(Global::Ci))[p], k.plane(plane(Global::Ci) + 1)[p],
                k.plane(plane(Global::Ci) + 2)[p]);
    double c = glm::dot(n, glm::normalize(P));
    worstAngle = std::max(worstAngle, std::acos(std::min(1.0, c)));
    areaSum += k.plane(plane(Global::Oi))[p];
  }
  EXPECT_LT(worstAngle, 2e-3) << "radians";
  // The micropolygon areas add up to the patch's area: r^2 dtheta (sin phi1 - sin phi0),
  // counting 16x16 point areas for 15x15 micropolygons.
  double dtheta = 0.2 * 2 * M_PI, phi0 = -M_PI / 2 + 0.3 * M_PI, phi1 = -M_PI / 2 + 0.6 * M_PI;
  double exact = 4 * dtheta * (std::sin(phi1) - std::sin(phi0));
  EXPECT_NEAR(areaSum * (15.0 * 15.0) / 256.0, exact, 0.02 * exact);
}

TEST(Derivatives, FilterstepBlursTheStepByTheGridSpacing) {
  slc::StringTable st;
  auto s = shader("Ci = color(filterstep(0.5, u), step(0.5, u), 0); Oi = 1;", st);
  ASSERT_TRUE(s);
  slvk::KernelRunner k(slvk::test::context(), st, *s, {}, 1);
  fillParams(k);
  k.run();
  float du = 0.6f / 15;
  for (int p = 0; p < 256; ++p) {
    float u = k.plane(plane(Global::u))[p];
    float want = std::clamp((u - 0.5f) / du + 0.5f, 0.f, 1.f);
    EXPECT_NEAR(k.plane(plane(Global::Ci))[p], want, 1e-4) << u;
  }
}

// Derivatives under varying conditions and in varying loops: predicated code, so
// every point reaches the barriers, and each point keeps its own result.
TEST(Derivatives, UnderVaryingBranchesAndLoopsArePredicated) {
  slc::StringTable st;
  auto s = shader(R"(
      float acc = 0, k = 0, fw = -1;
      if (u > 0.5)
        Ci = color(Du(u * u), 0, 0);
      else
        Ci = color(-1, 0, 0);
      while (k < floor(u * 4) + 1) {
        acc += Dv(v * 3);
        k += 1;
        if (k > 2) break;
      }
      fw = v < 0.4 || Du(u) > 100 ? filterstep(0.5, u) : -2;
      Ci += color(0, acc, fw);
      Oi = 1;)",
                  st);
  ASSERT_TRUE(s);
  slvk::KernelRunner k(slvk::test::context(), st, *s, {}, 1);
  fillParams(k);
  k.run();
  float du = 0.6f / 15;
  for (int p = 0; p < 256; ++p) {
    float u = k.plane(plane(Global::u))[p], v = k.plane(plane(Global::v))[p];
    float a = u > 0.5f ? 2 * u : -1;
    float iters = std::min(std::floor(u * 4) + 1, 3.f);
    float fw = v < 0.4f ? std::clamp((u - 0.5f) / du + 0.5f, 0.f, 1.f) : -2.f;
    EXPECT_NEAR(k.plane(plane(Global::Ci))[p], a, 2e-4) << "point " << p;
    EXPECT_NEAR(k.plane(plane(Global::Ci) + 1)[p], 3 * iters, 2e-3) << "point " << p;
    EXPECT_NEAR(k.plane(plane(Global::Ci) + 2)[p], fw, 1e-4) << "point " << p;
  }
}

TEST(Derivatives, InALightStatementArePredicatedByTheCone) {
  // A light whose illuminate body takes a derivative (over the illuminated points Ps),
  // lighting only the points in its cone (45 degrees about +x from the origin: those
  // with v < u, P being (u, v, 0)).
  slc::StringTable st;
  auto light = slc::compileSource("dl.sl", R"(
    light dl(float intensity = 1;) {
      illuminate(point(0, 0, 0), vector(1, 0, 0), PI / 4)
        Cl = intensity * color(Du(xcomp(Ps) * xcomp(Ps)), 1, 0);
    })",
                                  {}, st);
  ASSERT_TRUE(light.interface) << light.diagnostics;
  auto surf = shader("color c = 0; illuminance(P) { c += Cl; } Ci = c; Oi = 1;", st);
  ASSERT_TRUE(surf);
  std::string glsl = slc::emitKernel(*surf, {light.interface.get()}, st).glsl;
  EXPECT_NE(glsl.find("_lit = "), std::string::npos);  // the predicated light body
  slvk::KernelRunner k(slvk::test::context(), st, *surf, {light.interface.get()}, 1);
  fillParams(k);
  for (int p = 0; p < 256; ++p) {
    k.plane(plane(Global::P))[p] = k.plane(plane(Global::u))[p];
    k.plane(plane(Global::P) + 1)[p] = k.plane(plane(Global::v))[p];
    k.plane(plane(Global::P) + 2)[p] = 0;
  }
  k.run();
  int lit = 0;
  for (int p = 0; p < 256; ++p) {
    float u = k.plane(plane(Global::u))[p], v = k.plane(plane(Global::v))[p];
    bool in = v<u - 1e-4f, out = v> u + 1e-4f;
    if (in) {
      EXPECT_NEAR(k.plane(plane(Global::Ci))[p], 2 * u, 2e-4) << "point " << p;
      EXPECT_NEAR(k.plane(plane(Global::Ci) + 1)[p], 1.f, 1e-6) << "point " << p;
      ++lit;
    }
    if (out) {
      EXPECT_EQ(k.plane(plane(Global::Ci) + 1)[p], 0.f) << "point " << p;
    }
  }
  EXPECT_GT(lit, 80);
  // Such a light cannot be gathered at another position than P: a clear error.
  auto elsewhere = shader("color c = 0; illuminance(P + N) { c += Cl; } Ci = c; Oi = 1;", st);
  ASSERT_TRUE(elsewhere);
  try {
    slc::emitKernel(*elsewhere, {light.interface.get()}, st);
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("light shader 'dl' takes derivatives"), std::string::npos)
        << e.what();
  }
}

TEST(Derivatives, InAnIlluminanceBodyArePredicatedPerLight) {
  // Two point lights, one far left and one far right; N tilts with u, so the cone of
  // illuminance(P, N, PI/2) lets the left light reach u < 0.5 and the right one u > 0.5.
  // A derivative inside the body must equal the same derivative taken outside.
  slc::StringTable st;
  auto light = slvk::test::standardShader("pointlight", st);
  auto inside = [&](const std::string& exit) {
    return shader("color c = 0; illuminance(P, N, PI / 2) { c += Cl * Du(u * u); " + exit +
                      " } Ci = c; Oi = 1;",
                  st);
  };
  auto outside = [&](const std::string& exit) {
    return shader("float d = Du(u * u); color c = 0; illuminance(P, N, PI / 2) { c += Cl * d; " +
                      exit + " } Ci = c; Oi = 1;",
                  st);
  };
  for (const std::string exit : {"", "break;"}) {
    auto a = inside(exit), b = outside(exit);
    ASSERT_TRUE(a && b && light);
    // The body with the derivative is predicated (every point runs it per light).
    std::string glsl = slc::emitKernel(*a, {light.get(), light.get()}, st).glsl;
    EXPECT_NE(glsl.find("_irun"), std::string::npos);
    EXPECT_EQ(slc::emitKernel(*b, {light.get(), light.get()}, st).glsl.find("_irun"),
              std::string::npos);
    std::vector<float> got[2];
    int k = 0;
    for (auto* sh : {a.get(), b.get()}) {
      slvk::KernelRunner run(slvk::test::context(), st, *sh, {light.get(), light.get()}, 1);
      fillParams(run);
      for (int p = 0; p < 256; ++p) {
        float u = run.plane(plane(Global::u))[p], v = run.plane(plane(Global::v))[p];
        float P[3] = {u, v, 0}, N[3] = {u - 0.5f, 0, -0.3f};
        for (int c = 0; c < 3; ++c) {
          run.plane(plane(Global::P) + c)[p] = P[c];
          run.plane(plane(Global::N) + c)[p] = N[c];
          run.plane(plane(Global::Ng) + c)[p] = N[c];
        }
      }
      run.setInstances({}, {{slvk::ParamValue{"from", "", {-10, 0.5f, 0}, {}},
                             slvk::ParamValue{"intensity", "", {100}, {}}},
                            {slvk::ParamValue{"from", "", {10, 0.5f, 0}, {}},
                             slvk::ParamValue{"intensity", "", {200}, {}}}});
      run.run();
      got[k++].assign(run.plane(plane(Global::Ci)), run.plane(plane(Global::Ci)) + 256);
    }
    int lit = 0;
    for (int p = 0; p < 256; ++p) {
      ASSERT_NEAR(got[0][p], got[1][p], 1e-4f * std::max(1.f, std::abs(got[1][p])))
          << "point " << p << " " << exit;
      lit += got[1][p] != 0;
    }
    EXPECT_GT(lit, 100);  // both lights reach some of the points, each only some
  }
}
TEST(Derivatives, ReturnsInsidePredicatedCodeKeepEachPointsResult) {
  // Early returns under varying conditions that also take derivatives: each point
  // gets the value of the first return it reaches, as if it ran alone.
  slc::StringTable st;
  auto r = slc::compileSource("r.sl", R"(
    float f(float x) {
      if (x > 0.5) return Du(x * x);
      float y = x * 3;
      if (x < 0.35) return y;
      return -1;
    }
    float g(float x) {
      float i;
      for (i = 0; i < 10; i += 1) {
        if (i >= x * 8) return i + Du(x);
      }
      return 100;
    }
    surface ret() {
      Ci = color(f(u), g(u), 7);
      Oi = 1;
      if (v > 0.5) {
        setcomp(Ci, 2, Dv(v) * 5);
        return;
      }
      setcomp(Ci, 2, -3);
    })",
                              {}, st);
  ASSERT_TRUE(r.interface) << r.diagnostics;
  // f, g and the shader body run predicated, with a mask of the points still live.
  std::string glsl = slc::emitKernel(*r.interface, {}, st).glsl;
  size_t lives = 0;
  for (size_t at = glsl.find("_live = true;"); at != std::string::npos;
       at = glsl.find("_live = true;", at + 1))
    ++lives;
  EXPECT_EQ(lives, 3u);
  slvk::KernelRunner k(slvk::test::context(), st, *r.interface, {}, 1);
  fillParams(k);
  k.run();
  for (int p = 0; p < 256; ++p) {
    float u = k.plane(plane(Global::u))[p], v = k.plane(plane(Global::v))[p];
    float want0 = u > 0.5f ? 2 * u : u < 0.35f ? 3 * u : -1.f;
    float want1 = std::ceil(u * 8 - 1e-5f) + 1;
    float want2 = v > 0.5f ? 5.f : -3.f;
    EXPECT_NEAR(k.plane(plane(Global::Ci))[p], want0, 2e-4) << "point " << p;
    EXPECT_NEAR(k.plane(plane(Global::Ci) + 1)[p], want1, 2e-4) << "point " << p;
    EXPECT_NEAR(k.plane(plane(Global::Ci) + 2)[p], want2, 2e-4) << "point " << p;
  }
}

}  // namespace
