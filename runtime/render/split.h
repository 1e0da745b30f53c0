#pragma once
// The split and bound stage: each job gets its kernels, then every visible primitive
// is split into grids by the shading rate, each with its exact raster bound, so that a
// bucket dices and shades only the grids that reach into it (and none off screen).
#include <string>
#include <vector>

#include "render/frame_plan.h"
#include "render/kernel_cache.h"

namespace slvk {

struct GridRef {
  const Job* job;
  geom::GridSpec spec;
  geom::RasterBound bound;
  bool shaded = false;  // printf speaks only the first time a grid is shaded
};

// Builds (or finds) the kernels of every job; a combination that cannot be built is
// named in `messages` and its jobs are left without a pipeline (the rest renders).
void bindKernels(FramePlan& plan, KernelCache& kernels, std::vector<std::string>& messages);

// The grids of the jobs that have kernels, culled and split.
std::vector<GridRef> splitPrimitives(const FramePlan& plan, const Scene& scene);

}  // namespace slvk
