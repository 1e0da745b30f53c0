// sltell: a shader's class, parameters and defaults, like sloinfo.
#include <iostream>
#include <string>

#include "shade/shader_library.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: sltell [-s shaderdir] shader...\n";
    return 2;
  }
  std::vector<std::string> dirs, names;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-s" && i + 1 < argc)
      dirs.push_back(argv[++i]);
    else
      names.push_back(a);
  }
  slvk::ShaderLibrary lib(dirs);
  int failures = 0;
  for (const auto& name : names) {
    std::string err;
    auto s = lib.find(name, err);
    if (!s) {
      std::cerr << "sltell: " << err << "\n";
      ++failures;
      continue;
    }
    std::cout << slc::className(s->cls) << " \"" << s->name << "\"\n";
    for (const auto& p : s->params) {
      std::cout << "    \"" << p.name << "\" \"" << (p.output ? "output " : "")
                << (p.varying ? "varying " : "uniform ") << slc::typeName(p.type) << "\"\n";
      std::cout << "\t\tDefault value: ";
      if (p.stringDefault) {
        std::cout << "\"" << *p.stringDefault << "\"";
      } else if (p.constDefault) {
        const auto& v = *p.constDefault;
        if (v.size() > 1) std::cout << "[";
        for (size_t k = 0; k < v.size(); ++k) std::cout << (k ? " " : "") << v[k];
        if (v.size() > 1) std::cout << "]";
      } else {
        std::cout << p.defaultText << "  (evaluated when the instance is made)";
      }
      std::cout << "\n";
    }
  }
  return failures ? 1 : 0;
}
