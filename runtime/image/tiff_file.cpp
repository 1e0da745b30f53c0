#include "image/tiff_file.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

namespace slvk::tiff_file {

namespace {

// The channel lists a baseline reader takes without names: colour, colour with its
// (premultiplied) alpha, or alpha alone.
int photometricChannels(const ImageFile& f) {
  auto is = [&](std::initializer_list<const char*> names) {
    if (static_cast<int>(names.size()) != f.channels) return false;
    int c = 0;
    for (const char* n : names)
      if (std::strcmp(f.channelNames[c++], n) != 0) return false;
    return true;
  };
  if (is({"R", "G", "B"}) || is({"R", "G", "B", "A"})) return 3;
  if (is({"A"})) return 1;
  return 0;
}

}  // namespace

bool nativeName(const std::string& path) {
  auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "tif" || ext == "tiff";
}

namespace {

int bytesPerSample(PixelFormat f) {
  return f == PixelFormat::Uint8 ? 1 : f == PixelFormat::Uint16 ? 2 : 4;
}

// A little-endian TIFF being laid out in memory.
struct Bytes {
  std::vector<uint8_t> data;
  void u16(uint16_t v) { data.insert(data.end(), {uint8_t(v), uint8_t(v >> 8)}); }
  void u32(uint32_t v) {
    data.insert(data.end(), {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)});
  }
  void put32(size_t at, uint32_t v) {
    for (int k = 0; k < 4; ++k) data[at + k] = uint8_t(v >> (8 * k));
  }
};

enum Type : uint16_t { kAscii = 2, kShort = 3, kLong = 4 };

struct Entry {
  uint16_t tag, type;
  std::vector<uint32_t> values;  // shorts or longs
  std::string text;              // kAscii
};

}  // namespace

bool writesNatively(const ImageFile& f) {
  if (f.depthFile != DepthFile::None || f.x != 0 || f.y != 0 || f.fullWidth != f.width ||
      f.fullHeight != f.height || f.width <= 0 || f.height <= 0)
    return false;
  if (!nativeName(f.path) || photometricChannels(f) == 0) return false;
  // One strip, addressed by 32-bit offsets.
  double bytes = double(f.width) * f.height * f.channels * bytesPerSample(f.format);
  return bytes < 4.0e9;
}

std::string write(const ImageFile& f, const RowSource& rows) {
  const int n = f.channels, bps = bytesPerSample(f.format);
  const bool colour = photometricChannels(f) == 3;
  const uint32_t pixelBytes = uint32_t(f.width) * uint32_t(f.height) * uint32_t(n * bps);
  std::vector<Entry> entries;
  auto perSample = [&](uint32_t v) { return std::vector<uint32_t>(size_t(n), v); };
  entries.push_back({256, kLong, {uint32_t(f.width)}, {}});
  entries.push_back({257, kLong, {uint32_t(f.height)}, {}});
  entries.push_back({258, kShort, perSample(uint32_t(bps * 8)), {}});  // BitsPerSample
  entries.push_back({259, kShort, {1}, {}});                           // no compression
  entries.push_back({262, kShort, {colour ? 2u : 1u}, {}});            // RGB, BlackIsZero
  entries.push_back({273, kLong, {0}, {}});                            // StripOffsets, below
  entries.push_back({277, kShort, {uint32_t(n)}, {}});
  entries.push_back({278, kLong, {uint32_t(f.height)}, {}});  // RowsPerStrip: one strip
  entries.push_back({279, kLong, {pixelBytes}, {}});
  entries.push_back({284, kShort, {1}, {}});  // interleaved
  entries.push_back({305, kAscii, {}, "slvk"});
  if (colour && n == 4) entries.push_back({338, kShort, {1}, {}});  // associated alpha
  entries.push_back({339, kShort, perSample(f.format == PixelFormat::Float ? 3u : 1u), {}});

  Bytes b;
  b.data.insert(b.data.end(), {'I', 'I'});
  b.u16(42);
  b.u32(8);
  b.u16(uint16_t(entries.size()));
  auto putValues = [&](const Entry& e) {
    for (uint32_t v : e.values) e.type == kLong ? b.u32(v) : b.u16(uint16_t(v));
    for (char c : e.text) b.data.push_back(uint8_t(c));
    if (e.type == kAscii) b.data.push_back(0);
  };
  // Values that do not fit an entry's four bytes follow the directory, word aligned;
  // their offsets are filled in when they are written.
  std::vector<std::pair<size_t, const Entry*>> outOfLine;
  size_t stripOffsetAt = 0;
  for (const Entry& e : entries) {
    uint32_t count = e.type == kAscii ? uint32_t(e.text.size() + 1) : uint32_t(e.values.size());
    uint32_t size = count * (e.type == kLong ? 4 : e.type == kShort ? 2 : 1);
    b.u16(e.tag);
    b.u16(e.type);
    b.u32(count);
    if (e.tag == 273) stripOffsetAt = b.data.size();
    if (size <= 4) {
      size_t start = b.data.size();
      putValues(e);
      while (b.data.size() < start + 4) b.data.push_back(0);
    } else {
      outOfLine.emplace_back(b.data.size(), &e);
      b.u32(0);
    }
  }
  b.u32(0);  // no next directory
  for (auto& [at, e] : outOfLine) {
    b.put32(at, uint32_t(b.data.size()));
    putValues(*e);
    if (b.data.size() & 1) b.data.push_back(0);
  }
  while (b.data.size() % 16) b.data.push_back(0);
  b.put32(stripOffsetAt, uint32_t(b.data.size()));

  // The pixels follow the header, a row at a time.
  const size_t rowValues = size_t(f.width) * size_t(n);
  std::vector<float> row(rowValues);
  std::vector<uint8_t> rowBytes(rowValues * size_t(bps));
  auto convert = [&] {
    uint8_t* px = rowBytes.data();
    for (size_t i = 0; i < rowValues; ++i) {
      float v = row[i];
      if (f.format == PixelFormat::Float) {
        std::memcpy(px + i * 4, &v, 4);  // x86 and ARM hosts are little-endian, as the file
      } else if (f.format == PixelFormat::Uint8) {
        px[i] = uint8_t(std::clamp(std::lround(v * 255.f), 0l, 255l));
      } else {
        uint16_t q = uint16_t(std::clamp(std::lround(v * 65535.f), 0l, 65535l));
        px[i * 2] = uint8_t(q), px[i * 2 + 1] = uint8_t(q >> 8);
      }
    }
  };

  std::string path = f.path, temp = path + ".partial-" + std::to_string(::getpid());
  std::FILE* out = std::fopen(temp.c_str(), "wb");
  if (!out) return "cannot write '" + path + "': " + std::strerror(errno);
  bool ok = std::fwrite(b.data.data(), 1, b.data.size(), out) == b.data.size();
  for (int y = 0; ok && y < f.height; ++y) {
    rows(y, row.data());
    convert();
    ok = std::fwrite(rowBytes.data(), 1, rowBytes.size(), out) == rowBytes.size();
  }
  int err = ok ? 0 : errno;
  if (std::fclose(out) != 0 && ok) ok = false, err = errno;
  if (ok && std::rename(temp.c_str(), path.c_str()) != 0) ok = false, err = errno;
  if (!ok) {
    std::remove(temp.c_str());
    return "cannot write '" + path + "': " + std::strerror(err ? err : EIO);
  }
  return "";
}

std::string write(const ImageFile& f) {
  const size_t rowValues = size_t(f.width) * size_t(f.channels);
  return write(
      f, [&](int y, float* row) { std::copy_n(f.values + size_t(y) * rowValues, rowValues, row); });
}

}  // namespace slvk::tiff_file
