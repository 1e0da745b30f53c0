#include "geom/curves.h"

#include <algorithm>
#include <cmath>

namespace slvk::geom {

namespace {

glm::vec3 safeNormalize(const glm::vec3& v, const glm::vec3& fallback) {
  float l = glm::length(v);
  return l > 1e-20f ? v / l : fallback;
}

// A direction across the tangent t: any, for a tangent along the direction looked along.
glm::vec3 anyAcross(const glm::vec3& t) {
  glm::vec3 a = std::abs(t.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return safeNormalize(glm::cross(t, a), glm::vec3(0, 1, 0));
}

}  // namespace

void CurveValue::at(const BasisMatrix* basis, float v, float* out) const {
  size_t n = static_cast<size_t>(comps), count = values.size() / n;
  float w[4] = {1, 0, 0, 0}, dw[4];
  if (count == 4 && basis)
    basisWeights(*basis, v, w, dw);
  else if (count >= 2)
    w[0] = 1 - v, w[1] = v;
  for (size_t k = 0; k < n; ++k) {
    out[k] = 0;
    for (size_t i = 0; i < std::min<size_t>(count, 4); ++i) out[k] += w[i] * values[i * n + k];
  }
}

CurveSegment::CurveSegment(std::vector<glm::vec3> controls, const BasisMatrix* basis,
                           CurveValue width, std::optional<CurveValue> normal, Facing facing)
    : p_(std::move(controls)),
      width_(std::move(width)),
      normal_(std::move(normal)),
      facing_(facing) {
  if (basis) basis_ = *basis;
}

glm::vec3 CurveSegment::center(float v, glm::vec3* tangent) const {
  if (!basis_) {
    *tangent = p_[1] - p_[0];
    return p_[0] + v * (p_[1] - p_[0]);
  }
  float w[4], dw[4];
  basisWeights(*basis_, v, w, dw);
  glm::vec3 c(0.f), t(0.f);
  for (int i = 0; i < 4; ++i) {
    c += w[i] * p_[static_cast<size_t>(i)];
    t += dw[i] * p_[static_cast<size_t>(i)];
  }
  *tangent = t;
  return c;
}

CurveSegment::Section CurveSegment::section(float v) const {
  glm::vec3 tangent;
  Section s;
  s.centre = center(v, &tangent);
  const BasisMatrix* b = basis_ ? &*basis_ : nullptr;
  glm::vec3 t = safeNormalize(tangent, glm::vec3(0, 0, 1));
  // Across the curve: perpendicular to the tangent and to N (a ribbon), or to the
  // direction to the eye (facing it); in this order dPdu x dPdv points along N, or at
  // the eye, as the shaders' faceforward(N, I) expects of Ng.
  glm::vec3 facing = facing_.perspective ? facing_.eye - s.centre : facing_.eye;
  if (normal_) normal_->at(b, v, &facing.x);
  glm::vec3 across = glm::cross(t, facing);
  float l = glm::length(across);
  s.across = l > 1e-20f ? across / l : anyAcross(t);  // looked at along the tangent
  s.tangent = tangent;
  width_.at(b, v, &s.width);
  return s;
}

glm::vec3 CurveSegment::position(float u, float v) const { return section(v).at(u); }

void CurveSegment::evaluateGrid(const Lattice& l, SurfacePoint* out) const {
  // dPdu exactly, the ribbon being straight across; dPdv from the curve's tangent and
  // the width's rate (a central difference over 2e-3, one-sided at the ends), leaving
  // out how fast the direction across turns (its share is the width over the length).
  constexpr float h = 1e-3f;
  const BasisMatrix* b = basis_ ? &*basis_ : nullptr;
  for (int j = 0; j < l.nv; ++j) {
    float v = l.v0 + l.dv * static_cast<float>(j);
    float v0 = std::max(0.f, v - h), v1 = std::min(1.f, v + h), w0, w1;
    width_.at(b, v0, &w0);
    width_.at(b, v1, &w1);
    float widthRate = (w1 - w0) / (v1 - v0);
    Section s = section(v);
    for (int i = 0; i < l.nu; ++i) {
      float u = l.u0 + l.du * static_cast<float>(i);
      SurfacePoint& p = out[j * l.nu + i];
      p.P = s.at(u);
      p.dPdu = s.width * s.across;
      p.dPdv = s.tangent + (u - 0.5f) * widthRate * s.across;
    }
  }
}

void CurveSegment::positionGrid(const Lattice& l, glm::vec3* out) const {
  for (int j = 0; j < l.nv; ++j) {
    Section s = section(l.v0 + l.dv * static_cast<float>(j));
    for (int i = 0; i < l.nu; ++i) out[j * l.nu + i] = s.at(l.u0 + l.du * static_cast<float>(i));
  }
}

Bound CurveSegment::bound() const {
  // The curve's bound (control hulls do not hold every basis: Catmull-Rom overshoots),
  // grown by the widest half width in every direction.
  Bound b;
  float widest = 0;
  glm::vec3 t;
  const BasisMatrix* basis = basis_ ? &*basis_ : nullptr;
  constexpr int n = 32;
  for (int i = 0; i <= n; ++i) {
    float v = static_cast<float>(i) / n;
    b.add(center(v, &t));
    float width;
    width_.at(basis, v, &width);
    widest = std::max(widest, std::abs(width));
  }
  glm::vec3 pad = (b.hi - b.lo) * 0.02f + 0.5f * widest * 1.05f + 1e-5f;
  b.lo -= pad;
  b.hi += pad;
  return b;
}

void CurveSegment::interpolate(const PrimVar& var, float u, float v, float* out) const {
  // Vertex variables of a cubic curve: its four controls, interpolated by the basis.
  size_t n = static_cast<size_t>(var.comps);
  if (!basis_ || var.values.size() != 16 * n) {
    Surface::interpolate(var, u, v, out);
    return;
  }
  float w[4], dw[4];
  basisWeights(*basis_, v, w, dw);
  for (size_t k = 0; k < n; ++k) {
    float sum = 0;
    for (size_t j = 0; j < 4; ++j) sum += w[j] * var.values[(j * 4) * n + k];
    out[k] = sum;
  }
}

}  // namespace slvk::geom
