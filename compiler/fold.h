#pragma once
// The optimiser's first passes over a checked tree: constant folding (arithmetic,
// comparisons and pure builtins with constant arguments, casts of constants, locals
// that are never reassigned after a constant initialiser) and dead code removal (if,
// while and ?: with constant conditions). Nodes taken out of the tree are kept alive
// in the program, because the checker's tables may point at them.
#include "ast.h"

namespace slc {

struct FoldStats {
  int folded = 0;           // expressions replaced by constants
  int branchesRemoved = 0;  // statements, ?: arms and declarations that can never matter
};

FoldStats fold(Program& program);

}  // namespace slc
