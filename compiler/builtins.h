#pragma once
// The table of built-in functions implemented in GLSL (glsl_prelude/) or by the code
// generator. Builtins written in RSL itself live in glsl_prelude/stdlib.sl.
#include <string>
#include <vector>

#include "types.h"

namespace slc {

// Parameter and result letters: f float, s string, c color, p point, v vector,
// n normal, m matrix, T any float/colour/point-like (all T's unify), P any point-like,
// 0 (as a result) void.
struct Signature {
  std::string ret;
  std::vector<std::string> params;
  bool variadic = false;  // the last parameter repeats
};

struct Builtin {
  std::string name;
  std::vector<Signature> sigs;
  std::string glsl;      // GLSL function to call; empty: the code generator handles it
  bool varying = false;  // result is varying even with uniform arguments
  uint32_t reads = 0;    // globals read (bit per slc::Global)
  // The return type is chosen by context (a cast, the variable assigned), not by the
  // arguments: noise, pnoise, cellnoise, random. Float when nothing says otherwise.
  bool polyReturn = false;
  // Reads neighbouring points (derivatives): a workgroup barrier, so only where the
  // whole grid runs the call together.
  bool neighbours = false;
  uint32_t outputs = 0;  // parameters (bit per position) that the call writes
};

const Builtin* findBuiltin(const std::string& name);
const std::vector<Builtin>& allBuiltins();
std::string signatureText(const Builtin& b, const Signature& s);

}  // namespace slc
