#pragma once
// Split and dice: a surface's parameter rectangle is split until a grid of
// micropolygons about `shadingRate` pixels in area fits kGridMaxPoints points.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "geom/surface.h"

namespace slvk::geom {

struct View {
  glm::mat4 toRaster;  // camera -> raster (projective)
  float near = 1e-4f;
  float far = 1e30f;
  int width = 0;
  int height = 0;
  // Depth of field: points move on the screen by up to lensRadius |invFocus - 1/z|.
  float lensRadius = 0, invFocus = 0;
  // Motion blur: the shutter's length when some primitive moves; 0 renders every point
  // at the opening.
  float shutterLength = 0;
};

struct GridSpec {
  float u0, u1, v0, v1;
  int nu, nv;  // points along u and v (micropolygons + 1)
};

// Is the bound (in object space, placed by objToCamera) entirely outside the view?
bool culled(const Bound& b, const glm::mat4& objToCamera, const View& view, float margin);

// Splits [0,1]^2 of the surface into grids sized by the shading rate.
void split(const Surface& s, const glm::mat4& objToCamera, const View& view, float shadingRate,
           int maxPoints, std::vector<GridSpec>& out);

// The raster bound of a grid's micropolygons (exact: they are bilinear between the
// diced points), grown by a pixel and by `displacement` (a camera-space distance the
// points may move). Points in front of the near plane are left out (the hider drops
// their micropolygons).
struct RasterBound {
  float lo[2], hi[2];
  float nearZ;  // the nearest camera depth any point can reach (displacement included)
};
RasterBound rasterBound(const Surface& s, const GridSpec& g, const glm::mat4& objToCamera,
                        const View& view, float displacement);

// Per-point values written by dice(), in the kernel's plane layout.
struct PlaneWriter {
  float* base;      // the varying buffer
  uint32_t stride;  // floats per plane
  uint32_t slot;    // first point of this grid
  void set(int plane, uint32_t i, float v) const {
    base[static_cast<size_t>(plane) * stride + slot + i] = v;
  }
  void set3(int plane, uint32_t i, const glm::vec3& v) const {
    set(plane, i, v.x);
    set(plane + 1, i, v.y);
    set(plane + 2, i, v.z);
  }
  // The grid's run of one plane.
  float* run(int plane) const { return base + static_cast<size_t>(plane) * stride + slot; }
};

struct DiceAttributes {
  glm::vec3 Cs{1.f};
  glm::vec3 Os{1.f};
  bool flipNormals = false;
  bool colorPlanes = true;  // write Cs and Os per point
  bool ngPlane = true;      // write Ng (else kernels take it from N)
  // Primitive variables: Cs, Os, s, t and N replace the diced values; the others go to
  // the planes named for them (user variables read by shader parameters).
  const PrimVars* vars = nullptr;
  const float* textureCoordinates = nullptr;     // TextureCoordinates s1 t1 ... s4 t4
  const std::vector<int>* zeroPlanes = nullptr;  // planes set to 0 (unused output variables)
  const std::vector<std::pair<std::string, int>>* userPlanes = nullptr;
  // Motion blur: the surface and placement at the end of the primitive's stretch of the
  // shutter; dPdtime is the points' motion over it divided by its `shutterLength` (0
  // where this is null, and
  // only written when `timePlane` asks: a plane nothing reads costs a first touch).
  bool timePlane = false;
  const Surface* closeSurface = nullptr;
  glm::mat4 closeObjectToCamera{1.f};
  float shutterLength = 1;
};

// Dices one grid: P, N, Ng, dPdu, dPdv, dPdtime (camera space), u, v, du, dv, s, t, Cs, Os.
void dice(const Surface& s, const GridSpec& g, const glm::mat4& objToCamera,
          const DiceAttributes& attrs, const PlaneWriter& out);

}  // namespace slvk::geom
