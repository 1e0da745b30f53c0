// The checker's entry point and the facts about expressions other stages ask for; the
// checker itself lives in its stage files (checker.h lists them).
#include "sema.h"

#include <algorithm>
#include <cctype>

#include "checker.h"

namespace slc {

int editDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      int sub = a[i - 1] == b[j - 1] ? 0
                : std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]))
                    ? 0
                    : 1;
      // A change of case alone still counts, but less than a wrong letter.
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

bool mayVary(const Expr& e) {
  if (e.varying) return true;
  if (e.kind == ExprKind::Ident && e.sym && e.sym->maybeVarying) return true;
  for (const auto& k : e.kids)
    if (k && mayVary(*k)) return true;
  return false;
}

bool instanceConstant(const Expr& e, const std::function<bool(const Symbol*)>& symbolOk) {
  if (e.kind == ExprKind::Ident && e.sym) {
    if (e.sym->kind == SymKind::Global) return false;
    if (e.sym->kind != SymKind::Constant && !symbolOk(e.sym)) return false;
  }
  if (e.kind == ExprKind::String && e.name == "object") return false;
  if (e.kind == ExprKind::Assign) return false;
  if (e.kind == ExprKind::Call) {
    if (e.func && (e.func->readsVarying || e.func->usesIlluminance || !e.func->externs.empty()))
      return false;
    if (e.func)
      for (const auto& p : e.func->params)
        if (p.output) return false;
    if (e.builtin && (e.builtin->varying || e.builtin->reads || e.builtin->outputs)) return false;
    if (e.name.rfind("fallback:", 0) == 0) return false;
    // A space named by a string variable may be "object".
    if ((e.name == "transform" || e.name == "vtransform" || e.name == "ntransform") &&
        e.kids[0]->kind != ExprKind::String && e.kids[0]->type.base == Base::String)
      return false;
  }
  if (e.kind == ExprKind::Cast && e.hasSpace && e.kids[1]->kind != ExprKind::String) return false;
  for (const auto& k : e.kids)
    if (k && !instanceConstant(*k, symbolOk)) return false;
  return true;
}

void check(CompiledShader& shader, Diagnostics& diags, StringTable& strings, bool hoist,
           bool optimise) {
  Checker(shader, diags, strings, hoist, optimise).run();
}

}  // namespace slc
