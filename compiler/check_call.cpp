// Calls: user functions and builtin overloads, and the builtins checked by hand
// (fallbacks, splines, string functions, printf).
#include "checker.h"

namespace slc {

bool Checker::matchSignature(const Signature& s, std::vector<ExprPtr>& args, int& cost, Type& ret) {
  size_t np = s.params.size();
  if (s.variadic ? args.size() < np : args.size() != np) return false;
  Type generic = T(Base::Float);
  bool bound = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& l = s.params[std::min(i, np - 1)];
    const Type& at = args[i]->type;
    if (l == "a") {  // a float array of any length
      if (!at.isArray() || at.base != Base::Float) return false;
      continue;
    }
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

bool Checker::checkFallback(Expr& e) {
  struct Fallback {
    const char* name;
    bool colorResult;  // float unless the context asks for a colour
    const char* value;
    const char* subsystem;
  };
  static const Fallback table[] = {
      {"trace", true, "colour 0", "ray tracing"},
      {"occlusion", false, "0 (unoccluded)", "ray tracing"},
      {"transmission", true, "colour 1 (fully transmitted)", "ray tracing"},
      {"indirectdiffuse", true, "colour 0", "ray tracing"},
      {"rayinfo", false, "0 (no information)", "ray tracing"},
      {"raylevel", false, "0", "ray tracing"},
      {"isshadowray", false, "0", "ray tracing"},
      {"visibility", false, "1 (visible)", "ray tracing"},
      {"bake", false, "0 (nothing written)", "baking"},
      {"bake3d", false, "0 (nothing written)", "point clouds"},
      {"texture3d", false, "0 (nothing read: its output arguments keep their values)",
       "point clouds"},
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

bool Checker::checkSpline(Expr& e) {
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

bool Checker::checkStringFunction(Expr& e) {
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

bool Checker::checkPrintf(Expr& e) {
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
  // They run on through as many print records as they need (PrintBuffer).
  if (words > 256) error(e, "printf arguments take more than 256 words; split the call");
  return true;
}

void Checker::checkCall(Expr& e) {
  if (e.name == "arraylength") {
    for (auto& a : e.kids) checkExpr(*a);
    e.type = T(Base::Float);
    e.varying = false;
    if (e.kids.size() != 1 || !e.kids[0]->type.isArray()) error(e, "arraylength takes one array");
    return;
  }
  if (checkMapCall(e) || checkFallback(e) || checkSpline(e) || checkStringFunction(e) ||
      checkPrintf(e))
    return;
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
    if (f->checking) {  // in its own body, or in a function its body calls
      d_.error(e.loc, "'" + e.name + "' calls itself: shading language functions are " +
                          "expanded in place and cannot recurse");
      e.type = T(Base::Error);
      return;
    }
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
  e.builtin = b;
  e.overload = best;
  e.type = bestRet;
  e.varying = argsVarying || b->varying;
  for (int g = 0; g < kGlobalCount; ++g)
    if (b->reads & (1u << g)) cs_.globalsRead |= 1u << g;
  if (b->check) b->check(*this, e);  // the row's own rules
}

std::string Checker::argTypes(const Expr& e) {
  std::string s;
  for (size_t i = 0; i < e.kids.size(); ++i) s += (i ? ", " : "") + typeName(e.kids[i]->type);
  return s;
}

}  // namespace slc
