// Uniform hoisting (expressions per instance move to the record) and string folding.
#include <regex>

#include "checker.h"

namespace slc {

void Checker::hoistUniforms(Function& f) {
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

const Expr* Checker::constantOf(const Expr& a) const {
  if (a.kind == ExprKind::String || a.kind == ExprKind::Number) return &a;
  if (a.kind == ExprKind::Unary && a.name == "-" && a.kids[0]->kind == ExprKind::Number) return &a;
  if (a.kind == ExprKind::Ident && a.sym && a.sym->kind == SymKind::Local && a.sym->writes == 0 &&
      a.sym->constString && a.sym->constString->kind == ExprKind::String)
    return a.sym->constString;
  return nullptr;
}

// An argument of a string made per instance: a uniform shader parameter (a string or
// a float) whose value is known when the instance is made.
static bool instanceValue(const Expr& a, const std::vector<ParamInfo>& params) {
  if (a.kind != ExprKind::Ident || !a.sym || a.sym->kind != SymKind::ShaderParam) return false;
  if (a.sym->varying || a.sym->writes != 0 || a.sym->paramIndex < 0) return false;
  const ParamInfo& p = params[static_cast<size_t>(a.sym->paramIndex)];
  return !p.output && !p.type.isArray() && p.perInstanceDefault &&
         (p.type.base == Base::String || p.type.base == Base::Float);
}

void Checker::foldStrings() {
  for (Expr* ep : deferredStrings_) {
    Expr& e = *ep;
    std::vector<const Expr*> vals;
    bool ok = true, perInstance = false;
    for (auto& a : e.kids) {
      const Expr* c = constantOf(*a);
      if (!c && instanceValue(*a, cs_.params)) {
        perInstance = true;
        vals.push_back(a.get());
        continue;
      }
      if (!c) {
        error(*a, e.name +
                      "() of values that vary per point is not supported: its arguments must be "
                      "constants or uniform parameters");
        ok = false;
        break;
      }
      vals.push_back(c);
    }
    if (!ok) continue;
    auto num = [](const Expr& a) {
      return a.kind == ExprKind::Number ? a.number : -a.kids[0]->number;
    };
    bool namesMap =
        std::find(mapNameExprs_.begin(), mapNameExprs_.end(), &e) != mapNameExprs_.end();
    if (perInstance) {
      // Made per instance by the host, read from the record (see StringRecipe).
      StringRecipe r;
      r.op = e.name;
      for (const Expr* v : vals) {
        StringRecipe::Arg arg;
        if (v->kind == ExprKind::Ident)
          arg.param = v->sym->paramIndex;
        else if (v->kind == ExprKind::String)
          arg.text = v->name;
        else
          arg.number = num(*v), arg.isNumber = true;
        r.args.push_back(arg);
      }
      if (e.name == "concat" || e.name == "match")
        for (const auto& arg : r.args)
          if (arg.isNumber ||
              (arg.param >= 0 &&
               cs_.params[static_cast<size_t>(arg.param)].type.base != Base::String))
            error(e, e.name + " takes strings");
      r.word = cs_.recordWords++;
      r.namesMap = namesMap;
      // match() gives a float (1 where the pattern is found), the others a string.
      e.name = (e.name == "match" ? "instancefloat:" : "instancestring:") + std::to_string(r.word);
      e.kids.clear();
      e.builtin = nullptr;
      cs_.stringRecipes.push_back(std::move(r));
      continue;
    }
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
      std::vector<FormatValue> fv;
      for (size_t k = 1; k < vals.size(); ++k) {
        FormatValue x;
        if (vals[k]->kind == ExprKind::String)
          x.text = vals[k]->name;
        else
          x.number = num(*vals[k]), x.isNumber = true;
        fv.push_back(x);
      }
      bool tooFew = false;
      out = formatRsl(vals[0]->name, fv, &tooFew);
      if (tooFew) error(e, "format has more % conversions than arguments");
    }
    e.kind = ExprKind::String;
    e.name = out;
    e.kids.clear();
    st_.intern(out);
    if (std::find(cs_.strings.begin(), cs_.strings.end(), out) == cs_.strings.end())
      cs_.strings.push_back(out);
    if (namesMap && std::find(cs_.mapNames.begin(), cs_.mapNames.end(), out) == cs_.mapNames.end())
      cs_.mapNames.push_back(out);
  }
}

}  // namespace slc
