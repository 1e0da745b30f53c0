// The host's and the kernels' views of the ABI agree: each push struct, filled with
// distinct values, comes back word for word from a kernel that reads every member by
// name, and each constant the GLSL sees equals the C++ one.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "compiler.h"
#include "prelude_sources.h"
#include "slvk_abi.h"
#include "test_util.h"

namespace {

namespace abi = slvk::abi;

// A kernel with the struct `members` as its push constants whose body `body` writes
// words to out[]; returns them.
std::vector<uint32_t> runKernel(const std::string& members, const std::string& body,
                                const void* push, uint32_t pushBytes, size_t words) {
  std::string glsl = std::string("#version 440\nlayout(local_size_x = 1) in;\n") +
                     slc::prelude::abiGlsl() + "\nlayout(push_constant) uniform Push { " + members +
                     " } pc;\nlayout(std430, binding = 0) buffer Out { uint o[]; };\n"
                     "void main() {\n  uint w = 0u;\n" +
                     body + "}\n";
  std::vector<uint32_t> spv;
  std::string log;
  EXPECT_TRUE(slc::glslToSpirv(glsl, spv, log)) << log << "\n" << glsl;
  auto& ctx = slvk::test::context();
  slvk::vk::Buffer out(ctx, words * 4);
  std::memset(out.data(), 0xAB, words * 4);
  slvk::vk::ComputePipeline pipe(ctx, spv, 1, pushBytes);
  ctx.run([&](VkCommandBuffer cmd) { pipe.dispatch(cmd, {&out}, push, 1); });
  return std::vector<uint32_t>(out.as<uint32_t>(), out.as<uint32_t>() + words);
}

// GLSL that writes a member's words in order, and host code that fills it.
std::string writeMember(const char* type, const char* member, int count) {
  std::ostringstream o;
  std::string t = type;
  for (int i = 0; i < count; ++i) {
    std::string m = std::string("pc.") + member + (count > 1 ? "[" + std::to_string(i) + "]" : "");
    if (t == "u32")
      o << "  o[w++] = " << m << ";\n";
    else if (t == "f32")
      o << "  o[w++] = floatBitsToUint(" << m << ");\n";
    else  // mat4, column-major
      o << "  for (int c = 0; c < 4; ++c) for (int r = 0; r < 4; ++r) o[w++] = "
           "floatBitsToUint("
        << m << "[c][r]);\n";
  }
  return o.str();
}

// Distinct, exactly representable values for every word of a struct.
template <class T>
T distinctValues(std::vector<std::string>& kinds) {
  T s;
  uint32_t* w = reinterpret_cast<uint32_t*>(&s);
  for (size_t i = 0; i < sizeof(T) / 4; ++i) {
    float f = 1.5f + static_cast<float>(i);
    if (kinds[i] == "u32")
      w[i] = 0x01000000u + static_cast<uint32_t>(i) * 0x10101u;
    else
      std::memcpy(&w[i], &f, 4);
  }
  return s;
}

#define SLVK_TEST_KIND(type, member) kinds.push_back(#type == std::string("mat4") ? "" : #type);
#define SLVK_TEST_KIND_ARRAY(type, member, count) \
  for (int i = 0; i < (count); ++i) kinds.push_back(#type);
#define SLVK_TEST_BODY(type, member) body += writeMember(#type, #member, 1);
#define SLVK_TEST_BODY_ARRAY(type, member, count) body += writeMember(#type, #member, count);

#define SLVK_PUSH_ROUND_TRIP(name, rows, glslMembers)                                            \
  TEST(Abi, name##RoundTrips) {                                                                  \
    std::vector<std::string> kinds;                                                              \
    std::string body;                                                                            \
    rows(SLVK_TEST_KIND, SLVK_TEST_KIND_ARRAY);                                                  \
    rows(SLVK_TEST_BODY, SLVK_TEST_BODY_ARRAY);                                                  \
    /* A mat4 row is 16 float words. */                                                          \
    std::vector<std::string> words;                                                              \
    for (const auto& k : kinds)                                                                  \
      for (int i = 0; i < (k.empty() ? 16 : 1); ++i) words.push_back(k.empty() ? "f32" : k);     \
    ASSERT_EQ(words.size() * 4, sizeof(abi::name)) << "C++ padding in " #name;                   \
    abi::name push = distinctValues<abi::name>(words);                                           \
    auto got = runKernel(glslMembers, body, &push, sizeof(push), words.size());                  \
    const uint32_t* want = reinterpret_cast<const uint32_t*>(&push);                             \
    for (size_t i = 0; i < words.size(); ++i) EXPECT_EQ(got[i], want[i]) << #name " word " << i; \
  }

SLVK_PUSH_ROUND_TRIP(ShadePush, SLVK_ABI_SHADE_PUSH, "SLVK_SHADE_PUSH_MEMBERS")
SLVK_PUSH_ROUND_TRIP(HidePush, SLVK_ABI_HIDE_PUSH, "SLVK_HIDE_PUSH_MEMBERS")
SLVK_PUSH_ROUND_TRIP(ResolvePush, SLVK_ABI_RESOLVE_PUSH, "SLVK_RESOLVE_PUSH_MEMBERS")
SLVK_PUSH_ROUND_TRIP(FilterPush, SLVK_ABI_FILTER_PUSH, "SLVK_FILTER_PUSH_MEMBERS")

TEST(Abi, ConstantsAgree) {
  std::vector<uint32_t> want;
  std::string body;
  // The GLSL names are the generator's: read them back from the generated text, in order.
  std::istringstream text(slc::prelude::abiGlsl());
  std::string line;
  while (std::getline(text, line)) {
    if (line.rfind("const uint ", 0) != 0) continue;
    std::string name = line.substr(11, line.find(' ', 11) - 11);
    body += "  o[w++] = " + name + ";\n";
  }
#define SLVK_TEST_CONSTANT(name, value) want.push_back(abi::k##name);
  SLVK_ABI_CONSTANTS(SLVK_TEST_CONSTANT)
#undef SLVK_TEST_CONSTANT
  uint32_t dummy[1] = {0};
  auto got = runKernel("uint unused;", body, dummy, 4, want.size());
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(got[i], want[i]) << "constant " << i;
}

}  // namespace
