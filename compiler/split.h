#pragma once
// The split of a surface by the data flow of one parameter, for the previewer's edits
// (issue 10: an edit of Ks re-runs only what Ks reaches). A value of the shader body
// that does not depend on the parameter, used where the parameter's value flows, is a
// cut: one kernel (record) computes and stores each cut per point, and the next
// (replay) loads it, so what only fed the cuts is dead code there. The analysis is
// conservative: a symbol is tainted when any assignment to it, anywhere in the body,
// takes a tainted value or sits under a tainted condition; cuts are taken only where
// the statement runs for the same points in both kernels (not in loops, illuminance
// bodies, predicated code, or under a condition that depends on the parameter).
#include <map>
#include <string>
#include <vector>

#include "shader.h"

namespace slc {

struct ShaderSplit {
  std::map<const Expr*, int> cuts;  // the expression -> its first float in the cache
  int floats = 0;                   // of the cache, per point
};

// The cuts of `shader`'s body, compiled with `lights`, for `param`: at most `maxFloats`
// floats of them; none when the parameter is unknown, nothing is worth caching, or a
// light reads the surface's parameters (surface(): what it lights depends on them).
ShaderSplit splitShader(const CompiledShader& shader,
                        const std::vector<const CompiledShader*>& lights, const std::string& param,
                        int maxFloats);

// Floats a cut of this type takes in the cache (0: not cached: strings, matrices, arrays).
int cutFloats(const Type& t);

}  // namespace slc
