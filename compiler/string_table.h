#pragma once
// Strings are uint ids in kernels. Space names have fixed ids known to the prelude;
// other strings are interned in a table the host shares with the compiler.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace slc {

enum KnownString : uint32_t {
  kStrEmpty = 0,
  kStrCurrent,
  kStrObject,
  kStrShader,
  kStrWorld,
  kStrCamera,
  kStrScreen,
  kStrRaster,
  kStrNDC,
  kStrRgb,
  kStrHsv,
  kStrHsl,
  kStrXyz,
  kStrXyY,
  kStrYiq,
  kStrXYZ,
  kStrKnownCount
};

class StringTable {
 public:
  StringTable();
  uint32_t intern(const std::string& s);
  std::string lookup(uint32_t id) const;
  size_t size() const;
  // Light categories (illuminance("name", ...)) as bits of a 32-bit mask shared by the
  // compiler and the host; -1 once 32 categories are taken.
  int categoryBit(const std::string& category);

 private:
  mutable std::mutex mutex_;
  std::map<std::string, int> categories_;
  std::map<std::string, uint32_t> ids_;
  std::vector<std::string> names_;
};

}  // namespace slc
