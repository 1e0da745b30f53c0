#pragma once
// The compiler's front door: RSL source to a checked shader, GLSL and SPIR-V.
#include <cstdint>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "glsl_emit.h"
#include "shader_interface.h"
#include "string_table.h"

namespace slc {

struct CompiledShader;  // shader.h: the interface with its syntax tree

struct CompileOptions {
  std::vector<std::string> includeDirs;
  std::vector<std::pair<std::string, std::string>> defines;
  // Compute uniform, instance-only declarations once per instance (see HoistedDecl).
  bool hoistUniforms = true;
  bool fold = true;  // constant folding and dead code removal (compiler/fold.h)
  // Declarations (file, line, column) of uniform locals to check as varying; the
  // compiler fills it when a first check finds uniform locals that need it.
  std::vector<std::tuple<int, int, int>> demote;
};

struct CompileResult {
  std::shared_ptr<CompiledShader> shader;  // null when there were errors
  // The same shader as the runtime sees it.
  std::shared_ptr<const ShaderInterface> interface;
  std::string diagnostics;  // formatted errors, warnings and notes
  int errors = 0;
  int warnings = 0;
};

// Preprocesses, parses and checks one shader file (or source text).
CompileResult compileFile(const std::string& path, const CompileOptions& opts, StringTable& st);
CompileResult compileSource(const std::string& name, const std::string& text,
                            const CompileOptions& opts, StringTable& st);

// GLSL to SPIR-V through glslang (initialised once per process).
bool glslToSpirv(const std::string& glsl, std::vector<uint32_t>& spirv, std::string& log);
// The GLSL version of every kernel (the renderer's .comp files say the same). Not 450:
// from 450 on glslang builds the built-in symbol tables of the ray tracing and mesh
// stages too, which took 40% of a cold compile (0.18-0.25 s against 0.10-0.14 s for
// plastic), and the kernels use nothing of 450 (the SPIR-V is the same but its
// OpSource line).
inline constexpr int kGlslVersion = 440;
inline constexpr const char* kGlslVersionLine = "#version 440\n";
// spirv-val's checks, in process.
bool validateSpirv(const std::vector<uint32_t>& spirv, std::string& log);

// The shader info as JSON (name, class, parameters, globals, strings, entry point).
std::string shaderInfoJson(const ShaderInterface& s, StringTable& st);

constexpr const char* kCompilerVersion = "slvk-slc 0.1";

}  // namespace slc
