// slvk_compile_bench: compile time per shader (front end, and to validated SPIR-V)
// over the given shader files, as JSON: median and worst, and how many compiled.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "compiler.h"

int main(int argc, char** argv) {
  slc::StringTable st;
  slc::CompileOptions opts;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("-I", 0) == 0)
      opts.includeDirs.push_back(a.substr(2));
    else
      files.push_back(a);
  }
  // glslang's one-time start-up is not a per-shader cost.
  std::vector<uint32_t> warm;
  std::string log;
  slc::glslToSpirv("#version 440\nlayout(local_size_x = 1) in;\nvoid main() {}\n", warm, log);
  std::vector<double> front, total;
  int ok = 0;
  for (const auto& f : files) {
    auto t0 = std::chrono::steady_clock::now();
    auto r = slc::compileFile(f, opts, st);
    auto t1 = std::chrono::steady_clock::now();
    if (!r.shader) {
      std::fprintf(stderr, "%s", r.diagnostics.c_str());
      continue;
    }
    auto k = slc::emitKernel(*r.interface, {}, st);
    std::vector<uint32_t> spv;
    bool good = slc::glslToSpirv(k.glsl, spv, log) && slc::validateSpirv(spv, log);
    auto t2 = std::chrono::steady_clock::now();
    if (!good) continue;
    ++ok;
    front.push_back(std::chrono::duration<double>(t1 - t0).count());
    total.push_back(std::chrono::duration<double>(t2 - t0).count());
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  auto worst = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  std::printf(
      "{\"shaders\": %zu, \"compiled\": %d, \"front_end_median_s\": %.5f, \"front_end_worst_s\": "
      "%.5f, \"to_spirv_median_s\": %.5f, \"to_spirv_worst_s\": %.5f}\n",
      files.size(), ok, median(front), worst(front), median(total), worst(total));
  return ok == static_cast<int>(files.size()) ? 0 : 1;
}
