#include "render/procedurals.h"

#include <algorithm>
#include <cmath>

namespace slvk {

geom::RasterBound boxRasterBound(const glm::vec3& lo, const glm::vec3& hi, const glm::mat4& open,
                                 const glm::mat4& close, const geom::View& view) {
  geom::RasterBound b{{1e30f, 1e30f}, {-1e30f, -1e30f}, 1e30f};
  bool perspective = view.toRaster[2][3] != 0.f;
  float scale = std::max(std::abs(view.toRaster[0][0]), std::abs(view.toRaster[1][1]));
  for (const glm::mat4* m : {&open, &close})
    for (int c = 0; c < 8; ++c) {
      glm::vec4 o((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z, 1.f);
      glm::vec3 p(*m * o);
      b.nearZ = std::min(b.nearZ, p.z);
      if (perspective && p.z <= view.near) {
        b.lo[0] = b.lo[1] = -1e30f;
        b.hi[0] = b.hi[1] = 1e30f;
        b.nearZ = view.near;
        return b;
      }
      glm::vec4 r = view.toRaster * glm::vec4(p, 1.f);
      float x = r.x / r.w, y = r.y / r.w;
      float pad = 1.f;
      if (view.lensRadius > 0) pad += view.lensRadius * std::abs(view.invFocus - 1.f / p.z) * scale;
      b.lo[0] = std::min(b.lo[0], x - pad);
      b.lo[1] = std::min(b.lo[1], y - pad);
      b.hi[0] = std::max(b.hi[0], x + pad);
      b.hi[1] = std::max(b.hi[1], y + pad);
    }
  return b;
}

std::vector<FrameProcedurals::Waiting> FrameProcedurals::waiting(const geom::View& view) const {
  std::vector<Waiting> out;
  for (const Scene* s : scenes_) {
    const auto& w = s->waitingProcedurals();
    for (size_t i = 0; i < w.size(); ++i)
      if (!expanded_.count({s, i}))
        out.push_back({s, i, boxRasterBound(w[i].lo, w[i].hi, w[i].open, w[i].close, view)});
  }
  std::stable_sort(out.begin(), out.end(), [](const Waiting& a, const Waiting& b) {
    return a.bound.nearZ < b.bound.nearZ;
  });
  return out;
}

int FrameProcedurals::waitingCount() const {
  size_t n = 0;
  for (const Scene* s : scenes_) n += s->waitingProcedurals().size();
  return static_cast<int>(n - expanded_.size());
}

void FrameProcedurals::expand(const std::vector<Waiting>& reached) {
  for (const Waiting& w : reached) {
    if (!expanded_.insert({w.owner, w.index}).second) continue;
    made_.push_back(w.owner->expandWaiting(w.index));
    scenes_.push_back(made_.back().get());
  }
}

}  // namespace slvk
