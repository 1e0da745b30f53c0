#include "geom/particles.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace slvk::geom {

namespace {

// The bits of a 10-bit coordinate spread to every third bit (a Morton code's axis).
uint32_t spread(uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x030000ffu;
  x = (x | (x << 8)) & 0x0300f00fu;
  x = (x | (x << 4)) & 0x030c30c3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

glm::vec3 across(const glm::vec3& n) {
  glm::vec3 a = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(n, a));
}

// The centres' order along a Z-order curve through their box: runs of it are compact.
std::vector<uint32_t> zOrder(const std::vector<glm::vec3>& centres) {
  size_t n = centres.size();
  Bound centresBound;
  for (const glm::vec3& c : centres) centresBound.add(c);
  glm::vec3 extent = glm::max(centresBound.hi - centresBound.lo, glm::vec3(1e-30f));
  std::vector<uint32_t> code(n);
  for (size_t i = 0; i < n; ++i) {
    glm::vec3 f = (centres[i] - centresBound.lo) / extent * 1023.f;
    code[i] = spread(static_cast<uint32_t>(f.x)) | spread(static_cast<uint32_t>(f.y)) << 1 |
              spread(static_cast<uint32_t>(f.z)) << 2;
  }
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return code[a] < code[b]; });
  return order;
}

}  // namespace

ParticleSet::ParticleSet(const std::vector<glm::vec3>& centres, const std::vector<float>& widths,
                         const Facing& facing, const std::vector<uint32_t>* order)
    : facing_(facing) {
  size_t n = centres.size();
  if (order && order->size() == n) {
    order_ = *order;
  } else {
    order_ = zOrder(centres);
  }
  centre_.reserve(n);
  radius_.reserve(n);
  for (uint32_t i : order_) {
    centre_.push_back(centres[i]);
    radius_.push_back(0.5f * widths[i]);
    maxRadius_ = std::max(maxRadius_, radius_.back());
    bound_.add(centres[i] - glm::vec3(radius_.back()));
    bound_.add(centres[i] + glm::vec3(radius_.back()));
  }
}

void ParticleSet::grids(int maxPoints, std::vector<GridSpec>& out) const {
  size_t run = static_cast<size_t>(std::max(maxPoints, 1));
  for (size_t first = 0; first < centre_.size(); first += run) {
    size_t count = std::min(run, centre_.size() - first);
    float u0 = static_cast<float>(first);
    out.push_back({u0, u0 + static_cast<float>(count - 1), 0, 0, static_cast<int>(count), 1});
  }
}

size_t ParticleSet::index(float u) const {
  return std::min(static_cast<size_t>(std::max(u + 0.5f, 0.f)), centre_.size() - 1);
}

SurfacePoint ParticleSet::evaluate(float u, float) const {
  size_t i = index(u);
  const glm::vec3& c = centre_[i];
  glm::vec3 toEye = facing_.perspective ? facing_.eye - c : -facing_.eye;
  float l = glm::length(toEye);
  glm::vec3 n = l > 1e-20f ? toEye / l : glm::vec3(0, 0, -1);
  glm::vec3 a = across(n) * (2 * radius_[i]);
  return {c, a, glm::cross(n, a)};  // (a, b, n) right-handed: a x b along n
}

Bound ParticleSet::bound() const { return bound_; }

void ParticleSet::interpolate(const PrimVar& var, float u, float, float* out) const {
  size_t comps = static_cast<size_t>(var.comps);
  size_t at = var.values.size() > comps ? index(u) * comps : 0;
  for (size_t c = 0; c < comps; ++c) out[c] = var.values[at + c];
}

}  // namespace slvk::geom
