// Plain statements: blocks, declarations, control flow.
#include "emitter.h"

namespace slc {

void Emitter::stmt(const Stmt& s) {
  if (!mask_.empty()) return maskedStmt(s);
  if (s.masked) {
    // Predicated from here in: every point runs the statement, writes are selected.
    mask_ = "true";
    maskedStmt(s);
    mask_.clear();
    return;
  }
  switch (s.kind) {
    case StmtKind::Block:
      line("{");
      ++indent_;
      for (auto& b : s.body) stmt(*b);
      --indent_;
      line("}");
      break;
    case StmtKind::Expr:
      line(expr(*s.exprs[0]) + ";");
      break;
    case StmtKind::Decl:
      for (const auto& v : s.decls) {
        if (v.isExtern) continue;
        std::string name = symName(v.sym);
        if (!v.init) {
          if (v.type.isArray())
            line(decl(v.type, name) + ";");
          else
            line(decl(v.type, name) + " = " + zero(v.type) + ";");
        } else if (v.init->kind == ExprKind::ArrayInit) {
          std::string list;
          for (size_t k = 0; k < v.init->kids.size(); ++k)
            list += (k ? ", " : "") + conv(*v.init->kids[k], v.type.element());
          line(decl(v.type, name) + " = " + glslType(v.type) + "[" +
               std::to_string(v.type.arrayLen) + "](" + list + ");");
        } else if (const HoistedDecl* h = hoistedOf(v)) {
          // Computed once per instance (see HoistedDecl).
          line(decl(v.type, name) + " = " +
               loadWord(v.type, ibase_ + " + " + std::to_string(h->offset) + "u") + ";");
        } else {
          line(decl(v.type, name) + " = " + conv(*v.init, v.type) + ";");
        }
      }
      break;
    case StmtKind::If:
      line("if (" + cond(*s.exprs[0]) + ")");
      branch(*s.body[0]);
      if (s.body.size() > 1) {
        line("else");
        branch(*s.body[1]);
      }
      break;
    case StmtKind::While:
    case StmtKind::For: {
      LoopFrame f{tmp("brk"), tmp("cont"), false, {}};
      std::string guard = tmp("it");
      line("bool " + f.brk + " = false, " + f.cont + " = false;");
      line("uint " + guard + " = 0u;");
      if (s.kind == StmtKind::While) {
        line("while (" + cond(*s.exprs[0]) + ") {");
      } else {
        std::string init = s.exprs[0] ? expr(*s.exprs[0]) : "";
        std::string c = s.exprs[1] ? cond(*s.exprs[1]) : "true";
        std::string inc = s.exprs[2] ? expr(*s.exprs[2]) : "";
        line("for (" + init + "; " + c + "; " + inc + ") {");
      }
      ++indent_;
      loopGuard(guard);
      loops_.push_back(f);
      branch(*s.body[0]);
      --indent_;
      line("}");
      endLoop();
      break;
    }
    case StmtKind::Break:
    case StmtKind::Continue:
      loopExit(s.kind == StmtKind::Break, s.level);
      break;
    case StmtKind::Return:
      if (s.exprs.empty() || !fn_)
        line("return;");
      else
        line("return " + conv(*s.exprs[0], fn_->ret) + ";");
      break;
    case StmtKind::Illuminance:
      illuminance(s);
      break;
    case StmtKind::Illuminate:
    case StmtKind::Solar:
      lightStatement(s);
      break;
    case StmtKind::FuncDef:
    case StmtKind::Empty:
      break;
  }
}

// Every loop runs at most the frame's budget of iterations per point (a runaway loop
// must not hang the device, nor end silently at the driver's limit): past it the loop
// is left, and the grid is marked for the renderer's warning.
void Emitter::loopGuard(const std::string& counter) {
  line("if (++" + counter + " > slvk_loop_budget()) { slvk_loop_stopped(); break; }");
}

void Emitter::branch(const Stmt& s) {
  if (s.kind == StmtKind::Block) {
    stmt(s);
  } else {
    line("{");
    ++indent_;
    stmt(s);
    --indent_;
    line("}");
  }
}

}  // namespace slc
