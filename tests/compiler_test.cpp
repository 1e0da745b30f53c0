// The compiler front end and back end: preprocessing, parsing real-style code,
// and every standard shader through GLSL and SPIR-V validation.
#include "compiler.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "compile_util.h"

namespace {

slc::CompileResult compile(const std::string& text, slc::CompileOptions opts = {}) {
  static slc::StringTable st;
  return slc::compileSource("test.sl", text, opts, st);
}

// The shader checked, and its kernel (no lights) compiles and validates.
void expectKernelValidates(const slc::CompileResult& r) {
  ASSERT_TRUE(r.interface) << r.diagnostics;
  slc::StringTable st;
  auto k = slc::emitKernel(*r.interface, {}, st);
  std::vector<uint32_t> spv;
  std::string log;
  ASSERT_TRUE(slc::glslToSpirv(k.glsl, spv, log)) << log << k.glsl;
  EXPECT_TRUE(slc::validateSpirv(spv, log)) << log;
}

// Every .sl file of the folder compiles, emits GLSL that glslang accepts and SPIR-V
// that validates; returns how many there were.
int expectFolderCompiles(const std::string& dir) {
  slc::StringTable st;
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".sl") continue;
    ++count;
    auto r = slc::compileFile(e.path().string(), {}, st);
    EXPECT_TRUE(r.interface) << e.path() << "\n" << r.diagnostics;
    if (!r.interface) continue;
    auto k = slc::emitKernel(*r.interface, {}, st);
    std::vector<uint32_t> spv;
    std::string log;
    EXPECT_TRUE(slc::glslToSpirv(k.glsl, spv, log)) << e.path() << "\n" << log << k.glsl;
    EXPECT_TRUE(slc::validateSpirv(spv, log)) << e.path() << "\n" << log;
  }
  return count;
}

TEST(Compiler, EveryStandardShaderCompilesAndValidates) {
  EXPECT_GE(expectFolderCompiles(std::string(SLVK_SOURCE_DIR) + "/shaders"), 9);
}

TEST(Compiler, SurfaceWithLightsValidates) {
  slc::StringTable st;
  auto plastic = slvk::test::standardShader("plastic", st);
  auto amb = slvk::test::standardShader("ambientlight", st);
  auto spot = slvk::test::standardShader("spotlight", st);
  auto dist = slvk::test::standardShader("distantlight", st);
  auto k = slc::emitKernel(*plastic, {amb.get(), spot.get(), dist.get(), spot.get()}, st);
  std::vector<uint32_t> spv;
  std::string log;
  ASSERT_TRUE(slc::glslToSpirv(k.glsl, spv, log)) << log;
  EXPECT_TRUE(slc::validateSpirv(spv, log)) << log;
}

TEST(Preprocessor, MacrosWithArgumentsIncludesAndConditions) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "slvk_pp_test";
  fs::create_directories(dir);
  {
    std::ofstream h(dir / "filterwidth.h");
    h << "#ifndef FW_H\n#define FW_H\n#define MINFILTWIDTH 1.0e-6\n"
         "#define filterwidth(x) max(abs(x), MINFILTWIDTH)\n#endif\n";
  }
  slc::CompileOptions opts;
  opts.includeDirs.push_back(dir.string());
  opts.defines.push_back({"USE_SPEC", "1"});
  auto r = compile(
      "#include \"filterwidth.h\"\r\n"
      "#include <filterwidth.h>\r\n"
      "#define SQR(a) ((a) * (a))\r\n"
      "#define CAT(a, b) a##b\r\n"
      "surface t(float Kd = SQR(0.5);)\r\n"
      "{\r\n"
      "  float CAT(my, var) = filterwidth(s) /* comment */ + SQR(t);\r\n"
      "#if defined(USE_SPEC) && USE_SPEC > 0\r\n"
      "  Ci = myvar * Kd;\r\n"
      "#else\r\n"
      "  Ci = undefined_thing;\r\n"
      "#endif\r\n"
      "  Oi = \\\r\n Os;\r\n"
      "}\r\n",
      opts);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  EXPECT_EQ(r.errors, 0);
}

// The library of builtins written in RSL is preprocessed on its own: a shader's macros
// do not reach into it.
TEST(Preprocessor, AShadersMacrosDoNotReachTheLibrary) {
  auto r = compile(
      "#define V color(1, 0, 0)\n#define N 3\n#define L 0\n"
      "surface m() { normal Nf = faceforward(normalize(normal \"current\" (0, 0, 1)), I);"
      " Ci = V * specular(Nf, -normalize(I), 0.1) + diffuse(Nf) + phong(Nf, -I, 8); }");
  EXPECT_TRUE(r.interface) << r.diagnostics;
}

// What classic sources write and other compilers take: storage on a function's
// result and parameters, an empty parameter ";;" (a warning), components by index and
// pow of a colour (warnings naming the extension).
TEST(Parser, ClassicCompilersExtensionsCompile) {
  auto r = compile(
      "uniform float twice(uniform float x; varying float y;) { return 2 * x + 0 * y; }\n"
      "varying color tint(color c) { return c * 0.5; }\n"
      "surface c(float Kd = 1;; float Ks = 0.5;) {\n"
      "  point p = P; p[1] = Cs[2];\n"
      "  Ci = pow(tint(Cs), 2.2) * twice(Kd, s) + p[1] + (s > 0.5);\n}\n");
  ASSERT_TRUE(r.interface) << r.diagnostics;
  EXPECT_EQ(r.warnings, 5) << r.diagnostics;
  EXPECT_NE(r.diagnostics.find("indexing a point with [] is an extension"), std::string::npos)
      << r.diagnostics;
}

TEST(Parser, ClassicStyleCodeParses) {
  // 1990-style code: point for vectors, nested expressions, old-style function.
  auto r = compile(R"(
    float sqr(float x) { return x * x; }
    color blend(color a; color b; float t) { return mix(a, b, t); }
    /* C-style commas between typed parameters, as some compilers accept */
    float avg3(float a, float b, output float c) { c = a + b; return c / 2; }
    surface classic(float Ka = 1, Kd = .5; color tint = color "rgb" (1, .5, .25);
                    point origin = point "shader" (0, 0, 0); string sp = "world";)
    {
      point Nf = faceforward(normalize(N), I);
      point V = -normalize(I);
      float d = 0, i;
      for (i = 0; i < 4; i += 1) {
        if (d > 2) break; else d += sqr(i) * 0.1;
      }
      while (d > 1) d -= 0.5;
      point Pw = transform(sp, P);
      vector dir = vtransform("shader", "world", vector (1, 0, 0));
      float dd = depth(P) + ptlined(origin, Pw, P) + xcomp(dir);
      Oi = Os;
      float sum;
      d += avg3(1, 2, sum) * 0 + sum * 0;
      Ci = Os * blend(Cs, tint, clamp(d, 0, 1)) * (Ka * ambient() + Kd * diffuse(Nf))
           + (dd > 100 ? color 0 : color (0, 0, 0)) + (Nf . V) * 0;
    }
  )");
  expectKernelValidates(r);
}

TEST(ShaderInfo, ParametersAndGlobals) {
  slc::StringTable st;
  auto s = slvk::test::standardShader("plastic", st);
  ASSERT_TRUE(s);
  std::string json = slc::shaderInfoJson(*s, st);
  EXPECT_NE(json.find("\"class\": \"surface\""), std::string::npos);
  EXPECT_NE(json.find("{\"name\": \"roughness\", \"type\": \"float\""), std::string::npos);
  EXPECT_NE(json.find("\"default\": [0.1]"), std::string::npos);
  EXPECT_NE(json.find("\"globalsWritten\": [\"Ci\", \"Oi\"]"), std::string::npos) << json;
}

}  // namespace

namespace {

// The repository's own real-style shaders (tests/shaders): every one compiles,
// emits GLSL that glslang accepts and SPIR-V that validates.
TEST(Compiler, RealStyleShadersCompile) {
  EXPECT_GE(expectFolderCompiles(std::string(SLVK_SOURCE_DIR) + "/tests/shaders"), 18);
}

}  // namespace

TEST(Compiler, TransformsPromoteAFloatToAPoint) {
  // Found by the fuzzer: transform("object", PI) emitted the float where GLSL wants a
  // vec3. RSL promotes it, as everywhere else a point is taken.
  auto r = compile(R"(
    surface xf(float scale = 2;) {
      point a = transform("object", PI) * scale;
      vector b = vtransform("world", 1);
      normal c = ntransform("object", "world", 0.5);
      Ci = color (a + b + c);
    }
  )");
  expectKernelValidates(r);
}

// The split of a shader by one parameter (split.h, the previewer's edits).
namespace {
std::string splitBody(const slc::ShaderInterface& sh,
                      const std::vector<const slc::ShaderInterface*>& lights,
                      const std::string& param, slc::KernelVariant::Split mode,
                      slc::StringTable& st) {
  slc::KernelVariant v;
  v.split = mode;
  v.splitParam = param;
  v.splitPlane = 40;
  auto k = slc::emitKernel(sh, lights, st, v);
  std::vector<uint32_t> spv;
  std::string log;
  EXPECT_TRUE(slc::glslToSpirv(k.glsl, spv, log)) << log;
  auto b = k.glsl.find("void slvk_body()");
  return k.glsl.substr(b, k.glsl.find("\nvoid main()", b) - b);
}
size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

TEST(Split, AnEditOfKsLoadsTheDiffuseAndSpecularTerms) {
  slc::StringTable st;
  auto plastic = slvk::test::standardShader("plastic", st);
  auto dist = slvk::test::standardShader("distantlight", st);
  EXPECT_EQ(slc::splitFloats(*plastic, {dist.get()}, "Ks", 6), 6);
  std::string record =
      splitBody(*plastic, {dist.get()}, "Ks", slc::KernelVariant::Split::Record, st);
  std::string replay =
      splitBody(*plastic, {dist.get()}, "Ks", slc::KernelVariant::Split::Replay, st);
  // Record computes both terms and stores them; replay loads them and calls neither.
  EXPECT_EQ(count(record, "slvk_store3(40u"), 1u) << record;
  EXPECT_EQ(count(record, "slvk_store3(43u"), 1u) << record;
  EXPECT_EQ(count(replay, "slvk_load3(4"), 2u) << replay;
  EXPECT_EQ(count(replay, "fn_specular"), 0u) << replay;
  EXPECT_EQ(count(replay, "fn_diffuse"), 0u) << replay;
  EXPECT_EQ(count(replay, "_Ks"), 1u) << replay;
  // roughness reaches the specular term: the diffuse term and the specular's normal
  // Nf are cut (its weight, specularcolor * Ks, is parameters alone: as cheap to
  // compute as to load); the budget of 6 floats leaves V computed.
  std::string rough =
      splitBody(*plastic, {dist.get()}, "roughness", slc::KernelVariant::Split::Replay, st);
  EXPECT_EQ(slc::splitFloats(*plastic, {dist.get()}, "roughness", 6), 6) << rough;
  EXPECT_EQ(slc::splitFloats(*plastic, {dist.get()}, "roughness", 3), 3) << rough;
  EXPECT_EQ(count(rough, "fn_specular"), 1u) << rough;
  EXPECT_EQ(count(rough, "fn_diffuse"), 0u) << rough;
  EXPECT_EQ(slc::splitFloats(*plastic, {dist.get()}, "nosuch", 6), 0);
}

TEST(Split, ControlAndLoopsThatTheParameterReachesAreNotCut) {
  slc::StringTable st;
  auto r = compile(R"(
    surface s(float K = 1; float J = 2;) {
      float a = noise(P * J);      // not reached by K
      float b = 0, i;
      for (i = 0; i < 3; i += 1) b += K * noise(P * i);  // a loop: computed whole
      if (K > 0.5)
        Ci = color (a * J);        // under K: computed whole
      else
        Ci = color (b + a);
      Ci += K * color (sin(a), cos(a), a);  // the colour of a is cut
    }
  )");
  ASSERT_TRUE(r.interface) << r.diagnostics;
  EXPECT_EQ(slc::splitFloats(*r.interface, {}, "K", 6), 3);
  std::string replay = splitBody(*r.interface, {}, "K", slc::KernelVariant::Split::Replay, st);
  EXPECT_EQ(count(replay, "slvk_load3(40u)"), 1u) << replay;
  EXPECT_EQ(count(replay, "sin("), 0u) << replay;
  // J reaches a and what uses it; the loop's b is not reached: cut where the else
  // branch reads it (the condition does not depend on J).
  EXPECT_EQ(slc::splitFloats(*r.interface, {}, "J", 6), 1);
  std::string j = splitBody(*r.interface, {}, "J", slc::KernelVariant::Split::Replay, st);
  EXPECT_EQ(count(j, "slvk_load1(40u)"), 1u) << j;
  // A return under the parameter decides which points go on: no split.
  auto ret = compile(R"(
    surface s(float K = 1;) {
      float a = noise(P);
      if (K > 0.5) { Ci = 1; return; }
      Ci = color (sin(a)) * K;
    }
  )");
  ASSERT_TRUE(ret.interface) << ret.diagnostics;
  EXPECT_EQ(slc::splitFloats(*ret.interface, {}, "K", 6), 0);
}
