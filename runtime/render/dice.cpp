// The dice stage: a grid's points into the batch's varying planes, its record into the
// batch's grid records.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "render/grid_batch.h"

namespace slvk {

GridBatch::Slot::Slot(vk::Context& ctx, VkDeviceSize gridBytes, VkDeviceSize varBytes)
    : grids(ctx, gridBytes),
      var(ctx, varBytes),
      mpEntries(ctx, (kPoints + 256) * 4),
      cull(ctx, kGrids * abi::kCullEntryWords * 4),
      timer(ctx) {}

GridBatch::GridBatch(vk::Context& ctx, const FramePlan& plan, vk::Buffer& params,
                     PrintBuffer& prints, const MapStore& maps, bool keepGrids, SpareSlots* spares)
    : ctx_(ctx),
      params_(params),
      prints_(prints),
      maps_(maps),
      gridWords_(gridRecordWords(plan.maxLights)),
      stride_(kPoints),
      varBytes_(static_cast<VkDeviceSize>(plan.planes) * kPoints * 4),
      keep_(keepGrids),
      spares_(spares) {
  for (auto& s : slots_) s = makeSlot();
}

GridBatch::~GridBatch() {
  if (!spares_) return;
  // At most a frame's worth of spares (the first batches of a bucket are small).
  constexpr size_t kMostSpares = 16;
  auto give = [&](std::unique_ptr<Slot>& s) {
    if (!s || spares_->size() >= kMostSpares) return;
    ctx_.wait(s->inFlight);
    s->ranges.clear();
    s->added.clear();
    s->order.clear();
    s->used = s->points = s->micropolygons = 0;
    s->holdsBatch = false;
    spares_->push_back(std::move(s));
  };
  for (auto& bucket : kept_)
    for (auto& s : bucket) give(s);
  for (auto& s : slots_) give(s);
}

std::unique_ptr<GridBatch::Slot> GridBatch::makeSlot() const {
  VkDeviceSize gridBytes = static_cast<VkDeviceSize>(kGrids) * gridWords_ * 4;
  if (spares_)
    for (auto it = spares_->begin(); it != spares_->end(); ++it)
      if ((*it)->grids.size() == gridBytes && (*it)->var.size() == varBytes_) {
        auto s = std::move(*it);
        spares_->erase(it);
        return s;
      }
  return std::make_unique<Slot>(ctx_, gridBytes, varBytes_);
}

void GridBatch::add(GridRef& ref, FrameStats& stats, const Hider& hider) {
  Slot& sl = slot();
  await(sl, stats);  // the slot's last batch may still be on the device
  auto t0 = std::chrono::steady_clock::now();
  const Shading& j = *ref.job->shading;
  const Primitive& prim = *ref.job->prim;
  Stage displace{j.displacePipe, j.displacementBase};
  Stage atmos{j.atmosPipe, j.atmosphereBase};
  abi::ShadePush push =
      shadePush(stride_, gridWords_, 0, 0, j.surfaceBase, j.lightBases, j.kernelId);
  // The run of the grid's kernels and every push constant after the grid range.
  auto sameRun = [&](const Range& r) {
    return r.pipeline == j.pipeline && !(r.displace != displace) && !(r.atmos != atmos) &&
           std::memcmp(&r.push.surfaceBase, &push.surfaceBase,
                       sizeof(abi::ShadePush) - offsetof(abi::ShadePush, surfaceBase)) == 0;
  };
  std::vector<Range>& ranges = sl.ranges;
  auto run = std::find_if(ranges.rbegin(), ranges.rend(), sameRun);
  Range& range =
      run != ranges.rend()
          ? *run
          : ranges.emplace_back(Range{j.pipeline, push, displace, atmos, j.kernel, 0, {}});
  range.members.push_back(sl.used);
  range.maxPoints = std::max(range.maxPoints, ref.spec.nu * ref.spec.nv);

  const Attributes& a = *prim.attrs;
  geom::DiceAttributes da;
  da.Cs = a.color;
  if (a.textureCoordinatesSet) da.textureCoordinates = a.textureCoordinates;
  da.Os = a.opacity;
  da.flipNormals = a.flipOrientation;
  // The kernels read uniform Cs and Os from the object record, and Ng from N, unless
  // the primitive's variables say otherwise.
  da.colorPlanes = !j.variant.uniformColors;
  da.ngPlane = !j.variant.ngIsN;
  da.vars = prim.vars.get();
  da.userPlanes = &j.userPlanes;
  da.zeroPlanes = &j.zeroPlanes;
  const geom::GridSpec& g = ref.spec;
  uint32_t first = sl.points;
  geom::dice(*prim.surface, g, prim.objectToCamera, da,
             geom::PlaneWriter{sl.var.as<float>(), stride_, first});
  Added& ad = sl.added.emplace_back();
  GridRecord& rec = ad.record;
  rec.firstPoint = first;
  rec.pointCount = static_cast<uint32_t>(g.nu * g.nv);
  rec.nu = static_cast<uint32_t>(g.nu);
  rec.nv = static_cast<uint32_t>(g.nv);
  rec.surfaceBase = j.surfaceBase;
  rec.objectBase = ref.job->objectBase;
  rec.flags = j.flags | (ref.shaded ? abi::kGridFlagQuiet : 0u);
  rec.lightBases = &j.lightBases;
  ad.ref = &ref;
  ad.micropolygons = static_cast<uint32_t>(std::max(g.nu - 1, 0) * std::max(g.nv - 1, 0));
  // A grid the cull pass cannot place (no tile in the region) is never culled: depth 0
  // is behind no tile.
  bool placed = hider.tileSpan(ref.bound, ad.cull[0], ad.cull[1]);
  if (!placed) ad.cull[0] = ad.cull[1] = 0;
  ad.cull[2] = placed ? Hider::cullDepth(ref.bound.nearZ) : 0u;
  sl.micropolygons += ad.micropolygons;
  sl.points += rec.pointCount;
  ++sl.used;
  stats.diceSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void GridBatch::layOut(Slot& s) {
  uint32_t* grids = s.grids.as<uint32_t>();
  uint32_t* mps = s.mpEntries.as<uint32_t>();
  uint32_t* cull = s.cull.as<uint32_t>();
  uint32_t next = 0, micropolygons = 0;
  s.order.clear();
  for (Range& r : s.ranges) {
    r.push.firstGrid = next;
    r.push.gridCount = static_cast<uint32_t>(r.members.size());
    for (uint32_t m : r.members) {
      const Added& ad = s.added[m];
      writeGridRecord(grids + static_cast<size_t>(next) * gridWords_, ad.record);
      std::memcpy(cull + static_cast<size_t>(next) * abi::kCullEntryWords, ad.cull,
                  sizeof(ad.cull));
      const GridRecord& g = ad.record;
      const uint32_t grid = next << abi::kMicropolygonGridShift;
      for (uint32_t j = 0; j + 1 < g.nv; ++j)
        for (uint32_t i = 0; i + 1 < g.nu; ++i)
          mps[micropolygons++] = (g.firstPoint + j * g.nu + i) | grid;
      s.order.push_back(m);
      ++next;
    }
  }
  while (micropolygons % 256) mps[micropolygons++] = ~0u;
}

void GridBatch::account(Slot& s, FrameStats& stats) {
  const uint32_t* grids = s.grids.as<uint32_t>();
  for (size_t i = 0; i < s.order.size(); ++i) {
    const Added& ad = s.added[s.order[i]];
    GridRef& ref = *ad.ref;
    if (grids[i * gridWords_ + abi::kGridFlags] & abi::kGridFlagCulled) {
      ++stats.gridsCulledOnDevice;
      stats.micropolygonsCulled += ad.micropolygons;
    } else if (ref.shaded) {
      ++stats.gridsReshaded;
    } else {
      ref.shaded = true;
      ++stats.grids;
      stats.points += ad.record.pointCount;
      stats.micropolygons += ad.micropolygons;
    }
  }
  s.order.clear();
  s.added.clear();
}

}  // namespace slvk
