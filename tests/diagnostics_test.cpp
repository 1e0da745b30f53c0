// Diagnostics: file:line:col, the source line and a caret, several errors per run.
#include <gtest/gtest.h>

#include "compiler.h"

namespace {

std::string errorsOf(const std::string& text) {
  slc::StringTable st;
  auto r = slc::compileSource("bad.sl", text, {}, st);
  EXPECT_GT(r.errors, 0) << "expected an error in:\n" << text;
  EXPECT_FALSE(r.shader);
  return r.diagnostics;
}

void expectAt(const std::string& d, const std::string& where, const std::string& words) {
  EXPECT_NE(d.find("bad.sl:" + where + ": error: "), std::string::npos) << d;
  EXPECT_NE(d.find(words), std::string::npos) << d;
}

TEST(Diagnostics, SyntaxError) {
  std::string d = errorsOf("surface s()\n{\n  Ci = Cs +;\n}\n");
  expectAt(d, "3:12", "expected an expression before ';'");
  EXPECT_NE(d.find("  Ci = Cs +;\n           ^\n"), std::string::npos) << d;
}

TEST(Diagnostics, UnknownIdentifierSuggests) {
  std::string d = errorsOf("surface s()\n{\n  Ci = Cz;\n}\n");
  expectAt(d, "3:8", "unknown identifier 'Cz'; did you mean 'Cs'?");
}

TEST(Diagnostics, TypeMismatch) {
  std::string d = errorsOf("surface s()\n{\n  float f = \"text\";\n  Ci = Cs;\n}\n");
  expectAt(d, "3:13", "type mismatch");
}

TEST(Diagnostics, ColorPlusPointIsAnError) {
  std::string d = errorsOf("surface s()\n{\n  Ci = Cs + P;\n}\n");
  expectAt(d, "3:11", "cannot combine color and point");
}

TEST(Diagnostics, IlluminanceInALight) {
  std::string d = errorsOf("light l()\n{\n  Cl = 0;\n  illuminance(P) { Cl = 1; }\n}\n");
  expectAt(d, "4:3", "illuminance is allowed only in surface and volume shaders");
}

TEST(Diagnostics, VaryingAssignedToUniform) {
  std::string d = errorsOf("surface s()\n{\n  uniform float x = 0;\n  x = u;\n  Ci = x;\n}\n");
  expectAt(d, "4:5", "cannot assign a varying value to uniform variable 'x'");
}

TEST(Diagnostics, WrongArgumentCountListsSignatures) {
  std::string d = errorsOf("surface s()\n{\n  Ci = mix(Cs, Os);\n}\n");
  expectAt(d, "3:8", "no version of 'mix' takes (color, color)");
  EXPECT_NE(d.find("mix(float|color|point|vector|normal"), std::string::npos) << d;
}

TEST(Diagnostics, SeveralErrorsInOneRun) {
  std::string d =
      errorsOf("surface s()\n{\n  float a = nope1;\n  float b = nope2;\n  Ci = P . Cs . 2;\n}\n");
  expectAt(d, "3:13", "nope1");
  expectAt(d, "4:13", "nope2");
  expectAt(d, "5:15", "'.' (dot product) needs two points");
}

TEST(Diagnostics, SeveralSyntaxErrorsInOneRun) {
  std::string d = errorsOf("surface s()\n{\n  Ci = (1,2);\n  float = 3;\n  Oi = 1;\n}\n");
  expectAt(d, "3:8", "a tuple needs 3 components");
  expectAt(d, "4:9", "expected an expression before '='");
}

TEST(Diagnostics, LightStatementOutsideLight) {
  std::string d = errorsOf("surface s()\n{\n  solar() { Ci = 1; }\n}\n");
  expectAt(d, "3:3", "solar is allowed only in light shaders");
}

TEST(Diagnostics, UnterminatedCommentAndMissingInclude) {
  std::string d = errorsOf("#include \"nowhere.h\"\nsurface s() { Ci = 1; }\n/* open");
  expectAt(d, "1:2", "cannot find include file 'nowhere.h'");
  expectAt(d, "3:1", "unterminated comment");
}

}  // namespace
