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

void Checker::foldStrings() {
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

}  // namespace slc
