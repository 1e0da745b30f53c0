// libFuzzer target: the whole compiler on any text. A shader that checks is emitted as
// a kernel, compiled by glslang and validated by spirv-val: a checked shader whose
// GLSL does not compile is a bug of the emitter, and aborts.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "compiler.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  slc::StringTable st;
  slc::CompileResult r = slc::compileSource("fuzz.sl", text, {}, st);
  if (!r.interface) return 0;
  slc::KernelSource k;
  try {
    k = slc::emitKernel(*r.interface, {}, st);
  } catch (const std::exception&) {
    return 0;  // a limitation the emitter names (lights that slvk cannot run, ...)
  }
  std::vector<uint32_t> spv;
  std::string log;
  if (!slc::glslToSpirv(k.glsl, spv, log) || !slc::validateSpirv(spv, log)) {
    std::fprintf(stderr, "checked shader, bad kernel:\n%s\n--- GLSL ---\n%s\n", log.c_str(),
                 k.glsl.c_str());
    std::abort();
  }
  return 0;
}
