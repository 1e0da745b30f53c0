#include "geom/triangulate.h"

#include <algorithm>
#include <cmath>

namespace slvk::geom {

namespace {

double cross(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double signedArea(const std::vector<glm::dvec2>& p, const std::vector<int>& loop) {
  double a = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const glm::dvec2 &u = p[static_cast<size_t>(loop[i])],
                     &v = p[static_cast<size_t>(loop[(i + 1) % loop.size()])];
    a += u.x * v.y - v.x * u.y;
  }
  return a * 0.5;
}

bool inTriangle(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b,
                const glm::dvec2& c) {
  double d1 = cross(a, b, p), d2 = cross(b, c, p), d3 = cross(c, a, p);
  return d1 >= 0 && d2 >= 0 && d3 >= 0;
}

bool segmentsCross(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c,
                   const glm::dvec2& d) {
  double d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

}  // namespace

glm::vec3 newellNormal(const std::vector<glm::vec3>& loop) {
  glm::vec3 n(0.f);
  for (size_t i = 0; i < loop.size(); ++i) {
    const glm::vec3 &a = loop[i], &b = loop[(i + 1) % loop.size()];
    n += glm::vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  return n;
}

std::vector<std::array<int, 3>> triangulate(const std::vector<std::vector<glm::vec3>>& loops) {
  std::vector<std::array<int, 3>> tris;
  if (loops.empty() || loops[0].size() < 3) return tris;
  // Project onto the plane that the outline's Newell normal is most aligned with.
  glm::dvec3 n(newellNormal(loops[0]));
  int axis = std::abs(n.x) > std::abs(n.y) ? (std::abs(n.x) > std::abs(n.z) ? 0 : 2)
                                           : (std::abs(n.y) > std::abs(n.z) ? 1 : 2);
  std::vector<glm::dvec2> p;
  std::vector<std::vector<int>> idx;
  for (const auto& loop : loops) {
    idx.emplace_back();
    for (const auto& v : loop) {
      glm::dvec3 d(v);
      idx.back().push_back(static_cast<int>(p.size()));
      p.push_back(axis == 0   ? glm::dvec2(d.y, d.z)
                  : axis == 1 ? glm::dvec2(d.z, d.x)
                              : glm::dvec2(d.x, d.y));
    }
  }
  // Outline counter-clockwise, holes clockwise.
  std::vector<int> poly = idx[0];
  if (signedArea(p, poly) < 0) std::reverse(poly.begin(), poly.end());
  std::vector<std::vector<int>> holes(idx.begin() + 1, idx.end());
  for (auto& h : holes)
    if (h.size() >= 3 && signedArea(p, h) > 0) std::reverse(h.begin(), h.end());
  // Bridge holes, rightmost first, each to an outline vertex it can see.
  std::sort(holes.begin(), holes.end(), [&](const std::vector<int>& a, const std::vector<int>& b) {
    auto mx = [&](const std::vector<int>& h) {
      double m = -1e300;
      for (int i : h) m = std::max(m, p[static_cast<size_t>(i)].x);
      return m;
    };
    return mx(a) > mx(b);
  });
  for (const auto& h : holes) {
    if (h.size() < 3) continue;
    size_t hi = 0;
    for (size_t i = 1; i < h.size(); ++i)
      if (p[static_cast<size_t>(h[i])].x > p[static_cast<size_t>(h[hi])].x) hi = i;
    const glm::dvec2& hp = p[static_cast<size_t>(h[hi])];
    size_t best = poly.size();
    double bestDist = 1e300;
    for (size_t i = 0; i < poly.size(); ++i) {
      const glm::dvec2& q = p[static_cast<size_t>(poly[i])];
      bool visible = true;
      for (size_t k = 0; k < poly.size() && visible; ++k)
        visible = !segmentsCross(hp, q, p[static_cast<size_t>(poly[k])],
                                 p[static_cast<size_t>(poly[(k + 1) % poly.size()])]);
      for (size_t k = 0; k < h.size() && visible; ++k)
        visible = !segmentsCross(hp, q, p[static_cast<size_t>(h[k])],
                                 p[static_cast<size_t>(h[(k + 1) % h.size()])]);
      double dist = glm::length(q - hp);
      if (visible && dist < bestDist) {
        bestDist = dist;
        best = i;
      }
    }
    if (best == poly.size()) return {};
    std::vector<int> merged(poly.begin(), poly.begin() + static_cast<long>(best) + 1);
    for (size_t k = 0; k <= h.size(); ++k) merged.push_back(h[(hi + k) % h.size()]);
    merged.insert(merged.end(), poly.begin() + static_cast<long>(best), poly.end());
    poly = std::move(merged);
  }
  // Ear clipping.
  std::vector<int> v = poly;
  size_t guard = 0;
  while (v.size() > 3 && guard++ < 10 * poly.size() * poly.size()) {
    bool clipped = false;
    for (size_t i = 0; i < v.size(); ++i) {
      int a = v[(i + v.size() - 1) % v.size()], b = v[i], c = v[(i + 1) % v.size()];
      const glm::dvec2 &pa = p[static_cast<size_t>(a)], &pb = p[static_cast<size_t>(b)],
                       &pc = p[static_cast<size_t>(c)];
      if (cross(pa, pb, pc) <= 1e-14) continue;  // reflex or flat
      bool ear = true;
      for (int q : v) {
        if (q == a || q == b || q == c) continue;
        const glm::dvec2& pq = p[static_cast<size_t>(q)];
        if (pq == pa || pq == pb || pq == pc) continue;  // bridge duplicates
        if (inTriangle(pq, pa, pb, pc)) {
          ear = false;
          break;
        }
      }
      if (!ear) continue;
      tris.push_back({a, b, c});
      v.erase(v.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;
  }
  if (v.size() == 3) tris.push_back({v[0], v[1], v[2]});
  return tris;
}

}  // namespace slvk::geom
