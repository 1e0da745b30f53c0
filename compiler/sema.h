#pragma once
// Semantic checks: scopes, types and promotions, builtin overloads, shader class
// rules, uniform/varying. Annotates the tree in place and fills CompiledShader.
#include "shader.h"
#include "string_table.h"

namespace slc {

void check(CompiledShader& shader, Diagnostics& diags, StringTable& strings);

// Edit distance for did-you-mean suggestions.
int editDistance(const std::string& a, const std::string& b);

}  // namespace slc
