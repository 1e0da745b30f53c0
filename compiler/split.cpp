#include "split.h"

#include <set>

#include "builtins.h"
#include "globals.h"

namespace slc {

int cutFloats(const Type& t) {
  if (t.isArray()) return 0;
  if (t.base == Base::Float || t.base == Base::Bool) return 1;
  if (isTriple(t.base)) return 3;
  return 0;
}

namespace {

// The globals a function reads and writes (its callees' too).
struct Effects {
  uint32_t reads = 0, writes = 0;
  bool outputs = false;  // it has output parameters
};

class Splitter {
 public:
  explicit Splitter(const CompiledShader& cs) : cs_(cs) {}

  ShaderSplit run(const std::string& param, int maxFloats) {
    ShaderSplit out;
    int idx = cs_.paramIndex(param);
    if (idx < 0 || !cs_.program.shader || !cs_.program.shader->body) return out;
    tainted_.insert(cs_.paramSources[static_cast<size_t>(idx)].sym);
    // To a fixed point: what the parameter reaches through assignments, defaults,
    // hoisted declarations and control.
    do {
      changed_ = false;
      for (const ParamSource& p : cs_.paramSources)
        if (p.decl && p.decl->init && dep(*p.decl->init)) taint(p.sym);
      for (const HoistedDecl& h : cs_.hoisted)
        if (h.decl && h.decl->init && dep(*h.decl->init)) taint(h.decl->sym);
      taintStmt(*cs_.program.shader->body, false);
    } while (changed_);
    if (returnsUnderTaint_) return out;  // which points go on would depend on it
    max_ = maxFloats;
    cutStmt(*cs_.program.shader->body, true, out);
    return out;
  }

 private:
  const Effects& effects(const Function* f, int depth = 0) {
    auto it = effects_.find(f);
    if (it != effects_.end()) return it->second;
    Effects& e = effects_[f];
    for (const VarDecl& p : f->params) e.outputs |= p.output;
    if (f->body && depth < 64) effectsOf(*f->body, e, depth);
    return e;
  }
  void effectsOf(const Stmt& s, Effects& e, int depth) {
    for (const auto& x : s.exprs) effectsOf(*x, e, depth);
    for (const VarDecl& d : s.decls)
      if (d.init) effectsOf(*d.init, e, depth);
    for (const auto& b : s.body)
      if (b) effectsOf(*b, e, depth);
    // An illuminance reads the lights' L and Cl (not what a surface parameter reaches).
  }
  void effectsOf(const Expr& x, Effects& e, int depth) {
    if (x.kind == ExprKind::Ident && x.sym && x.sym->kind == SymKind::Global)
      e.reads |= 1u << x.sym->global;
    if (x.kind == ExprKind::Assign) {
      const Symbol* s = root(*x.kids[0]);
      if (s && s->kind == SymKind::Global) e.writes |= 1u << s->global;
    }
    if (x.kind == ExprKind::Call) {
      if (x.builtin) e.reads |= x.builtin->reads;
      if (x.func) {
        const Effects& c = effects(x.func, depth + 1);
        e.reads |= c.reads, e.writes |= c.writes;
      }
    }
    for (const auto& k : x.kids) effectsOf(*k, e, depth);
  }

  static const Symbol* root(const Expr& lhs) {
    const Expr* e = &lhs;
    while (e->kind == ExprKind::Index) e = e->kids[0].get();
    return e->kind == ExprKind::Ident ? e->sym : nullptr;
  }

  // Whether the value of `e` may depend on the parameter.
  bool dep(const Expr& e) {
    if (e.kind == ExprKind::Ident) {
      if (!e.sym) return false;
      if (e.sym->kind == SymKind::Global) return (taintedGlobals_ >> e.sym->global) & 1u;
      return tainted_.count(e.sym) != 0;
    }
    if (e.kind == ExprKind::Call) {
      if (e.builtin && (e.builtin->reads & taintedGlobals_)) return true;
      if (e.func && (effects(e.func).reads & taintedGlobals_)) return true;
    }
    for (const auto& k : e.kids)
      if (dep(*k)) return true;
    return false;
  }

  void taint(const Symbol* s) {
    if (!s) return;
    if (s->kind == SymKind::Global)
      taintGlobals(1u << s->global);
    else if (tainted_.insert(s).second)
      changed_ = true;
  }
  void taintGlobals(uint32_t mask) {
    if ((taintedGlobals_ | mask) != taintedGlobals_) changed_ = true;
    taintedGlobals_ |= mask;
  }

  // Any condition inside that depends on the parameter (a loop's exits then do).
  bool taintedCondition(const Stmt& s) {
    if ((s.kind == StmtKind::If || s.kind == StmtKind::While || s.kind == StmtKind::For ||
         s.kind == StmtKind::Illuminance))
      for (const auto& x : s.exprs)
        if (x && dep(*x)) return true;
    for (const auto& b : s.body)
      if (b && taintedCondition(*b)) return true;
    return false;
  }

  void taintStmt(const Stmt& s, bool control) {
    switch (s.kind) {
      case StmtKind::Expr:
        for (const auto& x : s.exprs) taintExpr(*x, control);
        return;
      case StmtKind::Decl:
        for (const VarDecl& d : s.decls)
          if (d.init) {
            taintExpr(*d.init, control);
            if (control || dep(*d.init)) taint(d.sym);
          }
        return;
      case StmtKind::If: {
        bool c = control || dep(*s.exprs[0]);
        taintExpr(*s.exprs[0], control);
        for (const auto& b : s.body)
          if (b) taintStmt(*b, c);
        return;
      }
      case StmtKind::While:
      case StmtKind::For:
      case StmtKind::Illuminance: {
        bool c = control || taintedCondition(s);
        for (const auto& x : s.exprs)
          if (x) taintExpr(*x, c);
        for (const auto& b : s.body)
          if (b) taintStmt(*b, c);
        return;
      }
      case StmtKind::Return:
        if (control) returnsUnderTaint_ = true;
        for (const auto& x : s.exprs) taintExpr(*x, control);
        return;
      case StmtKind::Block:
        for (const auto& b : s.body)
          if (b) taintStmt(*b, control);
        return;
      default:
        for (const auto& x : s.exprs)
          if (x) taintExpr(*x, control);
        return;
    }
  }

  void taintExpr(const Expr& e, bool control) {
    for (const auto& k : e.kids) taintExpr(*k, control);
    if (e.kind == ExprKind::Assign) {
      bool d = control || dep(*e.kids[1]) || (e.name != "=" && dep(*e.kids[0]));
      if (d) taint(root(*e.kids[0]));
    } else if (e.kind == ExprKind::Call) {
      bool d = control || dep(e);
      if (!d) return;
      // What the call writes takes its arguments' dependence.
      for (size_t i = 0; i < e.kids.size(); ++i) {
        bool out = e.builtin ? ((e.builtin->outputs >> i) & 1u) != 0
                             : (e.func && i < e.func->params.size() && e.func->params[i].output);
        if (out) taint(root(*e.kids[i]));
      }
      if (e.func) taintGlobals(effects(e.func).writes);
    }
  }

  // A value that costs more to compute than to load: it calls something or reads a
  // value the body computed (a local, a global it writes); arithmetic on parameters and
  // on the globals as the kernel loads them is as cheap as the load.
  bool worth(const Expr& e) const {
    if (e.kind == ExprKind::Call) return true;
    if (e.kind == ExprKind::Ident) {
      if (!e.sym) return false;
      if (e.sym->kind == SymKind::Local) return true;
      return e.sym->kind == SymKind::Global && ((cs_.globalsWritten >> e.sym->global) & 1u);
    }
    for (const auto& k : e.kids)
      if (worth(*k)) return true;
    return false;
  }
  // Nothing it evaluates writes anything or differs between two evaluations.
  bool pure(const Expr& e) {
    if (e.kind == ExprKind::Assign || e.masked) return false;
    if (e.kind == ExprKind::Call) {
      if (e.builtin && (e.builtin->outputs != 0 || e.name == "printf" || e.name == "random"))
        return false;
      if (e.func) {
        const Effects& f = effects(e.func);
        if (f.writes != 0 || f.outputs) return false;
      }
    }
    for (const auto& k : e.kids)
      if (!pure(*k)) return false;
    return true;
  }

  void candidate(const Expr& e, ShaderSplit& out) {
    int n = cutFloats(e.type);
    if (n > 0 && worth(e) && pure(e) && out.floats + n <= max_) {
      out.cuts[&e] = out.floats;
      out.floats += n;
      return;
    }
    // Too large or not worth it whole: its parts may be.
    if (e.kind != ExprKind::Assign && !e.masked)
      for (const auto& k : e.kids) candidate(*k, out);
  }
  // The independent parts of a dependent expression.
  void cutIn(const Expr& e, ShaderSplit& out) {
    if (e.masked) return;  // both sides run under a mask: leave it whole
    for (size_t i = 0; i < e.kids.size(); ++i) {
      const Expr& k = *e.kids[i];
      if (e.kind == ExprKind::Assign && i == 0) continue;  // the target
      if (e.kind == ExprKind::Call && e.builtin && ((e.builtin->outputs >> i) & 1u)) continue;
      if (e.kind == ExprKind::Call && e.func && i < e.func->params.size() &&
          e.func->params[i].output)
        continue;
      if (dep(k))
        cutIn(k, out);
      else
        candidate(k, out);
    }
  }
  void cutStmt(const Stmt& s, bool ok, ShaderSplit& out) {
    if (s.masked) ok = false;
    switch (s.kind) {
      case StmtKind::Expr:
      case StmtKind::Return:
        if (ok)
          for (const auto& x : s.exprs)
            if (x && dep(*x)) cutIn(*x, out);
        return;
      case StmtKind::Decl:
        if (ok)
          for (const VarDecl& d : s.decls)
            if (d.init && dep(*d.init)) {
              if (d.init->masked) continue;
              cutIn(*d.init, out);
            }
        return;
      case StmtKind::If: {
        bool d = dep(*s.exprs[0]);
        if (ok && d) cutIn(*s.exprs[0], out);
        for (const auto& b : s.body)
          if (b) cutStmt(*b, ok && !d, out);
        return;
      }
      case StmtKind::Block:
        for (const auto& b : s.body)
          if (b) cutStmt(*b, ok, out);
        return;
      default:
        return;  // loops, illuminance, light statements: computed whole
    }
  }

  const CompiledShader& cs_;
  std::set<const Symbol*> tainted_;  // locals and parameters
  uint32_t taintedGlobals_ = 0;      // a bit per slc::Global
  std::map<const Function*, Effects> effects_;
  bool changed_ = false, returnsUnderTaint_ = false;
  int max_ = 0;
};

// Whether a light reads the surface's parameters (surface()).
bool callsSurface(const Expr& e) {
  if (e.kind == ExprKind::Call && e.name == "surface") return true;
  for (const auto& k : e.kids)
    if (callsSurface(*k)) return true;
  return false;
}
bool callsSurface(const Stmt& s) {
  for (const auto& x : s.exprs)
    if (x && callsSurface(*x)) return true;
  for (const VarDecl& d : s.decls)
    if (d.init && callsSurface(*d.init)) return true;
  for (const auto& b : s.body)
    if (b && callsSurface(*b)) return true;
  return false;
}
bool readsSurfaceParameters(const CompiledShader& light) {
  if (light.program.shader && light.program.shader->body &&
      callsSurface(*light.program.shader->body))
    return true;
  for (const Function* f : light.usedFunctions)
    if (f && f->body && callsSurface(*f->body)) return true;
  return false;
}
}  // namespace

ShaderSplit splitShader(const CompiledShader& shader,
                        const std::vector<const CompiledShader*>& lights, const std::string& param,
                        int maxFloats) {
  for (const CompiledShader* l : lights)
    if (readsSurfaceParameters(*l)) return {};
  return Splitter(shader).run(param, maxFloats);
}

}  // namespace slc
