// Hostile shader sources (issue 11): nesting and sums deep enough to overflow a
// recursive compiler's stack, #if arithmetic that traps or overflows, and names the file
// system refuses. Each must be a file:line:col error, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "compiler.h"

namespace {

slc::CompileResult compile(const std::string& text) {
  slc::StringTable st;
  return slc::compileSource("hostile.sl", text, {}, st);
}

void expectError(const std::string& text, const std::string& words) {
  auto r = compile(text);
  EXPECT_GT(r.errors, 0);
  EXPECT_FALSE(r.interface);
  EXPECT_NE(r.diagnostics.find("hostile.sl:"), std::string::npos) << r.diagnostics;
  EXPECT_NE(r.diagnostics.find(words), std::string::npos) << r.diagnostics;
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

TEST(HostileInput, DeepParenthesesAreAnError) {
  expectError("surface s() { Ci = " + repeat("(", 20000) + "1" + repeat(")", 20000) + "; }\n",
              "too deeply nested");
}

TEST(HostileInput, LongSumsAreAnError) {
  // One loop in the parser, 30,000 levels for every pass after it.
  expectError("surface s() { float x = 1; Ci = x" + repeat(" + x", 30000) + "; }\n",
              "expression too deeply nested (more than 1000 levels)");
}

TEST(HostileInput, DeepUnaryAndStatementsAreAnError) {
  expectError("surface s() { Ci = " + repeat("- ", 20000) + "1; }\n", "too deeply nested");
  expectError("surface s() { " + repeat("if (u > 0) ", 20000) + "Ci = 1; }\n", "too deeply nested");
  expectError("surface s() { " + repeat("{", 20000) + repeat("}", 20000) + " }\n",
              "too deeply nested");
}

TEST(HostileInput, NestingThatShadersUseCompiles) {
  auto r = compile("surface s() { float x = 1; Ci = " + repeat("(", 50) + "x" + repeat(")", 50) +
                   repeat(" + x", 200) + "; }\n");
  EXPECT_EQ(r.errors, 0) << r.diagnostics;
}

TEST(HostileInput, IfArithmeticIsDefined) {
  // LLONG_MIN / -1 traps in C++; shifts past 63 and overflowing sums are undefined.
  auto r = compile(
      "#if (-9223372036854775807 - 1) / -1 < 0 && (1 << 62) * 4 == 0\n"
      "surface s() { Ci = 1; }\n#else\nsurface s() { Ci = 0; }\n#endif\n");
  EXPECT_EQ(r.errors, 0) << r.diagnostics;
  expectError("#if 1 << 64\n#endif\nsurface s() { Ci = 1; }\n", "shift count out of range");
  expectError("#if 1e300\n#endif\nsurface s() { Ci = 1; }\n", "number out of range");
  expectError("#if " + repeat("(", 20000) + "1" + repeat(")", 20000) +
                  "\n#endif\nsurface s() { Ci = 1; }\n",
              "#if expression nests too deeply");
  expectError("#if " + repeat("- ", 20000) + "1\n#endif\nsurface s() { Ci = 1; }\n",
              "#if expression nests too deeply");
}

TEST(HostileInput, IncludesThatAreNoFile) {
  // Too long for the file system, and a device that never ends.
  expectError("#include \"" + std::string(5000, 'a') + ".h\"\nsurface s() { Ci = 1; }\n",
              "include");
  expectError("#include \"/dev/zero\"\nsurface s() { Ci = 1; }\n", "include");
}

TEST(HostileInput, RecursionAndRedefinitionAreErrors) {
  // Both reached glslang before ("internal: generated GLSL does not compile"), and a
  // second definition was silently ignored.
  expectError("float f(float x) { return x > 0 ? f(x - 1) : 0; }\nsurface s() { Ci = f(u); }\n",
              "hostile.sl:1:35: error: 'f' calls itself");
  expectError(
      "float a(float x) { return b(x); }\nfloat b(float x) { return a(x); }\n"
      "surface s() { Ci = a(u); }\n",
      "hostile.sl:2:27: error: 'a' calls itself");
  expectError(
      "float f(float x) { return x; }\nfloat f(float y) { return 2 * y; }\n"
      "surface s() { Ci = f(u); }\n",
      "hostile.sl:2:7: error: function 'f' is defined twice with these parameter types "
      "(first at line 1)");
  // Overloads by parameter type stay allowed.
  auto r = compile(
      "float f(float x) { return x; }\nfloat f(point p) { return xcomp(p); }\n"
      "surface s() { Ci = f(u) + f(P); }\n");
  EXPECT_EQ(r.errors, 0) << r.diagnostics;
}

TEST(HostileInput, ArraySizesAndConstantIndicesAreChecked) {
  // 4 GB of varying array (a time-out), a length that wrapped to 1, and indices the
  // kernel clamped silently.
  expectError("surface s() { float a[100000000]; Ci = 1; }\n",
              "hostile.sl:1:23: error: array length must be a whole number from 1 to 4096, not "
              "100000000");
  expectError("surface s() { float a[4294967297]; Ci = 1; }\n", "not 4294967297");
  expectError("surface s(float k[0] = {}) { Ci = 1; }\n", "array length must be");
  expectError("surface s() { float a[4]; a[0] = 1; Ci = a[4]; }\n",
              "hostile.sl:1:44: error: index 4 is out of range for float[4] (0 to 3)");
  expectError("surface s() { float a[4]; a[0] = 1; Ci = a[-1]; }\n", "index -1 is out of range");
  auto r = compile("surface s() { float a[4] = {1, 2, 3, 4}; Ci = a[0] + a[3]; }\n");
  EXPECT_EQ(r.errors, 0) << r.diagnostics;
}

TEST(HostileInput, SourcesThatGrowWithoutEndStop) {
  // A header that includes itself twice: 2^64 reads under the depth limit alone.
  auto dir = std::filesystem::temp_directory_path() / "slvk_hostile_input";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "self.h") << "#include \"self.h\"\n#include \"self.h\"\n";
  slc::StringTable st;
  slc::CompileOptions opts;
  opts.includeDirs = {dir.string()};
  auto r =
      slc::compileSource("hostile.sl", "#include \"self.h\"\nsurface s() { Ci = 1; }\n", opts, st);
  EXPECT_GT(r.errors, 0);
  EXPECT_NE(r.diagnostics.find("more than 10000 #include files read"), std::string::npos)
      << r.diagnostics.substr(0, 2000);
  // A macro used on many lines between directives: each expansion stays under its own
  // guard, the run does not (1.1 M substitutions of one token each).
  std::string text = "#define X y\nsurface s() {\n" +
                     repeat(repeat("X ", 1000) + "\n#undef NOTHING\n", 1100) + "}\n";
  expectError(text, "more than 1000000 macro substitutions");
}

TEST(HostileInput, MacroArgumentsThatGrowStopBeforeTheirMemoryDoes) {
  // fuzz_preprocess found a source that took past 3 GB in few substitutions: tokens made
  // inside arguments (expanded once per use) waited in queues no budget counted, each
  // with the macros of its hide set. Here 2^16 uses of a 100-token macro through a
  // doubling argument: 131 k substitutions, 6.5 M tokens of 17 hidden macros each.
  std::string text = "#define W" + repeat(" a", 100) + "\n#define D(x) x x\n";
  text += "surface s() {\n" + repeat("D(", 16) + "W" + repeat(")", 16) + "\n}\n";
  expectError(text, "macro expansion makes more than 4000000 tokens");
}

}  // namespace
