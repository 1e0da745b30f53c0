#pragma once
// A checked shader: its syntax tree, symbols and the facts the code generator and the
// runtime need (parameters and their record layout, globals read and written).
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ast.h"
#include "slvk_abi.h"
#include "source.h"

namespace slc {

enum class SymKind { Global, ShaderParam, FuncParam, Local, Constant };

struct Symbol {
  std::string name;
  Type type;
  bool varying = true;
  // A function parameter without uniform/varying takes its argument's storage: it
  // checks as uniform but may be varying at a call, so barriers treat it as varying.
  bool maybeVarying = false;
  SymKind kind = SymKind::Local;
  bool output = false;
  int global = -1;   // slc::Global for globals
  std::string glsl;  // GLSL name (shader parameters get a per-shader prefix at emission)
  SourceLoc loc;
  int paramIndex = -1;
  const Function* owner = nullptr;    // the function (or shader) whose local this is
  const Expr* constString = nullptr;  // a string local's constant initialiser
  int writes = 0;                     // assignments after the declaration
};

struct ParamInfo {
  std::string name;
  Type type;
  bool varying = false;
  bool output = false;
  uint32_t offset = 0;  // word offset in the instance record
  // The default when it is a constant (numbers, tuples, strings); else the source text.
  std::optional<std::vector<float>> constDefault;
  std::optional<std::string> stringDefault;
  std::string defaultText;
  const VarDecl* decl = nullptr;
  Symbol* sym = nullptr;
  // The default is the same for every point (no globals, no "object" space): the
  // instance initialisation kernel evaluates it once.
  bool perInstanceDefault = true;
};

// A uniform local of the shader body whose value depends only on the instance: the
// paper's uniform expression, computed once per instance by the initialisation kernel
// and stored in the record instead of once per point.
struct HoistedDecl {
  const VarDecl* decl;
  uint32_t offset;
};

struct CompiledShader {
  std::string name;
  ShaderClass cls = ShaderClass::None;
  std::shared_ptr<SourceManager> sources;
  Program program;                               // the shader's file
  std::shared_ptr<Program> library;              // stdlib.sl, shared
  int constantsFolded = 0, branchesRemoved = 0;  // by the optimiser (fold.h)
  std::deque<Symbol> symbols;
  std::vector<Function*> usedFunctions;  // callees before callers
  std::vector<ParamInfo> params;
  std::vector<HoistedDecl> hoisted;
  uint32_t recordWords = 0;   // size of one instance record
  uint32_t maskWords = 0;     // words of the "parameter given" bit mask after the matrices
  uint32_t categoryWord = 0;  // lights: the record word with the light's category bits
  uint32_t globalsRead = 0;
  uint32_t globalsWritten = 0;
  bool ambientLight = false;  // a light with neither illuminate nor solar
  bool usesIlluminance = false;
  bool usesLightsource = false;      // lightsource() needs each light's own values
  bool usesAmbient = false;          // calls ambient() (directly or in a function)
  std::vector<std::string> strings;  // string constants used
  int paramIndex(const std::string& n) const {
    for (size_t i = 0; i < params.size(); ++i)
      if (params[i].name == n) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace slc
