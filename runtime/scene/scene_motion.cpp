// Motion blocks: MotionBegin's times, one request per time, and what MotionEnd makes of
// them: a transform at the shutter's opening and close, or primitives that deform.
#include <algorithm>
#include <typeinfo>

#include "geom/motion_blend.h"
#include "geom/particles.h"
#include "scene/scene.h"

namespace slvk {

namespace {

// Where time t falls among the block's times: the time before it and the weight of the
// one after (0 at or before the first, 1 at or past the last: the ends hold).
struct Bracket {
  size_t k = 0;
  float w = 0;
};
Bracket bracket(const std::vector<float>& times, float t) {
  if (times.size() < 2 || t <= times.front()) return {0, 0};
  if (t >= times.back()) return {times.size() - 2, 1};
  size_t k = 0;
  while (k + 2 < times.size() && t >= times[k + 1]) ++k;
  return {k, (t - times[k]) / (times[k + 1] - times[k])};
}

glm::mat4 mixMatrices(const glm::mat4& a, const glm::mat4& b, float w) {
  glm::mat4 m;
  for (int c = 0; c < 4; ++c) m[c] = glm::mix(a[c], b[c], w);
  return m;
}

}  // namespace

void Scene::motionBegin(const std::vector<float>& times) {
  if (motion_) {
    error("MotionBegin inside a motion block; ignored");
    return;
  }
  if (times.empty()) {
    error("MotionBegin needs at least one time");
    return;
  }
  for (size_t k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1])) {
      error("MotionBegin's times must increase; the block is drawn without motion");
      motion_ = MotionBlock{};
      motion_->times = {times[0]};
      return;
    }
  motion_ = MotionBlock{};
  motion_->times = times;
}

void Scene::motionTime(bool transform) {
  MotionBlock& b = *motion_;
  if (b.serial != requestSerial) {
    b.serial = requestSerial;
    bool first = b.placements.empty() && b.prims.empty();
    if (!first && (b.transforms != transform || b.request != currentRequest)) b.mixed = true;
    b.transforms = transform;
    b.request = currentRequest;
    if (transform)
      b.placements.emplace_back();
    else
      b.prims.emplace_back();
  }
}

void Scene::applyTransform(const std::function<glm::mat4(const glm::mat4&, bool)>& op) {
  if (motion_) {
    motionTime(true);
    motion_->placements.back() = {op(ctm_, false), op(ctmClose_, true)};
    return;
  }
  ctm_ = op(ctm_, false);
  ctmClose_ = op(ctmClose_, true);
  for (auto& key : ctmInner_) key.second = op(key.second, false);
}

glm::mat4 Scene::ctmAt(float t) const {
  if (t <= 0) return ctm_;
  if (t >= 1) return ctmClose_;
  float t0 = 0, t1 = 1;
  const glm::mat4 *m0 = &ctm_, *m1 = &ctmClose_;
  for (const auto& [tk, mk] : ctmInner_) {
    if (tk <= t) {
      t0 = tk, m0 = &mk;
    } else {
      t1 = tk, m1 = &mk;
      break;
    }
  }
  if (t == t0) return *m0;
  return mixMatrices(*m0, *m1, (t - t0) / (t1 - t0));
}

void Scene::motionEnd() {
  if (!motion_) {
    error("MotionEnd without MotionBegin");
    return;
  }
  MotionBlock b = std::move(*motion_);
  motion_.reset();
  size_t keys = b.transforms ? b.placements.size() : b.prims.size();
  if (keys == 0) return;
  std::string what = b.request ? b.request : "request";
  if (b.mixed) {
    error("a motion block holds requests of different kinds; drawn at its first time");
    b.times.resize(1);
  } else if (keys != b.times.size()) {
    error("MotionBegin gave " + std::to_string(b.times.size()) + " times, and the block holds " +
          std::to_string(keys) + " " + what + " requests; drawn at its first time");
    b.times.resize(1);
  }
  if (b.times.size() == 1) {
    // No motion: the first request as if alone.
    b.placements.resize(std::min<size_t>(b.placements.size(), 1));
    b.prims.resize(std::min<size_t>(b.prims.size(), 1));
  }
  const float open = options.shutter[0], close = options.shutter[1];
  Bracket at0 = bracket(b.times, open), at1 = bracket(b.times, close);
  if (b.transforms) {
    auto placed = [&](const Bracket& at, int end) {
      if (b.placements.size() == 1) return b.placements[0][end];
      return mixMatrices(b.placements[at.k][end], b.placements[at.k + 1][end], at.w);
    };
    ctm_ = placed(at0, 0);
    ctmClose_ = placed(at1, 1);
    // The times between the shutter's ends are followed: the stretches between them
    // are primitives of their own (placePrimitive).
    ctmInner_.clear();
    if (close > open)
      for (size_t k = 0; k < b.placements.size() && b.placements.size() > 1; ++k)
        if (b.times[k] > open && b.times[k] < close)
          ctmInner_.emplace_back((b.times[k] - open) / (close - open), b.placements[k][0]);
    return;
  }
  // Deformation: primitive i of every time is one primitive at different times.
  const std::vector<Primitive>& first = b.prims[0];
  for (size_t k = 1; k < b.prims.size(); ++k) {
    bool same = b.prims[k].size() == first.size();
    for (size_t i = 0; same && i < first.size(); ++i) {
      same = typeid(*b.prims[k][i].surface) == typeid(*first[i].surface);
      // Deforming points: as many particles at every time.
      if (const auto* set = dynamic_cast<const geom::ParticleSet*>(first[i].surface.get());
          same && set)
        same = static_cast<const geom::ParticleSet&>(*b.prims[k][i].surface).size() == set->size();
    }
    if (!same) {
      error("the " + what + " requests of a motion block differ in shape (each time must " +
            "give the same primitive); drawn at its first time");
      b.prims.resize(1);
      break;
    }
  }
  auto surfaceAt = [&](size_t i, const Bracket& at) -> std::shared_ptr<const geom::Surface> {
    if (b.prims.size() == 1) return b.prims[0][i].surface;
    const auto& s0 = b.prims[at.k][i].surface;
    const auto& s1 = b.prims[at.k + 1][i].surface;
    if (at.w <= 0) return s0;
    if (at.w >= 1) return s1;
    return std::make_shared<geom::MotionBlend>(s0, s1, at.w);
  };
  // The block's times inside the shutter, in shutter time, where the shape bends.
  std::vector<float> shapeTimes;
  if (close > open && b.prims.size() > 1)
    for (float t : b.times)
      if (t > open && t < close) shapeTimes.push_back((t - open) / (close - open));
  for (size_t i = 0; i < first.size(); ++i) {
    auto shapeAt = [&, i](float t) {
      return surfaceAt(i, bracket(b.times, open + (close - open) * t));
    };
    placePrimitive(first[i], shapeAt, shapeTimes);
  }
}

}  // namespace slvk
