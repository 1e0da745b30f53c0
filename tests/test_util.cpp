#include "test_util.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ri/rib_reader.h"
#include "shade/shader_library.h"

namespace slvk::test {

vk::Context& context() {
  static vk::Context ctx;
  return ctx;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::shared_ptr<const slc::CompiledShader> standardShader(const std::string& name,
                                                          slc::StringTable& st) {
  auto r = slc::compileFile(std::string(SLVK_SOURCE_DIR) + "/shaders/" + name + ".sl", {}, st);
  EXPECT_TRUE(r.shader) << r.diagnostics;
  return r.shader;
}

double RibFrame::coverage() const {
  double sum = 0;
  for (size_t i = 3; i < image.rgba.size(); i += 4) sum += image.rgba[i];
  return sum;
}

RibFrame renderRib(const std::string& rib, bool writeFiles) {
  RibFrame f;
  ShaderLibrary shaders;
  Renderer renderer(context(), shaders);
  renderer.writeFiles = writeFiles;
  Scene scene(shaders, [&](const std::string& m) { f.messages.push_back(m); });
  scene.setRenderer([&](const Scene& s) {
    f.image = renderer.render(s, "");
    f.stats = renderer.stats();
    for (auto& m : renderer.messages) f.messages.push_back(m);
    f.widths.push_back(s.options.xres);
    ++f.frames;
  });
  readRibText(scene, "test.rib", rib);
  return f;
}

}  // namespace slvk::test
