#include "fold.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "builtins.h"
#include "shader.h"

namespace slc {

namespace {

class Folder {
 public:
  FoldStats stats;
  // Locals that nested functions reach through extern: they stay variables (the
  // functions take them as inout parameters).
  std::set<const Symbol*> externs;
  std::vector<ExprPtr> graveExprs;
  std::vector<StmtPtr> graveStmts;

  void function(Function& f) {
    if (f.body) stmt(f.body);
  }

  // Declarations of locals whose every read was folded away: nothing reads them now.
  void removeDeadLocals(Function& f) {
    if (!f.body) return;
    std::set<const Symbol*> read;
    collectReads(*f.body, read);
    sweep(f.body, read);
  }

 private:
  // Constant values of locals never reassigned after a constant initialiser.
  std::map<const Symbol*, double> constLocals_;

  static void collectReads(const Expr& e, std::set<const Symbol*>& read) {
    if (e.kind == ExprKind::Ident && e.sym) read.insert(e.sym);
    for (const auto& k : e.kids)
      if (k) collectReads(*k, read);
  }
  static void collectReads(const Stmt& s, std::set<const Symbol*>& read) {
    for (const auto& e : s.exprs)
      if (e) collectReads(*e, read);
    for (const auto& d : s.decls)
      if (d.init) collectReads(*d.init, read);
    for (const auto& b : s.body)
      if (b) collectReads(*b, read);
    if (s.func && s.func->body) collectReads(*s.func->body, read);
  }
  void sweep(StmtPtr& slot, const std::set<const Symbol*>& read) {
    Stmt& s = *slot;
    for (auto& b : s.body)
      if (b) sweep(b, read);
    if (s.kind != StmtKind::Decl) return;
    auto dead = [&](const VarDecl& d) {
      return d.sym && constLocals_.count(d.sym) && !read.count(d.sym);
    };
    size_t before = s.decls.size();
    s.decls.erase(std::remove_if(s.decls.begin(), s.decls.end(), dead), s.decls.end());
    stats.branchesRemoved += static_cast<int>(before - s.decls.size());
    if (s.decls.empty()) replaceStmt(slot, nullptr);
  }

  static bool isConst(const Expr& e) {
    return e.kind == ExprKind::Number && (e.type.base == Base::Float || e.type.base == Base::Bool);
  }

  void replace(ExprPtr& slot, double value, Base type) {
    auto n = std::make_unique<Expr>();
    n->kind = ExprKind::Number;
    n->loc = slot->loc;
    n->number = static_cast<float>(value);
    n->type = Type{type};
    n->varying = false;
    graveExprs.push_back(std::move(slot));
    slot = std::move(n);
    ++stats.folded;
  }

  void expr(ExprPtr& slot) {
    Expr& e = *slot;
    switch (e.kind) {
      case ExprKind::Assign:
        // The target stays a place; only the value folds.
        if (e.kids.size() > 1) expr(e.kids[1]);
        return;
      case ExprKind::Index:
        if (e.kids.size() > 1) expr(e.kids[1]);
        return;
      case ExprKind::Call: {
        for (size_t i = 0; i < e.kids.size(); ++i) {
          bool output = (e.builtin && (e.builtin->outputs & (1u << i))) ||
                        (e.func && i < e.func->params.size() && e.func->params[i].output);
          if (!output) expr(e.kids[i]);
        }
        if (!e.builtin || e.type.base != Base::Float || e.type.isArray()) return;
        std::vector<double> args;
        for (auto& k : e.kids) {
          if (!isConst(*k) || k->type.base != Base::Float) return;
          args.push_back(k->number);
        }
        if (auto v = e.builtin->fold ? e.builtin->fold(args) : std::nullopt; v && std::isfinite(*v))
          replace(slot, *v, Base::Float);
        return;
      }
      case ExprKind::Ident: {
        if (!e.sym || e.type.isArray()) return;
        if (e.sym->kind == SymKind::Constant && e.sym->name == "PI") {
          replace(slot, M_PI, Base::Float);
          return;
        }
        auto it = constLocals_.find(e.sym);
        if (it != constLocals_.end() && e.type.base == Base::Float)
          replace(slot, it->second, Base::Float);
        return;
      }
      case ExprKind::Unary: {
        expr(e.kids[0]);
        const Expr& x = *e.kids[0];
        if (!isConst(x)) return;
        if (e.name == "-" && e.type.base == Base::Float && x.type.base == Base::Float)
          replace(slot, -x.number, Base::Float);
        else if (e.name == "!" && e.type.base == Base::Bool)
          replace(slot, x.number == 0 ? 1 : 0, Base::Bool);
        return;
      }
      case ExprKind::Binary: {
        expr(e.kids[0]);
        expr(e.kids[1]);
        const Expr &a = *e.kids[0], &b = *e.kids[1];
        if (!isConst(a) || !isConst(b)) return;
        double x = a.number, y = b.number;
        const std::string& op = e.name;
        if (e.type.base == Base::Float && a.type.base == Base::Float &&
            b.type.base == Base::Float) {
          if (op == "+")
            replace(slot, x + y, Base::Float);
          else if (op == "-")
            replace(slot, x - y, Base::Float);
          else if (op == "*")
            replace(slot, x * y, Base::Float);
          else if (op == "/" && y != 0)
            replace(slot, x / y, Base::Float);
        } else if (e.type.base == Base::Bool) {
          // Comparisons of floats compare the float values the GPU would.
          float fx = static_cast<float>(x), fy = static_cast<float>(y);
          if (op == "<")
            replace(slot, fx < fy, Base::Bool);
          else if (op == ">")
            replace(slot, fx > fy, Base::Bool);
          else if (op == "<=")
            replace(slot, fx <= fy, Base::Bool);
          else if (op == ">=")
            replace(slot, fx >= fy, Base::Bool);
          else if (op == "==")
            replace(slot, fx == fy, Base::Bool);
          else if (op == "!=")
            replace(slot, fx != fy, Base::Bool);
          else if (op == "&&")
            replace(slot, x != 0 && y != 0, Base::Bool);
          else if (op == "||")
            replace(slot, x != 0 || y != 0, Base::Bool);
        }
        return;
      }
      case ExprKind::Ternary: {
        for (auto& k : e.kids) expr(k);
        if (!isConst(*e.kids[0])) return;
        size_t pick = e.kids[0]->number != 0 ? 1 : 2;
        // Only when the arm already has the type of the whole (no conversion lost).
        if (e.kids[pick]->type != e.type) return;
        ExprPtr arm = std::move(e.kids[pick]);
        graveExprs.push_back(std::move(slot));
        slot = std::move(arm);
        ++stats.branchesRemoved;
        return;
      }
      case ExprKind::Cast:
        expr(e.kids[0]);
        if (e.hasSpace) expr(e.kids[1]);
        return;
      default:
        for (auto& k : e.kids) expr(k);
        return;
    }
  }

  static bool constCondition(const Expr& c, bool& value) {
    if (!isConst(c)) return false;
    value = c.number != 0;
    return true;
  }

  // Puts `replacement` (an empty statement when null) where the statement was.
  void replaceStmt(StmtPtr& slot, StmtPtr replacement) {
    if (!replacement) {
      replacement = std::make_unique<Stmt>();
      replacement->kind = StmtKind::Empty;
      replacement->loc = slot->loc;
    }
    graveStmts.push_back(std::move(slot));
    slot = std::move(replacement);
  }
  void removeStmt(StmtPtr& slot, StmtPtr replacement) {
    replaceStmt(slot, std::move(replacement));
    ++stats.branchesRemoved;
  }

  void stmt(StmtPtr& slot) {
    Stmt& s = *slot;
    switch (s.kind) {
      case StmtKind::Block:
        for (auto& b : s.body) stmt(b);
        return;
      case StmtKind::Decl:
        for (VarDecl& d : s.decls) {
          if (!d.init) continue;
          if (d.init->kind != ExprKind::ArrayInit) expr(d.init);
          if (d.sym && d.sym->kind == SymKind::Local && d.sym->writes == 0 && !d.output &&
              !externs.count(d.sym) && !d.isExtern && d.type.base == Base::Float &&
              !d.type.isArray() && isConst(*d.init) && d.init->type.base == Base::Float)
            constLocals_[d.sym] = d.init->number;
        }
        return;
      case StmtKind::If: {
        expr(s.exprs[0]);
        for (auto& b : s.body) stmt(b);
        bool v;
        if (!constCondition(*s.exprs[0], v)) return;
        StmtPtr keep;
        if (v)
          keep = std::move(s.body[0]);
        else if (s.body.size() > 1 && s.body[1])
          keep = std::move(s.body[1]);
        removeStmt(slot, std::move(keep));
        return;
      }
      case StmtKind::While: {
        for (auto& e : s.exprs) expr(e);
        for (auto& b : s.body) stmt(b);
        bool v;
        if (constCondition(*s.exprs[0], v) && !v) removeStmt(slot, nullptr);
        return;
      }
      case StmtKind::FuncDef:
        if (s.func) function(*s.func);
        return;
      default:
        for (auto& e : s.exprs)
          if (e) expr(e);
        for (auto& b : s.body)
          if (b) stmt(b);
        return;
    }
  }
};

}  // namespace

FoldStats fold(Program& program) {
  Folder f;
  std::vector<Function*> all;
  for (auto& fn : program.functions)
    if (fn) all.push_back(fn.get());
  if (program.shader && std::find(all.begin(), all.end(), program.shader.get()) == all.end())
    all.push_back(program.shader.get());
  // Nested functions too: their extern lists name the outer locals they reach.
  std::function<void(const Stmt&)> nested = [&](const Stmt& s) {
    if (s.func) {
      for (const Symbol* x : s.func->externs) f.externs.insert(x);
      if (s.func->body) nested(*s.func->body);
    }
    for (const auto& b : s.body)
      if (b) nested(*b);
  };
  for (Function* fn : all) {
    for (const Symbol* x : fn->externs) f.externs.insert(x);
    if (fn->body) nested(*fn->body);
  }
  for (Function* fn : all) f.function(*fn);
  for (Function* fn : all) f.removeDeadLocals(*fn);
  for (auto& e : f.graveExprs) program.foldedAway.push_back(std::move(e));
  for (auto& s : f.graveStmts) program.removed.push_back(std::move(s));
  return f.stats;
}

}  // namespace slc
