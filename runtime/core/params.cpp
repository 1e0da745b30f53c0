#include "core/params.h"

#include <sstream>

namespace slvk {

ParamValue makeParam(const std::string& token) {
  ParamValue p;
  std::istringstream ss(token);
  std::vector<std::string> words;
  std::string w;
  while (ss >> w) words.push_back(w);
  if (words.empty()) return p;
  p.name = words.back();
  for (size_t i = 0; i + 1 < words.size(); ++i) p.decl += (i ? " " : "") + words[i];
  return p;
}

const ParamValue* findParam(const ParamList& list, const std::string& name) {
  for (const auto& p : list)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace slvk
