// The dice stage: a grid's points into the batch's varying planes, its record into the
// batch's grid records.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "geom/particles.h"
#include "render/grid_batch.h"

namespace slvk {

GridBatch::Slot::Slot(vk::Context& ctx, uint32_t gridCount, uint32_t points, uint32_t gridWords,
                      uint32_t planes)
    : gridCapacity(gridCount),
      pointCapacity(points),
      grids(ctx,
            (static_cast<VkDeviceSize>(gridCount) * gridWords + laneTableWords(gridCount, points)) *
                4),
      var(ctx, static_cast<VkDeviceSize>(planes) * points * 4),
      mpEntries(ctx, (static_cast<VkDeviceSize>(points) + 256) * 4),
      cull(ctx, static_cast<VkDeviceSize>(gridCount) * abi::kCullEntryWords * 4),
      trims(std::make_unique<vk::Buffer>(ctx, 64)),
      timer(ctx) {}

GridBatch::GridBatch(vk::Context& ctx, const FramePlan& plan, vk::Buffer& params,
                     vk::Buffer& objects, PrintBuffer& prints, const MapStore& maps, bool keepGrids,
                     SpareSlots* spares)
    : ctx_(ctx),
      params_(params),
      objects_(objects),
      prints_(prints),
      maps_(maps),
      gridWords_(gridRecordWords(plan.maxLights)),
      // Kept batches have room for a split's cuts past the frame's planes.
      planes_(static_cast<uint32_t>(plan.planes) + (keepGrids ? abi::kSplitCacheFloats : 0u)),
      shutterLength_(plan.camera.view.shutterLength),
      keep_(keepGrids),
      spares_(spares) {
  // Two slots of the largest batch take turns; kept batches get slots of their size.
  if (!keep_)
    for (auto& s : slots_) s = makeSlot(kGrids);
}

GridBatch::~GridBatch() {
  // Nothing on the device may use a slot that goes (a frame given up mid-batch).
  for (auto& s : slots_)
    if (s) ctx_.wait(s->inFlight);
  if (!spares_) return;
  // Spares up to a bound, the latest kept first (the next frame is most likely alike).
  constexpr size_t kMostSpareBytes = size_t(128) << 20;
  size_t held = slotBytes(*spares_);
  auto give = [&](std::unique_ptr<Slot>& s) {
    if (!s) return;
    size_t bytes = s->bytes();
    if (held + bytes > kMostSpareBytes) return;
    held += bytes;
    ctx_.wait(s->inFlight);
    s->ranges.clear();
    s->added.clear();
    s->order.clear();
    s->used = s->points = s->micropolygons = 0;
    s->tileIds.clear();
    s->holdsBatch = false;
    std::vector<uint32_t>().swap(s->undisplaced);
    s->displacedPlanes.clear();
    spares_->push_back(std::move(s));
  };
  for (auto& bucket : kept_)
    for (auto& s : bucket) give(s);
  for (auto& s : slots_) give(s);
}

size_t GridBatch::slotBytes(const SpareSlots& slots) {
  size_t bytes = 0;
  for (const auto& s : slots)
    if (s) bytes += s->bytes();
  return bytes;
}

size_t GridBatch::deviceBytes() const {
  size_t bytes = 0;
  for (const auto& bucket : kept_) bytes += slotBytes(bucket);
  for (const auto& s : slots_)
    if (s) bytes += s->bytes();
  return bytes;
}

std::unique_ptr<GridBatch::Slot> GridBatch::makeSlot(uint32_t grids) const {
  uint32_t points = std::min(kPoints, grids * abi::kGridMaxPoints);
  if (spares_) {
    // The smallest spare that holds the batch, of the frame's record and plane sizes.
    auto best = spares_->end();
    for (auto it = spares_->begin(); it != spares_->end(); ++it) {
      const Slot& s = **it;
      if (s.gridCapacity >= grids && s.pointCapacity >= points &&
          s.grids.size() == (static_cast<VkDeviceSize>(s.gridCapacity) * gridWords_ +
                             laneTableWords(s.gridCapacity, s.pointCapacity)) *
                                4 &&
          s.var.size() == static_cast<VkDeviceSize>(s.pointCapacity) * planes_ * 4 &&
          (best == spares_->end() || s.pointCapacity < (*best)->pointCapacity))
        best = it;
    }
    if (best != spares_->end()) {
      auto s = std::move(*best);
      spares_->erase(best);
      return s;
    }
  }
  return std::make_unique<Slot>(ctx_, grids, points, gridWords_, planes_);
}

void GridBatch::add(GridRef& ref, FrameStats& stats, Hider& hider) {
  if (!slots_[current_]) slots_[current_] = makeSlot(limit_);
  Slot& sl = slot();
  await(sl, stats);  // the slot's last batch may still be on the device
  auto t0 = std::chrono::steady_clock::now();
  const Shading& j = *ref.job->shading;
  const Primitive& prim = *ref.job->prim;
  Stage displace{j.displacePipe, j.displacementBase};
  Stage atmos{j.atmosPipe, j.atmosphereBase};
  abi::ShadePush push =
      shadePush(sl.pointCapacity, gridWords_, 0, 0, j.surfaceBase, j.lightBases, j.kernelId);
  // The run of the grid's kernels and every push constant after the grid range.
  auto sameRun = [&](const Range& r) {
    return r.pipeline == j.pipeline && !(r.displace != displace) && !(r.atmos != atmos) &&
           std::memcmp(&r.push.surfaceBase, &push.surfaceBase,
                       sizeof(abi::ShadePush) - offsetof(abi::ShadePush, surfaceBase)) == 0;
  };
  std::vector<Range>& ranges = sl.ranges;
  auto run = std::find_if(ranges.rbegin(), ranges.rend(), sameRun);
  Range& range = run != ranges.rend()
                     ? *run
                     : ranges.emplace_back(Range{j.pipeline, push, displace, atmos, {}});
  range.members.push_back(sl.used);
  if (keep_ && j.displacement) markDisplacedPlanes(sl, j);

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
  bool moving = shutterLength_ > 0 && prim.moving();
  da.timePlane = j.readsDPdtime;
  if (moving) {
    da.closeSurface = prim.motion->closeSurface.get();
    da.closeObjectToCamera = prim.motion->closeObjectToCamera;
    // dPdtime over the grid's own stretch of the shutter.
    da.shutterLength = shutterLength_ * (prim.motion->timeWindow[1] - prim.motion->timeWindow[0]);
  }
  const geom::GridSpec& g = ref.spec;
  uint32_t first = sl.points;
  geom::dice(*prim.surface, g, prim.objectToCamera(), da,
             geom::PlaneWriter{sl.var.as<float>(), sl.pointCapacity, first});
  Added& ad = sl.added.emplace_back();
  GridRecord& rec = ad.record;
  rec.firstPoint = first;
  rec.pointCount = static_cast<uint32_t>(g.nu * g.nv);
  rec.nu = static_cast<uint32_t>(g.nu);
  rec.nv = static_cast<uint32_t>(g.nv);
  rec.surfaceBase = j.surfaceBase;
  rec.objectBase = ref.job->objectBase;
  const bool particles = geom::particlesOf(*prim.surface) != nullptr;
  rec.flags = j.flags | (ref.shaded ? abi::kGridFlagQuiet : 0u) |
              (moving ? abi::kGridFlagMoving : 0u) | (particles ? abi::kGridFlagParticles : 0u);
  if (moving) rec.timeFrom = prim.motion->timeWindow[0], rec.timeTo = prim.motion->timeWindow[1];
  rec.solid = ref.job->solid;
  if (ref.trim) {
    rec.trim = static_cast<uint32_t>(sl.trimData.size()) + 1;
    const GridTrim& t = *ref.trim;
    sl.trimData.insert(sl.trimData.end(),
                       {static_cast<float>(t.segments.size()), t.referenceKept ? 1.f : 0.f,
                        t.reference.x, t.reference.y});
    for (const glm::vec4& seg : t.segments)
      sl.trimData.insert(sl.trimData.end(), {seg.x, seg.y, seg.z, seg.w});
  }
  rec.lightBases = &j.lightBases;
  ad.ref = &ref;
  // (A particle is one disc: the hider's entries are its points.)
  ad.micropolygons = particles
                         ? rec.pointCount
                         : static_cast<uint32_t>(std::max(g.nu - 1, 0) * std::max(g.nv - 1, 0));
  // A grid the cull pass cannot place (no tile in the region) is never culled: depth 0
  // is behind no tile.
  if (sl.used == 0) sl.tileIds.clear();
  bool placed = hider.tileSpan(ref.bound, ad.cull[0], ad.cull[1]);
  if (placed)
    hider.reachTiles(ad.cull[0], ad.cull[1], batchTag_, sl.tileIds);
  else
    ad.cull[0] = ad.cull[1] = 0;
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
  uint32_t lanes = s.gridCapacity * gridWords_;  // the lane table follows the records
  s.order.clear();
  for (Range& r : s.ranges) {
    uint32_t workgroups = packLanes(s, r, next, lanes);
    r.push.firstGrid = lanes;
    r.push.gridCount = workgroups;
    lanes += workgroups * abi::kGridMaxPoints;
    for (uint32_t m : r.members) {
      const Added& ad = s.added[m];
      writeGridRecord(grids + static_cast<size_t>(next) * gridWords_, ad.record);
      std::memcpy(cull + static_cast<size_t>(next) * abi::kCullEntryWords, ad.cull,
                  sizeof(ad.cull));
      const GridRecord& g = ad.record;
      const uint32_t grid = next << abi::kMicropolygonGridShift;
      if (g.flags & abi::kGridFlagParticles)
        for (uint32_t i = 0; i < g.pointCount; ++i)
          mps[micropolygons++] = (g.firstPoint + i) | grid;
      else
        for (uint32_t j = 0; j + 1 < g.nv; ++j)
          for (uint32_t i = 0; i + 1 < g.nu; ++i)
            mps[micropolygons++] = (g.firstPoint + j * g.nu + i) | grid;
      s.order.push_back(m);
      ++next;
    }
  }
  while (micropolygons % 256) mps[micropolygons++] = ~0u;
  Hider::listTiles(ctx_, s.tileIds, s.tileList);
  if (!s.trimData.empty()) {
    size_t bytes = s.trimData.size() * 4;
    if (s.trims->size() < bytes)
      s.trims = std::make_unique<vk::Buffer>(ctx_, std::max<size_t>(bytes, 2 * s.trims->size()));
    std::memcpy(s.trims->as<float>(), s.trimData.data(), bytes);
    s.trimData.clear();
  }
}

uint32_t GridBatch::packLanes(Slot& s, const Range& r, uint32_t first, uint32_t lanes) {
  constexpr uint32_t kLanes = abi::kGridMaxPoints;
  // Largest first, each into the workgroup it leaves the least room in (withRoom[f]: the
  // workgroups with f lanes free).
  // The order is a counting sort on the sizes, which are at most kLanes (ties in member
  // order, as a stable sort leaves them; a mesh's thousands of tiny grids a batch made
  // that sort 6% of the host's time).
  auto points = [&](uint32_t i) { return s.added[r.members[i]].record.pointCount; };
  thread_local std::vector<uint32_t> order, start;
  order.resize(r.members.size());
  start.assign(kLanes + 2, 0);
  auto key = [&](uint32_t i) { return kLanes - std::min(points(i), kLanes); };  // largest first
  for (uint32_t i = 0; i < order.size(); ++i) ++start[key(i) + 1];
  for (uint32_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
  for (uint32_t i = 0; i < order.size(); ++i) order[start[key(i)]++] = i;
  struct Group {
    uint32_t used = 0, lastGrid = 0, lastStart = 0;
  };
  thread_local std::vector<Group> groups;
  thread_local std::vector<std::vector<uint32_t>> withRoom(kLanes + 1);
  groups.clear();
  for (auto& w : withRoom) w.clear();
  uint32_t* table = s.grids.as<uint32_t>() + lanes;
  for (uint32_t i : order) {
    uint32_t n = std::clamp(points(i), 1u, kLanes);
    uint32_t room = n;
    while (room <= kLanes && withRoom[room].empty()) ++room;
    uint32_t w;
    if (room > kLanes) {
      w = static_cast<uint32_t>(groups.size());
      groups.emplace_back();
    } else {
      w = withRoom[room].back();
      withRoom[room].pop_back();
    }
    Group& gr = groups[w];
    uint32_t grid = first + i;  // records are laid out in member order
    for (uint32_t lp = 0; lp < n; ++lp) table[w * kLanes + gr.used + lp] = grid | lp << 16;
    gr.lastGrid = grid, gr.lastStart = gr.used;
    gr.used += n;
    withRoom[kLanes - gr.used].push_back(w);
  }
  for (uint32_t w = 0; w < groups.size(); ++w) {
    const Group& gr = groups[w];
    uint32_t* lane = table + w * kLanes;
    // The lanes after the last grid carry it, past its points (spare lanes).
    for (uint32_t l = gr.used; l < kLanes; ++l) lane[l] = gr.lastGrid | (l - gr.lastStart) << 16;
  }
  return static_cast<uint32_t>(groups.size());
}

void GridBatch::account(Slot& s, FrameStats& stats) {
  const uint32_t* grids = s.grids.as<uint32_t>();
  FrameStats::KindCounts byKind(stats);
  for (size_t i = 0; i < s.order.size(); ++i) {
    const Added& ad = s.added[s.order[i]];
    GridRef& ref = *ad.ref;
    uint32_t flags = grids[i * gridWords_ + abi::kGridFlags];
    if (flags & abi::kGridFlagLoopStopped) {
      const Shading& j = *ref.job->shading;
      for (const Instance* inst : {j.surface, j.displacement, j.atmosphere})
        if (inst && !inst->shader->loopSites.empty()) loopsStopped_.insert(inst->shader.get());
      for (const Instance* l : j.lights)
        if (!l->shader->loopSites.empty()) loopsStopped_.insert(l->shader.get());
    }
    if (flags & abi::kGridFlagCulled) {
      ++stats.gridsCulledOnDevice;
      stats.micropolygonsCulled += ad.micropolygons;
    } else if (ref.shaded) {
      ++stats.gridsReshaded;
    } else {
      ref.shaded = true;
      ++stats.grids;
      stats.points += ad.record.pointCount;
      stats.micropolygons += ad.micropolygons;
      FrameStats::Kind& kind = byKind[ref.job->prim->kind];
      ++kind.grids;
      kind.micropolygons += ad.micropolygons;
    }
  }
  s.order.clear();
  s.added.clear();
}

}  // namespace slvk
