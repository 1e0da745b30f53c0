#pragma once
// RSL types. Colour stays a type of its own (spectral colours may come later).
#include <string>

namespace slc {

enum class Base { Error, Void, Bool, Float, String, Color, Point, Vector, Normal, Matrix, Triple };

struct Type {
  Base base = Base::Error;
  int arrayLen = 0;  // 0: not an array; > 0: fixed length; -1: unsized (function params)
  bool operator==(const Type& o) const { return base == o.base && arrayLen == o.arrayLen; }
  bool operator!=(const Type& o) const { return !(*this == o); }
  bool isArray() const { return arrayLen != 0; }
  Type element() const { return Type{base, 0}; }
};

inline Type T(Base b) { return Type{b, 0}; }
inline bool isPointLike(Base b) {
  return b == Base::Point || b == Base::Vector || b == Base::Normal;
}
inline bool isTriple(Base b) { return isPointLike(b) || b == Base::Color || b == Base::Triple; }
inline bool isNumeric(Base b) { return b == Base::Float || isTriple(b); }

std::string typeName(const Type& t);
std::string glslType(const Type& t);  // element type for arrays
// Can a value of type `from` be used where `to` is expected (assignment, argument)?
bool convertible(const Type& from, const Type& to);
int componentCount(Base b);  // words per element in parameter records
// Words a value of the type takes in parameter records (every element of an array).
inline int recordWords(const Type& t) {
  return componentCount(t.base) * (t.arrayLen > 0 ? t.arrayLen : 1);
}

}  // namespace slc
