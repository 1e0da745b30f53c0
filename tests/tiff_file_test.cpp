// The renderer's own TIFF pictures (image/tiff_file.h) read back through OpenImageIO:
// the same values for 8-bit, 16-bit and float samples, colour, alpha as the associated
// alpha channel, and a failed write that leaves the earlier picture in place.
#include "image/tiff_file.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

namespace {

namespace fs = std::filesystem;
using slvk::DepthFile;
using slvk::ImageFile;
using slvk::PixelFormat;

const char* kRgba[] = {"R", "G", "B", "A"};
const char* kAlpha[] = {"A"};
const char* kNamed[] = {"s"};

ImageFile picture(const std::string& path, int w, int h, int channels, const char* const* names,
                  PixelFormat format, const std::vector<float>& values) {
  ImageFile f{};
  f.path = path.c_str();
  f.width = f.fullWidth = w;
  f.height = f.fullHeight = h;
  f.channels = channels;
  f.format = format;
  f.channelNames = names;
  f.alphaChannel = channels == 4 ? 3 : -1;
  f.zChannel = -1;
  f.values = values.data();
  f.depthFile = DepthFile::None;
  return f;
}

std::vector<float> readBack(const std::string& path, OIIO::ImageSpec& spec) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  spec = in->spec();
  std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  return px;
}

fs::path dir() {
  fs::path d = fs::temp_directory_path() / "slvk_tiff_file_test";
  fs::create_directories(d);
  return d;
}

TEST(TiffFile, ValuesReadBackInEveryFormat) {
  const int w = 7, h = 5;
  std::vector<float> v(w * h * 4);
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i % 256) / 255.f;
  struct Case {
    PixelFormat format;
    const char* type;
    float tol;
  } cases[] = {{PixelFormat::Uint8, "uint8", 1e-6f},
               {PixelFormat::Uint16, "uint16", 0.5f / 65535},
               {PixelFormat::Float, "float", 0}};
  for (const Case& c : cases) {
    std::string path = (dir() / (std::string("v_") + c.type + ".tif")).string();
    ImageFile f = picture(path, w, h, 4, kRgba, c.format, v);
    ASSERT_TRUE(slvk::tiff_file::writesNatively(f));
    ASSERT_EQ(slvk::tiff_file::write(f), "");
    OIIO::ImageSpec spec;
    std::vector<float> got = readBack(path, spec);
    EXPECT_EQ(spec.format, OIIO::TypeDesc(c.type));
    EXPECT_EQ(spec.nchannels, 4);
    EXPECT_EQ(spec.alpha_channel, 3);
    EXPECT_EQ(spec.get_int_attribute("oiio:UnassociatedAlpha", 0), 0);  // premultiplied
    ASSERT_EQ(got.size(), v.size());
    for (size_t i = 0; i < v.size(); ++i) ASSERT_NEAR(got[i], v[i], c.tol) << c.type << " " << i;
  }
}

TEST(TiffFile, AlphaAloneIsOneGreyChannel) {
  std::vector<float> v{0, 0.5f, 1, 0.25f};
  std::string path = (dir() / "alpha.tif").string();
  ASSERT_EQ(slvk::tiff_file::write(picture(path, 2, 2, 1, kAlpha, PixelFormat::Float, v)), "");
  OIIO::ImageSpec spec;
  std::vector<float> got = readBack(path, spec);
  EXPECT_EQ(spec.nchannels, 1);
  EXPECT_EQ(got, v);
}

TEST(TiffFile, OtherPicturesAreTheImageProcesss) {
  std::vector<float> v(16, 0.5f);
  std::string tif = (dir() / "x.tif").string(), png = (dir() / "x.png").string();
  EXPECT_FALSE(
      slvk::tiff_file::writesNatively(picture(png, 2, 2, 4, kRgba, PixelFormat::Uint8, v)));
  // Output variables (named channels), crop windows and depth maps keep OpenImageIO's.
  EXPECT_FALSE(
      slvk::tiff_file::writesNatively(picture(tif, 2, 2, 1, kNamed, PixelFormat::Float, v)));
  ImageFile crop = picture(tif, 2, 2, 4, kRgba, PixelFormat::Uint8, v);
  crop.fullWidth = 4;
  EXPECT_FALSE(slvk::tiff_file::writesNatively(crop));
  ImageFile depth = picture(tif, 2, 2, 4, kRgba, PixelFormat::Float, v);
  depth.depthFile = DepthFile::Zfile;
  EXPECT_FALSE(slvk::tiff_file::writesNatively(depth));
  EXPECT_TRUE(slvk::tiff_file::writesNatively(
      picture((dir() / "X.TIFF").string(), 2, 2, 4, kRgba, PixelFormat::Uint8, v)));
}

TEST(TiffFile, AFailedWriteLeavesWhatWasThere) {
  std::vector<float> v(16, 0.5f);
  // A folder where the picture should go: the rename fails, the error names the path,
  // and no partial file is left beside it.
  fs::path target = dir() / "taken.tif";
  fs::create_directories(target);
  std::string e =
      slvk::tiff_file::write(picture(target.string(), 2, 2, 4, kRgba, PixelFormat::Uint8, v));
  EXPECT_NE(e.find("cannot write '" + target.string() + "'"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_directory(target));
  for (const auto& entry : fs::directory_iterator(dir()))
    EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << entry.path();
  // A folder that does not exist.
  std::string missing = (dir() / "no" / "such" / "x.tif").string();
  e = slvk::tiff_file::write(picture(missing, 2, 2, 4, kRgba, PixelFormat::Uint8, v));
  EXPECT_NE(e.find("cannot write '" + missing + "'"), std::string::npos) << e;
}

}  // namespace
