#pragma once
// Semantic checks: scopes, types and promotions, builtin overloads, shader class
// rules, uniform/varying. Annotates the tree in place and fills CompiledShader.
#include <functional>

#include "shader.h"
#include "string_table.h"

namespace slc {

// hoist: uniform expressions move to the instance record; optimise: constant folding
// and dead code removal (fold.h) before that.
void check(CompiledShader& shader, Diagnostics& diags, StringTable& strings, bool hoist = true,
           bool optimise = true);

// Is the expression the same for every point of an instance: no globals, no "object"
// space, no varying builtins, and only symbols that symbolOk accepts?
bool instanceConstant(const Expr& e, const std::function<bool(const Symbol*)>& symbolOk);

// May the expression differ between points: varying, or reading a function parameter
// that takes its argument's storage (barriers must treat those as varying)?
bool mayVary(const Expr& e);

// Edit distance for did-you-mean suggestions.
int editDistance(const std::string& a, const std::string& b);

}  // namespace slc
