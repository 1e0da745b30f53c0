// Memory and time as the scene grows, rendered at 1024x768 with 4x4 samples, occlusion
// culling off. Prints JSON: micropolygons, grids, buckets, frame seconds, the hider's
// device memory and the process's peak resident memory (on lavapipe device memory is
// host memory too).
//   slvk_scale_bench [count] [--kind spheres|subdivision|curves|points] [--bucket N]
// spheres and subdivision: about `count` micropolygons (a field of spheres; a bumpy
// Catmull-Clark sheet filling the frame, its shading rate set by the count); curves and
// points: `count` of them (hairs of four Bezier control points; two-pixel particles).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/memory.h"
#include "render/renderer.h"
#include "shade/shader_library.h"
#include "vk/context.h"

namespace {

double peakRssMb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

void startWorld(slvk::Scene& s, int bucket) {
  s.format(1024, 768, 1);
  s.projection("perspective", {slvk::ParamValue{"fov", "", {40.f}, {}}});
  s.pixelSamples(4, 4);
  if (bucket > 0)
    s.option("limits", {slvk::ParamValue{"bucketsize", "", {float(bucket), float(bucket)}, {}}});
  // The layers hide one another: without culling every micropolygon is shaded and
  // hidden, so the count scales with the target (the pipeline's cost, not the cull's).
  s.option("hider", {slvk::ParamValue{"occlusion", "", {0.f}, {}}});
  s.worldBegin();
  s.lightSource("distantlight", {slvk::ParamValue{"from", "", {-1, 1, -1}, {}},
                                 slvk::ParamValue{"to", "", {0, 0, 0}, {}}});
  s.surface("plastic", {});
}

slvk::ParamValue floats(const std::string& name, std::vector<float> v) {
  return slvk::ParamValue{name, "", std::move(v), {}};
}

// Rows of spheres, each layer a little behind and beside the last.
void buildSpheres(slvk::Scene& s, long long target, int bucket) {
  startWorld(s, bucket);
  // Each 16x12 layer of spheres of radius 0.25 at depth ~8 dices into about 2.6 M
  // micropolygons at shading rate 1 (measured): more layers for more micropolygons,
  // and the shading rate for the rest.
  const int cols = 16, rows = 12;
  double perLayer = 2.6e6;
  int layers = std::max(1, static_cast<int>(std::lround(static_cast<double>(target) / perLayer)));
  float rate = static_cast<float>(perLayer * layers / static_cast<double>(target));
  s.shadingRate(std::max(rate, 0.05f));
  for (int l = 0; l < layers; ++l)
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < cols; ++i) {
        s.attributeBegin();
        s.color(glm::vec3(0.3f + 0.7f * static_cast<float>(i) / cols, 0.5f,
                          0.3f + 0.7f * static_cast<float>(j) / rows));
        s.translate((static_cast<float>(i) - cols / 2.f + 0.5f) * 0.36f + 0.05f * l,
                    (static_cast<float>(j) - rows / 2.f + 0.5f) * 0.36f + 0.05f * l,
                    8.f + 0.3f * static_cast<float>(l));
        s.sphere(0.25f, -0.25f, 0.25f, 360.f);
        s.attributeEnd();
      }
  s.worldEnd();
}

// A 64 x 48 sheet of quads with bumps, seen face on and filling the frame (about 0.8 M
// pixels): its shading rate gives the micropolygons asked for.
void buildSubdivision(slvk::Scene& s, long long target, int bucket) {
  startWorld(s, bucket);
  s.shadingRate(std::max(static_cast<float>(0.8e6 / static_cast<double>(target)), 0.02f));
  const int nx = 64, ny = 48;
  std::vector<float> P;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      float x = (static_cast<float>(i) / nx - 0.5f) * 7.f,
            y = (static_cast<float>(j) / ny - 0.5f) * 5.2f;
      P.insert(P.end(), {x, y, 8.f + 0.15f * std::sin(3 * x) * std::cos(4 * y)});
    }
  std::vector<int> nverts, verts;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int a = j * (nx + 1) + i;
      nverts.push_back(4);
      verts.insert(verts.end(), {a, a + 1, a + nx + 2, a + nx + 1});
    }
  s.subdivisionMesh("catmull-clark", nverts, verts, {"interpolateboundary"}, {0, 0}, {}, {},
                    {floats("P", P)});
  s.worldEnd();
}

// `count` hairs: cubic Bezier curves of four control points, 0.3 long, in a box.
void buildCurves(slvk::Scene& s, long long count, int bucket) {
  startWorld(s, bucket);
  s.basis(slvk::geom::bezierBasis(), 3, slvk::geom::bezierBasis(), 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(-3.5f, 3.5f), y(-2.6f, 2.6f), z(7.f, 9.f),
      bend(-0.08f, 0.08f);
  std::vector<float> P;
  P.reserve(static_cast<size_t>(count) * 12);
  for (long long c = 0; c < count; ++c) {
    float x0 = x(rng), y0 = y(rng), z0 = z(rng);
    for (int k = 0; k < 4; ++k)
      P.insert(P.end(), {x0 + bend(rng) * k, y0 + 0.1f * k, z0 + bend(rng) * k});
  }
  s.curves("cubic", std::vector<int>(static_cast<size_t>(count), 4), "nonperiodic",
           {floats("P", P), floats("constantwidth", {0.004f})});
  s.worldEnd();
}

// `count` particles of two pixels, in a box.
void buildPoints(slvk::Scene& s, long long count, int bucket) {
  startWorld(s, bucket);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(-3.5f, 3.5f), y(-2.6f, 2.6f), z(7.f, 9.f);
  std::vector<float> P;
  P.reserve(static_cast<size_t>(count) * 3);
  for (long long c = 0; c < count; ++c) P.insert(P.end(), {x(rng), y(rng), z(rng)});
  s.particles({floats("P", P), floats("constantwidth", {0.016f})});
  s.worldEnd();
}

}  // namespace

int main(int argc, char** argv) {
  slvk::restartWithHugePageHeap(argv);  // first: it may start this process again
  long long target = argc > 1 ? std::atoll(argv[1]) : 1000000;
  int bucket = 0;
  std::string kind = "spheres";
  for (int i = 2; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--bucket") bucket = std::atoi(argv[i + 1]);
    if (std::string(argv[i]) == "--kind") kind = argv[i + 1];
  }
  auto build = kind == "spheres"       ? buildSpheres
               : kind == "subdivision" ? buildSubdivision
               : kind == "curves"      ? buildCurves
               : kind == "points"      ? buildPoints
                                       : nullptr;
  if (!build) {
    std::fprintf(stderr,
                 "slvk_scale_bench: unknown --kind %s (spheres, subdivision, curves, points)\n",
                 kind.c_str());
    return 2;
  }
  slvk::vk::Context ctx;
  slvk::ShaderLibrary lib;
  slvk::Renderer renderer(ctx, lib);
  renderer.writeFiles = false;
  slvk::Scene scene(lib, [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); });
  double frame = 0;
  scene.setRenderer([&](const slvk::Scene& s) {
    auto t0 = std::chrono::steady_clock::now();
    renderer.render(s, "");
    frame = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  build(scene, target, bucket);
  const auto& st = renderer.stats();
  std::printf(
      "{\"device\": \"%s\", \"kind\": \"%s\", \"count\": %lld, \"micropolygons\": %lld, "
      "\"grids\": %lld, \"grids_reshaded\": %lld, \"buckets\": %d, \"frame_s\": %.3f, "
      "\"shade_hide_s\": %.3f, \"dice_s\": %.3f, \"hider_device_mb\": %.1f, "
      "\"peak_rss_mb\": %.1f}\n",
      ctx.deviceName().c_str(), kind.c_str(), target, st.micropolygons, st.grids, st.gridsReshaded,
      st.buckets, frame, st.shadeSeconds, st.diceSeconds,
      static_cast<double>(st.hiderBytes) / (1 << 20), peakRssMb());
  return 0;
}
