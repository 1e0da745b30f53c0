// Language semantics run on lavapipe: nested functions with extern, break n /
// continue n, and varying control flow compared point by point with a scalar run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include "globals.h"
#include "shade/kernel_runner.h"
#include "shade/print_buffer.h"
#include "test_util.h"

namespace {

using slc::Global;
int plane(Global g) { return slc::globalInfo(g).plane; }

// Runs a whole shader source over 256 points with u = i/255 and v = (i*37 % 256)/255;
// returns Ci per point.
std::vector<glm::vec3> runShader(const std::string& src) {
  slc::StringTable st;
  auto r = slc::compileSource("lang.sl", src, {}, st);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  if (!r.interface) return {};
  slvk::KernelRunner k(slvk::test::context(), st, *r.interface, {}, 1);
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

namespace {

std::shared_ptr<const slc::ShaderInterface> compile(const std::string& src, slc::StringTable& st) {
  auto r = slc::compileSource("mp.sl", src, {}, st);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  return r.interface;
}

slvk::ParamValue num(const std::string& n, std::vector<float> v) {
  slvk::ParamValue p = slvk::makeParam(n);
  p.floats = std::move(v);
  return p;
}

TEST(Language, MessagePassingBetweenSurfaceAndLights) {
  slc::StringTable st;
  // Each light tells its own __nonspecular; the light reads the surface's Kd.
  auto light = compile(R"(
    light tagged(float intensity = 1; output float __nonspecular = 0;) {
      float kd = 0;
      float has = surface("Kd", kd);
      solar(vector(0, 0, 1), 0) Cl = intensity * color(kd, has, 1);
    })",
                       st);
  auto surf = compile(R"(
    surface listen(float Kd = 0.25;) {
      color sum = 0;
      illuminance(P) {
        float ns = -1, missing = 7;
        lightsource("__nonspecular", ns);
        float found = lightsource("nosuchparam", missing);
        sum += Cl * (1 + ns * 10) + color(missing - 7 + found, 0, 0);
      }
      Ci = sum;
      Oi = 1;
    })",
                      st);
  ASSERT_TRUE(light && surf);
  slvk::KernelRunner k(slvk::test::context(), st, *surf, {light.get(), light.get()}, 1);
  k.setInstances({}, {{num("__nonspecular", {1})}, {num("intensity", {2})}});
  k.run();
  // Light 1: Cl = (0.25, 1, 1) * (1 + 10); light 2: Cl = 2 * (0.25, 1, 1) * (1 + 0).
  glm::vec3 got(k.plane(plane(Global::Ci))[0], k.plane(plane(Global::Ci) + 1)[0],
                k.plane(plane(Global::Ci) + 2)[0]);
  EXPECT_NEAR(got.x, 0.25f * 11 + 0.5f, 1e-5f);
  EXPECT_NEAR(got.y, 11 + 2, 1e-5f);
  EXPECT_NEAR(got.z, 11 + 2, 1e-5f);
}

TEST(Language, ConstantStringFunctionsFold) {
  slc::StringTable st;
  auto s = compile(R"(
    surface strs() {
      string a = concat("tex", "_", "wood");
      string b = format("%s.%d.tx", a, 12);
      string r = "";
      float ok = rendererinfo("renderer", r);
      Ci = color(match("^tex_w", a), match("stone", b), ok * (r == "slvk" ? 1 : 0));
      if (shadername() != "strs") Ci = 0;
      if (b != "tex_wood.12.tx") Ci = 0;
      Oi = 1;
    })",
                   st);
  ASSERT_TRUE(s);
  slvk::KernelRunner k(slvk::test::context(), st, *s, {}, 1);
  k.run();
  EXPECT_EQ(k.plane(plane(Global::Ci))[0], 1.f);
  EXPECT_EQ(k.plane(plane(Global::Ci) + 1)[0], 0.f);
  EXPECT_EQ(k.plane(plane(Global::Ci) + 2)[0], 1.f);
}

}  // namespace

namespace {

TEST(Language, PrintfReachesTheHostInPointOrder) {
  slc::StringTable st;
  auto s = compile(R"(
    surface talk(string who = "grid";) {
      if (u > 0.97) {
        printf("%s %.3f at %p\n", who, u, point(u, 0, 1));
        printf("second %d\n", 7);
      }
      Ci = 0;
      Oi = 1;
    })",
                   st);
  ASSERT_TRUE(s);
  slvk::KernelRunner k(slvk::test::context(), st, *s, {}, 1);
  for (int i = 0; i < 256; ++i) k.plane(plane(Global::u))[i] = i / 255.f;
  k.run();
  // Points 248..255 have u > 0.97: two lines each, point by point, call by call.
  std::string want;
  for (int i = 248; i < 256; ++i) {
    char buf[128];
    float u = i / 255.f;
    std::snprintf(buf, sizeof buf, "grid %.3f at %f %f %f\nsecond 7\n", u, u, 0.0, 1.0);
    want += buf;
  }
  EXPECT_EQ(k.printed(), want);
}

// The host's side of the protocol, on a buffer of four records: an allocation of three
// at record 2 did not fit (the kernel marked it), so records 2 and 3 hold nothing of this
// batch, whatever an earlier one left there.
TEST(Language, PrintfReadsNoRecordPastTheFirstThatDidNotFit) {
  slc::StringTable st;
  slvk::PrintBuffer prints(slvk::test::context(), 4);
  std::vector<slc::PrintSite> sites{
      {"x %.1f\n", {slc::Type{slc::Base::Float, 0}}},
      {"nine points\n", std::vector<slc::Type>(9, {slc::Base::Point, 0})}};
  auto* p = prints.buffer().as<uint32_t>();
  auto record = [&](uint32_t i, uint32_t point, uint32_t site, float x) {
    uint32_t* r = p + 2 + i * slvk::abi::kPrintRecordWords;
    r[0] = point, r[1] = site, r[2] = 0;
    std::memcpy(&r[3], &x, 4);
  };
  record(0, 0, 0, 1.f);
  record(1, 1, 0, 2.f);
  record(2, 2, 0, 99.f);  // stale: the batch's allocation there did not fit
  p[0] = 7;               // x, x, nine points (3 records), x
  p[1] = 2;
  std::vector<const std::vector<slc::PrintSite>*> kernels{&sites};
  EXPECT_EQ(prints.flush(kernels, st),
            "x 1.0\nx 2.0\nslvk: 5 printf records did not fit and were dropped\n");
  EXPECT_EQ(p[0], 0u);
  EXPECT_EQ(p[1], ~0u);
}

// More records than the buffer holds (65536): what fits prints, the rest is counted, and
// no line comes from a record nobody wrote (a two-record call can straddle the end).
TEST(Language, PrintfPastTheBufferDropsAndCountsTheRest) {
  slc::StringTable st;
  auto s = compile(R"(
    surface flood() {
      float i;
      for (i = 0; i < 40; i += 1) {
        printf("a %.1f\n", i + 1000);
        printf("b %p %p %p %p %p\n", P, P, P, P, P);
      }
      Ci = 0;
      Oi = 1;
    })",
                   st);
  ASSERT_TRUE(s);
  slvk::KernelRunner k(slvk::test::context(), st, *s, {}, 8);  // 2048 points
  for (uint32_t i = 0; i < k.points(); ++i) k.plane(plane(Global::P))[i] = 2000.f + i;
  const long total = 2048L * 40 * 3;  // "a" takes a record, "b" two
  for (int run = 0; run < 2; ++run) {
    size_t from = k.printed().size();
    k.run();
    std::istringstream lines(k.printed().substr(from));
    std::string line;
    long records = 0, dropped = -1;
    while (std::getline(lines, line)) {
      if (line.rfind("slvk: ", 0) == 0) {
        dropped = std::stol(line.substr(6));
        EXPECT_NE(line.find("did not fit"), std::string::npos) << line;
      } else if (line.rfind("a ", 0) == 0) {
        EXPECT_GE(std::stof(line.substr(2)), 1000.f) << line;
        records += 1;
      } else {
        ASSERT_EQ(line.rfind("b ", 0), 0u) << line;
        EXPECT_GE(std::stof(line.substr(2)), 2000.f) << line;
        records += 2;
      }
    }
    EXPECT_GT(records, 60000) << "run " << run;
    EXPECT_EQ(records + dropped, total) << "run " << run;
  }
}

}  // namespace

namespace {

using slvk::test::stringParam;

TEST(Language, IlluminanceCategoriesSelectLights) {
  slc::StringTable st;
  auto light = compile(R"(
    light cat(float intensity = 1; string __category = "";) {
      solar(vector(0, 0, 1), 0) Cl = intensity;
    })",
                       st);
  auto surf = compile(R"(
    surface pick() {
      color a = 0, b = 0, c = 0;
      illuminance("key", P) a += Cl;
      illuminance("-key", P) b += Cl;
      illuminance("rim", P) c += Cl;
      Ci = color(comp(a, 0), comp(b, 0), comp(c, 0));
      Oi = 1;
    })",
                      st);
  ASSERT_TRUE(light && surf);
  slvk::KernelRunner k(slvk::test::context(), st, *surf, {light.get(), light.get(), light.get()},
                       1);
  k.setInstances({}, {{num("intensity", {1}), stringParam("__category", "key")},
                      {num("intensity", {10}), stringParam("__category", "fill, rim")},
                      {num("intensity", {100})}});
  k.run();
  EXPECT_EQ(k.plane(plane(Global::Ci))[0], 1.f);
  EXPECT_EQ(k.plane(plane(Global::Ci) + 1)[0], 110.f);
  EXPECT_EQ(k.plane(plane(Global::Ci) + 2)[0], 10.f);
}

}  // namespace

namespace {

TEST(Language, UnsizedArrayParametersGetACopyPerLength) {
  auto ci = runShader(R"(
    float total(float a[]) {
      float t = 0, i;
      for (i = 0; i < arraylength(a); i += 1) t += a[i];
      return t;
    }
    float twice(float b[]) { return 2 * total(b); }
    surface arr() {
      float three[3] = {1, 2, 3};
      float five[5] = {1, 1, 1, 1, u};
      Ci = color(total(three), twice(five), arraylength(five));
      Oi = 1;
    })");
  ASSERT_EQ(ci.size(), 256u);
  for (int i = 0; i < 256; i += 51) {
    float u = i / 255.f;
    EXPECT_FLOAT_EQ(ci[i].x, 6.f);
    EXPECT_FLOAT_EQ(ci[i].y, 2 * (4 + u));
    EXPECT_FLOAT_EQ(ci[i].z, 5.f);
  }
}

}  // namespace

namespace {

TEST(Language, RandomTakesTheStorageOfWhatItIsAssignedTo) {
  // A uniform variable gets one random value for the grid; a varying one a value per
  // point. Both lie in [0, 1).
  auto ci = runShader(R"(
    surface rnd() {
      uniform color c = color(random(), random(), random());
      uniform float k;
      k = random();
      float x = random();
      Ci = color(comp(c, 0), k, x);
      Oi = 1;
    })");
  ASSERT_EQ(ci.size(), 256u);
  std::set<float> perPoint;
  for (const auto& c : ci) {
    EXPECT_EQ(c.x, ci[0].x);
    EXPECT_EQ(c.y, ci[0].y);
    EXPECT_GE(c.z, 0.f);
    EXPECT_LT(c.z, 1.f);
    perPoint.insert(c.z);
  }
  EXPECT_NE(ci[0].x, ci[0].y);
  EXPECT_GT(perPoint.size(), 250u);
}

}  // namespace

namespace {

TEST(Language, SmoothstepWithEqualEdgesIsAStep) {
  // RSL: 0 below min, 1 from max on; GLSL leaves min >= max undefined.
  auto ci = runShader(R"(
    surface ss() {
      Ci = color(smoothstep(0.5, 0.5, u), smoothstep(0.2, 0.6, u), smoothstep(0.9, 0.1, u));
      Oi = 1;
    })");
  ASSERT_EQ(ci.size(), 256u);
  for (int i = 0; i < 256; ++i) {
    float u = i / 255.f;
    EXPECT_EQ(ci[i].x, u < 0.5f ? 0.f : 1.f) << u;
    float t = std::clamp((u - 0.2f) / 0.4f, 0.f, 1.f);
    EXPECT_NEAR(ci[i].y, t * t * (3 - 2 * t), 1e-5f) << u;
    EXPECT_EQ(ci[i].z, u < 0.9f ? 0.f : 1.f) << u;
  }
}

}  // namespace

namespace {

TEST(Language, NestedFunctionsOfTheSameNameStayInTheirOwnFunctions) {
  // Two functions each nest an "integral" (as patterns.h-style libraries do); each
  // call reaches its own, and only the second needs the extern.
  auto ci = runShader(R"(
    float twice(float x) {
      float integral(float t) { return t * 2; }
      return integral(x);
    }
    float shifted(float x) {
      float k = 10;
      float integral(float t) { extern float k; return t + k; }
      return integral(x);
    }
    surface nn() { Ci = color(twice(u), shifted(u), 0); Oi = 1; })");
  ASSERT_EQ(ci.size(), 256u);
  for (int i = 0; i < 256; ++i) {
    EXPECT_FLOAT_EQ(ci[i].x, 2 * (i / 255.f));
    EXPECT_FLOAT_EQ(ci[i].y, i / 255.f + 10);
  }
}

}  // namespace

namespace {

// What other renderers' compilers accept (each with a warning): components by index,
// read and written (also under a varying branch), pow of a colour, comparisons counted
// as 0 or 1, and uniform locals that become varying.
TEST(Language, ExtensionsOfOtherRenderers) {
  auto ci = runShader(R"(
    surface ext(float octaves = 3) {
      point p = point(u, 2 * u, 3);
      color c = color(0.25, 0.5, 1);
      float k = 1;
      p[2] = v;
      if (u > 0.5) p[k] = 7;
      c = pow(c, 2);
      uniform float i;
      float sum = 0;
      for (i = 0; i < octaves && sum < 2 * u; i += 1) sum += 1;
      Ci = color(p[0] + p[1] + p[2], c[0] + c[1] + (u > 0.5), sum);
      Oi = 1;
    })");
  ASSERT_EQ(ci.size(), 256u);
  for (int i = 0; i < 256; ++i) {
    float u = i / 255.f, v = float(i * 37 % 256) / 255.f;
    float p1 = u > 0.5f ? 7 : 2 * u;
    EXPECT_NEAR(ci[i].x, u + p1 + v, 1e-5) << i;
    EXPECT_NEAR(ci[i].y, 0.0625f + 0.25f + (u > 0.5f ? 1 : 0), 1e-5) << i;
    float sum = 0;
    for (int n = 0; n < 3 && sum < 2 * u; ++n) sum += 1;
    EXPECT_NEAR(ci[i].z, sum, 1e-6) << i;
  }
}

}  // namespace

namespace {

// I in a light shader (an extension): the eye's direction to the lit point, Ps here.
TEST(Language, ALightShaderReadsIAsTheViewDirection) {
  slc::StringTable st;
  auto surf = slc::compileSource(
      "s.sl", "surface s() { color c = 0; illuminance(P) { c += Cl; } Ci = c; Oi = 1; }", {}, st);
  auto light = slc::compileSource(
      "l.sl", "light l() { solar(vector(0, 0, 1), 0) { Cl = color(normalize(I)); } }", {}, st);
  ASSERT_TRUE(surf.interface && light.interface) << surf.diagnostics << light.diagnostics;
  EXPECT_NE(light.diagnostics.find("'I' in a light shader"), std::string::npos);
  slvk::KernelRunner k(slvk::test::context(), st, *surf.interface, {light.interface.get()}, 1);
  for (int i = 0; i < 256; ++i) {
    k.plane(plane(Global::P))[i] = 0.01f * (i % 16) - 0.08f;
    k.plane(plane(Global::P) + 1)[i] = 0.01f * (i / 16) - 0.08f;
    k.plane(plane(Global::P) + 2)[i] = 2;
  }
  k.run();
  for (int i = 0; i < 256; ++i) {
    glm::vec3 p(k.plane(plane(Global::P))[i], k.plane(plane(Global::P) + 1)[i], 2.f);
    glm::vec3 want = glm::normalize(p);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(k.plane(plane(Global::Ci) + c)[i], want[c], 1e-5) << i;
  }
}

}  // namespace
