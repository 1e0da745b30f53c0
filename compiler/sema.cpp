#include "sema.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <unordered_map>

#include "builtins.h"
#include "fold.h"
#include "globals.h"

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

namespace {

// GLSL reserves names with "__" (RSL has __nonspecular, __category): collapse them.
// The prefixes and counters around these names keep them unique.
std::string glslSafe(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (c == '_' && !out.empty() && out.back() == '_') {
      out.back() = 'u';
      out += '_';
      continue;
    }
    out += c;
  }
  return out;
}

Type letterType(const std::string& l) {
  if (l == "f") return T(Base::Float);
  if (l == "s") return T(Base::String);
  if (l == "c") return T(Base::Color);
  if (l == "p") return T(Base::Point);
  if (l == "v") return T(Base::Vector);
  if (l == "n") return T(Base::Normal);
  if (l == "m") return T(Base::Matrix);
  if (l == "0") return T(Base::Void);
  return T(Base::Error);
}

class Checker {
 public:
  Checker(CompiledShader& cs, Diagnostics& d, StringTable& st, bool hoist, bool optimise)
      : cs_(cs), d_(d), st_(st), hoist_(hoist), fold_(optimise) {}

  void run() {
    Function* shader = cs_.program.shader.get();
    if (!shader) {
      SourceLoc loc;
      if (!cs_.program.functions.empty()) loc = cs_.program.functions.front()->loc;
      d_.error(loc, "no shader definition (surface, light, displacement, volume or imager)");
      return;
    }
    cs_.name = shader->name;
    cs_.cls = shader->shaderClass;
    cls_ = shader->shaderClass;
    if (cls_ == ShaderClass::Transformation)
      d_.error(shader->loc, "transformation shaders are not part of RenderMan 3.2");
    // Top-level functions: the library first, so the user's own definitions win.
    pushScope();
    if (cs_.library)
      for (auto& f : cs_.library->functions) topFunctions_[f->name].push_back(f.get());
    for (auto& f : cs_.program.functions)
      if (f->shaderClass == ShaderClass::None) {
        auto& v = topFunctions_[f->name];
        v.erase(
            std::remove_if(v.begin(), v.end(), [](Function* g) { return g->fromBuiltinLibrary; }),
            v.end());
        v.push_back(f.get());
      }
    checkShader(*shader);
    foldStrings();
    closeExterns();
    popScope();
  }

 private:
  // ---- scopes
  void pushScope() { scopes_.emplace_back(); }
  void popScope() { scopes_.pop_back(); }
  Symbol* newSymbol(const std::string& name, Type type, SymKind kind, SourceLoc loc) {
    cs_.symbols.push_back({});
    Symbol* s = &cs_.symbols.back();
    s->name = name;
    s->type = type;
    s->kind = kind;
    s->loc = loc;
    s->owner = currentFunction_;
    return s;
  }
  void declare(Symbol* s) {
    auto& top = scopes_.back();
    auto it = top.find(s->name);
    if (it != top.end() && it->second->kind != SymKind::Global) {
      d_.error(s->loc, "'" + s->name + "' is already declared in this scope");
      d_.note(it->second->loc, "previous declaration is here");
    }
    top[s->name] = s;
  }
  Symbol* lookup(const std::string& name) {
    for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
      auto f = it->find(name);
      if (f != it->end()) return f->second;
    }
    int g = findGlobal(name);
    if (g >= 0) {
      auto& slot = globals_[g];
      if (!slot) {
        const GlobalInfo& gi = globalInfo(static_cast<Global>(g));
        slot = newSymbol(gi.name, T(gi.type), SymKind::Global, {});
        slot->varying = gi.varying;
        slot->global = g;
        slot->glsl = gi.name;
      }
      return slot;
    }
    if (name == "PI") {
      if (!pi_) {
        pi_ = newSymbol("PI", T(Base::Float), SymKind::Constant, {});
        pi_->varying = false;
        pi_->glsl = "SLVK_PI";
      }
      return pi_;
    }
    return nullptr;
  }
  std::string suggest(const std::string& name) {
    std::vector<std::string> candidates;
    for (auto& s : scopes_)
      for (auto& [n, _] : s) candidates.push_back(n);
    for (int g = 0; g < kGlobalCount; ++g) candidates.push_back(globalInfo(Global(g)).name);
    for (auto& b : allBuiltins()) candidates.push_back(b.name);
    for (auto& [n, _] : topFunctions_) candidates.push_back(n);
    for (const char* k :
         {"float", "string", "color", "point", "vector", "normal", "matrix", "void", "uniform",
          "varying", "output", "PI", "illuminance", "illuminate", "solar", "calculatenormal"})
      candidates.push_back(k);
    std::string best;
    int bestD = 1 << 30;
    for (auto& c : candidates) {
      int d = editDistance(name, c);
      bool caseOnly = name.size() == c.size() &&
                      std::equal(name.begin(), name.end(), c.begin(), [](char a, char b) {
                        return std::tolower(static_cast<unsigned char>(a)) ==
                               std::tolower(static_cast<unsigned char>(b));
                      });
      if (caseOnly) d = 0;
      if (d < bestD) {
        bestD = d;
        best = c;
      }
    }
    size_t limit = std::max<size_t>(1, name.size() / 3);
    if (!best.empty() && best != name && static_cast<size_t>(bestD) <= limit)
      return "; did you mean '" + best + "'?";
    return "";
  }

  // ---- functions
  void checkShader(Function& f) {
    pushScope();
    // Parameters: defaults are evaluated in order, each seeing the earlier ones.
    uint32_t nparams = static_cast<uint32_t>(f.params.size());
    cs_.maskWords = (nparams + 31) / 32;
    uint32_t offset = abi::kInstanceMatrixWords + cs_.maskWords;
    for (auto& p : f.params) {
      Symbol* s = newSymbol(p.name, p.type, SymKind::ShaderParam, p.loc);
      s->varying = p.storage == Storage::Varying;
      s->output = p.output;
      s->paramIndex = static_cast<int>(cs_.params.size());
      s->glsl = "p" + std::to_string(cs_.params.size()) + "_" + glslSafe(p.name);
      p.sym = s;
      shaderParams_.push_back(s);
      if (p.type.arrayLen < 0) d_.error(p.loc, "shader parameter arrays need a length");
      if (!p.init) {
        d_.error(p.loc, "shader parameter '" + p.name + "' needs a default value");
      } else {
        checkInit(p, *s);
      }
      ParamInfo info;
      info.name = p.name;
      info.type = p.type;
      info.varying = s->varying;
      info.output = p.output;
      info.offset = offset;
      info.decl = &p;
      info.sym = s;
      fillDefault(info, p.init.get());
      int n = componentCount(p.type.base) * std::max(1, p.type.arrayLen);
      offset += static_cast<uint32_t>(n);
      cs_.params.push_back(std::move(info));
      declare(s);
    }
    cs_.recordWords = offset;
    currentFunction_ = &f;
    checkStmt(*f.body);
    validateMasked(*f.body, false);
    currentFunction_ = nullptr;
    popScope();
    for (size_t i = 0; i < cs_.params.size(); ++i) {
      ParamInfo& p = cs_.params[i];
      p.perInstanceDefault = !p.decl->init || instanceConstant(*p.decl->init, [&](const Symbol* s) {
        return s->kind == SymKind::ShaderParam && s->paramIndex >= 0 &&
               static_cast<size_t>(s->paramIndex) < i &&
               cs_.params[static_cast<size_t>(s->paramIndex)].perInstanceDefault;
      });
    }
    // Fold before hoisting, so that constants do not take record slots. Only a tree
    // without errors is folded.
    if (fold_ && d_.errorCount() == 0) {
      FoldStats a = fold(cs_.program);
      FoldStats b = cs_.library ? fold(*cs_.library) : FoldStats{};
      cs_.constantsFolded = a.folded + b.folded;
      cs_.branchesRemoved = a.branchesRemoved + b.branchesRemoved;
    }
    if (hoist_) hoistUniforms(f);
    if (cls_ == ShaderClass::Light) cs_.categoryWord = cs_.recordWords++;
    if (cls_ == ShaderClass::Light && !f.usesLightStatement) cs_.ambientLight = true;
    cs_.usesIlluminance = f.usesIlluminance;
  }

  void fillDefault(ParamInfo& info, const Expr* e) {
    if (!e) return;
    std::vector<float> v;
    std::function<bool(const Expr*)> flatten = [&](const Expr* x) -> bool {
      switch (x->kind) {
        case ExprKind::Number:
          v.push_back(static_cast<float>(x->number));
          return true;
        case ExprKind::Unary:
          if (x->name == "-" && x->kids[0]->kind == ExprKind::Number) {
            v.push_back(-static_cast<float>(x->kids[0]->number));
            return true;
          }
          return false;
        case ExprKind::Tuple:
        case ExprKind::ArrayInit:
          for (auto& k : x->kids)
            if (!flatten(k.get())) return false;
          return true;
        case ExprKind::Cast:
          if (x->hasSpace && !(x->kids[1]->name == "rgb" || x->kids[1]->name == "current" ||
                               x->kids[1]->name == "camera"))
            return false;
          return flatten(x->kids[0].get());
        default:
          return false;
      }
    };
    if (e->kind == ExprKind::String) {
      info.stringDefault = e->name;
      return;
    }
    if (flatten(e)) {
      int per = componentCount(info.type.base);
      int n = per * std::max(1, info.type.arrayLen);
      if (static_cast<int>(v.size()) == 1 && n > 1 && info.type.base != Base::Matrix)
        v.assign(static_cast<size_t>(n), v[0]);
      if (info.type.base == Base::Matrix && v.size() == 1) {
        float d = v[0];
        v.assign(16, 0.f);
        v[0] = v[5] = v[10] = v[15] = d;
      }
      if (static_cast<int>(v.size()) == n) info.constDefault = v;
    }
    if (!info.constDefault) info.defaultText = exprText(*e);
  }

  void checkInit(VarDecl& v, Symbol& s) {
    Expr& e = *v.init;
    if (e.kind == ExprKind::ArrayInit) {
      if (!v.type.isArray()) {
        d_.error(e.loc, "a {...} initialiser needs an array variable");
        return;
      }
      if (static_cast<int>(e.kids.size()) != v.type.arrayLen)
        d_.error(e.loc, "array '" + v.name + "' has " + std::to_string(v.type.arrayLen) +
                            " elements but the initialiser has " + std::to_string(e.kids.size()));
      bool vary = false;
      for (auto& k : e.kids) {
        checkExpr(*k);
        vary |= k->varying;
        expectConvertible(*k, v.type.element(), "array element");
      }
      e.type = v.type;
      e.varying = vary;
    } else {
      e.hint = v.type;
      checkExpr(e);
      expectConvertible(e, v.type, "initialiser of '" + v.name + "'");
    }
    if (!s.varying && e.varying && canBeUniform(e)) makeUniform(e);
    if (!s.varying && e.varying)
      d_.error(e.loc, "cannot initialise uniform '" + v.name + "' with a varying value");
  }

  void expectConvertible(const Expr& e, const Type& to, const std::string& what) {
    if (!convertible(e.type, to))
      d_.error(e.loc,
               "type mismatch: " + what + " expects " + typeName(to) + ", not " + typeName(e.type));
  }

  void checkFunction(Function& f) {
    if (f.checked) return;
    f.checked = true;
    f.glslName = "fn_" + glslSafe(f.name) + "_" + std::to_string(fnCounter_++);
    // A function sees the globals and the top-level functions, not its caller's locals.
    auto savedScopes = std::move(scopes_);
    scopes_.clear();
    pushScope();
    Function* savedFn = currentFunction_;
    int savedDivergent = divergentDepth_;
    divergentDepth_ = 0;
    auto savedFlow = std::move(flowStack_);
    flowStack_.clear();
    int savedVaryingDepth = varyingDepth_, savedIllum = illumDepth_, savedLight = lightDepth_,
        savedLoops = loopDepth_;
    varyingDepth_ = 0;
    loopDepth_ = 0;
    currentFunction_ = &f;
    for (auto& p : f.params) {
      Symbol* s = newSymbol(p.name, p.type, SymKind::FuncParam, p.loc);
      s->varying = p.storage == Storage::Varying;
      s->maybeVarying = p.storage == Storage::Default;
      s->output = p.output;
      s->glsl = "a_" + glslSafe(p.name) + "_" + std::to_string(localCounter_++);
      p.sym = s;
      declare(s);
    }
    checkStmt(*f.body);
    popScope();
    scopes_ = std::move(savedScopes);
    currentFunction_ = savedFn;
    varyingDepth_ = savedVaryingDepth;
    divergentDepth_ = savedDivergent;
    flowStack_ = std::move(savedFlow);
    validateMasked(*f.body, false);
    illumDepth_ = savedIllum;
    lightDepth_ = savedLight;
    loopDepth_ = savedLoops;
    cs_.usedFunctions.push_back(&f);
  }

  // ---- control flow: entering a branch or loop whose condition is (maybe) varying.
  struct FlowEntry {
    Stmt* stmt;
    Expr* expr;
    bool hard;  // a light statement's body: cannot be predicated yet
  };
  struct Flow {
    Checker& c;
    bool vary, div;
    Flow(Checker& ch, bool v, bool d, Stmt* s = nullptr, Expr* e = nullptr, bool hard = false)
        : c(ch), vary(v), div(d || v) {
      c.varyingDepth_ += vary;
      c.divergentDepth_ += div;
      if (div) c.flowStack_.push_back({s, e, hard});
    }
    ~Flow() {
      c.varyingDepth_ -= vary;
      c.divergentDepth_ -= div;
      if (div) c.flowStack_.pop_back();
    }
  };

  // ---- statements
  bool conditionVarying(Expr& c) {
    checkExpr(c);
    if (c.type.base != Base::Bool && c.type.base != Base::Float && c.type.base != Base::Error)
      d_.error(c.loc, "a condition must be a relation or a float, not " + typeName(c.type));
    return c.varying;
  }

  void checkStmt(Stmt& s) {
    switch (s.kind) {
      case StmtKind::Block:
        pushScope();
        for (auto& b : s.body) checkStmt(*b);
        popScope();
        break;
      case StmtKind::Expr:
        checkExpr(*s.exprs[0]);
        break;
      case StmtKind::Decl:
        for (auto& v : s.decls) {
          if (v.isExtern) {
            Symbol* outer = lookupExtern(v.name);
            if (!outer) {
              d_.error(v.loc, "extern '" + v.name + "' does not name a variable of an " +
                                  "enclosing function, a global or a shader parameter" +
                                  suggest(v.name));
            } else {
              if (outer->type != v.type &&
                  !(isPointLike(outer->type.base) && isPointLike(v.type.base)))
                d_.error(v.loc, "extern '" + v.name + "' is declared " + typeName(v.type) +
                                    " but the variable is " + typeName(outer->type));
              v.sym = outer;
              scopes_.back()[v.name] = outer;
              bool local = outer->kind == SymKind::Local || outer->kind == SymKind::FuncParam;
              if (local && currentFunction_ && outer->owner != currentFunction_ &&
                  std::find(currentFunction_->externs.begin(), currentFunction_->externs.end(),
                            outer) == currentFunction_->externs.end())
                currentFunction_->externs.push_back(outer);
            }
            continue;
          }
          Symbol* sym = newSymbol(v.name, v.type, SymKind::Local, v.loc);
          sym->varying = v.storage != Storage::Uniform;
          sym->glsl = "v_" + glslSafe(v.name) + "_" + std::to_string(localCounter_++);
          v.sym = sym;
          if (v.init) checkInit(v, *sym);
          if (v.init && v.type == T(Base::String) &&
              (v.init->kind == ExprKind::String || v.init->kind == ExprKind::Call))
            sym->constString = v.init.get();
          declare(sym);
        }
        break;
      case StmtKind::If: {
        bool vary = conditionVarying(*s.exprs[0]);
        Flow flow(*this, vary, mayVary(*s.exprs[0]), &s);
        for (auto& b : s.body) checkScoped(*b);
        break;
      }
      case StmtKind::While:
      case StmtKind::For: {
        if (s.kind == StmtKind::For && s.exprs[0]) checkExpr(*s.exprs[0]);
        Expr* cond = s.kind == StmtKind::While ? s.exprs[0].get() : s.exprs[1].get();
        bool vary = cond ? conditionVarying(*cond) : false;
        Flow flow(*this, vary, cond && mayVary(*cond), &s);
        ++loopDepth_;
        if (s.kind == StmtKind::For && s.exprs[2]) checkExpr(*s.exprs[2]);
        checkScoped(*s.body[0]);
        --loopDepth_;
        break;
      }
      case StmtKind::Break:
      case StmtKind::Continue:
        if (loopDepth_ == 0 && illumDepth_ == 0)
          d_.error(s.loc, std::string(s.kind == StmtKind::Break ? "break" : "continue") +
                              " outside a loop");
        else if (s.level > loopDepth_ + (illumDepth_ > 0 ? 1 : 0))
          d_.error(s.loc, "there are only " + std::to_string(loopDepth_) +
                              " enclosing loops for this level " + std::to_string(s.level));
        break;
      case StmtKind::Return:
        if (!currentFunction_ || currentFunction_->shaderClass != ShaderClass::None) {
          if (!s.exprs.empty()) d_.error(s.loc, "a shader cannot return a value");
        } else if (currentFunction_->ret.base == Base::Void) {
          if (!s.exprs.empty()) d_.error(s.loc, "a void function cannot return a value");
        } else if (s.exprs.empty()) {
          d_.error(s.loc, "function '" + currentFunction_->name + "' must return a " +
                              typeName(currentFunction_->ret));
        } else {
          s.exprs[0]->hint = currentFunction_->ret;
          checkExpr(*s.exprs[0]);
          expectConvertible(*s.exprs[0], currentFunction_->ret, "return value");
        }
        break;
      case StmtKind::Illuminance:
        checkIlluminance(s);
        break;
      case StmtKind::Illuminate:
      case StmtKind::Solar:
        checkLightStatement(s);
        break;
      case StmtKind::FuncDef:
        // Nested functions are visible from here on in the enclosing scope, and see
        // its variables through extern.
        nestedFunctions_[s.func->name].push_back(s.func.get());
        nestedParent_[s.func.get()] = currentFunction_;
        defScopes_[s.func.get()] = scopes_;
        if (currentFunction_) defScopes_[s.func.get()].push_back({});
        break;
      case StmtKind::Empty:
        break;
    }
  }
  void checkScoped(Stmt& s) {
    pushScope();
    checkStmt(s);
    popScope();
  }

  void checkIlluminance(Stmt& s) {
    const char* rule =
        "illuminance is allowed only in surface and volume shaders and the functions they call";
    if (cls_ != ShaderClass::Surface && cls_ != ShaderClass::Volume)
      d_.error(s.loc, std::string(rule) + " (this is a " + className(cls_) + " shader)");
    if (illumDepth_ > 0) d_.error(s.loc, "illuminance statements cannot be nested");
    size_t n = s.exprs.size();
    size_t first = 0;
    if (n > 0) {
      checkExpr(*s.exprs[0]);
      if (s.exprs[0]->type.base == Base::String) first = 1;
    }
    size_t rest = n - first;
    if (rest != 1 && rest != 3)
      d_.error(s.loc,
               "illuminance takes ([string category,] point position [, vector axis, "
               "float angle])");
    for (size_t i = first; i < n; ++i) {
      checkExpr(*s.exprs[i]);
      Type want = i == first ? T(Base::Point) : i == first + 1 ? T(Base::Vector) : T(Base::Float);
      expectConvertible(*s.exprs[i], want, "illuminance argument");
    }
    if (first == 1 && s.exprs[0]->kind != ExprKind::String)
      d_.warning(s.exprs[0]->loc,
                 "a light category that is not a string constant cannot be matched yet: every "
                 "light is used");
    if (currentFunction_) currentFunction_->usesIlluminance = true;
    ++illumDepth_;
    {
      // The body runs for the lit points only: varying flow, predicated when it takes
      // derivatives.
      Flow flow(*this, true, true, &s);
      checkScoped(*s.body[0]);
    }
    --illumDepth_;
  }

  void checkLightStatement(Stmt& s) {
    bool solar = s.kind == StmtKind::Solar;
    const char* name = solar ? "solar" : "illuminate";
    if (cls_ != ShaderClass::Light)
      d_.error(s.loc, std::string(name) + " is allowed only in light shaders (this is a " +
                          className(cls_) + " shader)");
    if (lightDepth_ > 0) d_.error(s.loc, "illuminate and solar statements cannot be nested");
    size_t n = s.exprs.size();
    bool ok = solar ? (n == 0 || n == 2) : (n == 1 || n == 3);
    if (!ok)
      d_.error(s.loc, solar ? "solar takes () or (vector axis, float angle)"
                            : "illuminate takes (point from [, vector axis, float angle])");
    for (size_t i = 0; i < n; ++i) {
      checkExpr(*s.exprs[i]);
      size_t k = solar ? i + 1 : i;
      Type want = k == 0 ? T(Base::Point) : k == 1 ? T(Base::Vector) : T(Base::Float);
      expectConvertible(*s.exprs[i], want, std::string(name) + " argument");
    }
    if (currentFunction_) currentFunction_->usesLightStatement = true;
    ++lightDepth_;
    {
      // The body runs for the points inside the cone: predicated when it takes
      // derivatives.
      Flow flow(*this, true, true, &s);
      checkScoped(*s.body[0]);
    }
    --lightDepth_;
  }

  // ---- expressions
  void markGlobal(const Symbol* s, bool write, SourceLoc loc) {
    if (!s || s->kind != SymKind::Global) return;
    Global g = static_cast<Global>(s->global);
    bool inShader = currentFunction_ && currentFunction_->shaderClass != ShaderClass::None;
    if (write) {
      if (!classWrites(cls_, g))
        d_.error(loc,
                 std::string("a ") + className(cls_) + " shader cannot write '" + s->name + "'");
      cs_.globalsWritten |= globalBit(g);
    } else {
      if (cls_ == ShaderClass::Imager && (g == Global::s || g == Global::t)) {
        // Not an imager variable in RI spec 3.2, but older renderers offered it and
        // imagers use it: the pixel's position in NDC.
        if (!imagerStWarned_)
          d_.warning(loc, std::string("'") + s->name +
                              "' is not an imager variable in RI spec 3.2; slvk gives the "
                              "pixel's NDC coordinate");
        imagerStWarned_ = true;
      } else if (!classReads(cls_, g)) {
        d_.error(loc, std::string("'") + s->name + "' is not available in " + className(cls_) +
                          " shaders");
      }
      cs_.globalsRead |= globalBit(g);
      if (currentFunction_ && s->varying) currentFunction_->readsVarying = true;
    }
    // L and Cl exist only inside the light statements; check that in the shader body.
    if (inShader && (g == Global::L || g == Global::Cl || g == Global::Ol)) {
      if (cls_ == ShaderClass::Surface && illumDepth_ == 0)
        d_.error(loc, "'" + s->name + "' can be used only inside an illuminance statement");
      if (cls_ == ShaderClass::Light && g == Global::L && lightDepth_ == 0)
        d_.error(loc, "'L' can be used only inside illuminate or solar");
    }
  }

  void error(Expr& e, const std::string& msg) {
    d_.error(e.loc, msg);
    e.type = T(Base::Error);
  }

  void checkExpr(Expr& e) {
    switch (e.kind) {
      case ExprKind::Number:
        e.type = T(Base::Float);
        e.varying = false;
        break;
      case ExprKind::String:
        e.type = T(Base::String);
        e.varying = false;
        st_.intern(e.name);
        if (std::find(cs_.strings.begin(), cs_.strings.end(), e.name) == cs_.strings.end())
          cs_.strings.push_back(e.name);
        break;
      case ExprKind::Ident: {
        Symbol* s = lookup(e.name);
        if (!s) {
          error(e, "unknown identifier '" + e.name + "'" + suggest(e.name));
          return;
        }
        e.sym = s;
        e.type = s->type;
        e.varying = s->varying;
        markGlobal(s, false, e.loc);
        break;
      }
      case ExprKind::Index: {
        checkExpr(*e.kids[0]);
        checkExpr(*e.kids[1]);
        const Type& bt = e.kids[0]->type;
        if (bt.base == Base::Error) {
          e.type = bt;
          return;
        }
        if (bt.base == Base::String && channelAllowed_) {
          // texture("map"[1], ...): the channel to start from.
          e.type = bt;
          e.varying = e.kids[0]->varying;
          return;
        }
        if (!bt.isArray()) {
          error(e, "'[]' needs an array, not " + typeName(bt));
          return;
        }
        if (e.kids[1]->type.base != Base::Float)
          error(*e.kids[1], "an array index must be a float");
        e.type = bt.element();
        e.varying = e.kids[0]->varying || e.kids[1]->varying;
        break;
      }
      case ExprKind::Call:
        checkCall(e);
        break;
      case ExprKind::Unary: {
        checkExpr(*e.kids[0]);
        const Type& t = e.kids[0]->type;
        e.varying = e.kids[0]->varying;
        if (t.base == Base::Error) {
          e.type = t;
        } else if (e.name == "!") {
          if (t.base != Base::Bool && t.base != Base::Float)
            error(e, "'!' needs a relation, not " + typeName(t));
          else
            e.type = T(Base::Bool);
        } else if (!isNumeric(t.base) && t.base != Base::Matrix) {
          error(e, "cannot negate a " + typeName(t));
        } else {
          e.type = t;
        }
        break;
      }
      case ExprKind::Binary:
        checkBinary(e);
        break;
      case ExprKind::Ternary: {
        bool vary = conditionVarying(*e.kids[0]);
        {
          Flow flow(*this, vary, mayVary(*e.kids[0]), nullptr, &e);
          checkExpr(*e.kids[1]);
          checkExpr(*e.kids[2]);
        }
        e.varying = e.kids[0]->varying || e.kids[1]->varying || e.kids[2]->varying;
        Type a = e.kids[1]->type, b = e.kids[2]->type;
        if (convertible(b, a) && a.base != Base::Float)
          e.type = a;
        else if (convertible(a, b))
          e.type = b;
        else
          error(e, "the branches of '?:' have different types: " + typeName(a) + " and " +
                       typeName(b));
        if (e.type.base == Base::Triple) e.type = T(Base::Point);
        break;
      }
      case ExprKind::Assign:
        checkAssign(e);
        break;
      case ExprKind::Tuple: {
        bool vary = false;
        for (auto& k : e.kids) {
          checkExpr(*k);
          vary |= k->varying;
          if (k->type.base != Base::Float && k->type.base != Base::Error)
            error(*k, "tuple components must be floats, not " + typeName(k->type));
        }
        e.varying = vary;
        e.type = T(e.kids.size() == 16 ? Base::Matrix : Base::Triple);
        break;
      }
      case ExprKind::Cast:
        checkCast(e);
        break;
      case ExprKind::ArrayInit:
        error(e, "a {...} initialiser can only initialise an array");
        break;
    }
  }

  void checkCast(Expr& e) {
    Expr& x = *e.kids[0];
    x.hint = e.castType;
    checkExpr(x);
    if (e.hasSpace) checkExpr(*e.kids[1]);
    e.varying = x.varying;
    Base to = e.castType.base;
    Base from = x.type.base;
    e.type = e.castType;
    if (from == Base::Error) return;
    if (e.hasSpace) {
      const std::string& space = e.kids[1]->name;
      static const char* spaces[] = {"rgb", "hsv", "hsl", "xyz", "XYZ", "xyY", "YIQ"};
      if (to == Base::Color && e.kids[1]->kind == ExprKind::String &&
          std::find(std::begin(spaces), std::end(spaces), space) == std::end(spaces))
        d_.error(e.kids[1]->loc,
                 "unknown colour space '" + space + "' (known: rgb hsv hsl xyz xyY YIQ)");
      if (to == Base::Float || to == Base::String)
        error(e, "a " + typeName(e.castType) + " cast cannot name a space");
      if (to == Base::Matrix && from != Base::Float && from != Base::Matrix)
        error(e, "a matrix with a space needs a float or 16 floats");
    }
    if (from == to) return;
    if (to == Base::Float && from == Base::Bool) return;
    if (to == Base::String || from == Base::String || to == Base::Float) {
      error(e, "cannot cast " + typeName(x.type) + " to " + typeName(e.castType));
      return;
    }
    if (!convertible(x.type, e.castType) && !(isTriple(from) && isTriple(to)))
      error(e, "cannot cast " + typeName(x.type) + " to " + typeName(e.castType));
  }

  Type arithmetic(Expr& e, const Type& a, const Type& b) {
    const std::string& op = e.name;
    if (a.isArray() || b.isArray()) {
      error(e, "operator '" + op + "' does not apply to arrays");
      return T(Base::Error);
    }
    Base x = a.base, y = b.base;
    if (x == Base::Matrix || y == Base::Matrix) {
      if (x == Base::Matrix && y == Base::Matrix && (op == "*" || op == "/")) return a;
      if ((x == Base::Float || y == Base::Float) && op != "-" && op != "+") return T(Base::Matrix);
      error(e, "operator '" + op + "' cannot combine " + typeName(a) + " and " + typeName(b));
      return T(Base::Error);
    }
    if (!isNumeric(x) || !isNumeric(y)) {
      error(e, "operator '" + op + "' cannot combine " + typeName(a) + " and " + typeName(b));
      return T(Base::Error);
    }
    if (x == Base::Float) return b;
    if (y == Base::Float) return a;
    if (x == Base::Triple) return b;
    if (y == Base::Triple) return a;
    if ((x == Base::Color) != (y == Base::Color)) {
      error(e, "operator '" + op + "' cannot combine " + typeName(a) + " and " + typeName(b));
      return T(Base::Error);
    }
    if (x == y) return (x == Base::Point && op == "-") ? T(Base::Vector) : a;
    if (x == Base::Point || y == Base::Point) return T(Base::Point);
    return T(Base::Vector);
  }

  void checkBinary(Expr& e) {
    checkExpr(*e.kids[0]);
    // The right side of && and || runs only where the left side allows.
    bool logical = e.name == "&&" || e.name == "||";
    {
      Flow flow(*this, logical && e.kids[0]->varying, logical && mayVary(*e.kids[0]), nullptr, &e);
      checkExpr(*e.kids[1]);
    }
    const Type a = e.kids[0]->type, b = e.kids[1]->type;
    e.varying = e.kids[0]->varying || e.kids[1]->varying;
    if (a.base == Base::Error || b.base == Base::Error) {
      e.type = T(Base::Error);
      return;
    }
    const std::string& op = e.name;
    if (op == "&&" || op == "||") {
      for (auto* k : {e.kids[0].get(), e.kids[1].get()})
        if (k->type.base != Base::Bool && k->type.base != Base::Float)
          error(*k, "'" + op + "' needs relations, not " + typeName(k->type));
      e.type = T(Base::Bool);
      return;
    }
    if (op == "==" || op == "!=") {
      bool ok = convertible(a, b) || convertible(b, a) || (isTriple(a.base) && isTriple(b.base));
      if (!ok || a.isArray())
        error(e, "cannot compare " + typeName(a) + " and " + typeName(b));
      else
        e.type = T(Base::Bool);
      return;
    }
    if (op == "<" || op == ">" || op == "<=" || op == ">=") {
      if (a.base != Base::Float || b.base != Base::Float)
        error(e,
              "operator '" + op + "' compares floats, not " + typeName(a) + " and " + typeName(b));
      else
        e.type = T(Base::Bool);
      return;
    }
    if (op == ".") {
      if (!isTriple(a.base) || !isTriple(b.base) || a.isArray() || b.isArray())
        error(e, "'.' (dot product) needs two points, vectors, normals or colours, not " +
                     typeName(a) + " and " + typeName(b));
      else
        e.type = T(Base::Float);
      return;
    }
    if (op == "^") {
      if (!isTriple(a.base) || !isTriple(b.base) || a.base == Base::Color ||
          b.base == Base::Color || a.isArray() || b.isArray())
        error(e, "'^' (cross product) needs two points, vectors or normals, not " + typeName(a) +
                     " and " + typeName(b));
      else
        e.type = T(Base::Vector);
      return;
    }
    e.type = arithmetic(e, a, b);
  }

  void checkLvalue(Expr& lhs, Expr& rhs, SourceLoc loc) {
    Expr* base = &lhs;
    while (base->kind == ExprKind::Index) base = base->kids[0].get();
    Symbol* s = base->sym;
    if (!s) return;
    ++s->writes;
    if (s->kind == SymKind::Constant) d_.error(loc, "cannot assign to the constant " + s->name);
    if (s->kind == SymKind::Global) markGlobal(s, true, loc);
    if (!s->varying && !s->maybeVarying) {
      // random() takes the storage of what it is assigned to: a uniform variable gets
      // one value per grid.
      if (rhs.varying && &rhs != &lhs && canBeUniform(rhs)) makeUniform(rhs);
      if (rhs.varying)
        d_.error(loc, "cannot assign a varying value to uniform variable '" + s->name + "'");
      else if (varyingDepth_ > 0)
        d_.error(loc,
                 "cannot assign to uniform variable '" + s->name + "' under a varying condition");
      else if (lhs.kind == ExprKind::Index && lhs.kids[1]->varying)
        d_.error(loc, "cannot index uniform array '" + s->name + "' with a varying index");
    }
  }

  void checkAssign(Expr& e) {
    Expr& lhs = *e.kids[0];
    Expr& rhs = *e.kids[1];
    // A plain "x = ..." does not read x.
    uint32_t readBefore = cs_.globalsRead;
    checkExpr(lhs);
    if (e.name == "=" && lhs.kind == ExprKind::Ident) cs_.globalsRead = readBefore;
    rhs.hint = lhs.type.element();
    checkExpr(rhs);
    e.type = lhs.type;
    e.varying = lhs.varying || rhs.varying;
    if (lhs.type.base == Base::Error || rhs.type.base == Base::Error) return;
    if (e.name == "=") {
      expectConvertible(rhs, lhs.type, "assignment to '" + lhsName(lhs) + "'");
    } else {
      Expr tmp;
      tmp.kind = ExprKind::Binary;
      tmp.loc = e.loc;
      tmp.name = e.name.substr(0, 1);
      Type r = arithmetic(tmp, lhs.type, rhs.type);
      if (tmp.type.base == Base::Error && r.base == Base::Error) {
        d_.error(e.loc, "operator '" + e.name + "' cannot combine " + typeName(lhs.type) + " and " +
                            typeName(rhs.type));
      } else if (!convertible(r, lhs.type)) {
        d_.error(e.loc, "type mismatch: '" + e.name + "' gives " + typeName(r) +
                            " which cannot be stored in " + typeName(lhs.type));
      }
    }
    checkLvalue(lhs, rhs, e.loc);
  }
  static std::string lhsName(const Expr& e) {
    const Expr* b = &e;
    while (b->kind == ExprKind::Index) b = b->kids[0].get();
    return b->name;
  }

  // Builtin overloads: each argument must convert to its parameter; generic T
  // binds to the first non-float argument. The match with the fewest conversions wins.
  bool matchSignature(const Signature& s, std::vector<ExprPtr>& args, int& cost, Type& ret) {
    size_t np = s.params.size();
    if (s.variadic ? args.size() < np : args.size() != np) return false;
    Type generic = T(Base::Float);
    bool bound = false;
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& l = s.params[std::min(i, np - 1)];
      const Type& at = args[i]->type;
      if (at.isArray()) return false;
      if (l == "T" || l == "P") {
        bool ok = l == "T" ? isNumeric(at.base) : isTriple(at.base) && at.base != Base::Color;
        if (at.base == Base::Error) ok = true;
        if (!ok) return false;
        if (at.base != Base::Float && at.base != Base::Error) {
          if (!bound) {
            generic = at.base == Base::Triple ? T(l == "T" ? Base::Color : Base::Point) : at;
            bound = true;
          } else if (!convertible(at, generic)) {
            return false;
          } else if (at.base != generic.base) {
            cost += 1;
          }
        } else if (l == "P" && at.base == Base::Float) {
          return false;
        }
        continue;
      }
      Type want = letterType(l);
      if (at.base == want.base) continue;
      if (!convertible(at, want)) return false;
      cost += (at.base == Base::Float || at.base == Base::Triple) ? 1 : 2;
    }
    // Generic arguments that were floats promote to the bound type.
    if (bound)
      for (size_t i = 0; i < args.size(); ++i) {
        const std::string& l = s.params[std::min(i, np - 1)];
        if ((l == "T" || l == "P") && args[i]->type.base == Base::Float) cost += 1;
      }
    if (s.ret == "T" || s.ret == "P")
      ret = generic;
    else
      ret = letterType(s.ret);
    return true;
  }

  // Declarations at the top of the shader body whose value is the same for every point
  // of an instance, and that nothing writes afterwards, move to the record.
  void hoistUniforms(Function& f) {
    std::set<const Symbol*> hoisted;
    auto ok = [&](const Symbol* s) {
      if (s->kind == SymKind::ShaderParam)
        return s->paramIndex >= 0 &&
               cs_.params[static_cast<size_t>(s->paramIndex)].perInstanceDefault;
      return hoisted.count(s) != 0;
    };
    for (auto& st : f.body->body) {
      if (st->kind != StmtKind::Decl) continue;
      for (auto& v : st->decls) {
        if (v.isExtern || !v.init || !v.sym || v.type.isArray() || v.sym->writes != 0 ||
            v.init->kind == ExprKind::ArrayInit || v.init->varying || v.output)
          continue;
        if (!instanceConstant(*v.init, ok)) continue;
        cs_.hoisted.push_back({&v, cs_.recordWords});
        cs_.recordWords += static_cast<uint32_t>(componentCount(v.type.base));
        hoisted.insert(v.sym);
      }
    }
  }

  // An extern name: the scopes where the current (nested) function was defined, then
  // the globals and shader parameters.
  Symbol* lookupExtern(const std::string& name) {
    if (Symbol* s = lookup(name)) return s;
    auto it = currentFunction_ ? defScopes_.find(currentFunction_) : defScopes_.end();
    if (it == defScopes_.end()) return nullptr;
    for (auto sc = it->second.rbegin(); sc != it->second.rend(); ++sc) {
      auto f = sc->find(name);
      if (f != sc->end()) return f->second;
    }
    for (auto& p : shaderParams_)
      if (p->name == name) return p;
    return nullptr;
  }

  // A nested function that calls another takes over the callee's externs that are not
  // its own locals, so that each call site can pass them on.
  void closeExterns() {
    bool changed = true;
    while (changed) {
      changed = false;
      for (Function* f : cs_.usedFunctions)
        for (Function* g : f->callees)
          for (Symbol* s : g->externs)
            if (s->owner != f &&
                std::find(f->externs.begin(), f->externs.end(), s) == f->externs.end()) {
              f->externs.push_back(s);
              changed = true;
            }
    }
  }

  // Nested functions are visible in the function that defines them (and in what it
  // nests), innermost first: two functions may each nest their own "integral".
  std::vector<Function*> findFunctions(const std::string& name) {
    std::vector<Function*> r;
    auto it = nestedFunctions_.find(name);
    if (it != nestedFunctions_.end()) {
      for (const Function* scope = currentFunction_; scope;) {
        for (Function* f : it->second)
          if (nestedParent_[f] == scope) r.push_back(f);
        auto p = nestedParent_.find(scope);
        scope = p == nestedParent_.end() ? nullptr : p->second;
      }
    }
    auto jt = topFunctions_.find(name);
    if (jt != topFunctions_.end()) r.insert(r.end(), jt->second.begin(), jt->second.end());
    return r;
  }

  // Builtins whose subsystem does not exist yet (texture maps, ray tracing): they
  // compile, warn once per shader, and give the documented fallback value.
  bool checkFallback(Expr& e) {
    struct Fallback {
      const char* name;
      bool colorResult;  // float unless the context asks for a colour
      const char* value;
      const char* subsystem;
    };
    static const Fallback table[] = {
        {"texture", true, "0", "texture maps"},
        {"environment", true, "0", "environment maps"},
        {"shadow", false, "0 (unshadowed)", "shadow maps"},
        {"textureinfo", false, "0 (no information)", "texture maps"},
        {"bump", false, "a zero vector", "bump maps"},
        {"trace", true, "colour 0", "ray tracing"},
        {"occlusion", false, "0 (unoccluded)", "ray tracing"},
        {"transmission", true, "colour 1 (fully transmitted)", "ray tracing"},
        {"indirectdiffuse", true, "colour 0", "ray tracing"},
        {"rayinfo", false, "0 (no information)", "ray tracing"},
        {"raylevel", false, "0", "ray tracing"},
        {"isshadowray", false, "0", "ray tracing"},
    };
    const Fallback* f = nullptr;
    for (const auto& x : table)
      if (e.name == x.name) f = &x;
    if (!f) return false;
    for (size_t i = 0; i < e.kids.size(); ++i) {
      channelAllowed_ = i == 0;
      checkExpr(*e.kids[i]);
      channelAllowed_ = false;
    }
    Base want = e.hint.element().base;
    if (e.name == "bump")
      e.type = T(Base::Vector);
    else if (f->colorResult && (want == Base::Color || isPointLike(want)))
      e.type = T(Base::Color);
    else if (e.name == "trace" || e.name == "transmission" || e.name == "indirectdiffuse")
      e.type = T(Base::Color);
    else
      e.type = T(Base::Float);
    e.varying = true;
    e.name = std::string("fallback:") + e.name;
    if (warnedFallbacks_.insert(f->subsystem).second)
      d_.warning(e.loc, "'" + std::string(f->name) + "' needs " + f->subsystem +
                            ", which slvk does not have yet: it returns " + f->value +
                            " (warned once per shader)");
    return true;
  }

  // spline([basis,] x, v1, ..., vn) and spline([basis,] x, array): the values' type
  // (float, colour, point, vector) is the result.
  bool checkSpline(Expr& e) {
    if (e.name != "spline") return false;
    for (auto& a : e.kids) checkExpr(*a);
    e.varying = false;
    for (auto& a : e.kids) e.varying |= a->varying;
    size_t first = 0;
    if (!e.kids.empty() && e.kids[0]->type.base == Base::String) first = 1;
    auto usage = [&] {
      error(e,
            "spline takes ([string basis,] float x, values...) with at least 4 values, or "
            "([string basis,] float x, values[])");
    };
    if (e.kids.size() < first + 2) return usage(), true;
    if (e.kids[first]->type.base != Base::Float)
      return error(*e.kids[first], "the spline parameter must be a float"), true;
    if (e.kids.size() == first + 2) {
      const Type& at = e.kids[first + 1]->type;
      if (!at.isArray() || !isNumeric(at.base) || at.arrayLen < 4) return usage(), true;
      e.type = at.element();
      return true;
    }
    if (e.kids.size() < first + 5) return usage(), true;
    Type t = T(Base::Float);
    for (size_t i = first + 1; i < e.kids.size(); ++i) {
      const Type& a = e.kids[i]->type;
      if (a.isArray() || !isNumeric(a.base)) return usage(), true;
      if (a.base != Base::Float && t.base == Base::Float)
        t = a.base == Base::Triple ? T(Base::Point) : a;
    }
    for (size_t i = first + 1; i < e.kids.size(); ++i)
      if (!convertible(e.kids[i]->type, t))
        return error(*e.kids[i], "spline values must share one type, not " + typeName(t) + " and " +
                                     typeName(e.kids[i]->type)),
               true;
    e.type = t;
    if (first == 1 && e.kids[0]->kind == ExprKind::String) {
      static const char* bases[] = {"catmull-rom", "bezier",  "bspline",
                                    "b-spline",    "hermite", "linear"};
      if (std::find(std::begin(bases), std::end(bases), e.kids[0]->name) == std::end(bases))
        error(*e.kids[0], "unknown spline basis '" + e.kids[0]->name +
                              "' (known: catmull-rom bezier bspline hermite linear)");
    }
    return true;
  }

  // concat, format and match over constant strings fold to constants (strings are
  // uniform ids in kernels and new ones cannot be made on the device). Arguments may
  // be string locals that keep their constant initialiser; that is known only after
  // the whole shader is checked, so folding waits for the end.
  bool checkStringFunction(Expr& e) {
    if (e.name != "concat" && e.name != "format" && e.name != "match") return false;
    for (auto& a : e.kids) checkExpr(*a);
    e.type = T(e.name == "match" ? Base::Float : Base::String);
    e.varying = false;
    if (e.kids.empty() || e.kids[0]->type.base != Base::String)
      return error(e, e.name + " needs a string first argument"), true;
    if (e.name == "match" && (e.kids.size() != 2 || e.kids[1]->type.base != Base::String))
      return error(e, "match takes (string pattern, string subject)"), true;
    if (e.name == "concat")
      for (auto& a : e.kids)
        if (a->type.base != Base::String) return error(*a, "concat takes strings"), true;
    deferredStrings_.push_back(&e);
    return true;
  }

  // The constant value of a string argument, or null.
  const Expr* constantOf(const Expr& a) const {
    if (a.kind == ExprKind::String || a.kind == ExprKind::Number) return &a;
    if (a.kind == ExprKind::Unary && a.name == "-" && a.kids[0]->kind == ExprKind::Number)
      return &a;
    if (a.kind == ExprKind::Ident && a.sym && a.sym->kind == SymKind::Local && a.sym->writes == 0 &&
        a.sym->constString && a.sym->constString->kind == ExprKind::String)
      return a.sym->constString;
    return nullptr;
  }

  void foldStrings() {
    for (Expr* ep : deferredStrings_) {
      Expr& e = *ep;
      std::vector<const Expr*> vals;
      bool ok = true;
      for (auto& a : e.kids) {
        const Expr* c = constantOf(*a);
        if (!c) {
          error(*a, e.name +
                        "() of values known only when shading is not supported yet: "
                        "its arguments must be constants");
          ok = false;
          break;
        }
        vals.push_back(c);
      }
      if (!ok) continue;
      auto num = [](const Expr& a) {
        return a.kind == ExprKind::Number ? a.number : -a.kids[0]->number;
      };
      if (e.name == "match") {
        bool found = false;
        try {
          found = std::regex_search(vals[1]->name, std::regex(vals[0]->name));
        } catch (const std::regex_error&) {
          error(*e.kids[0], "bad regular expression '" + vals[0]->name + "'");
        }
        e.kind = ExprKind::Number;
        e.number = found ? 1 : 0;
        e.kids.clear();
        continue;
      }
      std::string out;
      if (e.name == "concat") {
        for (auto* v : vals) out += v->name;
      } else {
        const std::string& f = vals[0]->name;
        size_t arg = 1;
        for (size_t i = 0; i < f.size(); ++i) {
          if (f[i] != '%' || i + 1 >= f.size()) {
            out += f[i];
            continue;
          }
          char c = f[++i];
          if (c == '%') {
            out += '%';
            continue;
          }
          if (arg >= vals.size()) {
            error(e, "format has more % conversions than arguments");
            break;
          }
          const Expr& a = *vals[arg++];
          char buf[64];
          if (c == 's')
            out += a.kind == ExprKind::String ? a.name : std::to_string(num(a));
          else if (c == 'd' || c == 'i')
            std::snprintf(buf, sizeof buf, "%d", static_cast<int>(num(a))), out += buf;
          else
            std::snprintf(buf, sizeof buf, "%g", num(a)), out += buf;
        }
      }
      e.kind = ExprKind::String;
      e.name = out;
      e.kids.clear();
      st_.intern(out);
      if (std::find(cs_.strings.begin(), cs_.strings.end(), out) == cs_.strings.end())
        cs_.strings.push_back(out);
    }
  }

  // printf("format", args...): the format must be a constant; each % conversion takes
  // one argument of a matching kind.
  bool checkPrintf(Expr& e) {
    if (e.name != "printf") return false;
    for (auto& a : e.kids) checkExpr(*a);
    e.type = T(Base::Void);
    e.varying = true;
    e.builtin = findBuiltin("printf");
    e.overload = 0;
    if (e.kids.empty() || e.kids[0]->kind != ExprKind::String)
      return error(e, "printf needs a string constant format"), true;
    size_t args = 0;
    const std::string& f = e.kids[0]->name;
    for (size_t i = 0; i + 1 < f.size(); ++i)
      if (f[i] == '%') {
        if (f[i + 1] == '%') {
          ++i;
          continue;
        }
        ++args;
      }
    if (args != e.kids.size() - 1)
      d_.warning(e.loc, "printf format has " + std::to_string(args) + " conversions but " +
                            std::to_string(e.kids.size() - 1) + " arguments");
    int words = 0;
    for (size_t i = 1; i < e.kids.size(); ++i) {
      const Type& t = e.kids[i]->type;
      if (t.isArray() || t.base == Base::Void || t.base == Base::Error)
        return error(*e.kids[i], "printf cannot print a " + typeName(t)), true;
      words += componentCount(t.base == Base::Bool ? Base::Float : t.base);
    }
    if (words > 13) error(e, "printf arguments take more than 13 words; split the call");
    return true;
  }

  void checkCall(Expr& e) {
    if (e.name == "arraylength") {
      for (auto& a : e.kids) checkExpr(*a);
      e.type = T(Base::Float);
      e.varying = false;
      if (e.kids.size() != 1 || !e.kids[0]->type.isArray()) error(e, "arraylength takes one array");
      return;
    }
    if (checkFallback(e) || checkSpline(e) || checkStringFunction(e) || checkPrintf(e)) return;
    for (auto& a : e.kids) checkExpr(*a);
    bool argsVarying = false;
    for (auto& a : e.kids) argsVarying |= a->varying;
    for (auto& a : e.kids)
      if (a->type.base == Base::Error) {
        e.type = T(Base::Error);
        return;
      }
    // User and library functions first.
    auto fns = findFunctions(e.name);
    for (Function* f : fns) {
      if (f->params.size() != e.kids.size()) continue;
      bool ok = true;
      for (size_t i = 0; i < e.kids.size() && ok; ++i)
        ok = convertible(e.kids[i]->type, f->params[i].type);
      if (!ok) continue;
      checkFunction(*f);
      if (currentFunction_) currentFunction_->callees.push_back(f);
      if (f->usesDerivatives) requireUniformFlow(e, "'" + e.name + "' (it takes derivatives)");
      e.func = f;
      e.type = f->ret;
      e.varying = argsVarying || f->usesIlluminance || f->readsVarying;
      if (f->readsVarying && currentFunction_) currentFunction_->readsVarying = true;
      for (size_t i = 0; i < e.kids.size(); ++i)
        if (f->params[i].output) {
          Expr& a = *e.kids[i];
          if (a.kind != ExprKind::Ident && a.kind != ExprKind::Index)
            d_.error(a.loc, "argument " + std::to_string(i + 1) + " of '" + e.name +
                                "' is an output and must be a variable");
          else
            checkLvalue(a, a, a.loc);
        }
      if (f->usesIlluminance && currentFunction_) currentFunction_->usesIlluminance = true;
      if (f->usesIlluminance && cls_ != ShaderClass::Surface && cls_ != ShaderClass::Volume)
        d_.error(e.loc, "'" + e.name +
                            "' uses illuminance, which is allowed only in surface "
                            "and volume shaders");
      return;
    }
    const Builtin* b = findBuiltin(e.name);
    if (!b) {
      if (!fns.empty()) {
        std::string msg = "no function '" + e.name + "' takes (" + argTypes(e) + ")";
        d_.error(e.loc, msg);
        for (Function* f : fns) d_.note(f->loc, "candidate: " + functionText(*f));
      } else {
        d_.error(e.loc, "unknown function '" + e.name + "'" + suggest(e.name));
      }
      e.type = T(Base::Error);
      return;
    }
    int best = -1, bestCost = 1 << 30;
    Type bestRet;
    for (size_t i = 0; i < b->sigs.size(); ++i) {
      int cost = 0;
      Type ret;
      if (!matchSignature(b->sigs[i], e.kids, cost, ret)) continue;
      if (b->polyReturn) {
        // The context picks the result: exactly its type, else one that converts, else float.
        Type want = e.hint.base == Base::Error || e.hint.base == Base::Bool ? T(Base::Float)
                                                                            : e.hint.element();
        if (ret.base != want.base)
          cost += (ret.base != Base::Float && convertible(ret, want)) ? 50 : 100;
      }
      if (cost < bestCost) {
        best = static_cast<int>(i);
        bestCost = cost;
        bestRet = ret;
      }
    }
    if (best < 0) {
      std::string msg = "no version of '" + e.name + "' takes (" + argTypes(e) + "); it takes";
      for (size_t i = 0; i < b->sigs.size(); ++i)
        msg += std::string(i ? " or" : "") + " " + signatureText(*b, b->sigs[i]);
      error(e, msg);
      return;
    }
    if (b->neighbours) requireUniformFlow(e, e.name);
    for (size_t i = 0; i < e.kids.size(); ++i)
      if (b->outputs & (1u << i)) {
        Expr& a = *e.kids[i];
        if (a.kind != ExprKind::Ident && a.kind != ExprKind::Index)
          d_.error(a.loc, "argument " + std::to_string(i + 1) + " of '" + e.name +
                              "' is written and must be a variable");
        else
          checkLvalue(a, a, a.loc);
      }
    if (e.name == "ambient") cs_.usesAmbient = true;
    if (e.name == "lightsource") {
      cs_.usesLightsource = true;
      if (cls_ != ShaderClass::Surface && cls_ != ShaderClass::Volume)
        error(e, "lightsource() is available only in surface and volume shaders");
    }
    if ((e.name == "lightsource" || e.name == "surface" || e.name == "attribute" ||
         e.name == "option" || e.name == "rendererinfo") &&
        e.kids[0]->kind != ExprKind::String)
      error(*e.kids[0], e.name + "() needs the name as a string constant");
    e.builtin = b;
    e.overload = best;
    e.type = bestRet;
    e.varying = argsVarying || b->varying;
    for (int g = 0; g < kGlobalCount; ++g)
      if (b->reads & (1u << g)) cs_.globalsRead |= 1u << g;
    if (e.name == "ambient" && cls_ != ShaderClass::Surface && cls_ != ShaderClass::Volume)
      error(e, "ambient() is allowed only in surface and volume shaders");
    // Space names given as literals must be known spaces.
    if (e.name == "transform" || e.name == "vtransform" || e.name == "ntransform") {
      for (auto& a : e.kids)
        if (a->kind == ExprKind::String) st_.intern(a->name);
    }
  }

  // Derivatives exchange values between the points of a grid: the whole grid must
  // reach them together. Masked compilation of varying code around them is to come.
  void requireUniformFlow(const Expr& e, const std::string& what) {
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

  // Is `e` varying only through random() calls (which can be made uniform)?
  static bool canBeUniform(const Expr& e) {
    if (!e.varying) return true;
    if (e.kind == ExprKind::Call && e.builtin && e.name == "random") return true;
    if (e.kind == ExprKind::Ident || e.kind == ExprKind::Assign ||
        (e.kind == ExprKind::Call && (e.func || (e.builtin && e.builtin->varying))))
      return false;
    for (const auto& k : e.kids)
      if (k && !canBeUniform(*k)) return false;
    return true;
  }
  static void makeUniform(Expr& e) {
    if (!e.varying) return;
    if (e.kind == ExprKind::Call && e.name == "random") e.uniformRandom = true;
    for (auto& k : e.kids)
      if (k) makeUniform(*k);
    e.varying = false;
  }

  // What predicated code cannot hold yet: exits of more than one loop. (Returns are
  // predicated: see the code generator's predicatedReturns.)
  void validateMasked(const Stmt& s, bool inside) {
    bool in = inside || s.masked;
    if (in && (s.kind == StmtKind::Break || s.kind == StmtKind::Continue) && s.level > 1)
      d_.error(s.loc,
               "break/continue with a level inside a varying loop that takes derivatives "
               "is not supported yet");
    for (const auto& b : s.body)
      if (b) validateMasked(*b, in);
  }

  static std::string argTypes(const Expr& e) {
    std::string s;
    for (size_t i = 0; i < e.kids.size(); ++i) s += (i ? ", " : "") + typeName(e.kids[i]->type);
    return s;
  }
  static std::string functionText(const Function& f) {
    std::string s = typeName(f.ret) + " " + f.name + "(";
    for (size_t i = 0; i < f.params.size(); ++i)
      s += (i ? "; " : "") + std::string(f.params[i].output ? "output " : "") +
           typeName(f.params[i].type) + " " + f.params[i].name;
    return s + ")";
  }

  CompiledShader& cs_;
  Diagnostics& d_;
  StringTable& st_;
  ShaderClass cls_ = ShaderClass::None;
  std::vector<std::unordered_map<std::string, Symbol*>> scopes_;
  std::map<std::string, std::vector<Function*>> topFunctions_;
  std::map<std::string, std::vector<Function*>> nestedFunctions_;
  std::map<const Function*, const Function*> nestedParent_;  // nested function -> definer
  Symbol* globals_[kGlobalCount] = {};
  Symbol* pi_ = nullptr;
  Function* currentFunction_ = nullptr;
  int varyingDepth_ = 0;    // conditions known varying (for uniform assignment errors)
  int divergentDepth_ = 0;  // conditions that may vary (for barriers)
  std::vector<FlowEntry> flowStack_;
  int illumDepth_ = 0;
  int lightDepth_ = 0;
  int loopDepth_ = 0;
  bool hoist_ = true;
  bool imagerStWarned_ = false;
  bool fold_ = true;
  int fnCounter_ = 0;
  std::map<const Function*, std::vector<std::unordered_map<std::string, Symbol*>>> defScopes_;
  std::vector<Symbol*> shaderParams_;
  std::vector<Expr*> deferredStrings_;
  bool channelAllowed_ = false;
  std::set<std::string> warnedFallbacks_;
  int localCounter_ = 0;
};

}  // namespace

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
