#include "compile_util.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace slvk::test {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::shared_ptr<const slc::ShaderInterface> standardShader(const std::string& name,
                                                           slc::StringTable& st) {
  auto r = slc::compileFile(std::string(SLVK_SOURCE_DIR) + "/shaders/" + name + ".sl", {}, st);
  EXPECT_TRUE(r.interface) << r.diagnostics;
  return r.interface;
}

}  // namespace slvk::test
