#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "ri/ri.h"
#include "ri/rib_reader.h"
#include "shade/shader_library.h"

namespace slvk::test {

vk::Context& context() {
  static vk::Context ctx;
  return ctx;
}

double RibFrame::coverage() const {
  double sum = 0;
  for (size_t i = 3; i < image.rgba.size(); i += 4) sum += image.rgba[i];
  return sum;
}

std::string RibFrame::allMessages() const {
  std::string s;
  for (const auto& m : messages) s += m + "\n";
  return s;
}

ParamValue stringParam(const std::string& name, const std::string& value) {
  ParamValue p = makeParam(name);
  p.strings = {value};
  return p;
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

RibFrame renderOrtho64(const std::string& body, const std::string& head) {
  return renderRib(head +
                   "Format 64 64 1\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\n"
                   "PixelSamples 4 4\nPixelFilter \"box\" 1 1\nQuantize \"rgba\" 0 0 0 0\n"
                   "Translate 0 0 5\nWorldBegin\n" +
                   body + "\nWorldEnd\n");
}

std::vector<float> riOrthoImage(int pixels, int samples, const std::function<void()>& options,
                                const std::function<void()>& world) {
  // A file of this test's own: ctest runs tests in parallel processes.
  std::string out = (std::filesystem::temp_directory_path() /
                     ("slvk_ri" + std::to_string(pixels) + "_" +
                      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                      "_" + std::to_string(::getpid()) + ".tif"))
                        .string();
  std::filesystem::remove(out);
  RiBegin(RI_NULL);
  RiFormat(pixels, pixels, 1);
  RiProjection((RtToken) "orthographic", RI_NULL);
  RiScreenWindow(-2, 2, -2, 2);
  RiPixelSamples(static_cast<RtFloat>(samples), static_cast<RtFloat>(samples));
  RiPixelFilter(RiBoxFilter, 1, 1);
  RiQuantize((RtToken) "rgba", 0, 0, 0, 0);
  RiDisplay(out.c_str(), (RtToken) "file", (RtToken) "rgba", RI_NULL);
  if (options) options();
  RiTranslate(0, 0, 5);
  RiWorldBegin();
  world();
  RiWorldEnd();
  RiEnd();
  std::vector<float> px;
  if (auto in = OIIO::ImageInput::open(out)) {
    px.resize(static_cast<size_t>(pixels) * pixels * 4);
    if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data())) px.clear();
    in->close();
  }
  std::filesystem::remove(out);
  return px;
}

std::vector<float> riOrtho64(const std::function<void()>& options,
                             const std::function<void()>& world) {
  return riOrthoImage(64, 4, options, world);
}

const float* orthoPixel(const RibFrame& f, float x, float y) {
  int px = static_cast<int>((x + 2) * 16), py = static_cast<int>((2 - y) * 16);
  return &f.image.rgba[(static_cast<size_t>(py) * 64 + px) * 4];
}

}  // namespace slvk::test
