#include "parser.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace slc {

const char* className(ShaderClass c) {
  switch (c) {
    case ShaderClass::Surface:
      return "surface";
    case ShaderClass::Light:
      return "light";
    case ShaderClass::Displacement:
      return "displacement";
    case ShaderClass::Volume:
      return "volume";
    case ShaderClass::Imager:
      return "imager";
    case ShaderClass::Transformation:
      return "transformation";
    default:
      return "function";
  }
}

namespace {

struct ParseError {};

bool typeKeyword(const Token& t, Base& b) {
  if (t.kind != Tok::Ident) return false;
  static const std::pair<const char*, Base> kw[] = {
      {"float", Base::Float},   {"string", Base::String}, {"color", Base::Color},
      {"point", Base::Point},   {"vector", Base::Vector}, {"normal", Base::Normal},
      {"matrix", Base::Matrix}, {"void", Base::Void}};
  for (auto& [s, base] : kw)
    if (t.text == s) {
      b = base;
      return true;
    }
  return false;
}

bool shaderKeyword(const Token& t, ShaderClass& c) {
  if (t.kind != Tok::Ident) return false;
  static const std::pair<const char*, ShaderClass> kw[] = {
      {"surface", ShaderClass::Surface},
      {"light", ShaderClass::Light},
      {"displacement", ShaderClass::Displacement},
      {"volume", ShaderClass::Volume},
      {"imager", ShaderClass::Imager},
      {"transformation", ShaderClass::Transformation}};
  for (auto& [s, cls] : kw)
    if (t.text == s) {
      c = cls;
      return true;
    }
  return false;
}

// "Float" for "float": a type name spelled with other capitals.
std::string typeSuggestion(const Token& t) {
  if (t.kind != Tok::Ident) return "";
  for (const char* k :
       {"float", "string", "color", "point", "vector", "normal", "matrix", "void"}) {
    std::string w = k;
    if (w.size() != t.text.size() || w == t.text) continue;
    bool same = true;
    for (size_t i = 0; i < w.size(); ++i)
      same &= std::tolower(static_cast<unsigned char>(t.text[i])) == w[i];
    if (same) return w;
  }
  return "";
}

bool reserved(const std::string& s) {
  static const char* words[] = {"if",           "else",    "while",         "for",        "break",
                                "continue",     "return",  "illuminance",   "illuminate", "solar",
                                "uniform",      "varying", "output",        "extern",     "float",
                                "string",       "color",   "point",         "vector",     "normal",
                                "matrix",       "void",    "surface",       "light",      "volume",
                                "displacement", "imager",  "transformation"};
  for (const char* w : words)
    if (s == w) return true;
  return false;
}

class Parser {
 public:
  Parser(const std::vector<Token>& t, Diagnostics& d, bool lib) : t_(t), d_(d), lib_(lib) {}

  Program program() {
    Program p;
    while (cur().kind != Tok::Eof) {
      size_t start = i_;
      try {
        auto f = definition();
        if (f->shaderClass != ShaderClass::None) {
          if (p.shader) {
            d_.error(f->loc, "only one shader may be defined per file (first was '" +
                                 p.shader->name + "')");
          } else {
            p.shader = f;
          }
        }
        p.functions.push_back(std::move(f));
      } catch (ParseError&) {
        // Skip to the end of the broken definition: a closing brace at depth 0.
        if (i_ == start) ++i_;
        syncDefinition();
      }
    }
    return p;
  }

 private:
  const Token& cur() const { return t_[i_]; }
  const Token& at(size_t k) const { return t_[std::min(i_ + k, t_.size() - 1)]; }
  bool is(const char* p) const { return cur().is(p); }
  bool accept(const char* p) {
    if (is(p)) {
      ++i_;
      return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& msg) { fail(cur().loc, msg); }
  [[noreturn]] void fail(SourceLoc loc, const std::string& msg) {
    d_.error(loc, msg);
    throw ParseError{};
  }
  std::string describe(const Token& t) const {
    if (t.kind == Tok::Eof) return "end of file";
    return "'" + spell(t) + "'";
  }
  void expect(const char* p) {
    if (!accept(p)) fail("expected '" + std::string(p) + "' before " + describe(cur()));
  }
  std::string identifier(const char* what) {
    if (cur().kind != Tok::Ident || reserved(cur().text))
      fail(std::string("expected ") + what + " before " + describe(cur()));
    return t_[i_++].text;
  }

  void syncDefinition() {
    int depth = 0;
    while (cur().kind != Tok::Eof) {
      if (is("{")) ++depth;
      if (is("}")) {
        --depth;
        if (depth <= 0) {
          ++i_;
          return;
        }
      }
      ++i_;
    }
  }
  void syncStatement() {
    int depth = 0;
    while (cur().kind != Tok::Eof) {
      if (is("{")) ++depth;
      if (is("}")) {
        if (depth == 0) return;
        --depth;
        if (depth == 0) {
          ++i_;
          return;
        }
      }
      if (is(";") && depth == 0) {
        ++i_;
        return;
      }
      ++i_;
    }
  }

  std::shared_ptr<Function> definition() {
    auto f = std::make_shared<Function>();
    f->loc = cur().loc;
    f->fromBuiltinLibrary = lib_;
    ShaderClass cls;
    Base b;
    // "uniform float f(...)", "varying color g(...)": the storage of a function's result
    // follows from its body and arguments, so the word is taken and not needed.
    if ((cur().isIdent("uniform") || cur().isIdent("varying")) && typeKeyword(at(1), b)) ++i_;
    if (shaderKeyword(cur(), cls) && at(1).kind == Tok::Ident && at(2).is("(")) {
      f->shaderClass = cls;
      f->ret = T(Base::Void);
      ++i_;
    } else if (typeKeyword(cur(), b)) {
      f->ret = T(b);
      ++i_;
    } else {
      f->ret = T(Base::Void);
    }
    f->loc = cur().loc;
    f->name = identifier(f->shaderClass != ShaderClass::None ? "a shader name" : "a function name");
    expect("(");
    formals(*f);
    expect(")");
    f->body = block();
    return f;
  }

  bool startsParamGroup(const Token& t) const {
    Base b;
    return t.isIdent("output") || t.isIdent("uniform") || t.isIdent("varying") ||
           (typeKeyword(t, b) && b != Base::Void);
  }

  void formals(Function& f) {
    while (!is(")") && cur().kind != Tok::Eof) {
      // An empty parameter ("float a;; float b"), as other compilers accept.
      if (is(";")) {
        d_.warning(cur().loc,
                   "an empty parameter (';;') is an extension of other renderers; accepted");
        ++i_;
        continue;
      }
      bool output = false;
      Storage storage = Storage::Default;
      for (;;) {
        if (cur().isIdent("output")) {
          output = true;
          ++i_;
        } else if (cur().isIdent("uniform")) {
          storage = Storage::Uniform;
          ++i_;
        } else if (cur().isIdent("varying")) {
          storage = Storage::Varying;
          ++i_;
        } else {
          break;
        }
      }
      Base b;
      if (!typeKeyword(cur(), b) || b == Base::Void)
        fail(typeSuggestion(cur()).empty() ? "expected a parameter type before " + describe(cur())
                                           : "unknown type '" + cur().text + "'; did you mean '" +
                                                 typeSuggestion(cur()) + "'?");
      ++i_;
      do {
        VarDecl v;
        v.loc = cur().loc;
        v.name = identifier("a parameter name");
        v.type = T(b);
        v.storage = storage;
        v.output = output;
        if (accept("[")) {
          if (cur().kind == Tok::Number) {
            v.type.arrayLen = arrayLength();
          } else {
            v.type.arrayLen = -1;
          }
          expect("]");
        }
        if (accept("=")) v.init = initializer();
        f.params.push_back(std::move(v));
        // C-style "float a, float b" (a comma before a new type, as some compilers
        // accept): the next group starts here.
        if (is(",") && startsParamGroup(at(1))) {
          ++i_;
          break;
        }
      } while (accept(","));
      if (is(")") || (i_ > 0 && t_[i_ - 1].is(","))) continue;
      if (!accept(";") && !is(")"))
        fail("expected ';' or ')' after parameter, not " + describe(cur()));
    }
  }

  ExprPtr initializer() {
    if (is("{")) {
      auto e = std::make_unique<Expr>();
      e->kind = ExprKind::ArrayInit;
      e->loc = cur().loc;
      ++i_;
      if (!is("}")) {
        do e->kids.push_back(expression());
        while (accept(","));
      }
      expect("}");
      return grown(std::move(e));
    }
    return expression();
  }

  StmtPtr block() {
    auto s = std::make_unique<Stmt>();
    s->kind = StmtKind::Block;
    s->loc = cur().loc;
    expect("{");
    while (!is("}") && cur().kind != Tok::Eof) {
      size_t start = i_;
      try {
        s->body.push_back(statement());
      } catch (ParseError&) {
        if (i_ == start) ++i_;
        syncStatement();
      }
    }
    expect("}");
    return s;
  }

  // A declaration starts with a storage word, output, extern, or a type followed by a name.
  bool startsDeclaration() const {
    const Token& t = cur();
    if (t.isIdent("uniform") || t.isIdent("varying") || t.isIdent("extern") || t.isIdent("output"))
      return true;
    Base b;
    return typeKeyword(t, b) && at(1).kind == Tok::Ident && !reserved(at(1).text);
  }
  bool startsNestedFunction() const {
    Base b;
    size_t k = 0;
    if (typeKeyword(cur(), b)) k = 1;
    return at(k).kind == Tok::Ident && !reserved(at(k).text) && at(k + 1).is("(") &&
           (k == 1 || false);
  }

  StmtPtr statement() {
    Nested n(*this);
    auto s = std::make_unique<Stmt>();
    s->loc = cur().loc;
    if (is("{")) return block();
    if (accept(";")) {
      s->kind = StmtKind::Empty;
      return s;
    }
    const Token& t = cur();
    if (t.isIdent("if")) {
      ++i_;
      s->kind = StmtKind::If;
      expect("(");
      s->exprs.push_back(expression());
      expect(")");
      s->body.push_back(statement());
      if (cur().isIdent("else")) {
        ++i_;
        s->body.push_back(statement());
      }
      return s;
    }
    if (t.isIdent("while")) {
      ++i_;
      s->kind = StmtKind::While;
      expect("(");
      s->exprs.push_back(expression());
      expect(")");
      s->body.push_back(statement());
      return s;
    }
    if (t.isIdent("for")) {
      ++i_;
      s->kind = StmtKind::For;
      expect("(");
      for (int part = 0; part < 3; ++part) {
        const char* end = part < 2 ? ";" : ")";
        if (is(end))
          s->exprs.push_back(nullptr);
        else
          s->exprs.push_back(expression());
        expect(end);
      }
      s->body.push_back(statement());
      return s;
    }
    if (t.isIdent("break") || t.isIdent("continue")) {
      s->kind = t.text == "break" ? StmtKind::Break : StmtKind::Continue;
      ++i_;
      if (cur().kind == Tok::Number) {
        s->level = std::atoi(cur().text.c_str());
        if (s->level < 1) fail("a loop level must be at least 1");
        ++i_;
      }
      expect(";");
      return s;
    }
    if (t.isIdent("return")) {
      ++i_;
      s->kind = StmtKind::Return;
      if (!is(";")) s->exprs.push_back(expression());
      expect(";");
      return s;
    }
    if (t.isIdent("gather") && at(1).is("(") && statementAfterParens()) return gather();
    if (t.isIdent("illuminance") || t.isIdent("illuminate") || t.isIdent("solar")) {
      s->kind = t.text == "illuminance"  ? StmtKind::Illuminance
                : t.text == "illuminate" ? StmtKind::Illuminate
                                         : StmtKind::Solar;
      ++i_;
      expect("(");
      if (!is(")")) {
        do s->exprs.push_back(expression());
        while (accept(","));
      }
      expect(")");
      s->body.push_back(statement());
      return s;
    }
    if (startsNestedFunction() || (cur().kind == Tok::Ident && !reserved(cur().text) &&
                                   at(1).is("(") && lookaheadFunctionBody())) {
      s->kind = StmtKind::FuncDef;
      s->func = definition();
      return s;
    }
    if (!typeSuggestion(cur()).empty() && at(1).kind == Tok::Ident && !reserved(at(1).text))
      fail("unknown type '" + cur().text + "'; did you mean '" + typeSuggestion(cur()) + "'?");
    if (startsDeclaration()) {
      s->kind = StmtKind::Decl;
      declaration(*s);
      expect(";");
      return s;
    }
    s->kind = StmtKind::Expr;
    s->exprs.push_back(expression());
    expect(";");
    return s;
  }

  // Whether the parenthesised list at the next token is followed by a statement (a
  // gather loop's), not by ';' (a call of a function of that name).
  bool statementAfterParens() const {
    int depth = 0;
    for (size_t k = 1; i_ + k < t_.size(); ++k) {
      const Token& x = at(k);
      if (x.kind == Tok::Eof) return false;
      if (x.is("(")) ++depth;
      if (x.is(")") && --depth == 0) return !at(k + 1).is(";");
    }
    return false;
  }

  static ExprPtr makeExpr(ExprKind kind, const SourceLoc& loc, const std::string& name) {
    auto e = std::make_unique<Expr>();
    e->kind = kind;
    e->loc = loc;
    e->name = name;
    return e;
  }

  // gather(category, P, dir, angle, samples, ...) stmt [else stmt]. Without ray tracing
  // no ray hits anything: the statement is checked but never runs, and the else
  // statement runs once per ray, as it would for rays that all miss:
  //   { if (0) { args; stmt } float __slvk_ray = 0;
  //     for (; __slvk_ray < samples; __slvk_ray += 1) else-stmt }
  StmtPtr gather() {
    auto s = std::make_unique<Stmt>();
    s->kind = StmtKind::Block;
    s->loc = cur().loc;
    SourceLoc loc = cur().loc;
    ++i_;
    expect("(");
    std::vector<ExprPtr> args;
    if (!is(")")) {
      do args.push_back(expression());
      while (accept(","));
    }
    expect(")");
    if (args.size() < 5)
      d_.error(loc, "gather takes (category, P, direction, angle, samples, ...) and a statement");
    if (!warnedGather_) {
      d_.warning(loc,
                 "'gather' needs ray tracing, which slvk does not have yet: no ray hits, so its "
                 "statement never runs and its else statement runs once per ray (warned once "
                 "per shader)");
      warnedGather_ = true;
    }
    auto never = std::make_unique<Stmt>();
    never->kind = StmtKind::If;
    never->loc = loc;
    never->exprs.push_back(makeExpr(ExprKind::Number, loc, ""));
    auto checked = std::make_unique<Stmt>();
    checked->kind = StmtKind::Block;
    checked->loc = loc;
    ExprPtr samples;
    for (size_t k = 0; k < args.size(); ++k) {
      if (k == 4) {
        samples = std::move(args[k]);
        continue;
      }
      auto use = std::make_unique<Stmt>();
      use->kind = StmtKind::Expr;
      use->loc = args[k]->loc;
      use->exprs.push_back(std::move(args[k]));
      checked->body.push_back(std::move(use));
    }
    checked->body.push_back(statement());
    never->body.push_back(std::move(checked));
    s->body.push_back(std::move(never));
    if (!cur().isIdent("else") || !samples) return s;
    ++i_;
    std::string ray = "__slvk_ray" + std::to_string(gathers_++);
    auto decl = std::make_unique<Stmt>();
    decl->kind = StmtKind::Decl;
    decl->loc = loc;
    VarDecl v;
    v.name = ray;
    v.loc = loc;
    v.type = Type{Base::Float, 0};
    v.init = makeExpr(ExprKind::Number, loc, "");
    decl->decls.push_back(std::move(v));
    s->body.push_back(std::move(decl));
    auto loop = std::make_unique<Stmt>();
    loop->kind = StmtKind::For;
    loop->loc = loc;
    loop->exprs.push_back(nullptr);
    auto cond = makeExpr(ExprKind::Binary, loc, "<");
    cond->kids.push_back(makeExpr(ExprKind::Ident, loc, ray));
    cond->kids.push_back(std::move(samples));
    loop->exprs.push_back(std::move(cond));
    auto step = makeExpr(ExprKind::Assign, loc, "+=");
    step->kids.push_back(makeExpr(ExprKind::Ident, loc, ray));
    auto one = makeExpr(ExprKind::Number, loc, "");
    one->number = 1;
    step->kids.push_back(std::move(one));
    loop->exprs.push_back(std::move(step));
    loop->body.push_back(statement());
    s->body.push_back(std::move(loop));
    return s;
  }

  // name ( ... ) { : a nested function without a return type.
  bool lookaheadFunctionBody() const {
    size_t k = 1;
    int depth = 0;
    for (; i_ + k < t_.size(); ++k) {
      const Token& x = at(k);
      if (x.kind == Tok::Eof) return false;
      if (x.is("(")) ++depth;
      if (x.is(")") && --depth == 0) break;
    }
    return at(k + 1).is("{");
  }

  void declaration(Stmt& s) {
    bool isExtern = false, output = false;
    Storage storage = Storage::Default;
    for (;;) {
      if (cur().isIdent("extern"))
        isExtern = true;
      else if (cur().isIdent("output"))
        output = true;
      else if (cur().isIdent("uniform"))
        storage = Storage::Uniform;
      else if (cur().isIdent("varying"))
        storage = Storage::Varying;
      else
        break;
      ++i_;
    }
    Base b;
    if (!typeKeyword(cur(), b) || b == Base::Void)
      fail("expected a type in declaration before " + describe(cur()));
    ++i_;
    do {
      VarDecl v;
      v.loc = cur().loc;
      v.name = identifier("a variable name");
      v.type = T(b);
      v.storage = storage;
      v.isExtern = isExtern;
      v.output = output;
      if (accept("[")) {
        if (cur().kind != Tok::Number) fail("array length must be a number");
        v.type.arrayLen = arrayLength();
        expect("]");
      }
      if (accept("=")) v.init = initializer();
      s.decls.push_back(std::move(v));
    } while (accept(","));
  }

  // The length of an array declaration: a whole number from 1 to kMaxArrayLength (every
  // point of a grid holds a varying array: 4 MB a grid at the limit).
  static constexpr int kMaxArrayLength = 4096;
  int arrayLength() {
    double n = std::strtod(cur().text.c_str(), nullptr);
    if (!(n >= 1 && n <= kMaxArrayLength && n == std::floor(n)))
      fail("array length must be a whole number from 1 to " + std::to_string(kMaxArrayLength) +
           ", not " + cur().text);
    ++i_;
    return static_cast<int>(n);
  }

  ExprPtr make(ExprKind k, SourceLoc loc, std::string name = {}) {
    auto e = std::make_unique<Expr>();
    e->kind = k;
    e->loc = loc;
    e->name = std::move(name);
    return e;
  }

  // Every later pass walks the tree recursively, so the parser bounds it: its own
  // recursion (parentheses, unary operators, nested statements) and the tree's height
  // (a chain of 30,000 sums is one loop here, and 30,000 levels below).
  static constexpr int kMaxNesting = 256, kMaxHeight = 1000;
  struct Nested {
    Parser& p;
    Nested(Parser& parser) : p(parser) {
      if (++p.nesting_ > kMaxNesting)
        p.fail("too deeply nested (more than " + std::to_string(kMaxNesting) + " levels)");
    }
    ~Nested() { --p.nesting_; }
  };
  ExprPtr grown(ExprPtr e) {
    for (const auto& k : e->kids) e->height = std::max(e->height, k->height + 1);
    if (e->height > kMaxHeight)
      fail(e->loc, "expression too deeply nested (more than " + std::to_string(kMaxHeight) +
                       " levels): split it with variables");
    return e;
  }

  ExprPtr expression() {
    Nested n(*this);
    return assignment();
  }

  ExprPtr assignment() {
    ExprPtr lhs = ternary();
    static const char* ops[] = {"=", "+=", "-=", "*=", "/="};
    for (const char* op : ops)
      if (is(op)) {
        SourceLoc loc = cur().loc;
        ++i_;
        if (lhs->kind != ExprKind::Ident && lhs->kind != ExprKind::Index)
          fail(loc, "the left side of '" + std::string(op) + "' must be a variable");
        auto e = make(ExprKind::Assign, loc, op);
        e->kids.push_back(std::move(lhs));
        Nested n(*this);
        e->kids.push_back(assignment());
        return grown(std::move(e));
      }
    return lhs;
  }

  ExprPtr ternary() {
    ExprPtr c = logicalOr();
    if (is("?")) {
      auto e = make(ExprKind::Ternary, cur().loc, "?");
      ++i_;
      e->kids.push_back(std::move(c));
      Nested n(*this);
      e->kids.push_back(assignment());
      expect(":");
      e->kids.push_back(assignment());
      return grown(std::move(e));
    }
    return c;
  }

  using Next = ExprPtr (Parser::*)();
  ExprPtr binaryLevel(Next next, std::initializer_list<const char*> ops) {
    ExprPtr lhs = (this->*next)();
    for (;;) {
      const char* found = nullptr;
      for (const char* op : ops)
        if (is(op)) found = op;
      if (!found) return lhs;
      auto e = make(ExprKind::Binary, cur().loc, found);
      ++i_;
      e->kids.push_back(std::move(lhs));
      e->kids.push_back((this->*next)());
      lhs = grown(std::move(e));
    }
  }
  ExprPtr logicalOr() { return binaryLevel(&Parser::logicalAnd, {"||"}); }
  ExprPtr logicalAnd() { return binaryLevel(&Parser::equality, {"&&"}); }
  ExprPtr equality() { return binaryLevel(&Parser::relation, {"==", "!="}); }
  ExprPtr relation() { return binaryLevel(&Parser::additive, {"<", ">", "<=", ">="}); }
  ExprPtr additive() { return binaryLevel(&Parser::cross, {"+", "-"}); }
  ExprPtr cross() { return binaryLevel(&Parser::multiplicative, {"^"}); }
  ExprPtr multiplicative() { return binaryLevel(&Parser::dot, {"*", "/"}); }
  ExprPtr dot() { return binaryLevel(&Parser::unary, {"."}); }

  ExprPtr unary() {
    if (is("-") || is("!") || is("+")) {
      auto e = make(ExprKind::Unary, cur().loc, cur().text);
      ++i_;
      Nested n(*this);
      e->kids.push_back(unary());
      if (e->name == "+") return std::move(e->kids[0]);
      return grown(std::move(e));
    }
    Base b;
    if (typeKeyword(cur(), b) && b != Base::Void) {
      // Casts and spaced literals: color "hsv" (h,s,v), point noise(P), float x.
      auto e = make(ExprKind::Cast, cur().loc);
      e->castType = T(b);
      ++i_;
      ExprPtr space;
      if (cur().kind == Tok::String) {
        space = make(ExprKind::String, cur().loc, cur().text);
        ++i_;
      }
      Nested n(*this);
      e->kids.push_back(unary());
      if (space) {
        e->hasSpace = true;
        e->kids.push_back(std::move(space));
      }
      return grown(std::move(e));
    }
    return postfix();
  }

  ExprPtr postfix() {
    ExprPtr e = primary();
    while (is("[")) {
      auto ix = make(ExprKind::Index, cur().loc);
      ++i_;
      ix->kids.push_back(std::move(e));
      ix->kids.push_back(expression());
      expect("]");
      e = grown(std::move(ix));
    }
    return e;
  }

  ExprPtr primary() {
    const Token& t = cur();
    if (t.kind == Tok::Number) {
      auto e = make(ExprKind::Number, t.loc, t.text);
      e->number = t.text.size() > 1 && (t.text[1] == 'x' || t.text[1] == 'X')
                      ? static_cast<double>(std::strtoll(t.text.c_str(), nullptr, 16))
                      : std::strtod(t.text.c_str(), nullptr);
      ++i_;
      return e;
    }
    if (t.kind == Tok::String) {
      auto e = make(ExprKind::String, t.loc, t.text);
      ++i_;
      // Adjacent string literals concatenate.
      while (cur().kind == Tok::String) e->name += t_[i_++].text;
      return e;
    }
    ShaderClass unused;
    bool messageCall = shaderKeyword(t, unused) && at(1).is("(");  // surface("Kd", v)
    if (t.kind == Tok::Ident) {
      if (reserved(t.text) && !messageCall) fail("expected an expression before '" + t.text + "'");
      ++i_;
      if (is("(")) {
        auto e = make(ExprKind::Call, t.loc, t.text);
        ++i_;
        if (!is(")")) {
          do e->kids.push_back(expression());
          while (accept(","));
        }
        expect(")");
        return grown(std::move(e));
      }
      return make(ExprKind::Ident, t.loc, t.text);
    }
    if (t.is("(")) {
      SourceLoc loc = t.loc;
      ++i_;
      ExprPtr first = expression();
      if (accept(")")) return first;
      auto e = make(ExprKind::Tuple, loc);
      e->kids.push_back(std::move(first));
      while (accept(",")) e->kids.push_back(expression());
      expect(")");
      if (e->kids.size() != 3 && e->kids.size() != 16)
        fail(loc, "a tuple needs 3 components (a point or colour) or 16 (a matrix), not " +
                      std::to_string(e->kids.size()));
      return grown(std::move(e));
    }
    fail("expected an expression before " + describe(t));
  }

  const std::vector<Token>& t_;
  Diagnostics& d_;
  bool lib_;
  size_t i_ = 0;
  int nesting_ = 0;
  bool warnedGather_ = false;
  int gathers_ = 0;  // names the ray counters of gather loops
};

}  // namespace

Program parse(const std::vector<Token>& tokens, Diagnostics& diags, bool builtinLibrary) {
  return Parser(tokens, diags, builtinLibrary).program();
}

}  // namespace slc
