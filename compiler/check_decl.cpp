// The shader and its functions: parameters, their defaults and record layout, bodies.
#include "checker.h"

namespace slc {

void Checker::run() {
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
      v.erase(std::remove_if(v.begin(), v.end(), [](Function* g) { return g->fromBuiltinLibrary; }),
              v.end());
      // A second body for the same parameter types would never be called.
      auto same = std::find_if(v.begin(), v.end(), [&](Function* g) {
        if (g->params.size() != f->params.size()) return false;
        for (size_t i = 0; i < g->params.size(); ++i)
          if (!(g->params[i].type == f->params[i].type)) return false;
        return true;
      });
      if (same != v.end()) {
        d_.error(f->loc, "function '" + f->name +
                             "' is defined twice with these parameter "
                             "types (first at line " +
                             std::to_string((*same)->loc.line) + ")");
        continue;
      }
      v.push_back(f.get());
    }
  checkShader(*shader);
  foldStrings();
  closeExterns();
  popScope();
}

void Checker::checkShader(Function& f) {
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
    fillDefault(info, p.init.get());
    cs_.paramSources.push_back({&p, s});
    offset += static_cast<uint32_t>(recordWords(p.type));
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
    const VarDecl* decl = cs_.paramSources[i].decl;
    p.perInstanceDefault = !decl->init || instanceConstant(*decl->init, [&](const Symbol* s) {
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

void Checker::fillDefault(ParamInfo& info, const Expr* e) {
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
    int n = recordWords(info.type);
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

void Checker::checkInit(VarDecl& v, Symbol& s) {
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

void Checker::expectConvertible(const Expr& e, const Type& to, const std::string& what) {
  if (!convertible(e.type, to))
    d_.error(e.loc,
             "type mismatch: " + what + " expects " + typeName(to) + ", not " + typeName(e.type));
}

void Checker::checkFunction(Function& f) {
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
  f.checking = true;
  checkStmt(*f.body);
  f.checking = false;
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

std::string Checker::functionText(const Function& f) {
  std::string s = typeName(f.ret) + " " + f.name + "(";
  for (size_t i = 0; i < f.params.size(); ++i)
    s += (i ? "; " : "") + std::string(f.params[i].output ? "output " : "") +
         typeName(f.params[i].type) + " " + f.params[i].name;
  return s + ")";
}

}  // namespace slc
