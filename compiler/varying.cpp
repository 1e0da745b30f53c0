// Varying analysis: uniform values under varying control flow, masked code.
#include "checker.h"

namespace slc {

void Checker::requireUniformFlow(const Expr& e, const std::string& what) {
  if (currentFunction_) currentFunction_->usesDerivatives = true;
  for (const FlowEntry& f : flowStack_)
    if (f.hard) {
      d_.error(e.loc, what + " in an illuminate or solar body is not supported yet");
      return;
    }
  // Every enclosing varying branch and loop becomes predicated code.
  for (FlowEntry& f : flowStack_) {
    if (f.stmt) f.stmt->masked = true;
    if (f.expr) f.expr->masked = true;
  }
}

bool Checker::canBeUniform(const Expr& e) {
  if (!e.varying) return true;
  if (e.kind == ExprKind::Call && e.builtin && e.name == "random") return true;
  if (e.kind == ExprKind::Ident || e.kind == ExprKind::Assign ||
      (e.kind == ExprKind::Call && (e.func || (e.builtin && e.builtin->varying))))
    return false;
  for (const auto& k : e.kids)
    if (k && !canBeUniform(*k)) return false;
  return true;
}

void Checker::makeUniform(Expr& e) {
  if (!e.varying) return;
  if (e.kind == ExprKind::Call && e.name == "random") e.uniformRandom = true;
  for (auto& k : e.kids)
    if (k) makeUniform(*k);
  e.varying = false;
}

void Checker::validateMasked(const Stmt& s, bool inside) {
  bool in = inside || s.masked;
  if (in && (s.kind == StmtKind::Break || s.kind == StmtKind::Continue) && s.level > 1)
    d_.error(s.loc,
             "break/continue with a level inside a varying loop that takes derivatives "
             "is not supported yet");
  for (const auto& b : s.body)
    if (b) validateMasked(*b, in);
}

}  // namespace slc
