#pragma once
// Recursive-descent parser for the grammar of RI spec 3.2 Appendix B.
#include <vector>

#include "ast.h"
#include "lexer.h"

namespace slc {

// Parses a preprocessed token stream. Errors go to diags; parsing recovers at
// statement and definition boundaries so several errors are reported in one run.
Program parse(const std::vector<Token>& tokens, Diagnostics& diags, bool builtinLibrary = false);

}  // namespace slc
