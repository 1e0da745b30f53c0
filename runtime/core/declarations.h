#pragma once
// Parameter declarations ("uniform float", "varying color", "vertex point",
// "constant string[2]"): the one parser and table that RIB, the C binding and the
// primitive variables share. A name's declaration is its inline one when given, else
// what Declare said, else the standard one (P, N, Cs, st, ... and the options and
// attributes slvk knows).
#include <map>
#include <string>

namespace slvk {

struct Declaration {
  enum class Class { Constant, Uniform, Varying, Vertex, FaceVarying };
  enum class Type { Unknown, Float, Integer, String, Color, Point, Vector, Normal, HPoint, Matrix };
  Class cls = Class::Uniform;
  Type type = Type::Unknown;
  int arraySize = 1;
  bool known() const { return type != Type::Unknown; }
  // Floats (or strings) in one value: 3 for a colour, 16 for a matrix, times the array size.
  int valuesPerItem() const;
  // Components interpolated over a surface: 0 for types slvk does not interpolate.
  int interpolatedComps() const;
  // 'p', 'v' or 'n' for one point, vector or normal (moved between spaces); else 0.
  char space() const;
};

Declaration parseDeclaration(const std::string& text);

class DeclarationTable {
 public:
  void declare(const std::string& name, const std::string& text);
  // Declare's declaration of `name`, if any.
  const Declaration* declared(const std::string& name) const;
  // The inline declaration if it names a type, else Declare's, else `fallback` (a
  // shader parameter's own type, for the C binding), else the standard one (unknown
  // when none).
  Declaration lookup(const std::string& name, const std::string& inlineDecl,
                     const Declaration* fallback = nullptr) const;
  static const Declaration* standard(const std::string& name);

 private:
  std::map<std::string, Declaration> declared_;
};

}  // namespace slvk
