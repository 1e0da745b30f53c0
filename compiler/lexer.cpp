#include "lexer.h"

#include <cctype>
#include <cstring>

namespace slc {

namespace {

const char* const kPuncts3[] = {"...", "<<=", ">>="};
const char* const kPuncts2[] = {
    "##", "&&", "||", "==", "!=", "<=", ">=", "+=", "-=", "*=", "/=", "<<", ">>", "++", "--"};
const char kPuncts1[] = "+-*/^.=<>!?:;,(){}[]#&|%~";

class Lexer {
 public:
  Lexer(int file, const std::string& text, Diagnostics& diags)
      : file_(file), src_(text), diags_(diags) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    bool bol = true;
    bool space = false;
    while (true) {
      skipSpace(bol, space);
      if (pos_ >= src_.size()) break;
      Token t;
      t.loc = {file_, line_, col_};
      t.bol = bol;
      t.space = space;
      bol = false;
      space = false;
      char c = peek();
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        t.kind = Tok::Ident;
        while (pos_ < src_.size() &&
               (std::isalnum(static_cast<unsigned char>(peek())) || peek() == '_'))
          t.text += get();
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 (c == '.' && std::isdigit(static_cast<unsigned char>(peek(1))))) {
        t.kind = Tok::Number;
        lexNumber(t.text);
      } else if (c == '"') {
        t.kind = Tok::String;
        lexString(t);
      } else {
        t.kind = Tok::Punct;
        if (!lexPunct(t.text)) {
          diags_.error(t.loc, std::string("unexpected character '") + c + "'");
          get();
          continue;
        }
      }
      out.push_back(std::move(t));
    }
    Token eof;
    eof.kind = Tok::Eof;
    eof.loc = {file_, line_, col_};
    eof.bol = true;
    out.push_back(eof);
    return out;
  }

 private:
  char peek(size_t k = 0) {
    size_t p = pos_;
    // Backslash-newline joins lines anywhere.
    for (size_t i = 0;; ++i) {
      p = skipSplices(p);
      if (p >= src_.size()) return '\0';
      if (i == k) return src_[p] == '\r' ? '\n' : src_[p];
      ++p;
    }
  }
  size_t skipSplices(size_t p) const {
    while (p < src_.size() && src_[p] == '\\') {
      size_t q = p + 1;
      if (q < src_.size() && src_[q] == '\r') ++q;
      if (q < src_.size() && src_[q] == '\n') {
        p = q + 1;
      } else {
        break;
      }
    }
    return p;
  }
  char get() {
    // Consume splices, counting their lines.
    while (pos_ < src_.size() && src_[pos_] == '\\') {
      size_t q = pos_ + 1;
      if (q < src_.size() && src_[q] == '\r') ++q;
      if (q < src_.size() && src_[q] == '\n') {
        pos_ = q + 1;
        ++line_;
        col_ = 1;
      } else {
        break;
      }
    }
    if (pos_ >= src_.size()) return '\0';
    char c = src_[pos_++];
    if (c == '\r') {
      if (pos_ < src_.size() && src_[pos_] == '\n') ++pos_;
      c = '\n';
    }
    if (c == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    return c;
  }
  void skipSpace(bool& bol, bool& space) {
    while (pos_ < src_.size()) {
      char c = peek();
      if (c == '\n') {
        get();
        bol = true;
        space = false;
      } else if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
        get();
        space = true;
      } else if (c == '/' && peek(1) == '/') {
        while (pos_ < src_.size() && peek() != '\n') get();
      } else if (c == '/' && peek(1) == '*') {
        SourceLoc start{file_, line_, col_};
        get();
        get();
        bool closed = false;
        while (pos_ < src_.size()) {
          if (peek() == '*' && peek(1) == '/') {
            get();
            get();
            closed = true;
            break;
          }
          get();
        }
        if (!closed) diags_.error(start, "unterminated comment");
        space = true;
      } else if (c == '\0' && pos_ < src_.size()) {
        get();  // stray NUL or trailing splice
      } else {
        break;
      }
    }
  }
  void lexNumber(std::string& s) {
    if (peek() == '0' && (peek(1) == 'x' || peek(1) == 'X')) {
      s += get();
      s += get();
      while (std::isxdigit(static_cast<unsigned char>(peek()))) s += get();
      return;
    }
    while (std::isdigit(static_cast<unsigned char>(peek()))) s += get();
    if (peek() == '.') {
      s += get();
      while (std::isdigit(static_cast<unsigned char>(peek()))) s += get();
    }
    if ((peek() == 'e' || peek() == 'E') && (std::isdigit(static_cast<unsigned char>(peek(1))) ||
                                             ((peek(1) == '+' || peek(1) == '-') &&
                                              std::isdigit(static_cast<unsigned char>(peek(2)))))) {
      s += get();
      if (peek() == '+' || peek() == '-') s += get();
      while (std::isdigit(static_cast<unsigned char>(peek()))) s += get();
    }
    // C suffixes (1.0f, 10L) appear in macro-heavy headers; accept and drop them.
    while (peek() == 'f' || peek() == 'F' || peek() == 'l' || peek() == 'L' || peek() == 'u' ||
           peek() == 'U')
      get();
  }
  void lexString(Token& t) {
    get();  // opening quote
    while (true) {
      if (pos_ >= src_.size() || peek() == '\n') {
        diags_.error(t.loc, "unterminated string literal");
        return;
      }
      char c = get();
      if (c == '"') return;
      if (c == '\\') {
        char e = get();
        switch (e) {
          case 'n':
            t.text += '\n';
            break;
          case 't':
            t.text += '\t';
            break;
          case 'r':
            t.text += '\r';
            break;
          case '\\':
            t.text += '\\';
            break;
          case '"':
            t.text += '"';
            break;
          case '\'':
            t.text += '\'';
            break;
          case '0':
            t.text += '\0';
            break;
          default:
            t.text += '\\';
            t.text += e;
            break;
        }
      } else {
        t.text += c;
      }
    }
  }
  bool lexPunct(std::string& s) {
    for (const char* p : kPuncts3)
      if (peek() == p[0] && peek(1) == p[1] && peek(2) == p[2]) {
        s = p;
        get(), get(), get();
        return true;
      }
    for (const char* p : kPuncts2)
      if (peek() == p[0] && peek(1) == p[1]) {
        s = p;
        get(), get();
        return true;
      }
    char c = peek();
    if (c != '\0' && std::strchr(kPuncts1, c)) {
      s = std::string(1, get());
      return true;
    }
    return false;
  }

  int file_;
  const std::string& src_;
  Diagnostics& diags_;
  size_t pos_ = 0;
  int line_ = 1;
  int col_ = 1;
};

}  // namespace

std::vector<Token> lexText(int file, const std::string& text, Diagnostics& diags) {
  return Lexer(file, text, diags).run();
}

std::string spell(const Token& t) {
  if (t.kind != Tok::String) return t.text;
  std::string s = "\"";
  for (char c : t.text) {
    if (c == '"' || c == '\\') s += '\\';
    if (c == '\n') {
      s += "\\n";
      continue;
    }
    s += c;
  }
  return s + "\"";
}

}  // namespace slc
