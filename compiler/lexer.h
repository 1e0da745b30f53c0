#pragma once
// Splits RSL source (and preprocessor lines) into tokens with their locations.
#include <string>
#include <vector>

#include "source.h"

namespace slc {

enum class Tok { Eof, Ident, Number, String, Punct };

struct Token {
  Tok kind = Tok::Eof;
  std::string text;  // spelling; for strings the unescaped value
  SourceLoc loc;
  bool bol = false;               // first token on its line
  bool space = false;             // whitespace before it
  std::vector<std::string> hide;  // macros that may not expand this token again
  bool is(const char* p) const { return kind == Tok::Punct && text == p; }
  bool isIdent(const char* s) const { return kind == Tok::Ident && text == s; }
};

// Tokenises one file. CRLF line endings, comments and backslash-newline are handled here.
std::vector<Token> lexText(int file, const std::string& text, Diagnostics& diags);

// The spelling of a token as it would appear in source (strings re-quoted).
std::string spell(const Token& t);

}  // namespace slc
