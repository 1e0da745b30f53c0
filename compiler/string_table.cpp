#include "string_table.h"

namespace slc {

StringTable::StringTable() {
  for (const char* s : {"", "current", "object", "shader", "world", "camera", "screen", "raster",
                        "NDC", "rgb", "hsv", "hsl", "xyz", "xyY", "YIQ", "XYZ"})
    intern(s);
}

uint32_t StringTable::intern(const std::string& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = ids_.find(s);
  if (it != ids_.end()) return it->second;
  uint32_t id = static_cast<uint32_t>(names_.size());
  names_.push_back(s);
  ids_[s] = id;
  return id;
}

std::string StringTable::lookup(uint32_t id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return id < names_.size() ? names_[id] : std::string();
}

int StringTable::categoryBit(const std::string& category) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = categories_.find(category);
  if (it != categories_.end()) return it->second;
  if (categories_.size() >= 32) return -1;
  int bit = static_cast<int>(categories_.size());
  categories_[category] = bit;
  return bit;
}

size_t StringTable::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return names_.size();
}

}  // namespace slc
