// Scopes and symbols: declarations, lookups with did-you-mean, externs, functions by name.
#include "checker.h"

namespace slc {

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

Symbol* Checker::newSymbol(const std::string& name, Type type, SymKind kind, SourceLoc loc) {
  cs_.symbols.push_back({});
  Symbol* s = &cs_.symbols.back();
  s->name = name;
  s->type = type;
  s->kind = kind;
  s->loc = loc;
  s->owner = currentFunction_;
  return s;
}

void Checker::declare(Symbol* s) {
  auto& top = scopes_.back();
  auto it = top.find(s->name);
  if (it != top.end() && it->second->kind != SymKind::Global) {
    d_.error(s->loc, "'" + s->name + "' is already declared in this scope");
    d_.note(it->second->loc, "previous declaration is here");
  }
  top[s->name] = s;
}

Symbol* Checker::lookup(const std::string& name) {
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

std::string Checker::suggest(const std::string& name) {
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

Symbol* Checker::lookupExtern(const std::string& name) {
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

void Checker::closeExterns() {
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

std::vector<Function*> Checker::findFunctions(const std::string& name) {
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

}  // namespace slc
