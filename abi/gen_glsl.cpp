// Writes the GLSL view of slvk_abi.h (abi.glsl) to the file named by its argument: a
// `const uint` per constant and, per push struct, a macro with its members in order,
// which kernels expand inside their `layout(push_constant)` block.
#include <cctype>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "slvk_abi.h"

namespace {

// kGridFlagMatte's name GridFlagMatte -> GRID_FLAG_MATTE.
std::string upperSnake(const std::string& name) {
  std::string out;
  for (size_t i = 0; i < name.size(); ++i) {
    char c = name[i];
    bool upper = std::isupper(static_cast<unsigned char>(c)) != 0;
    if (i > 0 && upper) {
      char prev = name[i - 1];
      bool nextLower =
          i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1])) != 0;
      if (std::islower(static_cast<unsigned char>(prev)) ||
          std::isdigit(static_cast<unsigned char>(prev)) || nextLower)
        out += '_';
    }
    out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return out;
}

std::string glslType(const std::string& t) {
  if (t == "u32") return "uint";
  if (t == "f32") return "float";
  return t;  // mat4
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: slvk_abi_glsl out.glsl\n";
    return 2;
  }
  std::ostringstream o;
  o << "// Generated from abi/slvk_abi.h by abi/gen_glsl.cpp at build time; do not edit.\n";
#define SLVK_GLSL_CONSTANT(name, value) \
  o << "const uint SLVK_" << upperSnake(#name) << " = " << (value) << "u;\n";
  SLVK_ABI_CONSTANTS(SLVK_GLSL_CONSTANT)
#undef SLVK_GLSL_CONSTANT
#define SLVK_GLSL_FIELD(type, member) o << " " << glslType(#type) << " " #member ";";
#define SLVK_GLSL_ARRAY(type, member, count) \
  o << " " << glslType(#type) << " " #member "[" << (count) << "];";
#define SLVK_GLSL_STRUCT(name, rows)                       \
  o << "#define SLVK_" << upperSnake(#name) << "_MEMBERS"; \
  rows(SLVK_GLSL_FIELD, SLVK_GLSL_ARRAY) o << "\n";
  SLVK_ABI_PUSH_STRUCTS(SLVK_GLSL_STRUCT)
#undef SLVK_GLSL_STRUCT
#undef SLVK_GLSL_ARRAY
#undef SLVK_GLSL_FIELD
  std::ofstream f(argv[1]);
  f << o.str();
  if (!f) {
    std::cerr << "slvk_abi_glsl: cannot write " << argv[1] << "\n";
    return 1;
  }
  return 0;
}
