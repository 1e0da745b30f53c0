#pragma once
// Source files, locations and diagnostics shared by every compiler stage.
#include <string>
#include <vector>

namespace slc {

struct SourceLoc {
  int file = -1;
  int line = 0;
  int col = 0;
};

class SourceManager {
 public:
  int add(std::string name, std::string text);
  const std::string& name(int file) const { return names_[file]; }
  const std::string& text(int file) const { return texts_[file]; }
  // The text of one line (without its end-of-line characters).
  std::string lineText(int file, int line) const;
  int count() const { return static_cast<int>(names_.size()); }

 private:
  std::vector<std::string> names_;
  std::vector<std::string> texts_;
};

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  Severity severity;
  SourceLoc loc;
  std::string message;
};

class Diagnostics {
 public:
  explicit Diagnostics(const SourceManager& sources) : sources_(sources) {}
  void error(SourceLoc loc, std::string message);
  void warning(SourceLoc loc, std::string message);
  void note(SourceLoc loc, std::string message);
  int errorCount() const { return errors_; }
  const std::vector<Diagnostic>& all() const { return list_; }
  // "file:line:col: error: message", the source line and a caret under the column.
  std::string format(const Diagnostic& d) const;
  std::string formatAll() const;
  const SourceManager& sources() const { return sources_; }

 private:
  const SourceManager& sources_;
  std::vector<Diagnostic> list_;
  int errors_ = 0;
};

}  // namespace slc
