#include "preprocessor.h"

#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace slc {

namespace fs = std::filesystem;

namespace {

bool readFile(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

bool inHide(const Token& t, const std::string& name) {
  for (const auto& h : t.hide)
    if (h == name) return true;
  return false;
}

// Integer constant expressions of #if, by recursive descent over tokens.
class CondParser {
 public:
  CondParser(const std::vector<Token>& t, Diagnostics& d, SourceLoc loc)
      : t_(t), d_(d), loc_(loc) {}
  long long parse() {
    long long v = ternary();
    if (i_ < t_.size()) fail("unexpected token in #if expression");
    return v;
  }
  bool failed = false;

 private:
  void fail(const char* m) {
    if (!failed) d_.error(i_ < t_.size() ? t_[i_].loc : loc_, m);
    failed = true;
  }
  bool accept(const char* p) {
    if (i_ < t_.size() && t_[i_].is(p)) {
      ++i_;
      return true;
    }
    return false;
  }
  // Nesting past this (parentheses, unary operators, ?:) is refused, not recursed into
  // until the stack overflows.
  static constexpr int kMaxDepth = 256;
  bool deeper() {
    if (++depth_ <= kMaxDepth) return true;
    fail(("#if expression nests too deeply (more than " + std::to_string(kMaxDepth) + " levels)")
             .c_str());
    return false;
  }
  // Two's complement arithmetic, defined for every operand (no overflow, no trap).
  static long long wrap(unsigned long long v) { return static_cast<long long>(v); }
  static unsigned long long bits(long long v) { return static_cast<unsigned long long>(v); }
  long long ternary() {
    if (!deeper()) return 0;
    long long c = binary(0);
    --depth_;
    if (accept("?")) {
      long long a = ternary();
      if (!accept(":")) fail("expected ':' in #if expression");
      long long b = ternary();
      return c ? a : b;
    }
    return c;
  }
  static int prec(const std::string& op) {
    static const std::pair<const char*, int> table[] = {
        {"||", 1}, {"&&", 2}, {"|", 3}, {"^", 4},  {"&", 5},  {"==", 6},
        {"!=", 6}, {"<", 7},  {">", 7}, {"<=", 7}, {">=", 7}, {"<<", 8},
        {">>", 8}, {"+", 9},  {"-", 9}, {"*", 10}, {"/", 10}, {"%", 10}};
    for (auto& [s, p] : table)
      if (op == s) return p;
    return -1;
  }
  long long binary(int minPrec) {
    long long lhs = unary();
    while (i_ < t_.size() && t_[i_].kind == Tok::Punct) {
      int p = prec(t_[i_].text);
      if (p < 0 || p <= minPrec - 1 || p < minPrec) break;
      std::string op = t_[i_++].text;
      long long rhs = binary(p + 1);
      if (op == "||")
        lhs = lhs || rhs;
      else if (op == "&&")
        lhs = lhs && rhs;
      else if (op == "|")
        lhs |= rhs;
      else if (op == "^")
        lhs ^= rhs;
      else if (op == "&")
        lhs &= rhs;
      else if (op == "==")
        lhs = lhs == rhs;
      else if (op == "!=")
        lhs = lhs != rhs;
      else if (op == "<")
        lhs = lhs < rhs;
      else if (op == ">")
        lhs = lhs > rhs;
      else if (op == "<=")
        lhs = lhs <= rhs;
      else if (op == ">=")
        lhs = lhs >= rhs;
      else if ((op == "<<" || op == ">>") && (rhs < 0 || rhs > 63))
        fail("shift count out of range in #if expression");
      else if (op == "<<")
        lhs = wrap(bits(lhs) << rhs);
      else if (op == ">>")
        lhs >>= rhs;
      else if (op == "+")
        lhs = wrap(bits(lhs) + bits(rhs));
      else if (op == "-")
        lhs = wrap(bits(lhs) - bits(rhs));
      else if (op == "*")
        lhs = wrap(bits(lhs) * bits(rhs));
      else if (rhs == 0)
        fail("division by zero in #if expression");
      else if (rhs == -1)  // the one quotient that overflows (LLONG_MIN / -1) wraps
        lhs = op == "/" ? wrap(0ull - bits(lhs)) : 0;
      else if (op == "/")
        lhs /= rhs;
      else
        lhs %= rhs;
    }
    return lhs;
  }
  long long unary() {
    if (!deeper()) return 0;
    long long v = operand();
    --depth_;
    return v;
  }
  long long operand() {
    if (accept("!")) return !unary();
    if (accept("-")) return wrap(0ull - bits(unary()));
    if (accept("+")) return unary();
    if (accept("~")) return ~unary();
    if (accept("(")) {
      long long v = ternary();
      if (!accept(")")) fail("expected ')' in #if expression");
      return v;
    }
    if (i_ < t_.size() && t_[i_].kind == Tok::Number) {
      const std::string& s = t_[i_++].text;
      try {
        // Integers exactly (as unsigned, wrapping into long long like C's), others
        // through double.
        size_t end = 0;
        bool hex = s.size() > 1 && (s[1] == 'x' || s[1] == 'X');
        unsigned long long u = std::stoull(s, &end, hex ? 16 : 10);
        if (end == s.size() || s.find_first_not_of("uUlL", end) == std::string::npos)
          return wrap(u);
        double d = std::stod(s);
        if (!(std::abs(d) < 9.2e18)) {  // past long long, or not a number
          fail("number out of range in #if expression");
          return 0;
        }
        return static_cast<long long>(d);
      } catch (...) {
        fail("bad number in #if expression");
        return 0;
      }
    }
    fail("expected a value in #if expression");
    if (i_ < t_.size()) ++i_;
    return 0;
  }
  const std::vector<Token>& t_;
  Diagnostics& d_;
  SourceLoc loc_;
  size_t i_ = 0;
  int depth_ = 0;
};

}  // namespace

Preprocessor::Preprocessor(SourceManager& sources, Diagnostics& diags,
                           std::vector<std::string> includeDirs)
    : sources_(sources), diags_(diags), includeDirs_(std::move(includeDirs)) {}

void Preprocessor::define(const std::string& name, const std::string& value) {
  int f = sources_.add("<command line>", value);
  auto toks = lexText(f, value, diags_);
  toks.pop_back();
  Macro m;
  m.body = std::move(toks);
  macros_[name] = std::move(m);
}

std::vector<Token> Preprocessor::runFile(const std::string& path) {
  std::string text;
  if (!readFile(path, text)) {
    diags_.error({}, "cannot open '" + path + "'");
    Token eof;
    return {eof};
  }
  return runText(path, text);
}

std::vector<Token> Preprocessor::runText(const std::string& name, const std::string& text) {
  int f = sources_.add(name, text);
  std::vector<Token> out;
  conds_.clear();
  processFile(f, 0, out);
  if (!conds_.empty()) diags_.error({f, 1, 1}, "unterminated #if");
  Token eof;
  eof.kind = Tok::Eof;
  eof.loc = out.empty() ? SourceLoc{f, 1, 1} : out.back().loc;
  out.push_back(eof);
  return out;
}

void Preprocessor::processFile(int file, int depth, std::vector<Token>& out) {
  std::vector<Token> toks = lexText(file, sources_.text(file), diags_);
  size_t condBase = conds_.size();
  std::vector<Token> run;
  auto live = [&] { return conds_.empty() || conds_.back().active; };
  auto flush = [&] {
    if (!run.empty()) expand(std::move(run), out);
    run.clear();
  };
  size_t i = 0;
  while (toks[i].kind != Tok::Eof) {
    if (toks[i].bol && toks[i].is("#")) {
      flush();
      std::vector<Token> line;
      size_t j = i + 1;
      while (toks[j].kind != Tok::Eof && !toks[j].bol) line.push_back(toks[j++]);
      if (line.empty()) {
        i = j;
        continue;
      }
      directive(line, file, depth, out);
      i = j;
      continue;
    }
    if (live()) run.push_back(toks[i]);
    ++i;
  }
  flush();
  if (conds_.size() > condBase) {
    diags_.error(toks[i].loc, "#if without #endif at end of file");
    conds_.resize(condBase);
  }
}

std::string Preprocessor::findInclude(const std::string& name, bool quoted, int fromFile) const {
  // A name the file system refuses (too long, say) is not found, rather than thrown.
  auto exists = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
  };
  if (fs::path(name).is_absolute()) return exists(name) ? name : "";
  if (quoted && fromFile >= 0) {
    fs::path p = fs::path(sources_.name(fromFile)).parent_path() / name;
    if (exists(p)) return p.string();
  }
  for (const auto& d : includeDirs_) {
    fs::path p = fs::path(d) / name;
    if (exists(p)) return p.string();
  }
  if (quoted && exists(name)) return name;
  return "";
}

void Preprocessor::directive(const std::vector<Token>& line, int file, int depth,
                             std::vector<Token>& out) {
  const Token& d = line[0];
  const std::string& name = d.text;
  bool live = conds_.empty() || conds_.back().active;
  std::vector<Token> rest(line.begin() + 1, line.end());

  if (name == "if" || name == "ifdef" || name == "ifndef") {
    bool v = false;
    if (live) {
      if (name == "if") {
        v = evalCondition(rest, d.loc);
      } else if (rest.empty() || rest[0].kind != Tok::Ident) {
        diags_.error(d.loc, "#" + name + " needs a macro name");
      } else {
        v = macros_.count(rest[0].text) != 0;
        if (name == "ifndef") v = !v;
      }
    }
    conds_.push_back({live && v, live && v, live});
    return;
  }
  if (name == "elif") {
    if (conds_.empty()) {
      diags_.error(d.loc, "#elif without #if");
      return;
    }
    Cond& c = conds_.back();
    if (c.taken || !c.parentLive) {
      c.active = false;
    } else {
      c.active = evalCondition(rest, d.loc);
      c.taken = c.active;
    }
    return;
  }
  if (name == "else") {
    if (conds_.empty()) {
      diags_.error(d.loc, "#else without #if");
      return;
    }
    Cond& c = conds_.back();
    c.active = c.parentLive && !c.taken;
    c.taken = true;
    return;
  }
  if (name == "endif") {
    if (conds_.empty())
      diags_.error(d.loc, "#endif without #if");
    else
      conds_.pop_back();
    return;
  }
  if (!live) return;

  if (name == "define") {
    if (rest.empty() || rest[0].kind != Tok::Ident) {
      diags_.error(d.loc, "#define needs a macro name");
      return;
    }
    Macro m;
    size_t k = 1;
    if (rest.size() > 1 && rest[1].is("(") && !rest[1].space) {
      m.function = true;
      k = 2;
      while (k < rest.size() && !rest[k].is(")")) {
        if (rest[k].is("...")) {
          m.variadic = true;
          m.params.push_back("__VA_ARGS__");
        } else if (rest[k].kind == Tok::Ident) {
          m.params.push_back(rest[k].text);
        } else if (!rest[k].is(",")) {
          diags_.error(rest[k].loc, "bad macro parameter list");
          return;
        }
        ++k;
      }
      if (k >= rest.size()) {
        diags_.error(d.loc, "missing ')' in macro parameter list");
        return;
      }
      ++k;
    }
    m.body.assign(rest.begin() + static_cast<long>(k), rest.end());
    macros_[rest[0].text] = std::move(m);
  } else if (name == "undef") {
    if (!rest.empty()) macros_.erase(rest[0].text);
  } else if (name == "include") {
    std::string target;
    bool quoted = true;
    std::vector<Token> toks = rest;
    if (!toks.empty() && toks[0].kind == Tok::Ident) {
      std::vector<Token> ex;
      expand(toks, ex);
      toks = ex;
    }
    if (!toks.empty() && toks[0].kind == Tok::String) {
      target = toks[0].text;
    } else if (!toks.empty() && toks[0].is("<")) {
      quoted = false;
      for (size_t k = 1; k < toks.size() && !toks[k].is(">"); ++k) target += toks[k].text;
    } else {
      diags_.error(d.loc, "#include expects \"file\" or <file>");
      return;
    }
    if (depth > 64) {
      diags_.error(d.loc, "#include nested too deeply");
      return;
    }
    if (++includes_ > kMaxIncludes || out.size() > kMaxTokens) {
      overBudget(d.loc, includes_ > kMaxIncludes
                            ? "more than " + std::to_string(kMaxIncludes) +
                                  " #include files read (does a file include itself?)"
                            : tooManyTokens());
      return;
    }
    std::string path = findInclude(target, quoted, file);
    std::string text;
    if (path.empty() || !readFile(path, text)) {
      diags_.error(d.loc, "cannot find include file '" + target + "'");
      return;
    }
    int f = sources_.add(path, text);
    processFile(f, depth + 1, out);
  } else if (name == "error") {
    std::string msg;
    for (auto& t : rest) msg += (msg.empty() ? "" : " ") + spell(t);
    diags_.error(d.loc, "#error " + msg);
  } else if (name == "warning") {
    std::string msg;
    for (auto& t : rest) msg += (msg.empty() ? "" : " ") + spell(t);
    diags_.warning(d.loc, "#warning " + msg);
  } else if (name == "pragma" || name == "line" || name == "ident") {
    // Accepted and ignored.
  } else if (d.kind == Tok::Number) {
    // "# 12 file" line markers from other preprocessors.
  } else {
    diags_.warning(d.loc, "unknown preprocessor directive '#" + name + "' ignored");
  }
}

bool Preprocessor::evalCondition(const std::vector<Token>& tokens, SourceLoc loc) {
  // Resolve defined(X) before expansion, as the standard requires.
  std::vector<Token> pre;
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].isIdent("defined")) {
      size_t k = i + 1;
      bool paren = k < tokens.size() && tokens[k].is("(");
      if (paren) ++k;
      if (k >= tokens.size() || tokens[k].kind != Tok::Ident) {
        diags_.error(tokens[i].loc, "'defined' needs a macro name");
        return false;
      }
      Token v = tokens[i];
      v.kind = Tok::Number;
      v.text = macros_.count(tokens[k].text) ? "1" : "0";
      pre.push_back(v);
      if (paren) ++k;
      i = k;
      continue;
    }
    pre.push_back(tokens[i]);
  }
  std::vector<Token> ex;
  expand(pre, ex);
  for (auto& t : ex)
    if (t.kind == Tok::Ident) {
      t.kind = Tok::Number;
      t.text = "0";
    }
  if (ex.empty()) {
    diags_.error(loc, "#if with no expression");
    return false;
  }
  CondParser p(ex, diags_, loc);
  long long v = p.parse();
  return !p.failed && v != 0;
}

void Preprocessor::overBudget(SourceLoc loc, const std::string& what) {
  if (!overBudget_) diags_.error(loc, what + "; the rest is not preprocessed");
  overBudget_ = true;
}

std::string Preprocessor::tooManyTokens() {
  return "the preprocessed source passes " + std::to_string(kMaxTokens) + " tokens";
}

void Preprocessor::expand(std::vector<Token> in, std::vector<Token>& out) {
  std::deque<Token> q(in.begin(), in.end());
  int steps = 0;
  // (Past a budget nothing more expands, in this call or the ones around it.)
  while (!q.empty() && !overBudget_) {
    Token t = std::move(q.front());
    q.pop_front();
    auto it = t.kind == Tok::Ident ? macros_.find(t.text) : macros_.end();
    if (it == macros_.end() || inHide(t, t.text)) {
      out.push_back(std::move(t));
      continue;
    }
    if (++steps > 100000) {
      diags_.error(t.loc, "macro expansion does not terminate");
      return;
    }
    if (++substitutions_ > kMaxSubstitutions || out.size() > kMaxTokens) {
      overBudget(t.loc,
                 substitutions_ > kMaxSubstitutions
                     ? "more than " + std::to_string(kMaxSubstitutions) + " macro substitutions"
                     : tooManyTokens());
      return;
    }
    const Macro& m = it->second;
    std::vector<std::vector<Token>> args;
    if (m.function) {
      if (q.empty() || !q.front().is("(")) {
        out.push_back(std::move(t));
        continue;
      }
      q.pop_front();
      int level = 0;
      args.emplace_back();
      bool closed = false;
      while (!q.empty()) {
        Token a = std::move(q.front());
        q.pop_front();
        if (a.is("(")) ++level;
        if (a.is(")")) {
          if (level == 0) {
            closed = true;
            break;
          }
          --level;
        }
        if (a.is(",") && level == 0 && !(m.variadic && args.size() == m.params.size())) {
          args.emplace_back();
          continue;
        }
        args.back().push_back(std::move(a));
      }
      if (!closed) {
        diags_.error(t.loc, "unterminated call of macro '" + t.text + "'");
        return;
      }
      if (args.size() == 1 && args[0].empty() && m.params.empty()) args.clear();
      if (args.size() != m.params.size() && !(m.variadic && args.size() + 1 == m.params.size())) {
        diags_.error(t.loc, "macro '" + t.text + "' takes " + std::to_string(m.params.size()) +
                                " arguments, " + std::to_string(args.size()) + " given");
        continue;
      }
      args.resize(m.params.size());
    }
    auto paramIndex = [&](const Token& b) -> int {
      if (b.kind != Tok::Ident) return -1;
      for (size_t p = 0; p < m.params.size(); ++p)
        if (m.params[p] == b.text) return static_cast<int>(p);
      return -1;
    };
    std::vector<Token> res;
    const auto& body = m.body;
    for (size_t k = 0; k < body.size(); ++k) {
      const Token& b = body[k];
      if (m.function && b.is("#") && k + 1 < body.size() && paramIndex(body[k + 1]) >= 0) {
        Token s;
        s.kind = Tok::String;
        for (const auto& a : args[paramIndex(body[k + 1])])
          s.text += (s.text.empty() || !a.space ? "" : " ") + spell(a);
        res.push_back(s);
        ++k;
        continue;
      }
      bool pasteNext = k + 1 < body.size() && body[k + 1].is("##");
      bool pastePrev = k > 0 && body[k - 1].is("##");
      if (b.is("##")) continue;
      int p = m.function ? paramIndex(b) : -1;
      std::vector<Token> piece;
      if (p >= 0) {
        if (pasteNext || pastePrev) {
          piece = args[p];
        } else {
          expand(args[p], piece);
        }
      } else {
        piece.push_back(b);
      }
      if (pastePrev && !res.empty() && !piece.empty()) {
        std::string joined = spell(res.back()) + spell(piece.front());
        auto lexed = lexText(res.back().loc.file, joined, diags_);
        lexed.pop_back();
        res.pop_back();
        for (auto& l : lexed) res.push_back(l);
        piece.erase(piece.begin());
      }
      for (auto& x : piece) res.push_back(std::move(x));
    }
    madeTokens_ += static_cast<long long>(res.size()) * static_cast<long long>(t.hide.size() + 2);
    if (madeTokens_ > kMaxMadeTokens) {
      overBudget(t.loc, "macro expansion makes more than " + std::to_string(kMaxMadeTokens) +
                            " tokens (each counted with the macros it came through)");
      return;
    }
    for (auto& r : res) {
      r.loc = t.loc;
      r.bol = false;
      r.hide = t.hide;
      r.hide.push_back(t.text);
    }
    if (!res.empty()) res[0].space = t.space;
    q.insert(q.begin(), res.begin(), res.end());
  }
}

}  // namespace slc
