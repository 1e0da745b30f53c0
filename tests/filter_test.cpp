// The pixel filter against a C++ reference of its definition: under an orthographic
// camera white polygons cover vertical strips of the frame (raster x in kStrips), so a
// sample is covered exactly when its position (the sample pattern, mirrored here) lies
// in a strip. Each pixel's alpha must then be the RI spec filter's weighted
// sum over the samples within its half widths, for every filter, widths that are listed
// and ones that take the kernel's loops, square and uneven sample counts, packed and
// float samples, and transparent ones (the resolved kernel).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "noise_reference.h"
#include "test_util.h"

namespace {

constexpr int kW = 48, kH = 32;
// Raster x from, to (world x = raster x - 24): strips narrower than a pixel and wider,
// and a last one past the right of the frame.
constexpr double kStrips[][2] = {{13.3, 13.9}, {15.1, 17.45}, {18.75, 19.2}, {21.63, 60}};
bool covered(double x) {
  for (const auto& s : kStrips)
    if (x >= s[0] && x < s[1]) return true;
  return false;
}
constexpr uint32_t kSeed = 0x5eed;  // HiderSettings::seed

// glsl_prelude/sample_pattern.glsl: sample (a, b) of pixel (x, y).
void samplePos(uint32_t px, uint32_t py, uint32_t a, uint32_t b, uint32_t sx, uint32_t sy,
               double& x, double& y) {
  using slvk::ref::mix32;
  uint32_t row = mix32(py * 0x85EBCA77u ^ mix32((b * sx + a) ^ kSeed));
  uint32_t h = mix32(px * 0x9E3779B1u ^ row);
  x = px + (a + (h & 0xffffu) / 65536.0) / sx;
  y = py + (b + (h >> 16) / 65536.0) / sy;
}

// RI spec 3.2's filters, d from the pixel centre, w the full width.
double filter1d(const std::string& name, double d, double w) {
  const double pi = 3.14159265358979;
  double h = w / 2;
  if (std::abs(d) >= h) return 0;
  if (name == "box") return 1;
  if (name == "triangle") return 1 - std::abs(d) / h;
  if (name == "catmull-rom") {
    double x = std::abs(d / h * 2);
    return x < 1 ? 1.5 * x * x * x - 2.5 * x * x + 1 : -0.5 * x * x * x + 2.5 * x * x - 4 * x + 2;
  }
  if (name == "gaussian") return std::exp(-2 * (d / h) * (d / h));
  double s = std::abs(d) < 1e-5 ? 1 : std::sin(pi * d) / (pi * d);
  return s * (0.5 + 0.5 * std::cos(pi * d / h));  // sinc
}

// The reference coverage of pixel (px, py), with `alpha` per covered sample.
double expectedAlpha(int px, int py, const std::string& name, double w, int sx, int sy) {
  double sum = 0, weights = 0;
  int reach = static_cast<int>(std::ceil(w / 2)) + 1;
  for (int qy = py - reach; qy <= py + reach; ++qy)
    for (int qx = px - reach; qx <= px + reach; ++qx) {
      if (qx < 0 || qy < 0 || qx >= kW || qy >= kH) continue;  // outside the frame
      for (int b = 0; b < sy; ++b)
        for (int a = 0; a < sx; ++a) {
          double x, y;
          samplePos(qx, qy, a, b, sx, sy, x, y);
          double wt = filter1d(name, x - (px + 0.5), w) * filter1d(name, y - (py + 0.5), w);
          weights += wt;
          if (covered(x)) sum += wt;
        }
    }
  return weights != 0 ? sum / weights : 0;
}

struct Case {
  std::string filter;
  double width;
  int sx, sy;
  bool floatSamples, transparent;
};

void expectFilterMatches(const Case& c) {
  char head[512];
  std::snprintf(head, sizeof head,
                "Format %d %d 1\nProjection \"orthographic\"\nScreenWindow %d %d %d %d\n"
                "PixelSamples %d %d\nPixelFilter \"%s\" %g %g\n%s"
                "WorldBegin\nSurface \"constant\"\nColor [1 1 1]\nOpacity [%s]\n",
                kW, kH, -kW / 2, kW / 2, -kH / 2, kH / 2, c.sx, c.sy, c.filter.c_str(), c.width,
                c.width, c.floatSamples ? "Quantize \"rgba\" 0 0 0 0\n" : "",
                c.transparent ? "0.5 0.5 0.5" : "1 1 1");
  std::string rib = head;
  for (const auto& s : kStrips) {
    char poly[256];
    double x0 = s[0] - kW / 2.0, x1 = s[1] - kW / 2.0;
    std::snprintf(poly, sizeof poly,
                  "Polygon \"P\" [%.6f -30 2  %.6f -30 2  %.6f 30 2  %.6f 30 2]\n", x0, x1, x1, x0);
    rib += poly;
  }
  auto f = slvk::test::renderRib(rib + "WorldEnd\n");
  ASSERT_EQ(f.image.width, kW) << f.allMessages();
  double opacity = c.transparent ? 0.5 : 1.0;
  // 8-bit output holds RGB9E5 samples and is rounded (and dithered) to 1/255.
  double tol = c.floatSamples ? 2e-4 : 1.5 / 255;
  int wrong = 0;
  std::string first;
  for (int py = 6; py < kH - 6; ++py)
    for (int px = 8; px < 28; ++px) {
      double want = opacity * expectedAlpha(px, py, c.filter, c.width, c.sx, c.sy);
      double got = f.image.rgba[(static_cast<size_t>(py) * kW + px) * 4 + 3];
      if (std::abs(got - want) > tol && wrong++ == 0)
        first = std::to_string(px) + "," + std::to_string(py) + ": " + std::to_string(got) +
                " for " + std::to_string(want);
    }
  // A sample within rounding of a strip's edge may fall either way (rare).
  EXPECT_LE(wrong, 2) << c.filter << " " << c.width << " at " << c.sx << "x" << c.sy << ", first "
                      << first;
}

TEST(Filter, GaussianTwoByTwoAtFourByFourMatchesItsDefinition) {
  expectFilterMatches({"gaussian", 2, 4, 4, false, false});
}

TEST(Filter, EveryFilterOfTheSpecMatchesItsDefinition) {
  expectFilterMatches({"box", 1, 3, 3, true, false});
  expectFilterMatches({"triangle", 2, 2, 2, true, false});
  expectFilterMatches({"catmull-rom", 3, 4, 4, true, false});
  expectFilterMatches({"sinc", 4, 4, 4, true, false});
}

TEST(Filter, UnevenSamplesAndWidthsThatKeepTheLoops) {
  expectFilterMatches({"gaussian", 1.5, 3, 2, true, false});
  expectFilterMatches({"box", 0.5, 1, 1, true, false});
  // 9 pixels of 8 strata across: more than the kernel lists, so its column loop runs.
  expectFilterMatches({"sinc", 8, 8, 8, true, false});
}

TEST(Filter, TransparentSamplesTakeTheResolvedKernel) {
  expectFilterMatches({"gaussian", 2, 4, 4, false, true});
  expectFilterMatches({"catmull-rom", 3, 2, 2, true, true});
}

}  // namespace
