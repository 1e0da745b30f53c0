#pragma once
// Triangulation of planar polygons, concave ones and ones with holes (GeneralPolygon,
// PointsGeneralPolygons): holes are bridged into the outer loop, then ears are clipped.
#include <array>
#include <glm/glm.hpp>
#include <vector>

namespace slvk::geom {

// Newell's normal of a planar polygon (its length is twice the area).
glm::vec3 newellNormal(const std::vector<glm::vec3>& loop);

// loops[0] is the outline, the others holes. Returns triangles as indices into the
// concatenation of the loops (outline first). Empty when the input is degenerate.
std::vector<std::array<int, 3>> triangulate(const std::vector<std::vector<glm::vec3>>& loops);

}  // namespace slvk::geom
