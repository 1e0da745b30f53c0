#include "texture/map_store.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "image/image_io.h"
#include "slvk_abi.h"

namespace slvk {

MapStore::MapStore(vk::Context& ctx) : ctx_(ctx) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(ctx.physicalDevice(), &props);
  // The kernels read the texels through a texel view of 4-byte texels.
  deviceLimit_ = std::min<size_t>(props.limits.maxStorageBufferRange,
                                  static_cast<size_t>(props.limits.maxTexelBufferElements) * 4);
  table_ = std::make_unique<vk::Buffer>(ctx_, 64);
  texels_ = std::make_unique<vk::Buffer>(ctx_, 64);
  std::memset(table_->data(), 0, 64);
  std::memset(texels_->data(), 0, 64);
}

namespace {
// A relative name is looked for in the search path's folders, in order ("&" and "." the
// current folder); found nowhere, it stays as given (and its read fails).
std::string findMap(const std::string& name, const std::string& searchPath) {
  if (name.empty() || name[0] == '/' || searchPath.empty()) return name;
  for (size_t at = 0; at <= searchPath.size();) {
    size_t end = searchPath.find(':', at);
    if (end == std::string::npos) end = searchPath.size();
    std::string dir = searchPath.substr(at, end - at);
    at = end + 1;
    if (dir.empty() || dir == "&" || dir == ".") dir = ".";
    std::error_code ec;
    std::filesystem::path p = std::filesystem::path(dir) / name;
    if (std::filesystem::is_regular_file(p, ec)) return p.string();
  }
  return name;
}
}  // namespace

MapStore::Held& MapStore::hold(const std::string& path, bool& readNow) {
  std::error_code ec;
  auto mtime = std::filesystem::last_write_time(path, ec);
  auto it = held_.find(path);
  // Read again only when the file changed (a missing file has no time: one that
  // appears since is read, and warned about afresh if it cannot be).
  readNow = it == held_.end() || it->second.mtime != mtime;
  Held& h = held_[path];
  if (!readNow) return h;
  h = Held{};
  h.mtime = mtime;
  h.error = image_io::readMap(path, h.image);
  h.ok = h.error.empty();
  if (!h.ok) h.image = MapImage{};
  return h;
}

void MapStore::prepare(const std::vector<std::pair<uint32_t, bool>>& nameIds,
                       const slc::StringTable& strings, const MapSettings& settings,
                       std::vector<std::string>& messages) {
  size_t budgetBytes = settings.budgetBytes;
  auto t0 = std::chrono::steady_clock::now();
  // What this frame resolved; the rest describes the buffers and changes with them.
  stats_.maps = stats_.read = 0;
  std::vector<const Held*> slots;
  std::vector<std::pair<uint32_t, uint32_t>> idSlots;
  std::string key;
  for (const auto& [id, warn] : nameIds) {
    std::string path = findMap(strings.lookup(id), settings.searchPath);
    if (path.empty()) continue;
    bool readNow = false;
    Held& h = hold(path, readNow);
    stats_.read += readNow && h.ok;
    if (!h.ok) {
      if (warn && !h.warned)
        messages.push_back(h.error +
                           "; its lookups give 0 (texture, environment) or "
                           "no shadow");
      h.warned |= warn;
      continue;
    }
    auto at = std::find(slots.begin(), slots.end(), &h);
    if (at == slots.end()) {
      slots.push_back(&h);
      at = slots.end() - 1;
    }
    uint32_t slot = static_cast<uint32_t>(at - slots.begin()) + 1;
    idSlots.emplace_back(id, slot);
    key += std::to_string(id) + ":" + path + "@" +
           std::to_string(h.mtime.time_since_epoch().count()) + ";";
  }
  stats_.maps = static_cast<int>(slots.size());
  size_t budget = budgetBytes > 0 ? std::min(budgetBytes, deviceLimit_) : deviceLimit_;
  key += "budget " + std::to_string(budget) + " bias " + std::to_string(settings.shadowBias);
  if (key != uploadedKey_) {
    stats_.levels = stats_.levelsDropped = 0;
    // The table: the slot of each string id, then the headers.
    uint32_t ids = 0;
    for (const auto& [id, slot] : idSlots) ids = std::max(ids, id + 1);
    uint32_t headers = abi::kMapTableFirstId + ids;
    std::vector<uint32_t> table(headers + slots.size() * abi::kMapHeaderWords, 0u);
    table[abi::kMapTableIds] = ids;
    table[abi::kMapTableHeaders] = headers;
    std::memcpy(&table[abi::kMapTableBias], &settings.shadowBias, 4);
    for (const auto& [id, slot] : idSlots) table[abi::kMapTableFirstId + id] = slot;
    // The budget: drop the finest level of the map whose finest level is largest,
    // until the texels fit (every map keeps its coarsest level).
    std::vector<size_t> firstLevel(slots.size(), 0);
    auto levelFloats = [&](size_t m, size_t l) { return slots[m]->image.levels[l].texels.size(); };
    size_t floats = 0;
    for (size_t m = 0; m < slots.size(); ++m) floats += slots[m]->image.texelCount();
    while (floats * sizeof(float) > budget) {
      size_t worst = slots.size();
      for (size_t m = 0; m < slots.size(); ++m)
        if (firstLevel[m] + 1 < slots[m]->image.levels.size() &&
            (worst == slots.size() ||
             levelFloats(m, firstLevel[m]) > levelFloats(worst, firstLevel[worst])))
          worst = m;
      if (worst == slots.size()) break;
      floats -= levelFloats(worst, firstLevel[worst]++);
      ++stats_.levelsDropped;
    }
    if (stats_.levelsDropped > 0)
      messages.push_back("the maps need more than the texture memory (" +
                         std::to_string(budget >> 20) +
                         " MB): " + std::to_string(stats_.levelsDropped) +
                         " finest level(s) stay off the device and lookups read coarser ones "
                         "(Option \"limits\" \"texturememory\" in KB sets the budget)");
    texels_ = std::make_unique<vk::Buffer>(ctx_, std::max<size_t>(floats * sizeof(float), 64));
    float* dst = texels_->as<float>();
    size_t at = 0;
    for (size_t m = 0; m < slots.size(); ++m) {
      const MapImage& img = slots[m]->image;
      uint32_t* h = &table[headers + m * abi::kMapHeaderWords];
      size_t levels = std::min<size_t>(img.levels.size() - firstLevel[m], abi::kMapMaxLevels);
      stats_.levels += static_cast<int>(levels);
      h[abi::kMapHeadKind] = static_cast<uint32_t>(img.kind);
      h[abi::kMapHeadChannels] = static_cast<uint32_t>(img.channels);
      h[abi::kMapHeadLevels] = static_cast<uint32_t>(levels);
      h[abi::kMapHeadSmode] = static_cast<uint32_t>(img.smode);
      h[abi::kMapHeadTmode] = static_cast<uint32_t>(img.tmode);
      h[abi::kMapHeadMatrices] = img.hasMatrices ? 1u : 0u;
      std::memcpy(&h[abi::kMapHeadWorldToCamera], img.worldToCamera, 64);
      std::memcpy(&h[abi::kMapHeadWorldToScreen], img.worldToScreen, 64);
      for (size_t l = 0; l < levels; ++l) {
        const MapLevel& lv = img.levels[firstLevel[m] + l];
        uint32_t* li = &h[abi::kMapHeadLevelInfo + l * abi::kMapLevelWords];
        li[0] = static_cast<uint32_t>(lv.width);
        li[1] = static_cast<uint32_t>(lv.height);
        li[2] = static_cast<uint32_t>(at);
        std::memcpy(dst + at, lv.texels.data(), lv.texels.size() * sizeof(float));
        at += lv.texels.size();
      }
    }
    table_ = std::make_unique<vk::Buffer>(ctx_, std::max<size_t>(table.size() * 4, 64));
    std::memcpy(table_->data(), table.data(), table.size() * 4);
    uploadedKey_ = key;
    stats_.bytes = floats * sizeof(float);
  }
  stats_.budgetBytes = budget;
  stats_.readSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace slvk
