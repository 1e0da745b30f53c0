#include "geom/surface.h"

#include <algorithm>
#include <cmath>

#include "core/bases.h"

namespace slvk::geom {

namespace {
constexpr float kPi = 3.14159265358979323846f;
float radians(float d) { return d * kPi / 180.f; }
}  // namespace

Sphere::Sphere(float radius, float zmin, float zmax, float thetamaxDeg)
    : r_(radius), thetaMax_(radians(thetamaxDeg)) {
  float r = std::abs(radius);
  zmin = std::clamp(zmin, -r, r);
  zmax = std::clamp(zmax, -r, r);
  phiMin_ = r > 0 ? std::asin(zmin / r) : 0.f;
  phiMax_ = r > 0 ? std::asin(zmax / r) : 0.f;
}

SurfacePoint Sphere::evaluate(float u, float v) const {
  float theta = u * thetaMax_;
  float phi = phiMin_ + v * (phiMax_ - phiMin_);
  float ct = std::cos(theta), st = std::sin(theta), cp = std::cos(phi), sp = std::sin(phi);
  SurfacePoint s;
  s.P = {r_ * ct * cp, r_ * st * cp, r_ * sp};
  s.dPdu = thetaMax_ * glm::vec3(-r_ * st * cp, r_ * ct * cp, 0.f);
  s.dPdv = (phiMax_ - phiMin_) * glm::vec3(-r_ * ct * sp, -r_ * st * sp, r_ * cp);
  return s;
}

// The sines and cosines of a lattice's columns (theta) and rows (phi), once each; the
// same expressions as evaluate(), so a point's value does not depend on its grid.
void Sphere::evaluateGrid(const Lattice& l, SurfacePoint* out) const {
  thread_local std::vector<glm::vec2> cols;
  cols.resize(l.nu);
  for (int i = 0; i < l.nu; ++i) {
    float theta = (l.u0 + l.du * i) * thetaMax_;
    cols[i] = {std::cos(theta), std::sin(theta)};
  }
  for (int j = 0; j < l.nv; ++j) {
    float phi = phiMin_ + (l.v0 + l.dv * j) * (phiMax_ - phiMin_);
    float cp = std::cos(phi), sp = std::sin(phi);
    for (int i = 0; i < l.nu; ++i) {
      float ct = cols[i].x, st = cols[i].y;
      SurfacePoint& s = out[j * l.nu + i];
      s.P = {r_ * ct * cp, r_ * st * cp, r_ * sp};
      s.dPdu = thetaMax_ * glm::vec3(-r_ * st * cp, r_ * ct * cp, 0.f);
      s.dPdv = (phiMax_ - phiMin_) * glm::vec3(-r_ * ct * sp, -r_ * st * sp, r_ * cp);
    }
  }
}

void Sphere::positionGrid(const Lattice& l, glm::vec3* out) const {
  thread_local std::vector<SurfacePoint> points;
  points.resize(static_cast<size_t>(l.nu) * l.nv);
  evaluateGrid(l, points.data());
  for (size_t k = 0; k < points.size(); ++k) out[k] = points[k].P;
}

Bound Sphere::bound() const {
  Bound b;
  float r = std::abs(r_);
  b.add({-r, -r, r * std::sin(phiMin_)});
  b.add({r, r, r * std::sin(phiMax_)});
  return b;
}

SurfacePoint BilinearPatch::evaluate(float u, float v) const {
  SurfacePoint s;
  glm::vec3 a = glm::mix(p_[0], p_[1], u), b = glm::mix(p_[2], p_[3], u);
  s.P = glm::mix(a, b, v);
  s.dPdu = glm::mix(p_[1] - p_[0], p_[3] - p_[2], v);
  s.dPdv = b - a;
  return s;
}

Bound BilinearPatch::bound() const {
  Bound b;
  for (auto& p : p_) b.add(p);
  return b;
}

namespace {
// A basis from its 4x4 rows (core/bases.h).
BasisMatrix flatten(const float (&rows)[4][4]) {
  BasisMatrix m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[static_cast<size_t>(r * 4 + c)] = rows[r][c];
  return m;
}
}  // namespace

const BasisMatrix& bezierBasis() {
  static const float rows[4][4] = SLVK_BEZIER_BASIS;
  static const BasisMatrix m = flatten(rows);
  return m;
}
const BasisMatrix& bsplineBasis() {
  static const float rows[4][4] = SLVK_BSPLINE_BASIS;
  static const BasisMatrix m = flatten(rows);
  return m;
}
const BasisMatrix& catmullRomBasis() {
  static const float rows[4][4] = SLVK_CATMULLROM_BASIS;
  static const BasisMatrix m = flatten(rows);
  return m;
}
const BasisMatrix& hermiteBasis() {
  static const float rows[4][4] = SLVK_HERMITE_BASIS;
  static const BasisMatrix m = flatten(rows);
  return m;
}
const BasisMatrix& powerBasis() {
  static const float rows[4][4] = SLVK_POWER_BASIS;
  static const BasisMatrix m = flatten(rows);
  return m;
}
const BasisMatrix* basisByName(const std::string& n) {
  if (n == "bezier") return &bezierBasis();
  if (n == "b-spline" || n == "bspline") return &bsplineBasis();
  if (n == "catmull-rom") return &catmullRomBasis();
  if (n == "hermite") return &hermiteBasis();
  if (n == "power") return &powerBasis();
  return nullptr;
}

BicubicPatch::BicubicPatch(const std::array<glm::vec3, 16>& p, const BasisMatrix& ubasis,
                           const BasisMatrix& vbasis)
    : p_(p), ub_(ubasis), vb_(vbasis) {}

void basisWeights(const BasisMatrix& b, float t, float w[4], float dw[4]) {
  float T[4] = {t * t * t, t * t, t, 1}, dT[4] = {3 * t * t, 2 * t, 1, 0};
  for (int i = 0; i < 4; ++i) {
    w[i] = dw[i] = 0;
    for (int k = 0; k < 4; ++k) {
      w[i] += T[k] * b[k * 4 + i];
      dw[i] += dT[k] * b[k * 4 + i];
    }
  }
}

void Surface::evaluateGrid(const Lattice& l, SurfacePoint* out) const {
  for (int j = 0; j < l.nv; ++j)
    for (int i = 0; i < l.nu; ++i) out[j * l.nu + i] = evaluate(l.u0 + l.du * i, l.v0 + l.dv * j);
}

void Surface::positionGrid(const Lattice& l, glm::vec3* out) const {
  for (int j = 0; j < l.nv; ++j)
    for (int i = 0; i < l.nu; ++i) out[j * l.nu + i] = position(l.u0 + l.du * i, l.v0 + l.dv * j);
}

void Surface::interpolate(const PrimVar& var, float u, float v, float* out) const {
  const std::vector<float>& c = var.values;
  size_t n = static_cast<size_t>(var.comps);
  for (size_t k = 0; k < n; ++k) {
    float a = c[k] + (c[n + k] - c[k]) * u;
    float b = c[2 * n + k] + (c[3 * n + k] - c[2 * n + k]) * u;
    out[k] = a + (b - a) * v;
  }
}

void BicubicPatch::interpolate(const PrimVar& var, float u, float v, float* out) const {
  size_t n = static_cast<size_t>(var.comps);
  if (var.values.size() != 16 * n) {
    Surface::interpolate(var, u, v, out);
    return;
  }
  float wu[4], dwu[4], wv[4], dwv[4];
  basisWeights(ub_, u, wu, dwu);
  basisWeights(vb_, v, wv, dwv);
  for (size_t k = 0; k < n; ++k) {
    float sum = 0;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) sum += wu[i] * wv[j] * var.values[(j * 4 + i) * n + k];
    out[k] = sum;
  }
}

glm::vec3 BicubicPatch::position(float u, float v) const {
  float wu[4], dwu[4], wv[4], dwv[4];
  basisWeights(ub_, u, wu, dwu);
  basisWeights(vb_, v, wv, dwv);
  glm::vec3 P(0.f);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) P += wu[i] * wv[j] * p_[j * 4 + i];
  return P;
}

SurfacePoint BicubicPatch::evaluate(float u, float v) const {
  float wu[4], dwu[4], wv[4], dwv[4];
  basisWeights(ub_, u, wu, dwu);
  basisWeights(vb_, v, wv, dwv);
  SurfacePoint s{glm::vec3(0), glm::vec3(0), glm::vec3(0)};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const glm::vec3& p = p_[j * 4 + i];
      s.P += wu[i] * wv[j] * p;
      s.dPdu += dwu[i] * wv[j] * p;
      s.dPdv += wu[i] * dwv[j] * p;
    }
  return s;
}

namespace {
// Basis weights of a lattice's columns, and each row's four curves in v (the control
// rows' combination for that v) with their v derivatives. The tensor product of the
// two gives the same sums as evaluate(), factored: 12 multiply-adds per point, not 48.
struct ColumnWeights {
  std::vector<std::array<float, 4>> w, dw;
  ColumnWeights(const BasisMatrix& b, const Lattice& l) : w(l.nu), dw(l.nu) {
    for (int i = 0; i < l.nu; ++i) basisWeights(b, l.u0 + l.du * i, w[i].data(), dw[i].data());
  }
};
void rowCurves(const std::array<glm::vec3, 16>& p, const BasisMatrix& b, float v, glm::vec3 r[4],
               glm::vec3 dr[4]) {
  float wv[4], dwv[4];
  basisWeights(b, v, wv, dwv);
  for (int i = 0; i < 4; ++i) {
    r[i] = dr[i] = glm::vec3(0.f);
    for (int j = 0; j < 4; ++j) {
      r[i] += wv[j] * p[j * 4 + i];
      dr[i] += dwv[j] * p[j * 4 + i];
    }
  }
}
}  // namespace

void BicubicPatch::evaluateGrid(const Lattice& l, SurfacePoint* out) const {
  ColumnWeights cw(ub_, l);
  for (int j = 0; j < l.nv; ++j) {
    glm::vec3 r[4], dr[4];
    rowCurves(p_, vb_, l.v0 + l.dv * j, r, dr);
    for (int i = 0; i < l.nu; ++i) {
      const auto &w = cw.w[i], &dw = cw.dw[i];
      SurfacePoint& s = out[j * l.nu + i];
      s.P = w[0] * r[0] + w[1] * r[1] + w[2] * r[2] + w[3] * r[3];
      s.dPdu = dw[0] * r[0] + dw[1] * r[1] + dw[2] * r[2] + dw[3] * r[3];
      s.dPdv = w[0] * dr[0] + w[1] * dr[1] + w[2] * dr[2] + w[3] * dr[3];
    }
  }
}

void BicubicPatch::positionGrid(const Lattice& l, glm::vec3* out) const {
  ColumnWeights cw(ub_, l);
  for (int j = 0; j < l.nv; ++j) {
    glm::vec3 r[4], dr[4];
    rowCurves(p_, vb_, l.v0 + l.dv * j, r, dr);
    for (int i = 0; i < l.nu; ++i) {
      const auto& w = cw.w[i];
      out[j * l.nu + i] = w[0] * r[0] + w[1] * r[1] + w[2] * r[2] + w[3] * r[3];
    }
  }
}

Bound BicubicPatch::bound() const {
  // Bezier and B-spline patches lie in their control points' hull; Catmull-Rom and
  // Hermite patches need not, so dense samples join the hull, padded by 5%.
  Bound b;
  for (auto& p : p_) b.add(p);
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i) b.add(evaluate(i / 8.f, j / 8.f).P);
  glm::vec3 pad = (b.hi - b.lo) * 0.05f;
  b.lo -= pad;
  b.hi += pad;
  return b;
}

SurfacePoint PolygonTriangle::evaluate(float u, float v) const {
  // Corners (0,0)=a, (1,0)=b, (0,1)=a, (1,1)=c: the v=1 edge runs from a to c.
  glm::vec3 e0 = glm::mix(a_, b_, u), e1 = glm::mix(a_, c_, u);
  SurfacePoint s;
  s.P = glm::mix(e0, e1, v);
  s.dPdu = glm::mix(b_ - a_, c_ - a_, v);
  s.dPdv = e1 - e0;
  return s;
}

Bound PolygonTriangle::bound() const {
  Bound b;
  b.add(a_);
  b.add(b_);
  b.add(c_);
  return b;
}

}  // namespace slvk::geom

namespace slvk::geom {

SurfacePoint PositionSurface::evaluate(float u, float v) const {
  constexpr float h = 1e-3f;
  auto diff = [&](float a0, float a1, auto at) { return (at(a1) - at(a0)) / (a1 - a0); };
  float u0 = std::max(0.f, u - h), u1 = std::min(1.f, u + h);
  float v0 = std::max(0.f, v - h), v1 = std::min(1.f, v + h);
  SurfacePoint s;
  s.P = position(u, v);
  s.dPdu = diff(u0, u1, [&](float x) { return position(x, v); });
  s.dPdv = diff(v0, v1, [&](float x) { return position(u, x); });
  return s;
}

Bound PositionSurface::bound() const {
  Bound b;
  constexpr int n = 16;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      b.add(position(static_cast<float>(i) / n, static_cast<float>(j) / n));
  glm::vec3 pad = (b.hi - b.lo) * 0.05f + 1e-4f;
  b.lo -= pad;
  b.hi += pad;
  return b;
}

glm::vec3 Cylinder::position(float u, float v) const {
  float t = u * tmax_;
  return {r_ * std::cos(t), r_ * std::sin(t), z0_ + v * (z1_ - z0_)};
}

glm::vec3 Cone::position(float u, float v) const {
  float t = u * tmax_;
  return {(1 - v) * r_ * std::cos(t), (1 - v) * r_ * std::sin(t), v * h_};
}

glm::vec3 Disk::position(float u, float v) const {
  float t = u * tmax_;
  return {(1 - v) * r_ * std::cos(t), (1 - v) * r_ * std::sin(t), h_};
}

glm::vec3 Paraboloid::position(float u, float v) const {
  float t = u * tmax_;
  float z = z0_ + v * (z1_ - z0_);
  float r = z1_ > 0 ? r_ * std::sqrt(std::max(0.f, z / z1_)) : 0.f;
  return {r * std::cos(t), r * std::sin(t), z};
}

glm::vec3 Hyperboloid::position(float u, float v) const {
  float t = u * tmax_;
  glm::vec3 p = p1_ + v * (p2_ - p1_);
  return {p.x * std::cos(t) - p.y * std::sin(t), p.x * std::sin(t) + p.y * std::cos(t), p.z};
}

glm::vec3 Torus::position(float u, float v) const {
  float t = u * tmax_, phi = p0_ + v * (p1_ - p0_);
  float r = R_ + r_ * std::cos(phi);
  return {r * std::cos(t), r * std::sin(t), r_ * std::sin(phi)};
}

}  // namespace slvk::geom
