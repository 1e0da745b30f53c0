#pragma once
// What the runtime knows of a shader: its class, its parameters with their record
// layout and defaults, the globals it reads and writes, and what its kernels need
// from the renderer. No syntax tree: a CompiledShader (shader.h) is one, with its
// source behind it, and the kernel emitters (glsl_emit.h) take it through this type.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "types.h"

namespace slc {

enum class ShaderClass { None, Surface, Light, Displacement, Volume, Imager, Transformation };
const char* className(ShaderClass c);

struct ParamInfo {
  std::string name;
  Type type;
  bool varying = false;
  bool output = false;
  uint32_t offset = 0;  // word offset in the instance record
  // The default when it is a constant (numbers, tuples, strings); else the source text.
  std::optional<std::vector<float>> constDefault;
  std::optional<std::string> stringDefault;
  std::string defaultText;
  // The default is the same for every point (no globals, no "object" space): the
  // instance initialisation kernel evaluates it once.
  bool perInstanceDefault = true;
};

// A string made once per instance from its values: concat or format of constants and
// uniform parameters (texture(concat(basename, ".tx"))). The host evaluates it when it
// builds the instance record and writes the string's id at `word`; kernels read it there.
struct StringRecipe {
  struct Arg {
    int param = -1;    // a shader parameter (its value, given or default), else:
    std::string text;  // a constant string
    double number = 0;
    bool isNumber = false;
  };
  // "concat", "format" (args[0] the format) or "match" (args[0] the pattern; the word
  // is then a float, 1 where the pattern is found in args[1]).
  std::string op;
  std::vector<Arg> args;
  uint32_t word = 0;
  bool namesMap = false;  // the name of a map lookup
};
// The RSL format() of `values` (strings or numbers): %s %d %i %f %g %e %%.
struct FormatValue {
  std::string text;
  double number = 0;
  bool isNumber = false;
};
std::string formatRsl(const std::string& format, const std::vector<FormatValue>& values,
                      bool* tooFew = nullptr);

struct ShaderInterface {
  virtual ~ShaderInterface() = default;
  std::string name;
  ShaderClass cls = ShaderClass::None;
  std::vector<ParamInfo> params;
  uint32_t recordWords = 0;   // size of one instance record
  uint32_t maskWords = 0;     // words of the "parameter given" bit mask after the matrices
  uint32_t categoryWord = 0;  // lights: the record word with the light's category bits
  uint32_t globalsRead = 0;
  uint32_t globalsWritten = 0;
  bool ambientLight = false;  // a light with neither illuminate nor solar
  bool usesIlluminance = false;
  bool usesLightsource = false;  // lightsource() needs each light's own values
  bool usesAmbient = false;      // calls ambient() (directly or in a function)
  // solar() without a cone: light from every direction, which arrives along the axis of
  // the illuminance statement asking (slvk_solar_axis; the surface normal for lights
  // evaluated once at P).
  bool omniSolar = false;
  std::vector<std::string> strings;  // string constants used
  // Maps: the constants and the string parameters that name them; when a name is made
  // from other values, any string of the shader may name one.
  bool usesMaps = false;
  // Where its loops are ("file:line"), for the renderer's message when one runs past
  // its iteration budget (Option "limits" "shaderloops").
  std::vector<std::string> loopSites;
  std::vector<std::string> mapNames, mapParams;
  bool mapNamesComputed = false;
  std::vector<StringRecipe> stringRecipes;
  int paramIndex(const std::string& n) const {
    for (size_t i = 0; i < params.size(); ++i)
      if (params[i].name == n) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace slc
