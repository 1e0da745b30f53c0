#pragma once
// Name-value parameter lists of the RenderMan Interface ("Kd" [0.5], "P" [...]).
#include <string>
#include <vector>

namespace slvk {

struct ParamValue {
  std::string name;  // bare name, "Kd" for "uniform float Kd"
  std::string decl;  // inline declaration words before the name, if any
  std::vector<float> floats;
  std::vector<std::string> strings;
};
using ParamList = std::vector<ParamValue>;

// Splits "uniform float Kd" into decl "uniform float" and name "Kd".
ParamValue makeParam(const std::string& token);
const ParamValue* findParam(const ParamList& list, const std::string& name);

}  // namespace slvk
