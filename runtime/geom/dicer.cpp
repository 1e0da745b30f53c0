#include "geom/dicer.h"

#include <algorithm>
#include <cmath>

#include "geom/particles.h"
#include "slvk_abi.h"

namespace slvk::geom {

namespace {

// Matrix products written out: GCC leaves glm's operator* out of line, and it was
// the dicer's largest item (8% of a frame's samples).
inline glm::vec3 transformPoint(const glm::mat4& m, const glm::vec3& p) {
  return glm::vec3(m[0]) * p.x + glm::vec3(m[1]) * p.y + glm::vec3(m[2]) * p.z + glm::vec3(m[3]);
}
inline glm::vec3 transformVector(const glm::mat3& m, const glm::vec3& v) {
  return m[0] * v.x + m[1] * v.y + m[2] * v.z;
}

glm::vec3 project(const glm::mat4& m, const glm::vec3& p) {
  glm::vec4 h = m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3];
  return {h.x / h.w, h.y / h.w, h.w};
}

// A step of (hi - lo) / (n - 1), 0 for a line of one point.
float latticeStep(float lo, float hi, int n) {
  return n > 1 ? (hi - lo) / static_cast<float>(n - 1) : 0.f;
}
// A grid's lattice; dice and rasterBound compute the same (u, v) for each point.
Lattice latticeOf(const GridSpec& g) {
  return {g.u0, latticeStep(g.u0, g.u1, g.nu), g.nu, g.v0, latticeStep(g.v0, g.v1, g.nv), g.nv};
}

}  // namespace

bool culled(const Bound& b, const glm::mat4& objToCamera, const View& view, float margin) {
  int left = 0, right = 0, top = 0, bottom = 0, nearC = 0, farC = 0;
  for (int k = 0; k < 8; ++k) {
    glm::vec3 c{(k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z};
    glm::vec3 p = transformPoint(objToCamera, c);
    if (p.z < view.near) {
      ++nearC;
      continue;
    }
    if (p.z > view.far) ++farC;
    glm::vec3 r = project(view.toRaster, p);
    left += r.x < -margin;
    right += r.x > view.width + margin;
    top += r.y < -margin;
    bottom += r.y > view.height + margin;
  }
  if (nearC == 8 || farC == 8) return true;
  if (nearC > 0) return false;  // straddles the eye plane: cannot judge by projection
  return left == 8 || right == 8 || top == 8 || bottom == 8;
}

namespace {

// Longest projected extent, in pixels, of the sampled u and v lines of the surface.
// Segments with an end in front of the near plane are skipped.
glm::vec2 rasterExtent(const Surface& s, const glm::mat4& objToCamera, const View& view,
                       const GridSpec& g, bool& offscreen, bool& crossesEye) {
  // Bilinear surfaces have straight u and v lines, which stay straight on the screen:
  // three samples along each measure them (a polygon of a mesh is bounded with 9
  // evaluations, not 81).
  constexpr int kMaxSamples = 9;
  const int kSamples = s.straightIsolines() ? 3 : kMaxSamples;
  glm::vec3 r[kMaxSamples][kMaxSamples];
  bool ok[kMaxSamples][kMaxSamples];
  // As one lattice: surfaces share work along its rows and columns (positionGrid).
  glm::vec3 samples[kMaxSamples * kMaxSamples];
  s.positionGrid({g.u0, latticeStep(g.u0, g.u1, kSamples), kSamples, g.v0,
                  latticeStep(g.v0, g.v1, kSamples), kSamples},
                 samples);
  for (int j = 0; j < kSamples; ++j)
    for (int i = 0; i < kSamples; ++i) {
      glm::vec3 p = transformPoint(objToCamera, samples[j * kSamples + i]);
      ok[j][i] = p.z >= view.near;
      r[j][i] = project(view.toRaster, p);
    }
  // Off screen when every sample is off one side, with a margin of a quarter of the
  // samples' extent for the bulge between them.
  glm::vec2 lo(1e30f), hi(-1e30f);
  bool anyBehind = false;
  for (int j = 0; j < kSamples; ++j)
    for (int i = 0; i < kSamples; ++i) {
      if (!ok[j][i]) {
        anyBehind = true;
        continue;
      }
      lo = glm::min(lo, glm::vec2(r[j][i]));
      hi = glm::max(hi, glm::vec2(r[j][i]));
    }
  crossesEye = anyBehind;
  glm::vec2 pad = 0.25f * (hi - lo) + 4.f;
  offscreen = !anyBehind && (hi.x + pad.x < 0 || hi.y + pad.y < 0 ||
                             lo.x - pad.x > static_cast<float>(view.width) ||
                             lo.y - pad.y > static_cast<float>(view.height));
  // Lengths are measured on the screen (with a margin): what lies far off screen needs
  // no fine dicing, and geometry near the eye plane projects without bound.
  constexpr float kMargin = 64.f;
  glm::vec2 wlo(-kMargin),
      whi(static_cast<float>(view.width) + kMargin, static_cast<float>(view.height) + kMargin);
  auto at = [&](int j, int i) { return glm::clamp(glm::vec2(r[j][i]), wlo, whi); };
  glm::vec2 len(0.f);
  for (int j = 0; j < kSamples; ++j) {
    float lu = 0, lv = 0;
    for (int i = 1; i < kSamples; ++i) {
      if (ok[j][i] && ok[j][i - 1]) lu += glm::length(at(j, i) - at(j, i - 1));
      if (ok[i][j] && ok[i - 1][j]) lv += glm::length(at(i, j) - at(i - 1, j));
    }
    len = glm::max(len, glm::vec2(lu, lv));
  }
  return len;
}

}  // namespace

namespace {

void splitRect(const Surface& s, const glm::mat4& objToCamera, const View& view, float side,
               int maxPoints, const GridSpec& rect, int depth, std::vector<GridSpec>& out) {
  // Large rectangles are halved first so that each part is diced at its own rate
  // (a ground plane seen in perspective needs far fewer points far away). Within a
  // part one lattice is cut into grids that share their edge vertices, so there are
  // no cracks inside a part; between parts the lattices meet in T-junctions, which
  // leave no gap on flat parts and sub-pixel ones on curved parts.
  // Eye splits: a part reaching behind the eye projects without bound near the eye
  // plane; it is split further, and what still crosses the plane at the last split is
  // dropped (as REYES does), rather than diced into millions of points.
  constexpr int kMaxPart = 60;
  constexpr int kMaxSplits = 16, kMaxEyeSplits = 22;
  constexpr int kMaxLattice = 1024;  // points per side of a part diced at the split limit
  bool offscreen = false, crossesEye = false;
  glm::vec2 len = rasterExtent(s, objToCamera, view, rect, offscreen, crossesEye);
  if (offscreen) return;
  const int least = s.minimumSegments();
  int nu = std::clamp(static_cast<int>(std::ceil(len.x / side)), least, kMaxLattice);
  int nv = std::clamp(static_cast<int>(std::ceil(len.y / side)), least, kMaxLattice);
  bool large = nu > kMaxPart || nv > kMaxPart;
  if (large && crossesEye && depth >= kMaxEyeSplits) return;
  if (large && depth < (crossesEye ? kMaxEyeSplits : kMaxSplits)) {
    GridSpec a = rect, b = rect;
    if (nu >= nv) {
      a.u1 = b.u0 = 0.5f * (rect.u0 + rect.u1);
    } else {
      a.v1 = b.v0 = 0.5f * (rect.v0 + rect.v1);
    }
    splitRect(s, objToCamera, view, side, maxPoints, a, depth + 1, out);
    splitRect(s, objToCamera, view, side, maxPoints, b, depth + 1, out);
    return;
  }
  // Grids of at most maxPoints points: squares of `edge` micropolygons, or, where the
  // lattice is narrower than that one way (a curve, a thin strip), its whole width and
  // as long as the points allow.
  int edge = static_cast<int>(std::sqrt(static_cast<float>(maxPoints))) - 1;  // 15 for 256
  int gu = nu, gv = nv;
  if ((nu + 1) * (nv + 1) > maxPoints) {
    if (nu < edge)
      gv = std::max(maxPoints / (nu + 1) - 1, 1);
    else if (nv < edge)
      gu = std::max(maxPoints / (nv + 1) - 1, 1);
    else
      gu = gv = edge;
  }
  float du = (rect.u1 - rect.u0) / static_cast<float>(nu);
  float dv = (rect.v1 - rect.v0) / static_cast<float>(nv);
  for (int j0 = 0; j0 < nv; j0 += gv)
    for (int i0 = 0; i0 < nu; i0 += gu) {
      int i1 = std::min(nu, i0 + gu), j1 = std::min(nv, j0 + gv);
      GridSpec g;
      g.u0 = rect.u0 + du * static_cast<float>(i0);
      g.u1 = i1 == nu ? rect.u1 : rect.u0 + du * static_cast<float>(i1);
      g.v0 = rect.v0 + dv * static_cast<float>(j0);
      g.v1 = j1 == nv ? rect.v1 : rect.v0 + dv * static_cast<float>(j1);
      g.nu = i1 - i0 + 1;
      g.nv = j1 - j0 + 1;
      out.push_back(g);
    }
}

}  // namespace

void split(const Surface& s, const glm::mat4& objToCamera, const View& view, float shadingRate,
           int maxPoints, std::vector<GridSpec>& out) {
  float side = std::sqrt(std::max(shadingRate, 1e-3f));
  splitRect(s, objToCamera, view, side, maxPoints, GridSpec{0, 1, 0, 1, 0, 0}, 0, out);
}

namespace {

// Where each primitive variable goes, found once per grid: Cs, Os, s and t replace the
// diced values, N the diced normal, the others the planes named for them.
struct VarTarget {
  const PrimVar* var;
  int plane;
  bool normal;  // N: transformed by the normal matrix
};

std::vector<VarTarget> varTargets(const PrimVars& vars,
                                  const std::vector<std::pair<std::string, int>>* userPlanes) {
  std::vector<VarTarget> targets;
  for (const PrimVar& var : vars) {
    if (var.comps > 16) continue;
    int target = -1;
    if (var.name == "Cs" && var.comps == 3)
      target = abi::kPlaneCs;
    else if (var.name == "Os" && var.comps == 3)
      target = abi::kPlaneOs;
    else if (var.name == "s" && var.comps == 1)
      target = abi::kPlaneS;
    else if (var.name == "t" && var.comps == 1)
      target = abi::kPlaneT;
    if (var.name == "N" && var.comps == 3) {
      targets.push_back({&var, abi::kPlaneN, true});
      continue;
    }
    if (target < 0 && userPlanes)
      for (const auto& [name, p] : *userPlanes)
        if (name == var.name) target = p;
    if (target >= 0) targets.push_back({&var, target, false});
  }
  return targets;
}

void writeVars(const Surface& s, const std::vector<VarTarget>& targets, float u, float v,
               const glm::mat4& objToCamera, const glm::mat3& normalMatrix, uint32_t k,
               const PlaneWriter& out) {
  float x[16];
  for (const VarTarget& t : targets) {
    const PrimVar& var = *t.var;
    s.interpolate(var, u, v, x);
    if (t.normal) {
      out.set3(t.plane, k, normalMatrix * glm::vec3(x[0], x[1], x[2]));
      continue;
    }
    if (var.space) {
      // Points, vectors and normals are given in object space; shaders see camera space.
      glm::vec3 p(x[0], x[1], x[2]);
      p = var.space == 'p'   ? transformPoint(objToCamera, p)
          : var.space == 'v' ? glm::mat3(objToCamera) * p
                             : normalMatrix * p;
      x[0] = p.x, x[1] = p.y, x[2] = p.z;
    }
    for (int c = 0; c < var.comps; ++c) out.set(t.plane + c, k, x[c]);
  }
}

}  // namespace

RasterBound rasterBound(const Surface& s, const GridSpec& g, const glm::mat4& objToCamera,
                        const View& view, float displacement) {
  RasterBound b{{1e30f, 1e30f}, {-1e30f, -1e30f}, 1e30f};
  bool perspective = view.toRaster[2][3] != 0.f;
  float scale = std::max(std::abs(view.toRaster[0][0]), std::abs(view.toRaster[1][1]));
  thread_local std::vector<glm::vec3> points;
  points.resize(static_cast<size_t>(g.nu) * g.nv);
  s.positionGrid(latticeOf(g), points.data());
  for (const glm::vec3& op : points) {
    glm::vec3 p = transformPoint(objToCamera, op);
    if (p.z < view.near) continue;
    glm::vec3 r = project(view.toRaster, p);
    float depth = perspective ? std::max(p.z - displacement, view.near) : 1.f;
    float pad = 1.f + displacement * scale / depth;
    if (view.lensRadius > 0)
      pad += view.lensRadius *
             std::abs(view.invFocus - 1.f / std::max(p.z - displacement, view.near)) * scale;
    b.nearZ = std::min(b.nearZ, p.z - displacement);
    b.lo[0] = std::min(b.lo[0], r.x - pad);
    b.lo[1] = std::min(b.lo[1], r.y - pad);
    b.hi[0] = std::max(b.hi[0], r.x + pad);
    b.hi[1] = std::max(b.hi[1], r.y + pad);
  }
  return b;
}

namespace {

// A vec3 per point into three planes' runs, one plane-triple at a time: the planes are
// far apart in the batch, and writing twenty of them point by point missed the cache
// on most stores (the dicer's largest cost).
template <typename F>
void writeRuns3(const PlaneWriter& out, int plane, size_t n, F&& value) {
  float *x = out.run(plane), *y = out.run(plane + 1), *z = out.run(plane + 2);
  for (size_t k = 0; k < n; ++k) {
    glm::vec3 v = value(k);
    x[k] = v.x, y[k] = v.y, z[k] = v.z;
  }
}

void fillRun(const PlaneWriter& out, int plane, size_t n, float value) {
  std::fill_n(out.run(plane), n, value);
}

void fillRuns3(const PlaneWriter& out, int plane, size_t n, const glm::vec3& value) {
  for (int c = 0; c < 3; ++c) fillRun(out, plane + c, n, value[c]);
}

}  // namespace

void dice(const Surface& s, const GridSpec& g, const glm::mat4& objToCamera,
          const DiceAttributes& attrs, const PlaneWriter& out) {
  glm::mat3 m3(objToCamera);
  glm::mat3 nm = glm::transpose(glm::inverse(m3));
  glm::vec3 fixedN;
  bool hasFixedN = s.constantNormal(fixedN);
  const float du = latticeStep(g.u0, g.u1, g.nu), dv = latticeStep(g.v0, g.v1, g.nv);
  const size_t n = static_cast<size_t>(g.nu) * g.nv;
  // Particles: each point is a disc of its own, at its centre's (u, v) = (0.5, 0.5), with
  // no neighbours to take derivatives across (du = dv = 0 makes them zero).
  const bool particles = particlesOf(s) != nullptr;
  thread_local std::vector<SurfacePoint> points;
  points.resize(n);
  s.evaluateGrid(latticeOf(g), points.data());
  auto uAt = [&](size_t k) { return g.u0 + du * static_cast<float>(k % g.nu); };
  auto vAt = [&](size_t k) { return g.v0 + dv * static_cast<float>(k / g.nu); };

  // Camera-space P, then N from the object-space derivatives.
  writeRuns3(out, abi::kPlaneP, n,
             [&](size_t k) { return transformPoint(objToCamera, points[k].P); });
  thread_local std::vector<glm::vec3> normals;
  normals.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const SurfacePoint& sp = points[k];
    glm::vec3 nk = hasFixedN ? fixedN : glm::cross(sp.dPdu, sp.dPdv);
    if (!hasFixedN && glm::dot(nk, nk) < 1e-20f * (glm::dot(sp.dPdu, sp.dPdu) +
                                                   glm::dot(sp.dPdv, sp.dPdv) + 1e-30f)) {
      // A collapsed edge (a pole): take the normal from just inside the surface.
      float u = uAt(k), v = vAt(k);
      float eu = u < 0.5f ? 1e-3f : -1e-3f, ev = v < 0.5f ? 1e-3f : -1e-3f;
      SurfacePoint q = s.evaluate(u + eu, v + ev);
      nk = glm::cross(q.dPdu, q.dPdv);
    }
    if (attrs.flipNormals) nk = -nk;
    normals[k] = transformVector(nm, nk);
  }
  writeRuns3(out, abi::kPlaneN, n, [&](size_t k) { return normals[k]; });
  if (attrs.ngPlane) writeRuns3(out, abi::kPlaneNg, n, [&](size_t k) { return normals[k]; });
  writeRuns3(out, abi::kPlaneDPdu, n,
             [&](size_t k) { return transformVector(m3, points[k].dPdu); });
  writeRuns3(out, abi::kPlaneDPdv, n,
             [&](size_t k) { return transformVector(m3, points[k].dPdv); });
  if (attrs.closeSurface) {
    thread_local std::vector<glm::vec3> closePoints;
    closePoints.resize(n);
    attrs.closeSurface->positionGrid(latticeOf(g), closePoints.data());
    const float perTime = 1.f / attrs.shutterLength;
    // The motion from the camera-space P written above.
    const float *px = out.run(abi::kPlaneP), *py = out.run(abi::kPlaneP + 1),
                *pz = out.run(abi::kPlaneP + 2);
    writeRuns3(out, abi::kPlaneDPdtime, n, [&](size_t k) {
      glm::vec3 P(px[k], py[k], pz[k]);
      return (transformPoint(attrs.closeObjectToCamera, closePoints[k]) - P) * perTime;
    });
  } else if (attrs.timePlane) {
    fillRuns3(out, abi::kPlaneDPdtime, n, glm::vec3(0.f));
  }

  // The parameters and texture coordinates.
  if (particles) {
    fillRun(out, abi::kPlaneU, n, 0.5f);
    fillRun(out, abi::kPlaneV, n, 0.5f);
    fillRun(out, abi::kPlaneDu, n, 0.f);
    fillRun(out, abi::kPlaneDv, n, 0.f);
  } else {
    float *pu = out.run(abi::kPlaneU), *pv = out.run(abi::kPlaneV);
    for (size_t k = 0; k < n; ++k) pu[k] = uAt(k), pv[k] = vAt(k);
    fillRun(out, abi::kPlaneDu, n, du);
    fillRun(out, abi::kPlaneDv, n, dv);
  }
  float *ps = out.run(abi::kPlaneS), *pt = out.run(abi::kPlaneT);
  for (size_t k = 0; k < n; ++k) {
    glm::vec2 st = particles ? glm::vec2(0.5f) : s.st(uAt(k), vAt(k));
    if (attrs.textureCoordinates) {
      // TextureCoordinates: the corners' s and t, bilinear over the surface's own.
      const float* c = attrs.textureCoordinates;
      glm::vec2 c00(c[0], c[1]), c10(c[2], c[3]), c01(c[4], c[5]), c11(c[6], c[7]);
      st = glm::mix(glm::mix(c00, c10, st.x), glm::mix(c01, c11, st.x), st.y);
    }
    ps[k] = st.x, pt[k] = st.y;
  }
  if (attrs.colorPlanes) {
    fillRuns3(out, abi::kPlaneCs, n, attrs.Cs);
    fillRuns3(out, abi::kPlaneOs, n, attrs.Os);
  }
  if (attrs.zeroPlanes)
    for (int p : *attrs.zeroPlanes) fillRun(out, p, n, 0.f);
  // Primitive variables last: they replace what was written above.
  if (attrs.vars) {
    std::vector<VarTarget> targets = varTargets(*attrs.vars, attrs.userPlanes);
    if (!targets.empty())
      for (size_t k = 0; k < n; ++k)
        writeVars(s, targets, uAt(k), vAt(k), objToCamera, nm, static_cast<uint32_t>(k), out);
  }
}

}  // namespace slvk::geom
