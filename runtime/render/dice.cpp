// The dice stage: a grid's points into the batch's varying planes, its record into the
// batch's grid records.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "render/grid_batch.h"

namespace slvk {

GridBatch::GridBatch(vk::Context& ctx, const FramePlan& plan, vk::Buffer& params,
                     PrintBuffer& prints, vk::DeviceTimer& timer)
    : ctx_(ctx),
      params_(params),
      prints_(prints),
      timer_(timer),
      gridWords_(gridRecordWords(plan.maxLights)),
      stride_(kGrids * abi::kGridMaxPoints),
      grids_(ctx, static_cast<VkDeviceSize>(kGrids) * gridWords_ * 4),
      var_(ctx, static_cast<VkDeviceSize>(plan.planes) * stride_ * 4),
      mpStart_(ctx, (kGrids + 1) * 4) {}

void GridBatch::add(GridRef& ref, FrameStats& stats) {
  auto t0 = std::chrono::steady_clock::now();
  const Job& j = *ref.job;
  Stage displace{j.displacePipe, j.displacementBase};
  Stage atmos{j.atmosPipe, j.atmosphereBase};
  abi::ShadePush push = shadePush(stride_, gridWords_, used_, 0, j.surfaceBase, j.objectBase,
                                  j.lightBases, j.kernelId);
  // A new run unless the grid shares the last one's kernels and every push constant
  // after the grid range.
  if (ranges_.empty() || ranges_.back().pipeline != j.pipeline ||
      ranges_.back().displace != displace || ranges_.back().atmos != atmos ||
      std::memcmp(&ranges_.back().push.surfaceBase, &push.surfaceBase,
                  sizeof(abi::ShadePush) - offsetof(abi::ShadePush, surfaceBase)) != 0)
    ranges_.push_back({j.pipeline, push, displace, atmos});
  ++ranges_.back().push.gridCount;

  const Attributes& a = *j.prim->attrs;
  geom::DiceAttributes da;
  da.Cs = a.color;
  if (a.textureCoordinatesSet) da.textureCoordinates = a.textureCoordinates;
  da.Os = a.opacity;
  da.flipNormals = a.flipOrientation;
  // The kernels read uniform Cs and Os from the object record, and Ng from N, unless
  // the primitive's variables say otherwise.
  da.colorPlanes = !j.variant.uniformColors;
  da.ngPlane = !j.variant.ngIsN;
  da.vars = j.prim->vars.get();
  da.userPlanes = &j.userPlanes;
  da.zeroPlanes = &j.zeroPlanes;
  const geom::GridSpec& g = ref.spec;
  uint32_t slot = used_ * abi::kGridMaxPoints;
  geom::dice(*j.prim->surface, g, j.prim->objectToCamera, da,
             geom::PlaneWriter{var_.as<float>(), stride_, slot});
  GridRecord rec;
  rec.firstPoint = slot;
  rec.pointCount = static_cast<uint32_t>(g.nu * g.nv);
  rec.nu = static_cast<uint32_t>(g.nu);
  rec.nv = static_cast<uint32_t>(g.nv);
  rec.surfaceBase = j.surfaceBase;
  rec.objectBase = j.objectBase;
  rec.flags = j.flags | (ref.shaded ? abi::kGridFlagQuiet : 0u);
  rec.lightBases = &j.lightBases;
  writeGridRecord(grids_.as<uint32_t>() + static_cast<size_t>(used_) * gridWords_, rec);
  mpStart_.as<uint32_t>()[used_] = micropolygons_;
  micropolygons_ += static_cast<uint32_t>(std::max(g.nu - 1, 0) * std::max(g.nv - 1, 0));
  ++used_;
  if (ref.shaded) {
    ++stats.gridsReshaded;
  } else {
    ref.shaded = true;
    ++stats.grids;
    stats.points += g.nu * g.nv;
    stats.micropolygons += (g.nu - 1) * (g.nv - 1);
  }
  stats.diceSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace slvk
