#include "render/frame_maps.h"

#include <algorithm>
#include <filesystem>

namespace slvk {

namespace {

void namesOf(const Instance& inst, slc::StringTable& strings,
             std::vector<std::pair<uint32_t, bool>>& out) {
  const slc::ShaderInterface& s = *inst.shader;
  if (!s.usesMaps) return;
  auto add = [&](uint32_t id, bool warn) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& p) { return p.first == id; });
    if (it == out.end())
      out.emplace_back(id, warn);
    else
      it->second |= warn;
  };
  auto given = [&](const std::string& name) {
    return std::any_of(inst.params.begin(), inst.params.end(),
                       [&](const ParamValue& p) { return p.name == name; });
  };
  // A string parameter's values: given (in the record), else its default.
  auto paramValues = [&](const slc::ParamInfo& info) {
    std::vector<uint32_t> ids;
    if (info.type.base != slc::Base::String || info.output) return ids;
    if (given(info.name)) {
      size_t n = static_cast<size_t>(std::max(1, info.type.arrayLen));
      for (size_t k = 0; k < n && info.offset + k < inst.record.size(); ++k)
        ids.push_back(inst.record[info.offset + k]);
    } else if (info.stringDefault) {
      ids.push_back(strings.intern(*info.stringDefault));
    }
    return ids;
  };
  for (const std::string& n : s.mapNames) add(strings.intern(n), true);
  // Names made per instance (concat, format): their values are in the record.
  for (const slc::StringRecipe& r : s.stringRecipes)
    if (r.namesMap && r.word < inst.record.size()) add(inst.record[r.word], true);
  for (const std::string& n : s.mapParams)
    if (int i = s.paramIndex(n); i >= 0)
      for (uint32_t id : paramValues(s.params[static_cast<size_t>(i)])) add(id, true);
  if (s.mapNamesComputed) {
    // Only strings that are files: "rgb" or a message is not a map to warn about.
    std::vector<uint32_t> candidates;
    for (const auto& info : s.params)
      for (uint32_t id : paramValues(info)) candidates.push_back(id);
    for (const std::string& c : s.strings) candidates.push_back(strings.intern(c));
    for (const slc::StringRecipe& r : s.stringRecipes)
      if (r.op != "match" && r.word < inst.record.size()) candidates.push_back(inst.record[r.word]);
    for (uint32_t id : candidates) {
      std::error_code ec;
      std::string path = strings.lookup(id);
      if (!path.empty() && std::filesystem::is_regular_file(path, ec)) add(id, false);
    }
  }
}

}  // namespace

std::vector<std::pair<uint32_t, bool>> frameMapNames(const FramePlan& plan, const Scene& scene,
                                                     slc::StringTable& strings) {
  std::vector<std::pair<uint32_t, bool>> out;
  for (const auto& [key, base] : plan.records->instances())
    namesOf(*static_cast<const Instance*>(key), strings, out);
  if (scene.options.imager) namesOf(*scene.options.imager, strings, out);
  return out;
}

}  // namespace slvk
