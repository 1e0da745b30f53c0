#include "glsl_emit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "builtins.h"
#include "compiler.h"
#include "globals.h"
#include "prelude_sources.h"
#include "sema.h"
#include "slvk_abi.h"

namespace slc {

int lightKernelLPlane() { return globalInfo(Global::I).plane; }

namespace {

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "(1.0/0.0)" : "(-1.0/0.0)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// Emits the GLSL of one program (the shader and its functions) with a name prefix,
// so that a surface and the lights compiled into its kernel do not collide.
class Emitter {
 public:
  Emitter(const CompiledShader& cs, std::string prefix, std::string ibase, StringTable& st,
          const std::vector<const CompiledShader*>* lights, std::vector<int> lightTypes)
      : cs_(cs),
        pre_(std::move(prefix)),
        ibase_(std::move(ibase)),
        st_(st),
        lights_(lights),
        lightTypes_(std::move(lightTypes)) {}

  std::string globalName(int g) const { return pre_ + globalInfo(Global(g)).name; }
  std::string symName(const Symbol* s) const {
    if (s->kind == SymKind::Global) return globalName(s->global);
    if (s->kind == SymKind::Constant) return s->glsl;
    return pre_ + s->glsl;
  }

  // Module-scope declarations of globals and parameters.
  std::string declarations() const {
    std::ostringstream o;
    for (int g = 0; g < kGlobalCount; ++g)
      o << glslType(T(globalInfo(Global(g)).type)) << " " << globalName(g) << ";\n";
    for (const auto& p : cs_.params) o << decl(p.type, symName(p.sym)) << ";\n";
    return o.str();
  }
  static std::string decl(const Type& t, const std::string& name) {
    std::string s = glslType(t) + " " + name;
    if (t.arrayLen > 0) s += "[" + std::to_string(t.arrayLen) + "]";
    return s;
  }

  // Is the default of parameter i the same for every point and primitive (it reads no
  // global variable, no "object" space and no parameter that is not)? Such defaults
  // are evaluated once per instance by the initialisation kernel.
  bool defaultPerInstance(size_t i) const { return cs_.params[i].perInstanceDefault; }

  const HoistedDecl* hoistedOf(const VarDecl& v) const {
    for (const auto& h : cs_.hoisted)
      if (h.decl == &v) return &h;
    return nullptr;
  }
  std::string loadWord(const Type& t, const std::string& w) const {
    return t.base == Base::Float    ? "slvk_pf(" + w + ")"
           : t.base == Base::String ? "slvk_ps(" + w + ")"
           : t.base == Base::Matrix ? "slvk_pm(" + w + ")"
                                    : "slvk_pv(" + w + ")";
  }

  // The init kernel computes the hoisted declarations after the parameters.
  std::string hoistedInit(const std::string& base) {
    std::string body;
    out_ = &body;
    indent_ = 1;
    for (const auto& h : cs_.hoisted) {
      const VarDecl& v = *h.decl;
      std::string name = symName(v.sym);
      line(decl(v.type, name) + " = " + conv(*v.init, v.type) + ";");
      int per = componentCount(v.type.base);
      const char* put = per == 1 ? "slvk_put1" : per == 3 ? "slvk_put3" : "slvk_put16";
      line(std::string(put) + "(" + base + " + " + std::to_string(h.offset) + "u, " + name + ");");
    }
    return body;
  }

  std::string loadValue(const ParamInfo& p, const std::string& base, int k) const {
    std::string w = base + " + " + std::to_string(p.offset + k * componentCount(p.type.base)) + "u";
    return p.type.base == Base::Float    ? "slvk_pf(" + w + ")"
           : p.type.base == Base::String ? "slvk_ps(" + w + ")"
           : p.type.base == Base::Matrix ? "slvk_pm(" + w + ")"
                                         : "slvk_pv(" + w + ")";
  }

  // Parameter `i` from the record at `base`: in a shading kernel a per-instance
  // default is already in the record; other defaults are evaluated here when the
  // parameter was not given. The initialisation kernel (init = true) evaluates the
  // per-instance defaults and writes them into the record.
  std::string loadParams(const std::string& base, bool init = false,
                         const KernelVariant* variant = nullptr) {
    std::ostringstream o;
    for (size_t i = 0; i < cs_.params.size(); ++i) {
      const ParamInfo& p = cs_.params[i];
      std::string name = symName(p.sym);
      int n = std::max(1, p.type.arrayLen);
      // A varying parameter given per point by the primitive: read from its plane.
      if (int plane = variant ? planeOf(*variant, p) : -1; plane >= 0) {
        o << "  " << name << " = "
          << (componentCount(p.type.base) == 1 ? "slvk_load1(" : "slvk_load3(") << plane << "u);\n";
        continue;
      }
      auto element = [&](int k) {
        return name + (p.type.isArray() ? "[" + std::to_string(k) + "]" : "");
      };
      bool perInstance = defaultPerInstance(i);
      if (perInstance && !init) {
        for (int k = 0; k < n; ++k)
          o << "  " << element(k) << " = " << loadValue(p, base, k) << ";\n";
        continue;
      }
      o << "  if (slvk_given(" << base << ", " << i << "u)) {\n";
      for (int k = 0; k < n; ++k)
        o << "    " << element(k) << " = " << loadValue(p, base, k) << ";\n";
      o << "  } else {\n";
      const Expr* initExpr = p.decl->init.get();
      if (initExpr) {
        std::string body;
        indent_ = 2;
        out_ = &body;
        if (initExpr->kind == ExprKind::ArrayInit) {
          for (size_t k = 0; k < initExpr->kids.size(); ++k)
            line(element(static_cast<int>(k)) + " = " + conv(*initExpr->kids[k], p.type.element()) +
                 ";");
        } else {
          line(name + " = " + conv(*initExpr, p.type) + ";");
        }
        o << body;
      }
      if (init && perInstance) {
        int per = componentCount(p.type.base);
        const char* put = per == 1 ? "slvk_put1" : per == 3 ? "slvk_put3" : "slvk_put16";
        for (int k = 0; k < n; ++k)
          o << "    " << put << "(" << base << " + " << (p.offset + k * per) << "u, " << element(k)
            << ");\n";
      }
      o << "  }\n";
    }
    return o.str();
  }

  std::string paramSymbol(size_t i) const { return symName(cs_.params[i].sym); }

  // Does every illuminance of the shader (and its functions) gather at P itself?
  bool illuminanceAllAtP() const {
    std::function<bool(const Stmt&)> walk = [&](const Stmt& s) {
      if (s.kind == StmtKind::Illuminance && !isGlobalP(*s.exprs[illuminancePosition(s)]))
        return false;
      for (const auto& b : s.body)
        if (b && !walk(*b)) return false;
      if (s.func && s.func->body && !walk(*s.func->body)) return false;
      return true;
    };
    if (cs_.program.shader && cs_.program.shader->body && !walk(*cs_.program.shader->body))
      return false;
    for (const Function* f : cs_.usedFunctions)
      if (f->body && !walk(*f->body)) return false;
    return true;
  }

  static int planeOf(const KernelVariant& v, const ParamInfo& p) {
    if (!p.varying || p.type.isArray() || p.type.base == Base::String ||
        p.type.base == Base::Matrix)
      return -1;
    int comps = componentCount(p.type.base);
    if (comps != 1 && comps != 3) return -1;
    for (const auto& [n, plane] : v.paramPlanes)
      if (n == p.name) return plane;
    return -1;
  }

  // GLSL functions for every user/library function the shader uses (callees first).
  // GLSL functions for the user/library functions the shader uses, with prototypes
  // first so that definition order does not matter. A function with unsized array
  // parameters gets one copy per combination of lengths it is called with; call it
  // after the code that calls functions has been emitted.
  std::string functions() {
    std::string protos, defs;
    auto emitOne = [&](Function* f, const std::vector<int>& lens) {
      std::string text;
      std::string* savedOut = out_;
      int savedIndent = indent_;
      auto savedLens = arrayLens_;
      out_ = &text;
      indent_ = 0;
      size_t k = 0;
      for (const auto& p : f->params)
        if (p.type.arrayLen < 0) arrayLens_[p.sym] = lens[k++];
      std::string sig = glslType(f->ret) + " " + variantName(f, lens) + "(";
      for (size_t i = 0; i < f->params.size(); ++i) {
        const VarDecl& p = f->params[i];
        sig += (i ? ", " : "") + std::string(p.output ? "inout " : "") + declOf(p.type, p.sym);
      }
      for (Symbol* x : f->externs)
        sig += std::string(f->params.empty() && x == f->externs.front() ? "" : ", ") + "inout " +
               decl(x->type, symName(x));
      sig += ")";
      protos += sig + ";\n";
      line(sig + " {");
      ++indent_;
      const Function* savedFn = fn_;
      fn_ = f;
      if (returnInMasked(*f->body, false)) {
        predicatedReturns(*f->body, f->ret);
      } else {
        stmt(*f->body);
        if (f->ret.base != Base::Void) line("return " + zero(f->ret) + ";");
      }
      fn_ = savedFn;
      --indent_;
      line("}");
      defs += text + "\n";
      out_ = savedOut;
      indent_ = savedIndent;
      arrayLens_ = savedLens;
    };
    for (Function* f : cs_.usedFunctions) {
      bool unsized = false;
      for (const auto& p : f->params) unsized |= p.type.arrayLen < 0;
      if (!unsized) emitOne(f, {});
    }
    // Copies asked for by calls, including calls inside copies.
    while (!requests_.empty()) {
      auto [f, lens] = requests_.back();
      requests_.pop_back();
      emitOne(f, lens);
    }
    return protos + defs;
  }

  // The GLSL declaration of a parameter or local, sizing unsized arrays from the copy
  // being emitted.
  std::string declOf(const Type& t, const Symbol* sym) const {
    Type sized = t;
    if (t.arrayLen < 0) {
      auto it = arrayLens_.find(sym);
      sized.arrayLen = it == arrayLens_.end() ? 1 : it->second;
    }
    return decl(sized, symName(sym));
  }
  int lengthOf(const Expr& array) const {
    if (array.type.arrayLen > 0) return array.type.arrayLen;
    if (array.kind == ExprKind::Ident) {
      auto it = arrayLens_.find(array.sym);
      if (it != arrayLens_.end()) return it->second;
    }
    return 1;
  }
  std::string variantName(const Function* f, const std::vector<int>& lens) const {
    std::string n = pre_ + f->glslName;
    for (int l : lens) n += "_n" + std::to_string(l);
    return n;
  }

  std::string shaderBody(const std::string& name) {
    std::string text;
    out_ = &text;
    indent_ = 0;
    line("void " + name + "() {");
    ++indent_;
    if (returnInMasked(*cs_.program.shader->body, false))
      predicatedReturns(*cs_.program.shader->body, T(Base::Void));
    else
      stmt(*cs_.program.shader->body);
    --indent_;
    line("}");
    return text;
  }

  std::vector<std::string> warnings;

 private:
  void line(const std::string& s) {
    *out_ += std::string(static_cast<size_t>(indent_) * 2, ' ') + s + "\n";
  }
  std::string tmp(const char* what) { return pre_ + "t" + std::to_string(counter_++) + "_" + what; }

  static std::string zero(const Type& t) {
    switch (t.base) {
      case Base::Float:
        return "0.0";
      case Base::String:
        return "0u";
      case Base::Bool:
        return "false";
      case Base::Matrix:
        return "mat4(0.0)";
      default:
        return "vec3(0.0)";
    }
  }

  // ---- statements
  void stmt(const Stmt& s) {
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
        line("bool " + f.brk + " = false, " + f.cont + " = false;");
        if (s.kind == StmtKind::While) {
          line("while (" + cond(*s.exprs[0]) + ")");
        } else {
          std::string init = s.exprs[0] ? expr(*s.exprs[0]) : "";
          std::string c = s.exprs[1] ? cond(*s.exprs[1]) : "true";
          std::string inc = s.exprs[2] ? expr(*s.exprs[2]) : "";
          line("for (" + init + "; " + c + "; " + inc + ")");
        }
        loops_.push_back(f);
        branch(*s.body[0]);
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
  // ---- predicated returns: a body with a return inside predicated code runs as a
  // whole under a mask of the points that have not returned yet; a return records the
  // value for its points and clears them from every mask that is open.
  static bool returnInMasked(const Stmt& s, bool inside) {
    bool in = inside || s.masked;
    if (in && s.kind == StmtKind::Return) return true;
    for (const auto& b : s.body)
      if (b && returnInMasked(*b, in)) return true;
    return false;
  }
  struct ReturnMode {
    std::string live, result;
  };
  std::vector<ReturnMode> returns_;
  std::vector<std::string> openMasks_;  // mask variables of the enclosing predicated code

  void predicatedReturns(const Stmt& body, const Type& ret) {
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

  void maskedReturn(const Stmt& s) {
    const ReturnMode& r = returns_.back();
    std::string m = tmp("ret");
    line("bool " + m + " = " + activeMask() + ";");
    if (!r.result.empty() && !s.exprs.empty())
      line(r.result + " = " + select(m, conv(*s.exprs[0], fn_->ret), r.result) + ";");
    for (const std::string& v : openMasks_) line(v + " = " + v + " && !" + m + ";");
  }

  // ---- predicated code (varying control flow around derivatives)
  // mask_ names the bool of the points a statement acts for; inside predicated loops
  // each loop has the points still looping (run) and those active in this iteration
  // (iter, cleared by continue and break).
  struct MaskedLoop {
    std::string run, iter;
    bool lightLoop;  // an illuminance body: break/continue are the light loop's
  };
  std::vector<MaskedLoop> mloops_;
  std::string mask_;

  std::string activeMask() const {
    if (!mloops_.empty() && !mloops_.back().lightLoop)
      return "(" + mask_ + " && " + mloops_.back().iter + ")";
    return "(" + mask_ + ")";
  }
  static bool hasLoopExit(const Stmt& s) {
    if (s.kind == StmtKind::Break || s.kind == StmtKind::Continue) return true;
    if (s.kind == StmtKind::While || s.kind == StmtKind::For || s.kind == StmtKind::Illuminance)
      return false;  // exits in there are that loop's
    for (const auto& b : s.body)
      if (b && hasLoopExit(*b)) return true;
    return false;
  }
  static std::string select(const std::string& m, const std::string& a, const std::string& b) {
    return "slvk_sel(" + m + ", " + a + ", " + b + ")";
  }

  // An assignment, a call with outputs, or any other expression statement, for the
  // active points only. Values are computed everywhere (barriers inside stay uniform).
  void maskedExprStmt(const Expr& e) {
    std::string m = activeMask();
    if (e.kind == ExprKind::Assign && !e.kids[0]->type.isArray()) {
      const Expr& lhs = *e.kids[0];
      const Type& lt = lhs.type;
      std::string target = expr(lhs);
      if (lhs.kind == ExprKind::Index) {
        std::string k = tmp("k");
        line("int " + k + " = clamp(int(" + expr(*lhs.kids[1]) + "), 0, " +
             std::to_string(lhs.kids[0]->type.arrayLen - 1) + ");");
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

  void maskedStmt(const Stmt& s) {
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
          line("while (" + (c ? cond(*c) : std::string("true")) + ") {");
          ++indent_;
          maskedStmt(*s.body[0]);
          if (s.kind == StmtKind::For && s.exprs[2]) maskedExprStmt(*s.exprs[2]);
          --indent_;
          line("}");
          break;
        }
        std::string run = tmp("run"), iter = tmp("iter"), outer = mask_;
        line("bool " + run + " = " + activeMask() + ";");
        line("while (true) {");
        ++indent_;
        if (c) line(run + " = " + run + " && " + cond(*c) + ";");
        line("if (!slvk_any(" + run + ")) break;");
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

  // Loops and illuminance bodies, innermost last, for break n / continue n: a
  // multi-level exit sets the target's flag and leaves each loop on the way out.
  struct LoopFrame {
    std::string brk, cont;
    bool illuminance;
    std::vector<std::pair<size_t, bool>> pending;  // (frame index, is break) set inside
  };
  std::vector<LoopFrame> loops_;

  void loopExit(bool isBreak, int level) {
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

  // After a loop: act on the flags that its body set for enclosing loops.
  void endLoop() {
    LoopFrame f = loops_.back();
    loops_.pop_back();
    afterLoop(f);
  }
  void afterLoop(const LoopFrame& f) {
    for (auto [target, isBreak] : f.pending) {
      size_t parent = loops_.size() - 1;
      const LoopFrame& t = loops_[target];
      std::string flag = isBreak ? t.brk : t.cont;
      if (target == parent) {
        if (isBreak)
          line("if (" + flag + ") break;");
        else
          line("if (" + flag + ") { " + flag + " = false; " +
               (t.illuminance ? "break" : "continue") + "; }");
      } else {
        line("if (" + flag + ") break;");
        auto& p = loops_[parent].pending;
        if (std::find(p.begin(), p.end(), std::make_pair(target, isBreak)) == p.end())
          p.emplace_back(target, isBreak);
      }
    }
  }

  void branch(const Stmt& s) {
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

  // illuminance: the body runs once per non-ambient light, unrolled in light order.
  // The arguments of an illuminance: ([category,] position [, axis, angle]).
  static size_t illuminancePosition(const Stmt& s) {
    return (!s.exprs.empty() && s.exprs[0]->type.base == Base::String) ? 1 : 0;
  }
  static bool isGlobalP(const Expr& e) {
    return e.kind == ExprKind::Ident && e.sym && e.sym->kind == SymKind::Global &&
           e.sym->global == int(Global::P);
  }

  // What both forms of illuminance start with: a block holding the position and the
  // cone, and the category test of each light.
  struct IlluminanceHead {
    std::string pos, axis, cosA;
    bool cone = false;
    std::string categoryMask;  // empty: every light
    bool exclude = false;      // "-name": the lights not in the category
  };
  IlluminanceHead illuminanceHead(const Stmt& s) {
    size_t first = illuminancePosition(s);
    IlluminanceHead h;
    h.pos = tmp("ipos");
    h.axis = tmp("iaxis");
    h.cosA = tmp("icos");
    line("{");
    ++indent_;
    line("vec3 " + h.pos + " = " + conv(*s.exprs[first], T(Base::Point)) + ";");
    h.cone = s.exprs.size() == first + 3;
    if (h.cone) {
      line("vec3 " + h.axis + " = " + conv(*s.exprs[first + 1], T(Base::Vector)) + ";");
      line("float " + h.cosA + " = cos(" + conv(*s.exprs[first + 2], T(Base::Float)) + ");");
    }
    // illuminance("name", ...): lights whose __category lists name; "-name": the others.
    if (first == 1 && s.exprs[0]->kind == ExprKind::String) {
      std::string c = s.exprs[0]->name;
      h.exclude = !c.empty() && c[0] == '-';
      if (h.exclude) c.erase(0, 1);
      int bit = st_.categoryBit(c);
      h.categoryMask = bit < 0 ? "0u" : std::to_string(1u << bit) + "u";
    }
    return h;
  }
  // Light j's category test, or "" when the illuminance takes every light.
  std::string categoryTest(const IlluminanceHead& h, int j) const {
    if (h.categoryMask.empty()) return "";
    return "((slvk_params[slvk_light_base(" + std::to_string(j) + "u) + " +
           std::to_string((*lights_)[j]->categoryWord) + "u] & " + h.categoryMask + ") " +
           (h.exclude ? "== 0u)" : "!= 0u)");
  }

  void illuminance(const Stmt& s) {
    IlluminanceHead head = illuminanceHead(s);
    const std::string &pos = head.pos, &axis = head.axis, &cosA = head.cosA;
    std::string brk = tmp("ibrk");
    line("bool " + brk + " = false;");
    std::string cont = tmp("icont");
    line("bool " + cont + " = false;");
    std::string L = pre_ + "L", Cl = pre_ + "Cl", Ol = pre_ + "Ol";
    int n = lights_ ? static_cast<int>(lights_->size()) : 0;
    bool cached = cacheLightsAtP_ && isGlobalP(*s.exprs[illuminancePosition(s)]);
    LoopFrame frame{brk, cont, true, {}};
    for (int j = 0; j < n; ++j) {
      if ((*lights_)[j]->ambientLight) continue;
      std::string js = std::to_string(j);
      if (std::string c = categoryTest(head, j); !c.empty()) line("if " + c);
      if (cached) {
        // The lights at P were evaluated once at the start of the kernel.
        line("if (!" + brk + " && slvk_lc_lit_" + js + ") do {");
        line("  " + L + " = slvk_lc_L_" + js + "; " + Cl + " = slvk_lc_Cl_" + js + "; " + Ol +
             " = slvk_lc_Ol_" + js + ";");
      } else {
        std::string lt = "slvk_light_" + std::to_string(lightTypes_[j]);
        line("if (!" + brk + " && " + lt + "(slvk_light_base(" + js + "u), " + pos + ", " + L +
             ", " + Cl + ", " + Ol + ")) do {");
      }
      line("  " + L + " = -" + L + ";");
      if (head.cone) line("  if (!slvk_in_cone(" + L + ", " + axis + ", " + cosA + ")) break;");
      // The body once per light, so that lightsource() can name this light's values.
      ++indent_;
      loops_.push_back({brk, cont, true, {}});
      int savedLight = currentLight_;
      currentLight_ = j;
      branch(*s.body[0]);
      currentLight_ = savedLight;
      frame = loops_.back();
      loops_.pop_back();
      --indent_;
      line("} while (false);");
    }
    --indent_;
    line("}");
    afterLoop(frame);
  }

  // An illuminance whose body takes derivatives: every point runs the body for every
  // light, its writes predicated on the point being lit (light, category and cone),
  // so the body's barriers stay in uniform control flow. The lights are the
  // iterations of a predicated loop: break and continue clear the point's flags.
  void maskedIlluminance(const Stmt& s) {
    std::string run = tmp("irun"), iter = tmp("iiter"), outer = mask_;
    IlluminanceHead head = illuminanceHead(s);
    line("bool " + run + " = " + activeMask() + ";");
    std::string L = pre_ + "L", Cl = pre_ + "Cl", Ol = pre_ + "Ol";
    int n = lights_ ? static_cast<int>(lights_->size()) : 0;
    for (int j = 0; j < n; ++j) {
      if ((*lights_)[j]->ambientLight) continue;
      std::string js = std::to_string(j);
      std::string lt = "slvk_light_" + std::to_string(lightTypes_[j]);
      line("{");
      ++indent_;
      line("bool " + iter + js + " = " + lt + "(slvk_light_base(" + js + "u), " + head.pos + ", " +
           L + ", " + Cl + ", " + Ol + ");");
      line(L + " = -" + L + ";");
      std::string it = iter + js;
      if (std::string c = categoryTest(head, j); !c.empty())
        line(it + " = " + it + " && " + c + ";");
      if (head.cone)
        line(it + " = " + it + " && slvk_in_cone(" + L + ", " + head.axis + ", " + head.cosA +
             ");");
      line(it + " = " + it + " && " + run + ";");
      mloops_.push_back({run, it, false});
      mask_ = "true";
      openMasks_.push_back(run);
      openMasks_.push_back(it);
      int savedLight = currentLight_;
      currentLight_ = j;
      maskedStmt(*s.body[0]);
      currentLight_ = savedLight;
      openMasks_.pop_back();
      openMasks_.pop_back();
      mloops_.pop_back();
      mask_ = outer;
      --indent_;
      line("}");
    }
    --indent_;
    line("}");
  }

  // illuminate/solar in a light: set L and mark the point lit inside the cone.
  void lightStatement(const Stmt& s) {
    std::string L = pre_ + "L", Ps = pre_ + "Ps";
    line("{");
    ++indent_;
    std::string test = "true";
    if (s.kind == StmtKind::Illuminate) {
      std::string from = tmp("from");
      line("vec3 " + from + " = " + conv(*s.exprs[0], T(Base::Point)) + ";");
      line(L + " = " + Ps + " - " + from + ";");
      if (s.exprs.size() == 3)
        test = "slvk_in_cone(" + L + ", " + conv(*s.exprs[1], T(Base::Vector)) + ", cos(" +
               conv(*s.exprs[2], T(Base::Float)) + "))";
    } else {
      if (s.exprs.size() == 2)
        line(L + " = " + conv(*s.exprs[0], T(Base::Vector)) + ";");
      else
        line(L + " = vec3(0.0);");
    }
    if (s.masked || !mask_.empty()) {
      // The body takes derivatives (or sits in predicated code): every point runs it;
      // writes are kept for the points inside the cone and active around it.
      std::string m = tmp("lit"), outer = mask_;
      line("bool " + m + " = " + (outer.empty() ? std::string("true") : activeMask()) + " && " +
           test + ";");
      line(pre_ + "lit = " + pre_ + "lit || " + m + ";");
      mask_ = m;
      openMasks_.push_back(m);
      maskedStmt(*s.body[0]);
      openMasks_.pop_back();
      mask_ = outer;
    } else {
      line("if (" + test + ") {");
      line("  " + pre_ + "lit = true;");
      ++indent_;
      branch(*s.body[0]);
      --indent_;
      line("}");
    }
    --indent_;
    line("}");
  }

  // ---- expressions
  std::string cond(const Expr& e) {
    std::string s = expr(e);
    if (e.type.base == Base::Float) return "(" + s + " != 0.0)";
    return s;
  }
  std::string conv(const Expr& e, const Type& to) { return convert(expr(e), e.type, to); }
  static std::string convert(const std::string& s, const Type& from, const Type& to) {
    Base f = from.base, t = to.base;
    if (f == t || from.isArray()) return s;
    if (f == Base::Float && isTriple(t)) return "vec3(" + s + ")";
    if (f == Base::Float && t == Base::Matrix) return "mat4(" + s + ")";
    if (f == Base::Bool && t == Base::Float) return "float(" + s + ")";
    if (f == Base::Float && t == Base::Bool) return "(" + s + " != 0.0)";
    return s;
  }

  // A space name as a matrix expression to or from "current".
  std::string spaceMatrix(const Expr& space, bool toCurrent) {
    if (space.kind == ExprKind::String) {
      const std::string& n = space.name;
      if (n == "current" || n == "camera") return "";
      if (n == "world")
        return toCurrent ? "slvk_pm(SLVK_FRAME_WORLD_TO_CURRENT)"
                         : "slvk_pm(SLVK_FRAME_CURRENT_TO_WORLD)";
      if (n == "object")
        return toCurrent ? "slvk_pm(slvk_obase + SLVK_OBJECT_TO_CURRENT)"
                         : "slvk_pm(slvk_obase + SLVK_OBJECT_FROM_CURRENT)";
      if (n == "shader")
        return toCurrent ? "slvk_pm(" + ibase_ + " + SLVK_INSTANCE_TO_CURRENT)"
                         : "slvk_pm(" + ibase_ + " + SLVK_INSTANCE_FROM_CURRENT)";
      if (n == "screen")
        return toCurrent ? "slvk_pm(SLVK_FRAME_SCREEN_TO_CURRENT)"
                         : "slvk_pm(SLVK_FRAME_CURRENT_TO_SCREEN)";
      if (n == "raster")
        return toCurrent ? "slvk_pm(SLVK_FRAME_RASTER_TO_CURRENT)"
                         : "slvk_pm(SLVK_FRAME_CURRENT_TO_RASTER)";
      if (n == "NDC")
        return toCurrent ? "slvk_pm(SLVK_FRAME_NDC_TO_CURRENT)"
                         : "slvk_pm(SLVK_FRAME_CURRENT_TO_NDC)";
      return std::string(toCurrent ? "slvk_to_cur(" : "slvk_from_cur(") +
             std::to_string(st_.intern(n)) + "u, " + ibase_ + ")";
    }
    return std::string(toCurrent ? "slvk_to_cur(" : "slvk_from_cur(") + expr(space) + ", " +
           ibase_ + ")";
  }
  static std::string applyMatrix(const std::string& m, const std::string& v, Base kind) {
    if (m.empty()) return v;
    if (kind == Base::Point) return "slvk_xpt(" + m + ", " + v + ")";
    if (kind == Base::Normal) return "slvk_xnrm(" + m + ", " + v + ")";
    return "slvk_xvec(" + m + ", " + v + ")";
  }
  static std::string combine(const std::string& a, const std::string& b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    return "(" + a + " * " + b + ")";
  }

  std::string expr(const Expr& e) {
    switch (e.kind) {
      case ExprKind::Number:
        if (e.type.base == Base::Bool) return e.number != 0 ? "true" : "false";  // folded
        return num(e.number);
      case ExprKind::String:
        return std::to_string(st_.intern(e.name)) + "u";
      case ExprKind::Ident:
        return symName(e.sym);
      case ExprKind::Index: {
        int len = lengthOf(*e.kids[0]);
        return expr(*e.kids[0]) + "[clamp(int(" + expr(*e.kids[1]) + "), 0, " +
               std::to_string(len - 1) + ")]";
      }
      case ExprKind::Unary:
        if (e.name == "!") return "(!" + cond(*e.kids[0]) + ")";
        return "(-" + expr(*e.kids[0]) + ")";
      case ExprKind::Binary:
        return binary(e);
      case ExprKind::Ternary:
        if (e.masked)  // both sides everywhere: a side may hold a barrier
          return "slvk_sel(" + cond(*e.kids[0]) + ", " + conv(*e.kids[1], e.type) + ", " +
                 conv(*e.kids[2], e.type) + ")";
        return "(" + cond(*e.kids[0]) + " ? " + conv(*e.kids[1], e.type) + " : " +
               conv(*e.kids[2], e.type) + ")";
      case ExprKind::Assign: {
        std::string lhs = expr(*e.kids[0]);
        const Type& lt = e.kids[0]->type;
        if (e.name == "=") return "(" + lhs + " = " + conv(*e.kids[1], lt) + ")";
        std::string op = e.name.substr(0, 1);
        std::string rhs = expr(*e.kids[1]);
        if (lt.base == Base::Matrix && op == "/")
          return "(" + lhs + " = " + lhs + " * inverse(" + convert(rhs, e.kids[1]->type, lt) + "))";
        return "(" + lhs + " " + e.name + " " + rhs + ")";
      }
      case ExprKind::Tuple: {
        std::string s = e.kids.size() == 16 ? "mat4(" : "vec3(";
        for (size_t i = 0; i < e.kids.size(); ++i) s += (i ? ", " : "") + expr(*e.kids[i]);
        return s + ")";
      }
      case ExprKind::Cast:
        return cast(e);
      case ExprKind::Call:
        return call(e);
      case ExprKind::ArrayInit:
        return "0.0";
    }
    return "0.0";
  }

  std::string cast(const Expr& e) {
    const Expr& x = *e.kids[0];
    std::string v = conv(x, e.castType);
    if (x.type.base == Base::Bool && e.castType.base == Base::Float)
      return "float(" + expr(x) + ")";
    if (!e.hasSpace) return v;
    Base to = e.castType.base;
    if (to == Base::Color) return colorToRgb(*e.kids[1], v);
    if (to == Base::Matrix) {
      std::string m = spaceMatrix(*e.kids[1], false);
      // matrix "space" m: m interpreted in that space, returned relative to current.
      return m.empty() ? v : "(" + v + " * " + m + ")";
    }
    return applyMatrix(spaceMatrix(*e.kids[1], true), v, to);
  }

  // printf: a record per printing point, in a buffer the host prints from after the
  // batch, in point order. Lanes that only repeat the grid's last point stay silent.
  std::string printfCall(const Expr& e) {
    PrintSite site;
    site.format = e.kids[0]->name;
    for (size_t i = 1; i < e.kids.size(); ++i) site.args.push_back(e.kids[i]->type);
    uint32_t id = static_cast<uint32_t>(prints_->size());
    prints_->push_back(site);
    std::string name = "slvk_printf_" + std::to_string(id);
    std::ostringstream h;
    h << "void " << name << "(";
    for (size_t i = 1; i < e.kids.size(); ++i)
      h << (i > 1 ? ", " : "") << glslType(e.kids[i]->type) << " a" << i;
    h << ") {\n  if (gl_LocalInvocationID.x >= slvk_npts) return;\n"
      << "  if ((slvk_grids[slvk_rec + SLVK_GRID_FLAGS] & SLVK_GRID_FLAG_QUIET) != 0u) return;\n"
      << "  uint r = atomicAdd(slvk_print_count, 1u);\n"
      << "  uint w = r * SLVK_PRINT_RECORD_WORDS;\n"
      << "  if (w + SLVK_PRINT_RECORD_WORDS > uint(slvk_print_words.length())) return;\n"
      << "  slvk_print_words[w] = slvk_pt;\n"
      << "  slvk_print_words[w + 1u] = (slvk_pc.kernelId << 16) | " << id << "u;\n"
      << "  slvk_print_words[w + 2u] = slvk_print_seq++;\n";
    uint32_t word = abi::kPrintHeaderWords;
    for (size_t i = 1; i < e.kids.size(); ++i) {
      const Type& t = e.kids[i]->type;
      std::string a = "a" + std::to_string(i);
      auto put = [&](const std::string& v) {
        h << "  slvk_print_words[w + " << word++ << "u] = " << v << ";\n";
      };
      switch (t.base) {
        case Base::Float:
          put("floatBitsToUint(" + a + ")");
          break;
        case Base::Bool:
          put(a + " ? 1u : 0u");
          break;
        case Base::String:
          put(a);
          break;
        case Base::Matrix:
          for (int k = 0; k < 16 && word < abi::kPrintRecordWords; ++k)
            put("floatBitsToUint(" + a + "[" + std::to_string(k / 4) + "][" +
                std::to_string(k % 4) + "])");
          break;
        default:
          for (int k = 0; k < 3; ++k) put("floatBitsToUint(" + a + "[" + std::to_string(k) + "])");
      }
    }
    h << "}\n";
    (*helpers_)[name] = h.str();
    std::string call = name + "(";
    for (size_t i = 1; i < e.kids.size(); ++i) call += (i > 1 ? ", " : "") + expr(*e.kids[i]);
    return call + ")";
  }

  // A helper per (value type, count) evaluates the spline in any basis.
  std::string spline(const Expr& e) {
    size_t first = e.kids[0]->type.base == Base::String ? 1 : 0;
    std::string gt = glslType(e.type);
    std::string values;
    int n;
    if (e.kids.size() == first + 2) {
      n = e.kids[first + 1]->type.arrayLen;
      values = expr(*e.kids[first + 1]);
    } else {
      n = static_cast<int>(e.kids.size() - first - 1);
      values = gt + "[" + std::to_string(n) + "](";
      for (size_t i = first + 1; i < e.kids.size(); ++i)
        values += (i > first + 1 ? ", " : "") + conv(*e.kids[i], e.type);
      values += ")";
    }
    std::string name = "slvk_spline_" + gt + "_" + std::to_string(n);
    if (helpers_ && !helpers_->count(name)) {
      auto id = [&](const char* b) { return std::to_string(st_.intern(b)) + "u"; };
      std::ostringstream h;
      h << gt << " " << name << "(uint basis, float x, " << gt << " v[" << n << "]) {\n"
        << "  const int n = " << n << ";\n"
        << "  mat4 B = mat4(-0.5, 1.0, -0.5, 0.0, 1.5, -2.5, 0.0, 1.0, -1.5, 2.0, 0.5, 0.0, 0.5, "
           "-0.5, 0.0, 0.0);  // catmull-rom (columns weight the 4 values)\n"
        << "  int nseg = n - 3, step = 1, base = 0;\n"
        << "  if (basis == " << id("bezier") << ") {\n"
        << "    B = mat4(-1.0, 3.0, -3.0, 1.0, 3.0, -6.0, 3.0, 0.0, -3.0, 3.0, 0.0, 0.0, 1.0, 0.0, "
           "0.0, "
           "0.0);\n    nseg = (n - 1) / 3; step = 3;\n"
        << "  } else if (basis == " << id("bspline") << " || basis == " << id("b-spline") << ") {\n"
        << "    B = mat4(-1.0, 3.0, -3.0, 1.0, 3.0, -6.0, 0.0, 4.0, -3.0, 3.0, 3.0, 1.0, 1.0, 0.0, "
           "0.0, "
           "0.0) / 6.0;\n"
        << "  } else if (basis == " << id("hermite") << ") {\n"
        << "    B = mat4(2.0, -3.0, 0.0, 1.0, 1.0, -2.0, 1.0, 0.0, -2.0, 3.0, 0.0, 0.0, 1.0, -1.0, "
           "0.0, "
           "0.0);\n    nseg = (n - 2) / 2; step = 2;\n"
        << "  } else if (basis == " << id("linear") << ") {\n"
        << "    B = mat4(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, "
           "0.0, "
           "0.0);\n"
        << "  }\n"
        << "  nseg = max(nseg, 1);\n"
        << "  float t = clamp(x, 0.0, 1.0) * float(nseg);\n"
        << "  int seg = min(int(t), nseg - 1);\n"
        << "  float f = t - float(seg);\n"
        << "  vec4 w = vec4(f * f * f, f * f, f, 1.0) * B;\n"
        << "  int k = seg * step;\n"
        << "  return w.x * v[min(k, n - 1)] + w.y * v[min(k + 1, n - 1)] + w.z * v[min(k + 2, n - "
           "1)] + "
           "w.w * v[min(k + 3, n - 1)];\n"
        << "}\n";
      (*helpers_)[name] = h.str();
    }
    std::string basis = first ? expr(*e.kids[0]) : std::to_string(st_.intern("catmull-rom")) + "u";
    return name + "(" + basis + ", " + conv(*e.kids[first], T(Base::Float)) + ", " + values + ")";
  }

  // lightsource("name", out v) inside an illuminance body reads the current light's
  // parameter (given, default or output); surface("name", out v) in a light reads the
  // surface's. Found: the value goes to v and the call is 1; else 0 and v is untouched.
  // The other shader types and the attribute/option tables are not bound yet: 0.
  std::string messagePassing(const Expr& e) {
    const std::string& n = e.name;
    const std::string& name = e.kids[0]->kind == ExprKind::String ? e.kids[0]->name : "";
    const Expr& out = *e.kids[1];
    auto found = [&](const CompiledShader& s, const std::string& prefix) -> std::string {
      int idx = s.paramIndex(name);
      if (idx < 0) return "";
      const ParamInfo& p = s.params[static_cast<size_t>(idx)];
      bool same = p.type == out.type || (isPointLike(p.type.base) && isPointLike(out.type.base));
      if (!same) return "";
      return "((" + expr(out) + " = " + prefix + p.sym->glsl + "), 1.0)";
    };
    if (n == "lightsource" && currentLight_ >= 0 && lights_) {
      const CompiledShader& l = *(*lights_)[static_cast<size_t>(currentLight_)];
      std::string r =
          found(l, "l" + std::to_string(lightTypes_[static_cast<size_t>(currentLight_)]) + "_");
      if (!r.empty()) return r;
    }
    if (n == "surface" && surface_) {
      std::string r = found(*surface_, "g_");
      if (!r.empty()) return r;
    }
    if (n == "rendererinfo" && out.type.base == Base::String &&
        (name == "renderer" || name == "versionstring"))
      return "((" + expr(out) + " = " +
             std::to_string(st_.intern(name == "renderer" ? "slvk" : kCompilerVersion)) +
             "u), 1.0)";
    return "0.0";
  }

  // The id of a colour space (fixed ids, see string_table.h) as GLSL.
  std::string colorSpaceId(const Expr& space) {
    if (space.kind == ExprKind::String) return std::to_string(st_.intern(space.name)) + "u";
    return expr(space);
  }
  std::string colorToRgb(const Expr& space, const std::string& v) {
    if (space.kind == ExprKind::String && space.name == "rgb") return v;
    return "slvk_to_rgb(" + colorSpaceId(space) + ", " + v + ")";
  }

  std::string binary(const Expr& e) {
    const Expr& a = *e.kids[0];
    const Expr& b = *e.kids[1];
    const std::string& op = e.name;
    if (op == "&&" || op == "||") {
      if (e.masked)
        return std::string(op == "&&" ? "slvk_and(" : "slvk_or(") + cond(a) + ", " + cond(b) + ")";
      return "(" + cond(a) + " " + op + " " + cond(b) + ")";
    }
    if (op == ".") return "dot(" + expr(a) + ", " + expr(b) + ")";
    if (op == "^") return "cross(" + expr(a) + ", " + expr(b) + ")";
    if (op == "==" || op == "!=") {
      Type t = a.type.base == Base::Float ? b.type : a.type;
      return "(" + conv(a, t) + " " + op + " " + conv(b, t) + ")";
    }
    if (a.type.base == Base::Matrix && b.type.base == Base::Matrix && op == "/")
      return "(" + expr(a) + " * inverse(" + expr(b) + "))";
    if (b.type.base == Base::Matrix && a.type.base == Base::Float && op == "/")
      return "(" + expr(a) + " * inverse(" + expr(b) + "))";
    if (a.type.base == Base::Matrix && b.type.base == Base::Matrix && op == "*")
      return "(" + expr(b) + " * " + expr(a) + ")";  // row-vector order of RSL
    if ((a.type.base == Base::Matrix) != (b.type.base == Base::Matrix))
      return "(" + expr(a) + " " + op + " " + expr(b) + ")";
    // Componentwise arithmetic; GLSL broadcasts a float against a vec3.
    return "(" + expr(a) + " " + op + " " + expr(b) + ")";
  }

  std::string args(const Expr& e, size_t from = 0) {
    std::string s;
    for (size_t i = from; i < e.kids.size(); ++i) s += (i > from ? ", " : "") + expr(*e.kids[i]);
    return s;
  }

  std::string call(const Expr& e) {
    if (e.name == "spline") return spline(e);
    if (e.name == "arraylength") return num(lengthOf(*e.kids[0]));
    if (e.name == "printf") return printfCall(e);
    if (e.name.rfind("fallback:", 0) == 0) {
      // See checkFallback: a value without the subsystem behind it.
      bool one = e.name == "fallback:transmission";
      if (e.type.base == Base::Float) return "0.0";
      return one ? "vec3(1.0)" : "vec3(0.0)";
    }
    if (e.func) {
      std::vector<int> lens;
      for (size_t i = 0; i < e.kids.size(); ++i)
        if (e.func->params[i].type.arrayLen < 0) lens.push_back(lengthOf(*e.kids[i]));
      if (!lens.empty()) {
        std::string key = variantName(e.func, lens);
        if (requested_.insert(key).second) requests_.emplace_back(e.func, lens);
      }
      std::string s = variantName(e.func, lens) + "(";
      for (size_t i = 0; i < e.kids.size(); ++i)
        s +=
            (i ? ", " : "") + (e.func->params[i].output ? expr(*e.kids[i])
                                                        : conv(*e.kids[i], e.func->params[i].type));
      for (Symbol* x : e.func->externs) s += (s.back() == '(' ? "" : ", ") + symName(x);
      return s + ")";
    }
    const Builtin& b = *e.builtin;
    const Signature& sig = b.sigs[static_cast<size_t>(e.overload)];
    const std::string& n = b.name;
    auto argAs = [&](size_t i, const Type& t) { return conv(*e.kids[i], t); };
    // Generic arguments take the call's type (floats promote).
    auto genericArgs = [&](Type t) {
      std::vector<std::string> v;
      for (size_t i = 0; i < e.kids.size(); ++i) {
        const std::string& l = sig.params[std::min(i, sig.params.size() - 1)];
        if (l == "T" || l == "P")
          v.push_back(argAs(i, t));
        else if (l == "f")
          v.push_back(argAs(i, T(Base::Float)));
        else
          v.push_back(expr(*e.kids[i]));
      }
      return v;
    };
    if (n == "xcomp" || n == "ycomp" || n == "zcomp")
      return expr(*e.kids[0]) + "." + std::string(1, n[0] == 'x' ? 'x' : n[0] == 'y' ? 'y' : 'z');
    if (n == "comp") {
      // GLSL holds RSL's row-vector matrix transposed: element (r, c) is m[r][c].
      if (e.kids[0]->type.base == Base::Matrix)
        return expr(*e.kids[0]) + "[clamp(int(" + expr(*e.kids[1]) + "), 0, 3)][clamp(int(" +
               expr(*e.kids[2]) + "), 0, 3)]";
      return expr(*e.kids[0]) + "[clamp(int(" + expr(*e.kids[1]) + "), 0, 2)]";
    }
    if (n == "lightsource" || n == "surface" || n == "displacement" || n == "atmosphere" ||
        n == "incident" || n == "opposite" || n == "attribute" || n == "option" ||
        n == "rendererinfo")
      return messagePassing(e);
    if (n == "shadername") {
      std::string name = cs_.name;
      if (e.kids.size() == 1) {
        const std::string& cls = e.kids[0]->kind == ExprKind::String ? e.kids[0]->name : "";
        if (cls == "surface")
          name = cs_.cls == ShaderClass::Surface ? cs_.name : surface_ ? surface_->name : "";
        else if (cls != className(cs_.cls))
          name = "";
      }
      return std::to_string(st_.intern(name)) + "u";
    }
    if (n == "setxcomp" || n == "setycomp" || n == "setzcomp")
      return "(" + expr(*e.kids[0]) + "." + std::string(1, n[3]) + " = " +
             argAs(1, T(Base::Float)) + ")";
    if (n == "setcomp") {
      if (e.kids[0]->type.base == Base::Matrix)
        return "(" + expr(*e.kids[0]) + "[clamp(int(" + expr(*e.kids[1]) + "), 0, 3)][clamp(int(" +
               expr(*e.kids[2]) + "), 0, 3)] = " + argAs(3, T(Base::Float)) + ")";
      return "(" + expr(*e.kids[0]) + "[clamp(int(" + expr(*e.kids[1]) +
             "), 0, 2)] = " + argAs(2, T(Base::Float)) + ")";
    }
    if (n == "ctransform") {
      if (e.kids.size() == 2)
        return "slvk_from_rgb(" + colorSpaceId(*e.kids[0]) + ", " + argAs(1, T(Base::Color)) + ")";
      return "slvk_from_rgb(" + colorSpaceId(*e.kids[1]) + ", " +
             colorToRgb(*e.kids[0], argAs(2, T(Base::Color))) + ")";
    }
    if (n == "fresnel") {
      std::string s = "slvk_fresnel(" + argAs(0, T(Base::Vector)) + ", " +
                      argAs(1, T(Base::Normal)) + ", " + argAs(2, T(Base::Float)) + ", " +
                      expr(*e.kids[3]) + ", " + expr(*e.kids[4]);
      if (e.kids.size() == 7) return s + ", " + expr(*e.kids[5]) + ", " + expr(*e.kids[6]) + ")";
      return s + ", slvk_fresnel_R, slvk_fresnel_T)";
    }
    if (n == "faceforward") {
      std::string nref = e.kids.size() == 3 ? expr(*e.kids[2]) : pre_ + "Ng";
      return "faceforward(" + expr(*e.kids[0]) + ", " + expr(*e.kids[1]) + ", " + nref + ")";
    }
    if (n == "ambient") return "slvk_ambient()";
    if (n == "Du" || n == "Dv" || n == "area" || n == "calculatenormal")
      return "slvk_" + n + "(" +
             argAs(0, e.type.base == Base::Float ? T(Base::Float) : T(Base::Point)) + ")";
    if (n == "Deriv")
      return "slvk_Deriv(" +
             argAs(0, e.type.base == Base::Float ? T(Base::Float) : T(Base::Point)) + ", " +
             argAs(1, T(Base::Float)) + ")";
    if (n == "filterstep") {
      // filterstep(edge, s1 [, s2] [, "width", w]): other options are not known.
      size_t values =
          e.kids.size() >= 4 || (e.kids.size() == 3 && e.kids[2]->type.base != Base::String)
              ? (e.kids.size() == 3 || e.kids.size() == 5 ? 3 : 2)
              : 2;
      std::string width = "1.0";
      if (e.kids.size() > values) width = argAs(values + 1, T(Base::Float));
      std::string s =
          "slvk_filterstep(" + argAs(0, T(Base::Float)) + ", " + argAs(1, T(Base::Float));
      if (values == 3) s += ", " + argAs(2, T(Base::Float));
      return s + ", " + width + ")";
    }
    if (b.polyReturn) {
      // slvk_noise / slvk_vnoise, ... with the arguments as the signature has them.
      std::string fn = std::string(e.type.base == Base::Float ? "slvk_" : "slvk_v") +
                       (e.uniformRandom ? "u" + n : n);
      std::string s = fn + "(";
      for (size_t i = 0; i < e.kids.size(); ++i)
        s += (i ? ", " : "") + argAs(i, sig.params[i] == "f" ? T(Base::Float) : T(Base::Point));
      return s + ")";
    }
    if (n == "depth") {
      return "((" + expr(*e.kids[0]) +
             ".z - slvk_pf(SLVK_FRAME_NEAR)) / (slvk_pf(SLVK_FRAME_FAR) - "
             "slvk_pf(SLVK_FRAME_NEAR)))";
    }
    if (n == "transform" || n == "vtransform" || n == "ntransform") {
      Base kind = n == "transform" ? Base::Point : n == "vtransform" ? Base::Vector : Base::Normal;
      std::string v = expr(*e.kids.back());
      std::string m;
      const Expr& a0 = *e.kids[0];
      if (e.kids.size() == 2) {
        m = a0.type.base == Base::Matrix ? expr(a0) : spaceMatrix(a0, false);
      } else {
        const Expr& a1 = *e.kids[1];
        std::string second = a1.type.base == Base::Matrix ? expr(a1) : spaceMatrix(a1, false);
        m = combine(second, spaceMatrix(a0, true));
      }
      return applyMatrix(m, v, kind);
    }
    if (n == "min" || n == "max") {
      auto v = genericArgs(e.type);
      std::string s = v[0];
      for (size_t i = 1; i < v.size(); ++i) s = n + "(" + s + ", " + v[i] + ")";
      return s;
    }
    if (n == "mix" || n == "clamp" || n == "abs" || n == "normalize") {
      auto v = genericArgs(e.type);
      std::string s = b.glsl + "(";
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
      return s + ")";
    }
    // Plain GLSL calls with arguments converted to the signature's types.
    std::string s = b.glsl + "(";
    for (size_t i = 0; i < e.kids.size(); ++i) {
      const std::string& l = sig.params[std::min(i, sig.params.size() - 1)];
      std::string a;
      if (l == "f")
        a = argAs(i, T(Base::Float));
      else if (l == "T" || l == "P")
        a = argAs(i, e.type.base == Base::Float ? T(Base::Float) : T(Base::Vector));
      else
        a = expr(*e.kids[i]);
      s += (i ? ", " : "") + a;
    }
    return s + ")";
  }

  const CompiledShader& cs_;
  std::string pre_;
  std::string ibase_;
  StringTable& st_;
  const std::vector<const CompiledShader*>* lights_;
  std::vector<int> lightTypes_;
  std::string* out_ = nullptr;
  int indent_ = 0;
  int counter_ = 0;
  const Function* fn_ = nullptr;

 public:
  // Copies of functions with unsized array parameters: lengths per parameter symbol
  // while one is emitted, and the copies calls asked for.
  std::map<const Symbol*, int> arrayLens_;
  std::vector<std::pair<Function*, std::vector<int>>> requests_;
  std::set<std::string> requested_;

  // The light whose unrolled illuminance body is being emitted (-1: none), and for a
  // light shader the surface it is compiled with (for surface()).
  int currentLight_ = -1;
  const CompiledShader* surface_ = nullptr;
  std::vector<PrintSite>* prints_ = nullptr;  // the kernel's printf sites
  // Helper functions generated on demand (name -> GLSL), shared by a kernel's emitters.
  std::map<std::string, std::string>* helpers_ = nullptr;

 private:
 public:
  // Lights seen from P are evaluated once per kernel when P is never written: every
  // illuminance(P, ...) (diffuse, specular, ...) then reuses them.
  bool cacheLightsAtP_ = false;
};

std::string loadGlobals(const CompiledShader& cs, const std::string& pre,
                        const KernelVariant& variant) {
  std::ostringstream o;
  uint32_t need = cs.globalsRead | cs.globalsWritten;
  // I is P - E with the eye at the origin of current (camera) space.
  if (need & globalBit(Global::I)) need |= globalBit(Global::P);
  for (int g = 0; g < kGlobalCount; ++g) {
    const GlobalInfo& gi = globalInfo(Global(g));
    std::string name = pre + gi.name;
    bool read = (cs.globalsRead >> g) & 1u;
    if (!((need >> g) & 1u)) continue;
    Global G = Global(g);
    if (G == Global::E) {
      o << "  " << name << " = vec3(0.0);\n";
    } else if (G == Global::I) {
      // Perspective: from the eye at the origin; orthographic: along the view axis.
      o << "  " << name << " = slvk_params[SLVK_FRAME_PERSPECTIVE] != 0u ? " << pre
        << "P : vec3(0.0, 0.0, " << pre << "P.z);\n";
    } else if (G == Global::ncomps) {
      o << "  " << name << " = 3.0;\n";
    } else if (G == Global::time || G == Global::dtime) {
      o << "  " << name << " = 0.0;\n";
    } else if (G == Global::L || G == Global::Cl || G == Global::Ol || G == Global::Ps) {
      o << "  " << name << " = vec3(0.0);\n";
    } else if (!read && (G == Global::Ci)) {
      o << "  " << name << " = vec3(0.0);\n";
    } else if (!read && (G == Global::Oi)) {
      o << "  " << name << " = vec3(1.0);\n";
    } else if (variant.uniformColors && (G == Global::Cs || G == Global::Os)) {
      o << "  " << name << " = slvk_pv(slvk_obase + "
        << (G == Global::Cs ? "SLVK_OBJECT_CS" : "SLVK_OBJECT_OS") << ");\n";
    } else if (variant.ngIsN && G == Global::Ng) {
      o << "  " << name << " = slvk_load3(" << globalInfo(Global::N).plane << "u);\n";
    } else if (gi.plane >= 0) {
      o << "  " << name << " = slvk_load" << (componentCount(gi.type) == 3 ? "3" : "1") << "("
        << gi.plane << "u);\n";
    }
  }
  return o.str();
}

}  // namespace

// Inserts the generated helpers where the declarations end; a kernel that prints
// declares the printf buffer (binding 3).
std::string withHelpers(std::string text, size_t at,
                        const std::map<std::string, std::string>& helpers, bool prints) {
  std::string h;
  for (const auto& [name, code] : helpers) h += code;
  text.insert(at, h);
  if (prints) text.insert(text.find('\n') + 1, "#define SLVK_PRINT 1\n");
  return text;
}

KernelSource emitInstanceInitKernel(const CompiledShader& shader, StringTable& strings) {
  std::ostringstream o;
  o << "#version 450\n// slvk instance initialisation for " << className(shader.cls) << " '"
    << shader.name << "': evaluates parameter defaults once per instance\n";
  o << "layout(local_size_x = 1) in;\n#define SLVK_PARAMS_WRITABLE 1\n";
  o << prelude::glsl() << "\n";
  std::map<std::string, std::string> helpers;
  KernelSource ks;
  Emitter em(shader, "g_", "slvk_sbase", strings, nullptr, {});
  em.helpers_ = &helpers;
  em.prints_ = &ks.prints;
  o << em.declarations();
  size_t helperPos = o.tellp();
  o << "vec3 slvk_ambient() { return vec3(0.0); }\n";
  // Code that calls functions first, then the functions it needs.
  std::string init = em.loadParams("slvk_sbase", true);
  init += em.hoistedInit("slvk_sbase");
  o << em.functions();
  o << "void main() {\n  slvk_sbase = slvk_pc.surfaceBase;\n  slvk_lbase = slvk_sbase;\n"
       "  slvk_obase = 0u;\n  slvk_rec = 0u;\n  slvk_pt = 0u;\n";
  o << init;
  o << "}\n";
  ks.glsl = withHelpers(o.str(), helperPos, helpers, !ks.prints.empty());
  return ks;
}

namespace {
// Each shader's index among the distinct shaders of the list (in first-seen order).
std::vector<int> distinctIndex(const std::vector<const CompiledShader*>& list,
                               std::vector<const CompiledShader*>& distinct) {
  std::vector<int> index;
  for (const CompiledShader* l : list) {
    auto it = std::find(distinct.begin(), distinct.end(), l);
    if (it == distinct.end()) it = distinct.insert(distinct.end(), l);
    index.push_back(static_cast<int>(it - distinct.begin()));
  }
  return index;
}

bool takesDerivatives(const Function& f, int depth = 0) {
  if (f.usesDerivatives) return true;
  if (depth > 64) return false;
  for (const Function* c : f.callees)
    if (c && takesDerivatives(*c, depth + 1)) return true;
  return false;
}
}  // namespace

KernelSource emitKernel(const CompiledShader& shader,
                        const std::vector<const CompiledShader*>& lights, StringTable& strings,
                        const KernelVariant& variant) {
  KernelSource ks;
  std::ostringstream o;
  o << "#version 450\n";
  o << "// slvk kernel for " << className(shader.cls) << " '" << shader.name << "'";
  if (!lights.empty()) {
    o << " with lights";
    for (auto* l : lights) o << " " << l->name;
  }
  o << "\nlayout(local_size_x = " << abi::kGridMaxPoints << ") in;\n";
  if (lights.size() > static_cast<size_t>(abi::kPushLights)) o << "#define SLVK_LIGHTS_IN_GRID 1\n";
  o << prelude::glsl() << "\n";
  std::map<std::string, std::string> helpers;
  size_t helperPos = o.tellp();

  // The surface's globals and parameters come first: lights may read them (surface()).
  bool isLightAlone = shader.cls == ShaderClass::Light;
  std::string surfacePre = isLightAlone ? "l0_" : "g_";
  std::vector<const CompiledShader*> lightTypes;
  std::vector<int> typeOfAll = distinctIndex(lights, lightTypes);
  Emitter surfaceEm(shader, surfacePre, "slvk_sbase", strings, &lights, typeOfAll);
  surfaceEm.helpers_ = &helpers;
  surfaceEm.prints_ = &ks.prints;
  if (!isLightAlone) {
    o << "// " << className(shader.cls) << " shader '" << shader.name << "'\n";
    o << surfaceEm.declarations();
  }

  // Distinct light shaders, each compiled once as a function.
  std::vector<const CompiledShader*> types;
  std::vector<int> typeOf = shader.cls == ShaderClass::Light ? distinctIndex({&shader}, types)
                                                             : distinctIndex(lights, types);
  for (size_t k = 0; k < types.size(); ++k) {
    const CompiledShader& l = *types[k];
    std::string pre = "l" + std::to_string(k) + "_";
    Emitter em(l, pre, "slvk_lbase", strings, nullptr, {});
    em.helpers_ = &helpers;
    em.prints_ = &ks.prints;
    if (shader.cls == ShaderClass::Surface) em.surface_ = &shader;
    o << "// light shader '" << l.name << "'\n";
    o << em.declarations() << "bool " << pre << "lit;\n";
    std::string lightBody = em.shaderBody(pre + "body");
    std::string lightParams = em.loadParams("base");
    o << em.functions();
    o << lightBody;
    o << "bool slvk_light_" << k
      << "(uint base, vec3 Ps, out vec3 L, out vec3 Cl, out vec3 Ol) {\n";
    o << "  slvk_lbase = base;\n";
    // Only what the light reads is set: this runs per light, per illuminance.
    uint32_t lightUses = l.globalsRead | l.globalsWritten;
    for (int g = 0; g < kGlobalCount; ++g) {
      if (!((lightUses >> g) & 1u)) continue;
      Global G = Global(g);
      if (G == Global::Ps || G == Global::L || G == Global::Cl || G == Global::Ol) continue;
      Base gt = globalInfo(G).type;
      o << "  " << pre << globalInfo(G).name << " = ";
      if (G == Global::P)
        o << "slvk_xpt(slvk_pm(base), vec3(0.0));\n";  // the light's origin
      else
        o << (gt == Base::Float ? "0.0" : "vec3(0.0)") << ";\n";
    }
    o << "  " << pre << "Ps = Ps;\n  " << pre << "L = vec3(0.0);\n  " << pre
      << "Cl = vec3(0.0);\n  " << pre << "Ol = vec3(1.0);\n  " << pre
      << "lit = " << (l.ambientLight ? "true" : "false") << ";\n";
    o << lightParams;
    o << "  " << pre << "body();\n";
    o << "  L = " << pre << "L;\n  Cl = " << pre << "Cl;\n  Ol = " << pre << "Ol;\n";
    o << "  return " << pre << "lit;\n}\n\n";
  }

  bool isLight = shader.cls == ShaderClass::Light;
  std::string pre = isLight ? "l0_" : "g_";
  if (isLight) {
    // The light alone: evaluate it at each point's P.
    o << "void main() {\n  slvk_begin();\n";
    o << "  vec3 L, Cl, Ol;\n";
    o << "  bool lit = slvk_light_0(slvk_sbase, slvk_load3(" << globalInfo(Global::P).plane
      << "u), L, Cl, Ol);\n";
    o << "  if (!lit) Cl = vec3(0.0);\n";
    o << "  slvk_store3(" << globalInfo(Global::Ci).plane << "u, Cl);\n";
    o << "  slvk_store3(" << globalInfo(Global::Oi).plane << "u, Ol);\n";
    o << "  slvk_store3(" << lightKernelLPlane() << "u, L);\n}\n";
    ks.glsl = withHelpers(o.str(), helperPos, helpers, !ks.prints.empty());
    return ks;
  }
  // The emission of a light function needs its parameters' types; reuse that path.
  Emitter& em = surfaceEm;
  // lightsource() reads light values after each light's own evaluation: no cache then.
  bool cacheLights = shader.usesIlluminance && !shader.usesLightsource &&
                     !(shader.globalsWritten & globalBit(Global::P));
  em.cacheLightsAtP_ = cacheLights;
  // Lights that take derivatives exchange values across the grid: they must run where
  // every point runs them, which the light cache at the start of the kernel does.
  for (const CompiledShader* l : lights) {
    if (!l->program.shader || !takesDerivatives(*l->program.shader)) continue;
    if (l->ambientLight || !cacheLights || !em.illuminanceAllAtP())
      throw std::runtime_error(
          "light shader '" + l->name +
          "' takes derivatives: slvk runs such lights only for "
          "illuminance at P, in surfaces that do not call lightsource() or move P, and not as "
          "ambient lights");
  }
  if (cacheLights)
    for (size_t j = 0; j < lights.size(); ++j)
      if (!lights[j]->ambientLight)
        o << "vec3 slvk_lc_L_" << j << ", slvk_lc_Cl_" << j << ", slvk_lc_Ol_" << j
          << ";\nbool slvk_lc_lit_" << j << ";\n";
  // ambient(): the sum of the ambient lights' Cl.
  o << "vec3 slvk_ambient() {\n  vec3 C = vec3(0.0);\n";
  for (size_t j = 0; j < lights.size(); ++j)
    if (lights[j]->ambientLight)
      o << "  { vec3 L, Cl, Ol; slvk_light_" << typeOf[j] << "(slvk_light_base(" << j
        << "u), g_P, L, Cl, Ol); C += Cl; }\n";
  o << "  return C;\n}\n";
  std::string body = em.shaderBody("slvk_body");
  std::string params = em.loadParams("slvk_sbase", false, &variant);
  o << em.functions();
  o << body;
  o << "void main() {\n  slvk_begin();\n";
  o << loadGlobals(shader, pre, variant);
  o << params;
  if (cacheLights)
    for (size_t j = 0; j < lights.size(); ++j)
      if (!lights[j]->ambientLight)
        o << "  slvk_lc_lit_" << j << " = slvk_light_" << typeOf[j] << "(slvk_light_base(" << j
          << "u), " << pre << "P, slvk_lc_L_" << j << ", slvk_lc_Cl_" << j << ", slvk_lc_Ol_" << j
          << ");\n";
  o << "  slvk_body();\n";
  for (int g = 0; g < kGlobalCount; ++g) {
    const GlobalInfo& gi = globalInfo(Global(g));
    bool out = (shader.globalsWritten >> g) & 1u;
    Global G = Global(g);
    // Surfaces always produce Ci and Oi, even when they leave them untouched.
    if ((shader.cls == ShaderClass::Surface || shader.cls == ShaderClass::Volume) &&
        (G == Global::Ci || G == Global::Oi))
      out = true;
    if (!out || gi.plane < 0) continue;
    o << "  slvk_store" << (componentCount(gi.type) == 3 ? "3" : "1") << "(" << gi.plane << "u, "
      << pre << gi.name << ");\n";
  }
  // Output parameters the hider samples as output variables.
  for (const auto& [name, plane] : variant.outputPlanes) {
    int idx = shader.paramIndex(name);
    if (idx < 0) continue;
    const ParamInfo& p = shader.params[static_cast<size_t>(idx)];
    int comps = componentCount(p.type.base);
    if (!p.output || p.type.isArray() || (comps != 1 && comps != 3) ||
        p.type.base == Base::String || p.type.base == Base::Matrix)
      continue;
    o << "  slvk_store" << comps << "(" << plane << "u, "
      << em.paramSymbol(static_cast<size_t>(idx)) << ");\n";
  }
  o << "}\n";
  for (auto& w : em.warnings) ks.warnings.push_back(w);
  ks.glsl = withHelpers(o.str(), helperPos, helpers, !ks.prints.empty());
  return ks;
}

}  // namespace slc
