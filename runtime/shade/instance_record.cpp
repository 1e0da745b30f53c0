#include "shade/instance_record.h"

#include <cstring>
#include <regex>

#include "slvk_abi.h"

namespace slvk {

std::vector<uint32_t> buildInstanceRecord(const slc::ShaderInterface& shader,
                                          const ParamList& params, const glm::mat4& shaderToCurrent,
                                          slc::StringTable& strings,
                                          const std::function<void(const std::string&)>& warn) {
  std::vector<uint32_t> rec(shader.recordWords, 0u);
  auto putMatrix = [&](uint32_t at, const glm::mat4& m) { std::memcpy(&rec[at], &m[0][0], 64); };
  putMatrix(0, shaderToCurrent);
  putMatrix(16, glm::inverse(shaderToCurrent));
  glm::mat3 m3(shaderToCurrent);
  glm::mat3 nm = glm::transpose(glm::inverse(m3));
  const std::string& name = shader.name;
  for (const auto& p : params) {
    int idx = shader.paramIndex(p.name);
    if (idx < 0) {
      warn("shader '" + name + "' has no parameter '" + p.name + "'");
      continue;
    }
    const slc::ParamInfo& info = shader.params[static_cast<size_t>(idx)];
    int per = slc::componentCount(info.type.base);
    size_t n = static_cast<size_t>(slc::recordWords(info.type));
    if (info.type.base == slc::Base::String) {
      if (p.strings.size() != n) {
        warn("parameter '" + p.name + "' of '" + name + "' needs " + std::to_string(n) +
             " string(s)");
        continue;
      }
      for (size_t k = 0; k < n; ++k) rec[info.offset + k] = strings.intern(p.strings[k]);
    } else {
      if (p.floats.size() != n) {
        warn("parameter '" + p.name + "' of '" + name + "' is " + slc::typeName(info.type) +
             " and needs " + std::to_string(n) + " number(s), not " +
             std::to_string(p.floats.size()));
        continue;
      }
      std::vector<float> v = p.floats;
      if (per == 3 && info.type.base != slc::Base::Color)
        for (size_t k = 0; k + 2 < n + 1; k += 3) {
          glm::vec3 x(v[k], v[k + 1], v[k + 2]);
          if (info.type.base == slc::Base::Point)
            x = glm::vec3(shaderToCurrent * glm::vec4(x, 1.f));
          if (info.type.base == slc::Base::Vector) x = m3 * x;
          if (info.type.base == slc::Base::Normal) x = nm * x;
          v[k] = x.x;
          v[k + 1] = x.y;
          v[k + 2] = x.z;
        }
      std::memcpy(&rec[info.offset], v.data(), n * 4);
    }
    rec[abi::kInstanceGivenMask + static_cast<uint32_t>(idx) / 32] |= 1u << (idx % 32);
  }
  // Strings made per instance (concat, format of parameters): evaluated here, once.
  for (const slc::StringRecipe& r : shader.stringRecipes) {
    std::vector<slc::FormatValue> v;
    for (const auto& a : r.args) {
      slc::FormatValue x;
      if (a.param < 0) {
        x.text = a.text, x.number = a.number, x.isNumber = a.isNumber;
      } else {
        const slc::ParamInfo& info = shader.params[static_cast<size_t>(a.param)];
        const ParamValue* given = findParam(params, info.name);
        if (info.type.base == slc::Base::String) {
          x.text = given && !given->strings.empty() ? given->strings[0]
                   : info.stringDefault             ? *info.stringDefault
                                                    : "";
        } else {
          x.isNumber = true;
          x.number = given && !given->floats.empty()                    ? given->floats[0]
                     : info.constDefault && !info.constDefault->empty() ? (*info.constDefault)[0]
                                                                        : 0.0;
        }
      }
      v.push_back(x);
    }
    if (r.op == "match") {
      float found = 0;
      try {
        found = v.size() == 2 && std::regex_search(v[1].text, std::regex(v[0].text)) ? 1.f : 0.f;
      } catch (const std::regex_error&) {
        if (warn) warn(shader.name + ": match() of a bad regular expression '" + v[0].text + "'");
      }
      if (r.word < rec.size()) std::memcpy(&rec[r.word], &found, 4);
      continue;
    }
    std::string out;
    if (r.op == "concat") {
      for (const auto& x : v) out += x.text;
    } else if (!v.empty()) {
      std::vector<slc::FormatValue> rest(v.begin() + 1, v.end());
      out = slc::formatRsl(v[0].text, rest);
    }
    if (r.word < rec.size()) rec[r.word] = strings.intern(out);
  }
  if (shader.cls == slc::ShaderClass::Light && shader.categoryWord < rec.size()) {
    // The light's categories (its __category string, comma-separated) as mask bits.
    std::string list;
    int idx = shader.paramIndex("__category");
    if (idx >= 0) {
      const slc::ParamInfo& info = shader.params[static_cast<size_t>(idx)];
      if (info.stringDefault) list = *info.stringDefault;
      if (const ParamValue* given = findParam(params, "__category");
          given && !given->strings.empty())
        list = given->strings[0];
    }
    uint32_t mask = 0;
    size_t pos = 0;
    while (pos <= list.size() && !list.empty()) {
      size_t comma = list.find(',', pos);
      std::string c =
          list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      c.erase(0, c.find_first_not_of(" \t"));
      c.erase(c.find_last_not_of(" \t") + 1);
      if (!c.empty()) {
        int bit = strings.categoryBit(c);
        if (bit >= 0) mask |= 1u << bit;
      }
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    rec[shader.categoryWord] = mask;
  }
  return rec;
}

}  // namespace slvk
