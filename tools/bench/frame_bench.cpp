// The frame benchmark: renders the bench scenes (tests/scenes/bench/*.rib, written by
// make_bench_scenes.py), the demo and an empty scene, each several times in a process
// of its own, and prints per-stage medians as JSON, one object per scene. A scene's
// first render is left out of the medians and reported as "cold_s" (it pays for
// kernel compilation and Mesa's JIT); "peak_rss_mb" is the process's, so the empty
// scene's is the fixed footprint (Vulkan, lavapipe, LLVM, glslang, the hider).
// "kernel_pts_per_s" is the scene's first surface with its lights, run by KernelRunner
// over a flat buffer of 1 M points (the kernel benchmark's set-up) after each measured
// frame (the median), and "shade_vs_kernel" the frame's shading rate against it;
// "peak_rss_mb" is taken before the first of those.
//   slvk_frame_bench [runs] [scene.rib | demo | empty ...]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/memory.h"
#include "globals.h"
#include "render/renderer.h"
#include "ri/rib_reader.h"
#include "scene/demo_scene.h"
#include "shade/kernel_runner.h"
#include "shade/shader_library.h"
#include "vk/context.h"

namespace {

double peakRssMb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Runs {
  std::vector<double> frame, dice, shadeHost, shade, hide, clear, resolve, filter;
  slvk::FrameStats last;
  void add(const slvk::FrameStats& s) {
    frame.push_back(s.totalSeconds);
    dice.push_back(s.diceSeconds);
    shadeHost.push_back(s.shadeSeconds);
    shade.push_back(s.device.shade);
    hide.push_back(s.device.hide);
    clear.push_back(s.device.clear);
    resolve.push_back(s.device.resolve);
    filter.push_back(s.device.filter);
    last = s;
  }
};

// Points per second of the scene's first primitive's surface shader, with the lights on
// for it and the instances' own parameters, over 4096 grids of random points in front
// of the eye (as slvk_bench runs plastic); 0 when the scene has no primitive or its
// surface is the default one.
double kernelRate(slvk::vk::Context& ctx, slvk::ShaderLibrary& shaders, const slvk::Scene& scene) {
  if (scene.primitives().empty()) return 0;
  const slvk::Attributes& a = *scene.primitives().front().attrs;
  if (!a.surface) return 0;
  const slc::ShaderInterface& surf = *a.surface->shader;
  std::vector<const slc::ShaderInterface*> lights;
  std::vector<slvk::ParamList> lightParams;
  if (surf.usesIlluminance || surf.usesAmbient)
    for (int h : a.lightsOn)
      if (const slvk::Instance* li = scene.lights()[static_cast<size_t>(h)].instance.get()) {
        lights.push_back(li->shader.get());
        lightParams.push_back(li->params);
      }
  slc::KernelVariant v;
  v.uniformColors = v.ngIsN = true;  // as the frame plan binds opaque primitives
  slvk::KernelRunner run(ctx, shaders.strings(), surf, lights, 4096, true, v);
  run.setInstances(a.surface->params, lightParams, [](const std::string&) {});
  run.setUniformColors(a.color, a.opacity);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(-1, 1);
  const uint32_t n = run.points();
  using G = slc::Global;
  for (G g : {G::P, G::N, G::dPdu, G::dPdv})
    for (int c = 0; c < 3; ++c) {
      float* p = run.plane(slc::globalInfo(g).plane + c);
      for (uint32_t i = 0; i < n; ++i) p[i] = g == G::P && c == 2 ? 3 + U(rng) : U(rng);
    }
  for (G g : {G::u, G::v, G::s, G::t}) {
    float* p = run.plane(slc::globalInfo(g).plane);
    for (uint32_t i = 0; i < n; ++i) p[i] = 0.5f + 0.5f * U(rng);
  }
  run.run(1);
  double best = 1e9;
  for (int k = 0; k < 3; ++k) best = std::min(best, run.run(10) / 10);
  return n / best;
}

}  // namespace

int main(int argc, char** argv) {
  slvk::restartWithHugePageHeap(argv);  // first: it may start this process again
  int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  std::vector<std::string> scenes;
  for (int i = 2; i < argc; ++i) scenes.push_back(argv[i]);
  if (scenes.empty()) {
    // Every scene in a process of its own: each peak resident size is its own.
    std::vector<std::string> all{"empty"};
    for (const auto& e : std::filesystem::directory_iterator(SLVK_SOURCE_DIR "/tests/scenes/bench"))
      if (e.path().extension() == ".rib") all.push_back(e.path().string());
    std::sort(all.begin() + 1, all.end());
    all.push_back("demo");
    int rc = 0;
    for (const auto& scene : all) {
      std::string cmd = std::string(argv[0]) + " " + std::to_string(runs) + " '" + scene + "'";
      rc |= std::system(cmd.c_str());
    }
    return rc == 0 ? 0 : 1;
  }
  auto t0 = std::chrono::steady_clock::now();
  slvk::vk::Context ctx;
  slvk::ShaderLibrary shaders(std::vector<std::string>{});
  slvk::Renderer renderer(ctx, shaders);
  renderer.writeFiles = false;
  double startup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("{\"device\": \"%s\", \"startup_s\": %.4f}\n", ctx.deviceName().c_str(), startup);
  for (const std::string& path : scenes) {
    Runs r;
    double cold = 0, peakRss = 0;
    std::vector<double> kernels;
    for (int k = 0; k <= runs; ++k) {
      slvk::Scene scene(shaders,
                        [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); });
      scene.setRenderer([&](const slvk::Scene& s) {
        renderer.render(s, "");
        // (the scene's primitives are gone after WorldEnd)
        // After each measured frame, so that both rates come from the same minutes (this
        // machine's speed drifts); the peak before the kernel's million points.
        if (k == 1) peakRss = peakRssMb();
        if (k >= 1) kernels.push_back(kernelRate(ctx, shaders, s));
      });
      if (path == "demo")
        slvk::buildDemoScene(scene, "");
      else if (path == "empty")
        slvk::readRibText(scene, "empty.rib",
                          "Format 1024 768 1\nPixelSamples 4 4\nPixelFilter \"gaussian\" 2 2\n"
                          "WorldBegin\nWorldEnd\n");
      else
        slvk::readRib(scene, path);
      if (k == 0)
        cold = renderer.stats().totalSeconds;  // the scene's first frame: not in the medians
      else
        r.add(renderer.stats());
    }
    const slvk::FrameStats& s = r.last;
    double kernel = median(kernels);
    double shadeRate = static_cast<double>(s.points) / std::max(median(r.shade), 1e-9);
    double hideRate = static_cast<double>(s.micropolygons) / std::max(median(r.hide), 1e-9);
    std::printf(
        "{\"scene\": \"%s\", \"runs\": %d, \"cold_s\": %.4f, \"frame_s\": %.4f, \"dice_s\": %.4f, "
        "\"shade_host_s\": %.4f, \"device_shade_s\": %.4f, \"device_hide_s\": %.4f, "
        "\"device_clear_s\": %.4f, \"device_resolve_s\": %.4f, \"device_filter_s\": %.4f, "
        "\"points\": %lld, \"micropolygons\": %lld, \"grids\": %lld, \"grids_reshaded\": %lld, "
        "\"grids_culled\": %lld, \"grids_culled_on_device\": %lld, "
        "\"micropolygons_culled_in_hider\": %lld, \"buckets\": %d, \"bucket_size\": [%d, %d], "
        "\"shade_points_per_s\": %.0f, "
        "\"hide_mp_per_s\": %.0f, \"kernel_pts_per_s\": %.0f, \"shade_vs_kernel\": %.3f, "
        "\"dice_points_per_s\": %.0f, \"peak_rss_mb\": %.1f}\n",
        std::filesystem::path(path).stem().c_str(), runs, cold, median(r.frame), median(r.dice),
        median(r.shadeHost), median(r.shade), median(r.hide), median(r.clear), median(r.resolve),
        median(r.filter), s.points, s.micropolygons, s.grids, s.gridsReshaded, s.gridsCulled,
        s.gridsCulledOnDevice, s.micropolygonsCulledInHider, s.buckets, s.bucketWidth,
        s.bucketHeight, shadeRate, hideRate, kernel, kernel > 0 ? shadeRate / kernel : 0.0,
        static_cast<double>(s.points) / std::max(median(r.dice), 1e-9),
        peakRss > 0 ? peakRss : peakRssMb());
    std::fflush(stdout);
  }
  return 0;
}
