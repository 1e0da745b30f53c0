// Memory and time as the scene grows: a field of spheres sized to give about the
// micropolygon count asked for, rendered at 1024x768 with 4x4 samples. Prints JSON:
// micropolygons, grids, buckets, frame seconds, the hider's device memory and the
// process's peak resident memory (on lavapipe device memory is host memory too).
// Occlusion culling is off.
//   slvk_scale_bench [micropolygons] [--bucket N]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "render/renderer.h"
#include "shade/shader_library.h"
#include "vk/context.h"

namespace {

double peakRssMb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

// Rows of spheres, each layer a little behind and beside the last.
void buildScene(slvk::Scene& s, long long target, int bucket) {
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

}  // namespace

int main(int argc, char** argv) {
  long long target = argc > 1 ? std::atoll(argv[1]) : 1000000;
  int bucket = 0;
  for (int i = 2; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--bucket") bucket = std::atoi(argv[i + 1]);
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
  buildScene(scene, target, bucket);
  const auto& st = renderer.stats();
  std::printf(
      "{\"device\": \"%s\", \"target_micropolygons\": %lld, \"micropolygons\": %lld, "
      "\"grids\": %lld, \"grids_reshaded\": %lld, \"buckets\": %d, \"frame_s\": %.3f, "
      "\"shade_hide_s\": %.3f, \"dice_s\": %.3f, \"hider_device_mb\": %.1f, "
      "\"peak_rss_mb\": %.1f}\n",
      ctx.deviceName().c_str(), target, st.micropolygons, st.grids, st.gridsReshaded, st.buckets,
      frame, st.shadeSeconds, st.diceSeconds, static_cast<double>(st.hiderBytes) / (1 << 20),
      peakRssMb());
  return 0;
}
