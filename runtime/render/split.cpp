#include "render/split.h"

#include <algorithm>

#include "geom/particles.h"

namespace slvk {

namespace {

// Level of detail: the raster area of the Detail bound, times RelativeDetail, against
// the DetailRange. A representation is drawn where it is at least half visible: the
// transitions switch at their midpoints (no dissolve between representations).
bool detailVisible(const Attributes& a, const glm::mat4& toRaster, const Options& o) {
  float detail = 1e38f;  // a bound reaching behind the eye is as near as can be
  if (a.detailSet) {
    glm::vec2 lo(1e30f), hi(-1e30f);
    bool behind = false;
    for (const glm::vec3& c : a.detailCorners) {
      if (c.z <= o.near) {
        behind = true;
        break;
      }
      glm::vec4 h = toRaster * glm::vec4(c, 1.f);
      glm::vec2 r(h.x / h.w, h.y / h.w);
      lo = glm::min(lo, r);
      hi = glm::max(hi, r);
    }
    if (!behind) detail = (hi.x - lo.x) * (hi.y - lo.y) * o.relativeDetail;
  }
  const float* r = a.detailRange;
  float w = 0;
  if (detail < r[0] || detail > r[3])
    w = 0;
  else if (detail < r[1])
    w = (detail - r[0]) / std::max(r[1] - r[0], 1e-30f);
  else if (detail <= r[2])
    w = 1;
  else
    w = (r[3] - detail) / std::max(r[3] - r[2], 1e-30f);
  return w >= 0.5f;
}

// How far a displacement bound reaches in camera space.
float cameraDisplacement(const Attributes& a, const glm::mat4& objectToCamera,
                         const glm::mat4& worldToCamera) {
  if (a.displacementBound <= 0) return 0;
  const glm::mat4& m = a.boundSpace == "camera"  ? glm::mat4(1.f)
                       : a.boundSpace == "world" ? worldToCamera
                                                 : objectToCamera;
  float scale = std::max(
      {glm::length(glm::vec3(m[0])), glm::length(glm::vec3(m[1])), glm::length(glm::vec3(m[2]))});
  return a.displacementBound * scale;
}

// The camera-space box of a moving primitive over the shutter: of both its ends.
geom::Bound sweptCameraBound(const Primitive& p) {
  geom::Bound out;
  auto add = [&](const geom::Surface& s, const glm::mat4& m) {
    geom::Bound b = s.bound();
    for (int k = 0; k < 8; ++k) {
      glm::vec4 c(k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y, k & 4 ? b.hi.z : b.lo.z, 1.f);
      out.add(glm::vec3(m * c));
    }
  };
  add(*p.surface, p.objectToCamera());
  add(*p.motion->closeSurface, p.motion->closeObjectToCamera);
  return out;
}

// How a trim curve meets grid g of a surface whose (u, v) spans knot range r: false
// when it removes the whole grid; else `trim` is set where it crosses the grid.
bool trimGrid(const geom::TrimCurves& curves, const float r[4], const geom::GridSpec& g,
              std::shared_ptr<const GridTrim>& trim) {
  auto knots = [&](glm::vec2 uv) {
    return glm::vec2(r[0] + (r[1] - r[0]) * uv.x, r[2] + (r[3] - r[2]) * uv.y);
  };
  glm::vec2 lo = knots({g.u0, g.v0}), hi = knots({g.u1, g.v1});
  std::vector<glm::vec4> segments = curves.segmentsIn(glm::min(lo, hi), glm::max(lo, hi));
  if (segments.empty()) return curves.keeps(knots({(g.u0 + g.u1) / 2, (g.v0 + g.v1) / 2}));
  auto t = std::make_shared<GridTrim>();
  glm::vec2 scale(1.f / (r[1] - r[0]), 1.f / (r[3] - r[2])), origin(r[0], r[2]);
  for (const glm::vec4& s : segments)
    t->segments.emplace_back((glm::vec2(s.x, s.y) - origin) * scale,
                             (glm::vec2(s.z, s.w) - origin) * scale);
  // A reference inside the grid, off its edges and off any simple fraction of it: an
  // outline along the patch's border passes through the grid's corners.
  t->reference = {g.u0 + 0.41421356f * (g.u1 - g.u0), g.v0 + 0.31830988f * (g.v1 - g.v0)};
  t->referenceKept = curves.keeps(knots(t->reference));
  trim = std::move(t);
  return true;
}

}  // namespace

void bindKernels(FramePlan& plan, KernelCache& kernels, std::vector<std::string>& messages) {
  for (auto& [key, jobs] : plan.groups) {
    const Shading& first = *jobs.front().shading;
    const slc::ShaderInterface& surf = *first.surface->shader;
    std::vector<const slc::ShaderInterface*> lightShaders;
    for (auto* l : first.lights) lightShaders.push_back(l->shader.get());
    KernelCache::Kernel* kern = nullptr;
    vk::ComputePipeline *displacePipe = nullptr, *atmosPipe = nullptr;
    bool uniform = plan.records->fitsUniform();
    try {
      kern = &kernels.get(surf, lightShaders, first.variant, uniform);
      if (first.displacement)
        displacePipe =
            kernels.get(*first.displacement->shader, {}, first.variant, uniform).pipeline.get();
      if (first.atmosphere)
        atmosPipe =
            kernels.get(*first.atmosphere->shader, {}, first.variant, uniform).pipeline.get();
    } catch (const std::exception& e) {
      // A combination slvk cannot build (a limitation it names): the rest renders.
      messages.push_back("'" + surf.name + "' with its lights is not rendered: " + e.what());
      continue;
    }
    for (Job& job : jobs) {
      Shading& j = *job.shading;  // shared by the jobs of a mesh: set again, the same
      j.pipeline = kern->pipeline.get();
      j.kernelId = kern->id;
      j.displacePipe = displacePipe;
      j.atmosPipe = atmosPipe;
    }
  }
}

std::vector<GridRef> splitPrimitives(const FramePlan& plan, const Scene& scene) {
  const Options& opt = scene.options;
  const geom::View& view = plan.camera.view;
  std::vector<GridRef> refs;
  size_t jobCount = 0;
  for (const auto& [key, group] : plan.groups) jobCount += group.size();
  refs.reserve(jobCount);  // (growing a million refs touched twice their memory, fresh)
  std::vector<geom::GridSpec> specs;
  for (const auto& [key, jobs] : plan.groups) {
    for (const Job& j : jobs) {
      if (!j.shading->pipeline) continue;
      const Attributes& a = *j.prim->attrs;
      const geom::Surface& s = *j.prim->surface;
      const bool moving = view.shutterLength > 0 && j.prim->moving();
      if (!moving &&
          geom::culled(s.bound(), j.prim->objectToCamera(), view, 2.f * opt.filterWidth[0]))
        continue;
      if (moving &&
          geom::culled(sweptCameraBound(*j.prim), glm::mat4(1.f), view, 2.f * opt.filterWidth[0]))
        continue;
      if (a.detailRangeSet && !detailVisible(a, view.toRaster, opt)) continue;
      specs.clear();
      int maxPoints = std::min(opt.gridSize, static_cast<int>(abi::kGridMaxPoints));
      const geom::ParticleSet* particles = geom::particlesOf(s);
      if (particles)
        particles->grids(maxPoints, specs);
      else
        geom::split(s, j.prim->objectToCamera(), view,
                    a.shadingRate * scene.options.shadingRateScale, maxPoints, specs);
      float reach = j.shading->displacement ? cameraDisplacement(a, j.prim->objectToCamera(),
                                                                 plan.camera.spaces.worldToCurrent)
                                            : 0.f;
      // A particle's disc reaches its radius (placed: the transform's largest scale) past
      // its centre, the point the bound is taken of.
      if (particles)
        reach += particles->maxRadius() *
                 std::max({glm::length(glm::vec3(j.prim->objectToCamera()[0])),
                           glm::length(glm::vec3(j.prim->objectToCamera()[1])),
                           glm::length(glm::vec3(j.prim->objectToCamera()[2]))});
      float knotRange[4];
      const geom::TrimCurves* trim = j.prim->trimCurves(knotRange);
      for (const auto& g : specs) {
        std::shared_ptr<const GridTrim> gridTrim;
        if (trim && !trimGrid(*trim, knotRange, g, gridTrim)) continue;
        geom::RasterBound b = geom::rasterBound(s, g, j.prim->objectToCamera(), view, reach);
        if (moving) {
          // Over the whole motion: the grid's points at the shutter's close too.
          geom::RasterBound c = geom::rasterBound(*j.prim->motion->closeSurface, g,
                                                  j.prim->motion->closeObjectToCamera, view, reach);
          for (int d = 0; d < 2; ++d) {
            b.lo[d] = std::min(b.lo[d], c.lo[d]);
            b.hi[d] = std::max(b.hi[d], c.hi[d]);
          }
          b.nearZ = std::min(b.nearZ, c.nearZ);
        }
        refs.push_back({&j, g, b, false, std::move(gridTrim)});
      }
    }
  }
  return refs;
}

}  // namespace slvk
