// Predicated code: varying control flow around derivatives runs under masks of live
// points; returns inside it record their value and clear their points.
#include "emitter.h"

namespace slc {

bool Emitter::returnInMasked(const Stmt& s, bool inside) {
  bool in = inside || s.masked;
  if (in && s.kind == StmtKind::Return) return true;
  for (const auto& b : s.body)
    if (b && returnInMasked(*b, in)) return true;
  return false;
}

std::vector<std::string> openMasks_;  // mask variables of the enclosing predicated code

void Emitter::predicatedReturns(const Stmt& body, const Type& ret) {
  ReturnMode r{tmp("live"), ret.base == Base::Void ? "" : tmp("result")};
  line("bool " + r.live + " = true;");
  if (!r.result.empty()) line(glslType(ret) + " " + r.result + " = " + zero(ret) + ";");
  std::string savedMask = mask_;
  auto savedOpen = std::move(openMasks_);
  auto savedLoops = std::move(mloops_);
  openMasks_ = {r.live};
  mloops_.clear();
  returns_.push_back(r);
  mask_ = r.live;
  maskedStmt(body);
  returns_.pop_back();
  mask_ = savedMask;
  openMasks_ = std::move(savedOpen);
  mloops_ = std::move(savedLoops);
  if (!r.result.empty()) line("return " + r.result + ";");
}

void Emitter::maskedReturn(const Stmt& s) {
  const ReturnMode& r = returns_.back();
  std::string m = tmp("ret");
  line("bool " + m + " = " + activeMask() + ";");
  if (!r.result.empty() && !s.exprs.empty())
    line(r.result + " = " + select(m, conv(*s.exprs[0], fn_->ret), r.result) + ";");
  for (const std::string& v : openMasks_) line(v + " = " + v + " && !" + m + ";");
}

std::string Emitter::activeMask() const {
  if (!mloops_.empty() && !mloops_.back().lightLoop)
    return "(" + mask_ + " && " + mloops_.back().iter + ")";
  return "(" + mask_ + ")";
}

bool Emitter::hasLoopExit(const Stmt& s) {
  if (s.kind == StmtKind::Break || s.kind == StmtKind::Continue) return true;
  if (s.kind == StmtKind::While || s.kind == StmtKind::For || s.kind == StmtKind::Illuminance)
    return false;  // exits in there are that loop's
  for (const auto& b : s.body)
    if (b && hasLoopExit(*b)) return true;
  return false;
}

std::string Emitter::select(const std::string& m, const std::string& a, const std::string& b) {
  return "slvk_sel(" + m + ", " + a + ", " + b + ")";
}

void Emitter::maskedExprStmt(const Expr& e) {
  std::string m = activeMask();
  if (e.kind == ExprKind::Assign && !e.kids[0]->type.isArray()) {
    const Expr& lhs = *e.kids[0];
    const Type& lt = lhs.type;
    std::string target = expr(lhs);
    if (lhs.kind == ExprKind::Index) {
      std::string k = tmp("k");
      line("int " + k + " = clamp(int(" + expr(*lhs.kids[1]) + "), 0, " +
           std::to_string(lengthOf(*lhs.kids[0]) - 1) + ");");
      target = expr(*lhs.kids[0]) + "[" + k + "]";
    }
    std::string v = tmp("v");
    std::string value;
    if (e.name == "=") {
      value = conv(*e.kids[1], lt);
    } else {
      std::string rhs = expr(*e.kids[1]);
      value = "(" + target + " " + e.name.substr(0, 1) + " " + rhs + ")";
    }
    line(glslType(lt) + " " + v + " = " + value + ";");
    line(target + " = " + select(m, v, target) + ";");
    return;
  }
  if (e.kind == ExprKind::Call) {
    if (e.name == "printf") {
      line("if " + m + " " + expr(e) + ";");
      return;
    }
    // Output arguments go through temporaries that are selected back.
    std::vector<size_t> outs;
    for (size_t i = 0; i < e.kids.size(); ++i) {
      bool out =
          e.func ? e.func->params[i].output : (e.builtin && (e.builtin->outputs & (1u << i)));
      if (out) outs.push_back(i);
    }
    bool writesExterns = e.func && !e.func->externs.empty();
    if (!outs.empty() || writesExterns) {
      std::vector<std::pair<std::string, std::string>> saved;  // (variable, copy)
      for (size_t i : outs) {
        std::string var = expr(*e.kids[i]), copy = tmp("o");
        line(glslType(e.kids[i]->type) + " " + copy + " = " + var + ";");
        saved.emplace_back(var, copy);
      }
      if (e.func)
        for (Symbol* x : e.func->externs) {
          std::string var = symName(x), copy = tmp("o");
          line(decl(x->type, copy) + " = " + var + ";");
          saved.emplace_back(var, copy);
        }
      line(expr(e) + ";");
      // Inactive points get their old values back.
      for (const auto& [var, copy] : saved) line(var + " = " + select(m, var, copy) + ";");
      return;
    }
  }
  line(expr(e) + ";");
}

void Emitter::maskedStmt(const Stmt& s) {
  switch (s.kind) {
    case StmtKind::Block:
      line("{");
      ++indent_;
      for (auto& b : s.body) maskedStmt(*b);
      --indent_;
      line("}");
      break;
    case StmtKind::Expr:
      maskedExprStmt(*s.exprs[0]);
      break;
    case StmtKind::Decl: {
      // A new local: initialised everywhere, nothing to select.
      std::string saved = mask_;
      mask_.clear();
      stmt(s);
      mask_ = saved;
      break;
    }
    case StmtKind::If: {
      const Expr& c = *s.exprs[0];
      if (!mayVary(c)) {
        line("if (" + cond(c) + ") {");
        ++indent_;
        maskedStmt(*s.body[0]);
        --indent_;
        line("}");
        if (s.body.size() > 1) {
          line("else {");
          ++indent_;
          maskedStmt(*s.body[1]);
          --indent_;
          line("}");
        }
        break;
      }
      std::string cv = tmp("c"), mt = tmp("mt"), me = tmp("me");
      std::string outer = mask_;
      line("bool " + cv + " = " + cond(c) + ";");
      line("bool " + mt + " = " + outer + " && " + cv + ";");
      if (s.body.size() > 1) line("bool " + me + " = " + outer + " && !" + cv + ";");
      line("{");
      ++indent_;
      mask_ = mt;
      openMasks_.push_back(mt);
      maskedStmt(*s.body[0]);
      openMasks_.pop_back();
      --indent_;
      line("}");
      if (s.body.size() > 1) {
        line("{");
        ++indent_;
        mask_ = me;
        openMasks_.push_back(me);
        maskedStmt(*s.body[1]);
        openMasks_.pop_back();
        --indent_;
        line("}");
      }
      mask_ = outer;
      break;
    }
    case StmtKind::While:
    case StmtKind::For: {
      const Expr* c = s.kind == StmtKind::While ? s.exprs[0].get() : s.exprs[1].get();
      if (s.kind == StmtKind::For && s.exprs[0]) maskedExprStmt(*s.exprs[0]);
      // A uniform loop without exits stays a loop; its body is predicated.
      if ((!c || !mayVary(*c)) && !hasLoopExit(*s.body[0])) {
        std::string guard = tmp("it");
        line("uint " + guard + " = 0u;");
        line("while (" + (c ? cond(*c) : std::string("true")) + ") {");
        ++indent_;
        loopGuard(guard);
        maskedStmt(*s.body[0]);
        if (s.kind == StmtKind::For && s.exprs[2]) maskedExprStmt(*s.exprs[2]);
        --indent_;
        line("}");
        break;
      }
      std::string run = tmp("run"), iter = tmp("iter"), outer = mask_, guard = tmp("it");
      line("bool " + run + " = " + activeMask() + ";");
      line("uint " + guard + " = 0u;");
      line("while (true) {");
      ++indent_;
      if (c) line(run + " = " + run + " && " + cond(*c) + ";");
      line("if (!slvk_any(" + run + ")) break;");
      // The points still running all leave together (every one reaches the barriers).
      line("if (++" + guard + " > slvk_loop_budget()) { if (" + run +
           ") slvk_loop_stopped(); break; }");
      line("bool " + iter + " = " + run + ";");
      mloops_.push_back({run, iter, false});
      mask_ = "true";
      openMasks_.push_back(run);
      openMasks_.push_back(iter);
      maskedStmt(*s.body[0]);
      openMasks_.pop_back();
      openMasks_.pop_back();
      // The increment runs for every point still in the loop (continue included).
      if (s.kind == StmtKind::For && s.exprs[2]) {
        mloops_.back().iter = run;
        maskedExprStmt(*s.exprs[2]);
      }
      mloops_.pop_back();
      mask_ = outer;
      --indent_;
      line("}");
      break;
    }
    case StmtKind::Break:
    case StmtKind::Continue: {
      if (mloops_.empty() || mloops_.back().lightLoop) {
        loopExit(s.kind == StmtKind::Break, s.level);  // not a predicated loop's exit
        break;
      }
      const MaskedLoop& l = mloops_.back();
      std::string m = activeMask();
      if (s.kind == StmtKind::Break) line(l.run + " = " + l.run + " && !" + m + ";");
      line(l.iter + " = " + l.iter + " && !" + m + ";");
      break;
    }
    case StmtKind::Illuminance: {
      if (s.masked) {
        maskedIlluminance(s);
        break;
      }
      // Its body runs per light under real control flow (no barriers in it), each
      // write still predicated by the enclosing mask.
      mloops_.push_back({"", "", true});
      illuminance(s);
      mloops_.pop_back();
      break;
    }
    case StmtKind::Return:
      if (!returns_.empty()) {
        maskedReturn(s);
        break;
      }
      stmt(s);  // a plain return (the body has none inside predicated code)
      break;
    case StmtKind::Illuminate:
    case StmtKind::Solar:
      lightStatement(s);  // predicated by the cone and the enclosing mask
      break;
    case StmtKind::FuncDef:
    case StmtKind::Empty:
      break;  // nothing to run
  }
}

void Emitter::loopExit(bool isBreak, int level) {
  size_t top = loops_.size() - 1;
  size_t target = top + 1 - static_cast<size_t>(level);
  LoopFrame& t = loops_[target];
  if (level == 1) {
    if (!t.illuminance) line(isBreak ? "break;" : "continue;");
    // In an unrolled light loop, continue leaves this light's do-while; break also
    // skips the remaining lights.
    else
      line(isBreak ? "{ " + t.brk + " = true; break; }" : "break;");
    return;
  }
  line("{ " + (isBreak ? t.brk : t.cont) + " = true; break; }");
  auto& p = loops_[top].pending;
  if (std::find(p.begin(), p.end(), std::make_pair(target, isBreak)) == p.end())
    p.emplace_back(target, isBreak);
}

void Emitter::endLoop() {
  LoopFrame f = loops_.back();
  loops_.pop_back();
  afterLoop(f);
}

void Emitter::afterLoop(const LoopFrame& f) {
  for (auto [target, isBreak] : f.pending) {
    size_t parent = loops_.size() - 1;
    const LoopFrame& t = loops_[target];
    std::string flag = isBreak ? t.brk : t.cont;
    if (target == parent) {
      if (isBreak)
        line("if (" + flag + ") break;");
      else
        line("if (" + flag + ") { " + flag + " = false; " + (t.illuminance ? "break" : "continue") +
             "; }");
    } else {
      line("if (" + flag + ") break;");
      auto& p = loops_[parent].pending;
      if (std::find(p.begin(), p.end(), std::make_pair(target, isBreak)) == p.end())
        p.emplace_back(target, isBreak);
    }
  }
}

}  // namespace slc
