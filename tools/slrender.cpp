// slrender: renders a RIB file (or the built-in demo) headless through Vulkan.
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>

#include "core/memory.h"
#include "image/image_io.h"
#include "image/tiff_file.h"
#include "image/write_image.h"
#include "render/renderer.h"
#include "ri/rib_reader.h"
#include "scene/demo_scene.h"
#include "shade/kernel_pipeline.h"
#include "shade/shader_library.h"
#include "vk/context.h"

namespace {

// SIGINT and SIGTERM stop the frame between grids (Renderer::stop); one more a second
// or longer after the first ends the process at once. Sooner, it is the same request:
// coreutils' timeout sends its signal to the process and then to its process group.
std::atomic<bool> stopRequested{false};
std::atomic<long long> firstStopNs{0};
long long monotonicNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return static_cast<long long>(t.tv_sec) * 1000000000ll + t.tv_nsec;
}
extern "C" void onStopSignal(int sig) {
  long long now = monotonicNs();
  if (!stopRequested.exchange(true)) {
    firstStopNs.store(now);
    return;
  }
  if (now - firstStopNs.load() < 1000000000ll) return;
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// The paper's Tables 1 and 2 for the frame: time per life-cycle stage, and the caches.
// Peak resident memory of the process (host and, on lavapipe, device memory).
double peakRssMb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

void printStats(const slvk::FrameStats& st, const slvk::ShaderLibrary& shaders,
                const slvk::Scene& scene, const std::string& device) {
  struct Row {
    const char* stage;
    long long count;
    double seconds;
  };
  Row rows[] = {
      {"compile", shaders.misses(), shaders.compileSeconds()},
      {"instance", scene.instanceProbes(), scene.instanceSeconds()},
      {"load (kernels)", st.kernelsBuilt, st.compileSeconds},
      {"elaborate", st.instancesElaborated, st.elaborateSeconds},
      {"dice", st.grids, st.diceSeconds},
      {"evaluate + hide", st.grids, st.shadeSeconds},
      {"filter", 1, st.filterSeconds},
  };
  double total = 0;
  for (const Row& r : rows) total += r.seconds;
  std::printf("Life cycle (%s)\n  %-16s %12s %10s %7s\n", device.c_str(), "stage", "invocations",
              "seconds", "%");
  for (const Row& r : rows)
    std::printf("  %-16s %12lld %10.4f %6.1f%%\n", r.stage, r.count, r.seconds,
                total > 0 ? 100 * r.seconds / total : 0.0);
  struct Cache {
    const char* name;
    long long probes, misses;
  };
  Cache caches[] = {
      {"shader", shaders.probes(), shaders.misses()},
      {"instance", scene.instanceProbes(), scene.instanceMisses()},
      {"bound instance", st.kernelProbes, st.kernelsBuilt},
      {"elaborated", st.instancesElaborated, st.instancesElaborated},
  };
  std::printf("Caches\n  %-16s %10s %10s %9s\n", "storage", "probes", "misses", "hit rate");
  for (const Cache& c : caches)
    std::printf("  %-16s %10lld %10lld %8.1f%%\n", c.name, c.probes, c.misses,
                c.probes > 0 ? 100.0 * static_cast<double>(c.probes - c.misses) /
                                   static_cast<double>(c.probes)
                             : 0.0);
  // Maps held from an earlier frame are hits; those read from their files now misses.
  const auto& m = st.maps;
  std::printf(
      "Texture cache\n  %d maps of %d names, %d read from files (hit rate %.1f%%), %d "
      "levels, %.1f MB resident of %.0f MB, %d finest levels left off, %.4f s\n",
      m.maps, m.probes, m.read, m.maps > 0 ? 100.0 * (m.maps - m.read) / m.maps : 0.0, m.levels,
      static_cast<double>(m.bytes) / 1048576.0, static_cast<double>(m.budgetBytes) / 1048576.0,
      m.levelsDropped, m.seconds);
  std::printf("Records\n  %lld words of the frame's and instances' records, %s\n", st.recordWords,
              st.recordsUniform ? "read by the kernels as a uniform buffer"
                                : "past the uniform buffer's 64 KB: read as a storage buffer "
                                  "(slower on lavapipe)");
  std::printf(
      "Occlusion culling\n  %lld grids culled before dicing, %lld diced and culled before "
      "shading (%lld micropolygons), %lld shaded micropolygons culled by the hider\n",
      st.gridsCulled, st.gridsCulledOnDevice, st.micropolygonsCulled,
      st.micropolygonsCulledInHider);
  std::printf(
      "Procedurals\n  %d expanded when a bucket reached them (%d buckets drawn again, %.4f s "
      "expanding), %d never reached or behind what was drawn\n",
      st.proceduralsExpanded, st.proceduralRounds, st.proceduralSeconds, st.proceduralsWaiting);
  std::printf("Primitives\n  %-24s %12s %10s %14s\n", "request", "primitives", "grids",
              "micropolygons");
  for (const auto& [kind, k] : st.byKind)
    std::printf("  %-24s %12lld %10lld %14lld\n", kind.c_str(), k.primitives, k.grids,
                k.micropolygons);
  slvk::PipelineBuildStats pb = slvk::pipelineBuildStats();
  std::printf("Cold start (this process)\n  %d pipelines: glslang %.4f s, creation %.4f s\n",
              pb.pipelines, pb.glslangSeconds, pb.createSeconds);
  std::printf(
      "Device time\n  shade %.4f s, hide %.4f s, clear %.4f s, resolve %.4f s, filter %.4f s\n",
      st.device.shade, st.device.hide, st.device.clear, st.device.resolve, st.device.filter);
  std::string byRequest;
  for (const auto& [kind, k] : st.byKind) {
    char one[160];
    std::snprintf(one, sizeof one,
                  "%s\"%s\": {\"primitives\": %lld, \"grids\": %lld, \"micropolygons\": %lld}",
                  byRequest.empty() ? "" : ", ", kind.c_str(), k.primitives, k.grids,
                  k.micropolygons);
    byRequest += one;
  }
  std::printf(
      "{\"device\": \"%s\", \"grids\": %lld, \"points\": %lld, \"micropolygons\": %lld, "
      "\"kernels\": %d, \"buckets\": %d, \"bucket_size\": [%d, %d], \"bucket_retries\": %d, "
      "\"grids_reshaded\": %lld, \"record_words\": %lld, \"records_uniform\": %s, "
      "\"grids_culled\": %lld, \"grids_culled_on_device\": %lld, "
      "\"micropolygons_culled_in_hider\": %lld, \"procedurals_expanded\": %d, "
      "\"procedurals_waiting\": %d, "
      "\"non_finite\": %lld, \"hider_mb\": %.1f, \"peak_rss_mb\": %.1f, \"frame_s\": %.4f, "
      "\"by_request\": {%s}}\n",
      device.c_str(), st.grids, st.points, st.micropolygons, st.kernelsBuilt, st.buckets,
      st.bucketWidth, st.bucketHeight, st.bucketRetries, st.gridsReshaded, st.recordWords,
      st.recordsUniform ? "true" : "false", st.gridsCulled, st.gridsCulledOnDevice,
      st.micropolygonsCulledInHider, st.proceduralsExpanded, st.proceduralsWaiting,
      st.nonFiniteValues, static_cast<double>(st.hiderBytes) / (1 << 20), peakRssMb(),
      st.totalSeconds, byRequest.c_str());
  std::fflush(stdout);
}

void usage() {
  std::cerr
      << "usage: slrender [scene.rib | --demo] [-o image] [--res WxH] [-s shaderdir]\n"
         "                [--stats] [--progress]\n"
         "  -o image   replaces the main Display's file; '#' in it becomes the frame number\n";
}
}  // namespace

int main(int argc, char** argv) {
  slvk::restartWithHugePageHeap(argv);  // first: it may start this process again
  // First of all: a signal during start-up stops the first frame as well.
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  std::string rib, output;
  bool demo = false, stats = false, progress = isatty(2) != 0;
  int resX = 0, resY = 0;
  std::vector<std::string> shaderDirs;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "slrender: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--demo")
      demo = true;
    else if (a == "-o")
      output = next();
    else if (a == "--res") {
      std::string r = next();
      if (std::sscanf(r.c_str(), "%dx%d", &resX, &resY) != 2 || resX <= 0 || resY <= 0) {
        std::cerr << "slrender: --res wants WxH, e.g. 640x480\n";
        return 2;
      }
    } else if (a == "-s")
      shaderDirs.push_back(next());
    else if (a == "--stats")
      stats = true;
    else if (a == "--progress") {
      progress = true;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "slrender: unknown option " << a << "\n";
      usage();
      return 2;
    } else
      rib = a;
  }
  if (!demo && rib.empty()) {
    usage();
    return 2;
  }
  try {
    slvk::vk::Context ctx;
    slvk::ShaderLibrary shaders(shaderDirs);
    slvk::Renderer renderer(ctx, shaders);
    renderer.stop = &stopRequested;
    // The image process (OpenImageIO) starts when a frame will need it: for maps, and
    // pictures other than the TIFFs the renderer writes itself (image/tiff_file.h). Named
    // on the command line, it starts now, to load while the scene is read and rendered.
    std::string named = demo && output.empty() ? "slvk_demo.png" : output;
    if (!named.empty() && !slvk::tiff_file::nativeName(named)) slvk::image_io::preload();
    if (progress)
      renderer.progress = [](double f) {
        int n = static_cast<int>(f * 40);
        std::fprintf(stderr, "\rslrender: [%.*s%*s] %3d%%", n,
                     "########################################", 40 - n, "",
                     static_cast<int>(f * 100));
        if (f >= 1) std::fprintf(stderr, "\n");
      };
    slvk::Scene scene(shaders, [](const std::string& m) { std::cerr << m << "\n"; });
    int frames = 0, pictures = 0, unwritten = 0;
    std::string written;
    scene.setRenderer([&](const slvk::Scene& s) {
      slvk::Scene& mut = const_cast<slvk::Scene&>(s);
      if (resX) mut.options.xres = resX, mut.options.yres = resY;
      // -o names the pictures; a depth pass (Display "zfile" or "shadow") keeps its file.
      bool picture = slvk::depthFileOf(s.options.displays.front()) == slvk::DepthFile::None;
      // -o with '#' numbers the frames of a sequence (FrameBegin n): out.#.png.
      std::string out = picture ? output : "";
      if (size_t hash = out.find('#'); hash != std::string::npos) {
        char num[16];
        std::snprintf(num, sizeof num, "%04d", s.frameNumber());
        out.replace(hash, 1, num);
      } else if (!out.empty() && pictures > 0) {
        std::cerr << "slrender: warning: frame " << s.frameNumber() << " overwrites " << out
                  << " (put '#' in -o to number the frames)\n";
      }
      std::string path = out.empty() ? s.options.displays.front().name : out;
      pictures += picture;
      if (slvk::needsImageProcess(s.options, out)) slvk::image_io::preload();
      renderer.render(s, out);
      for (auto& m : renderer.messages) std::cerr << "slrender: " << m << "\n";
      written = path;
      if (renderer.stats().displaysNotWritten > 0) ++unwritten;  // the message says why
      ++frames;
      if (stats) printStats(renderer.stats(), shaders, s, ctx.deviceName());
    });
    if (demo)
      slvk::buildDemoScene(scene, output.empty() ? "slvk_demo.png" : output);
    else
      slvk::readRib(scene, rib);
    if (scene.aborted()) {
      std::cerr << "slrender: the scene was stopped by the error above\n";
      return 1;
    }
    if (frames == 0) {
      std::cerr << "slrender: the scene has no WorldEnd: nothing rendered\n";
      return 1;
    }
    if (unwritten > 0) {
      std::cerr << "slrender: error: " << unwritten << " frame(s) not written\n";
      return 1;
    }
    std::cerr << "slrender: wrote " << written << " (" << ctx.deviceName() << ")\n";
    if (ctx.validationErrors() > 0) {
      std::cerr << "slrender: " << ctx.validationErrors() << " Vulkan validation error(s)\n";
      return 3;
    }
  } catch (const slvk::RenderStopped&) {
    std::cerr << "slrender: stopped by a signal: the frame was given up, no picture of it "
                 "written\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "slrender: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
