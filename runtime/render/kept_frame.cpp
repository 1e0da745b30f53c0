#include "render/kept_frame.h"

#include <algorithm>
#include <cstring>

#include "globals.h"

namespace slvk {

namespace {

bool sameHider(const HiderSettings& a, const HiderSettings& b) {
  return a.toRaster == b.toRaster && a.near == b.near && a.far == b.far &&
         a.samplesX == b.samplesX && a.samplesY == b.samplesY && a.filterType == b.filterType &&
         a.filterWidth[0] == b.filterWidth[0] && a.filterWidth[1] == b.filterWidth[1] &&
         a.aovPlanes == b.aovPlanes && a.fullFloat == b.fullFloat &&
         a.expectTransparency == b.expectTransparency && a.lensRadius == b.lensRadius &&
         a.shutterLength == b.shutterLength && a.trimmed == b.trimmed &&
         a.particles == b.particles && a.invFocus == b.invFocus && a.solids == b.solids &&
         a.seed == b.seed && a.occlusion == b.occlusion;
}

bool sameTiles(const std::vector<PixelRect>& a, const std::vector<PixelRect>& b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](const PixelRect& x, const PixelRect& y) {
           return x.x0 == y.x0 && x.y0 == y.y0 && x.w == y.w && x.h == y.h;
         });
}

}  // namespace

void describePlan(const FramePlan& plan, const Scene& scene, KeptFrame& into) {
  into.words = plan.records->words();
  into.objectWords = plan.records->objectWords();
  into.instances.clear();
  for (const auto& [key, base] : plan.records->instances()) {
    const auto* inst = static_cast<const Instance*>(key);
    into.instances.push_back(
        {base, static_cast<uint32_t>(inst->record.size()), inst->shader.get()});
  }
  std::sort(into.instances.begin(), into.instances.end(),
            [](const KeptFrame::Span& a, const KeptFrame::Span& b) { return a.base < b.base; });
  into.groups.clear();
  for (const auto& [key, jobs] : plan.groups) into.groups.emplace_back(key, jobs.size());
  const Options& o = scene.options;
  into.primitivesVersion = scene.primitivesVersion();
  into.shadingRateScale = o.shadingRateScale;
  into.relativeDetail = o.relativeDetail;
  into.filterWidth[0] = o.filterWidth[0];
  into.filterWidth[1] = o.filterWidth[1];
  into.gridSize = o.gridSize;
}

bool reshadeable(const FramePlan& plan) {
  const uint32_t colours = slc::globalBit(slc::Global::Ci) | slc::globalBit(slc::Global::Oi);
  for (const Shading& s : plan.shadings) {
    const slc::ShaderInterface& surf = *s.surface->shader;
    if ((surf.globalsWritten & ~colours) != 0) return false;
    if (s.atmosphere && (s.atmosphere->shader->globalsWritten & ~colours) != 0) return false;
  }
  return true;
}

bool editedInstances(const KeptFrame& kept, const FramePlan& plan, const Scene& scene,
                     const HiderSettings& hider, const std::vector<PixelRect>& tiles,
                     std::vector<KeptFrame::Span>& edited, bool& redisplace) {
  KeptFrame now;
  describePlan(plan, scene, now);
  if (now.primitivesVersion != kept.primitivesVersion ||
      now.shadingRateScale != kept.shadingRateScale || now.relativeDetail != kept.relativeDetail ||
      now.filterWidth[0] != kept.filterWidth[0] || now.filterWidth[1] != kept.filterWidth[1] ||
      now.gridSize != kept.gridSize || now.groups != kept.groups ||
      now.words.size() != kept.words.size() || now.objectWords != kept.objectWords ||
      now.instances.size() != kept.instances.size() || !sameHider(hider, kept.hider) ||
      !sameTiles(tiles, kept.tiles) || !reshadeable(plan))
    return false;
  for (size_t i = 0; i < now.instances.size(); ++i) {
    const KeptFrame::Span &a = now.instances[i], &b = kept.instances[i];
    if (a.base != b.base || a.size != b.size || a.shader != b.shader) return false;
  }
  edited.clear();
  redisplace = false;
  // Words outside instance records (the frame's) must be the same.
  size_t next = 0;  // the first instance record not below the word
  for (size_t w = 0; w < now.words.size(); ++w) {
    while (next < now.instances.size() && now.instances[next].base + now.instances[next].size <= w)
      ++next;
    if (now.words[w] == kept.words[w]) continue;
    bool inside = next < now.instances.size() && now.instances[next].base <= w;
    if (!inside) return false;
    if (now.instances[next].shader->cls == slc::ShaderClass::Displacement) {
      if (kept.stats.gridsCulled != 0 || kept.stats.gridsCulledOnDevice != 0) return false;
      redisplace = true;
    }
    if (edited.empty() || edited.back().base != now.instances[next].base)
      edited.push_back(now.instances[next]);
  }
  return true;
}

std::string editedSurfaceParameter(const KeptFrame& kept, const FramePlan& plan,
                                   const std::vector<KeptFrame::Span>& edited,
                                   const slc::ShaderInterface*& shader) {
  shader = nullptr;
  std::string param;
  const std::vector<uint32_t>& now = plan.records->words();
  for (const KeptFrame::Span& s : edited) {
    if (s.shader->cls != slc::ShaderClass::Surface || (shader && s.shader != shader)) return "";
    shader = s.shader;
    for (uint32_t w = s.base; w < s.base + s.size; ++w) {
      if (now[w] == kept.words[w]) continue;
      uint32_t rel = w - s.base;
      // The mask of the parameters given: the bit of the edited one may change.
      if (rel >= abi::kInstanceGivenMask && rel < abi::kInstanceGivenMask + s.shader->maskWords)
        continue;  // (checked below, once the parameter is known)
      const slc::ParamInfo* hit = nullptr;
      for (const slc::ParamInfo& p : s.shader->params) {
        if (rel >= p.offset && rel < p.offset + static_cast<uint32_t>(slc::recordWords(p.type)))
          hit = &p;
      }
      if (!hit || (!param.empty() && hit->name != param)) {
        shader = nullptr;
        return "";
      }
      param = hit->name;
    }
  }
  if (param.empty()) {
    shader = nullptr;
    return "";
  }
  // Given-mask changes of other parameters than this one make it no single edit.
  int idx = shader->paramIndex(param);
  for (const KeptFrame::Span& s : edited)
    for (uint32_t k = 0; k < s.shader->maskWords; ++k) {
      uint32_t w = s.base + abi::kInstanceGivenMask + k;
      uint32_t diff = now[w] ^ kept.words[w];
      uint32_t own = static_cast<uint32_t>(idx) / 32 == k ? 1u << (idx % 32) : 0u;
      if ((diff & ~own) != 0) {
        shader = nullptr;
        return "";
      }
    }
  return param;
}

}  // namespace slvk
