#include "types.h"

namespace slc {

std::string typeName(const Type& t) {
  static const char* names[] = {"<error>", "void",   "bool",   "float",  "string", "color",
                                "point",   "vector", "normal", "matrix", "triple"};
  std::string n = names[static_cast<int>(t.base)];
  if (t.arrayLen > 0) n += "[" + std::to_string(t.arrayLen) + "]";
  if (t.arrayLen < 0) n += "[]";
  return n;
}

std::string glslType(const Type& t) {
  switch (t.base) {
    case Base::Void:
      return "void";
    case Base::Bool:
      return "bool";
    case Base::Float:
      return "float";
    case Base::String:
      return "uint";
    case Base::Matrix:
      return "mat4";
    case Base::Error:
      return "float";
    default:
      return "vec3";
  }
}

bool convertible(const Type& from, const Type& to) {
  if (from.base == Base::Error || to.base == Base::Error) return true;
  if (from.arrayLen != to.arrayLen && !(to.arrayLen < 0 && from.arrayLen > 0)) return false;
  Base f = from.base, t = to.base;
  if (f == t) return true;
  if (f == Base::Float && (isTriple(t) || t == Base::Matrix)) return from.arrayLen == 0;
  if (f == Base::Triple && isTriple(t)) return true;
  // 1990-style code mixes point, vector and normal freely.
  if (isPointLike(f) && isPointLike(t)) return true;
  if (f == Base::Bool && t == Base::Float) return true;
  return false;
}

int componentCount(Base b) {
  switch (b) {
    case Base::Float:
    case Base::String:
    case Base::Bool:
      return 1;
    case Base::Matrix:
      return 16;
    case Base::Void:
    case Base::Error:
      return 0;
    default:
      return 3;
  }
}

}  // namespace slc
