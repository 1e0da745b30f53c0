// Cold start of the renderer's own kernels: the seconds lavapipe (or any driver) takes
// to create each pipeline from its SPIR-V, the median of N creations in this process
// (the SPIR-V comes from the project's cache; Mesa's own shader cache may hold the
// machine code, the front end's work is what remains). Prints one JSON object.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "prelude_sources.h"
#include "render/filter_kernel.h"
#include "render/hider.h"
#include "shade/kernel_pipeline.h"
#include "slvk_abi.h"
#include "vk/context.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  slvk::vk::Context ctx;
  // Each creation from a fresh set of kernels: they are built once per set.
  auto hide = [&](slvk::HiderKernels::Hide which) {
    slvk::HiderKernels kernels;
    kernels.hide(ctx, which);
  };
  struct Kernel {
    const char* name;
    std::function<void()> build;
  };
  auto filter = [&](bool packed) {
    slvk::FilterVariant v;
    v.samplesX = v.samplesY = 4;
    v.packed = packed;
    slvk::buildPipeline(ctx, slvk::filterKernelSource(v), "filter", 5,
                        sizeof(slvk::abi::FilterPush), {},
                        {VK_FORMAT_R32G32_UINT, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_UNDEFINED,
                         VK_FORMAT_R32_SFLOAT});
  };
  std::vector<Kernel> kernels = {
      {"hide_opaque", [&] { hide(slvk::HiderKernels::Hide::Opaque); }},
      {"hide_general", [&] { hide(slvk::HiderKernels::Hide::General); }},
      {"hide_lens", [&] { hide(slvk::HiderKernels::Hide::Sampled); }},
      {"hide_motion", [&] { hide(slvk::HiderKernels::Hide::Moving); }},
      {"filter_gaussian_4x4_packed", [&] { filter(true); }},
      {"filter_gaussian_4x4_float", [&] { filter(false); }},
      {"cull",
       [&] {
         slvk::buildPipeline(ctx, slc::prelude::cullKernel(), "cull", 3,
                             sizeof(slvk::abi::CullPush));
       }},
      {"tile_depth",
       [&] {
         slvk::buildPipeline(ctx, slc::prelude::tileDepthKernel(), "tile depth", 3,
                             sizeof(slvk::abi::TileDepthPush), {}, {VK_FORMAT_R32G32_UINT});
       }},
      {"resolve",
       [&] {
         slvk::buildPipeline(ctx, slc::prelude::resolveKernel(), "resolve", 5,
                             sizeof(slvk::abi::ResolvePush));
       }},
  };
  std::printf("{\"device\": \"%s\", \"runs\": %d", ctx.deviceName().c_str(), runs);
  double total = 0;
  for (const Kernel& k : kernels) {
    std::vector<double> t;
    for (int r = 0; r < runs; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      k.build();
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    double m = median(t);
    total += m;
    std::printf(", \"%s_s\": %.4f", k.name, m);
  }
  std::printf(", \"total_s\": %.4f}\n", total);
  return 0;
}
