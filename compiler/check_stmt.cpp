// Statements: blocks, control flow, illuminance, illuminate and solar.
#include "checker.h"

namespace slc {

bool Checker::conditionVarying(Expr& c) {
  checkExpr(c);
  if (c.type.base != Base::Bool && c.type.base != Base::Float && c.type.base != Base::Error)
    d_.error(c.loc, "a condition must be a relation or a float, not " + typeName(c.type));
  return c.varying;
}

void Checker::checkStmt(Stmt& s) {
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
        if (!sym->varying && cs_.demote.count({v.loc.file, v.loc.line, v.loc.col})) {
          sym->varying = true;
          d_.warning(v.loc, "uniform variable '" + v.name +
                                "' is assigned a varying value or under varying control flow: it "
                                "is made varying, as PRMan, BMRT and Aqsis do");
        }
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
      if (s.loc.file >= 0)
        cs_.loopSites.push_back(d_.sources().name(s.loc.file) + ":" + std::to_string(s.loc.line));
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
        d_.error(s.loc,
                 std::string(s.kind == StmtKind::Break ? "break" : "continue") + " outside a loop");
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

void Checker::checkScoped(Stmt& s) {
  pushScope();
  checkStmt(s);
  popScope();
}

void Checker::checkIlluminance(Stmt& s) {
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

void Checker::checkLightStatement(Stmt& s) {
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
  if (solar && n == 0) cs_.omniSolar = true;
  ++lightDepth_;
  {
    // The body runs for the points inside the cone: predicated when it takes
    // derivatives.
    Flow flow(*this, true, true, &s);
    checkScoped(*s.body[0]);
  }
  --lightDepth_;
}

}  // namespace slc
