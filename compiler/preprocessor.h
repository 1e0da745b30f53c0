#pragma once
// A C preprocessor working on tokens: #include (with -I), #define with arguments,
// # and ##, #if/#ifdef/#elif/#else/#endif, #undef, #error. Tokens keep the file and
// line they came from (macro expansions take the location of the invocation).
#include <map>
#include <string>
#include <vector>

#include "lexer.h"
#include "source.h"

namespace slc {

struct Macro {
  bool function = false;
  bool variadic = false;
  std::vector<std::string> params;
  std::vector<Token> body;
};

class Preprocessor {
 public:
  Preprocessor(SourceManager& sources, Diagnostics& diags, std::vector<std::string> includeDirs);
  // -D name[=value]
  void define(const std::string& name, const std::string& value = "1");
  // Preprocesses a file read from disk (or given as text) into a token stream ending in Eof.
  std::vector<Token> runFile(const std::string& path);
  std::vector<Token> runText(const std::string& name, const std::string& text);

 private:
  void processFile(int file, int depth, std::vector<Token>& out);
  void directive(const std::vector<Token>& line, int file, int depth, std::vector<Token>& out);
  void expand(std::vector<Token> in, std::vector<Token>& out);
  bool evalCondition(const std::vector<Token>& tokens, SourceLoc loc);
  std::string findInclude(const std::string& name, bool quoted, int fromFile) const;

  SourceManager& sources_;
  Diagnostics& diags_;
  std::vector<std::string> includeDirs_;
  std::map<std::string, Macro> macros_;
  struct Cond {
    bool active;      // this branch is being emitted
    bool taken;       // some branch of this #if was taken
    bool parentLive;  // the enclosing region is emitted
  };
  std::vector<Cond> conds_;
  // Budgets of one run, against sources that grow without end (a file including itself
  // twice, macros that double at each level): macro substitutions, #includes read, and
  // tokens made. Each is reported once.
  static constexpr long long kMaxSubstitutions = 1000000;
  static constexpr int kMaxIncludes = 10000;
  static constexpr size_t kMaxTokens = 4000000;
  // Tokens that substitutions make, each counted with the macros of its hide set: what
  // expansion holds in memory, wherever the tokens wait (a queue, a macro's arguments),
  // bounded by kMaxMadeTokens. (Counting substitutions and output tokens alone let an
  // input grow past 3 GB: fuzz_preprocess, 2026-12-18.)
  static constexpr long long kMaxMadeTokens = static_cast<long long>(kMaxTokens);
  long long substitutions_ = 0, madeTokens_ = 0;
  int includes_ = 0;
  bool overBudget_ = false;
  void overBudget(SourceLoc loc, const std::string& what);
  static std::string tooManyTokens();
};

}  // namespace slc
