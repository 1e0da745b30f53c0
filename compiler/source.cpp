#include "source.h"

namespace slc {

int SourceManager::add(std::string name, std::string text) {
  names_.push_back(std::move(name));
  texts_.push_back(std::move(text));
  return static_cast<int>(names_.size()) - 1;
}

std::string SourceManager::lineText(int file, int line) const {
  if (file < 0 || file >= count()) return {};
  const std::string& t = texts_[file];
  size_t pos = 0;
  for (int l = 1; l < line && pos < t.size(); ++l) {
    pos = t.find('\n', pos);
    if (pos == std::string::npos) return {};
    ++pos;
  }
  size_t end = t.find('\n', pos);
  std::string s = t.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
  while (!s.empty() && (s.back() == '\r')) s.pop_back();
  return s;
}

void Diagnostics::error(SourceLoc loc, std::string message) {
  list_.push_back({Severity::Error, loc, std::move(message)});
  ++errors_;
}
void Diagnostics::warning(SourceLoc loc, std::string message) {
  list_.push_back({Severity::Warning, loc, std::move(message)});
}
void Diagnostics::note(SourceLoc loc, std::string message) {
  list_.push_back({Severity::Note, loc, std::move(message)});
}

std::string Diagnostics::format(const Diagnostic& d) const {
  static const char* kinds[] = {"error", "warning", "note"};
  std::string out;
  if (d.loc.file >= 0) {
    out += sources_.name(d.loc.file) + ":" + std::to_string(d.loc.line) + ":" +
           std::to_string(d.loc.col) + ": ";
  }
  out += std::string(kinds[static_cast<int>(d.severity)]) + ": " + d.message + "\n";
  if (d.loc.file >= 0 && d.loc.line > 0) {
    std::string line = sources_.lineText(d.loc.file, d.loc.line);
    out += line + "\n";
    std::string caret;
    for (int i = 1; i < d.loc.col && i - 1 < static_cast<int>(line.size()); ++i)
      caret += line[i - 1] == '\t' ? '\t' : ' ';
    out += caret + "^\n";
  }
  return out;
}

std::string Diagnostics::formatAll() const {
  std::string out;
  for (const auto& d : list_) out += format(d);
  return out;
}

}  // namespace slc
