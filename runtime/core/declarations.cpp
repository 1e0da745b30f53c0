#include "core/declarations.h"

#include <cstdlib>
#include <sstream>

namespace slvk {

int Declaration::valuesPerItem() const {
  switch (type) {
    case Type::Color:
    case Type::Point:
    case Type::Vector:
    case Type::Normal:
      return 3 * arraySize;
    case Type::HPoint:
      return 4 * arraySize;
    case Type::Matrix:
      return 16 * arraySize;
    default:
      return arraySize;
  }
}

int Declaration::interpolatedComps() const {
  switch (type) {
    case Type::Float:
    case Type::Integer:
    case Type::Color:
    case Type::Point:
    case Type::Vector:
    case Type::Normal:
      return valuesPerItem();
    default:
      return 0;
  }
}

char Declaration::space() const {
  if (arraySize != 1) return 0;
  return type == Type::Point ? 'p' : type == Type::Vector ? 'v' : type == Type::Normal ? 'n' : 0;
}

Declaration parseDeclaration(const std::string& text) {
  using C = Declaration::Class;
  using T = Declaration::Type;
  static const std::map<std::string, C> classes = {{"constant", C::Constant},
                                                   {"uniform", C::Uniform},
                                                   {"varying", C::Varying},
                                                   {"vertex", C::Vertex},
                                                   {"facevarying", C::FaceVarying}};
  static const std::map<std::string, T> types = {
      {"float", T::Float},   {"integer", T::Integer}, {"int", T::Integer},   {"string", T::String},
      {"color", T::Color},   {"point", T::Point},     {"vector", T::Vector}, {"normal", T::Normal},
      {"hpoint", T::HPoint}, {"matrix", T::Matrix}};
  Declaration d;
  std::istringstream ss(text);
  std::string w;
  while (ss >> w) {
    int n = 1;
    if (size_t b = w.find('['); b != std::string::npos) {
      n = std::atoi(w.c_str() + b + 1);
      w = w.substr(0, b);
    }
    if (auto c = classes.find(w); c != classes.end()) {
      d.cls = c->second;
    } else if (auto t = types.find(w); t != types.end()) {
      d.type = t->second;
      d.arraySize = n > 0 ? n : 1;
    }
  }
  return d;
}

const Declaration* DeclarationTable::standard(const std::string& name) {
  static const std::map<std::string, Declaration> table = [] {
    std::map<std::string, Declaration> t;
    for (const auto& [n, text] :
         std::map<std::string, std::string>{// Primitive variables.
                                            {"P", "vertex point"},
                                            {"Pw", "vertex hpoint"},
                                            {"Pz", "vertex float"},
                                            {"N", "varying normal"},
                                            {"width", "varying float"},
                                            {"constantwidth", "constant float"},
                                            {"Np", "uniform normal"},
                                            {"Cs", "varying color"},
                                            {"Os", "varying color"},
                                            {"s", "varying float"},
                                            {"t", "varying float"},
                                            {"st", "varying float[2]"},
                                            // Options and attributes slvk knows.
                                            {"fov", "float"},
                                            {"bucketsize", "integer[2]"},
                                            {"gridsize", "integer"},
                                            {"occlusion", "integer"},
                                            {"shader", "string"},
                                            {"texture", "string"},
                                            {"texturememory", "integer"},
                                            {"bias", "float"},
                                            {"sphere", "float"},
                                            {"coordinatesystem", "string"},
                                            {"name", "string"}})
      t[n] = parseDeclaration(text);
    return t;
  }();
  auto it = table.find(name);
  return it == table.end() ? nullptr : &it->second;
}

void DeclarationTable::declare(const std::string& name, const std::string& text) {
  declared_[name] = parseDeclaration(text);
}

const Declaration* DeclarationTable::declared(const std::string& name) const {
  auto it = declared_.find(name);
  return it == declared_.end() ? nullptr : &it->second;
}

Declaration DeclarationTable::lookup(const std::string& name, const std::string& inlineDecl,
                                     const Declaration* fallback) const {
  Declaration d = parseDeclaration(inlineDecl);
  if (d.known()) return d;
  if (const Declaration* e = declared(name)) return *e;
  if (fallback && fallback->known()) return *fallback;
  if (const Declaration* s = standard(name)) return *s;
  return {};
}

}  // namespace slvk
