#pragma once
// A batch of grids on the device, the unit of the dice, shade and hide stages. Grids
// are diced into the batch's planes (dice.cpp) behind the run of grids they can share
// a dispatch with; a flush (shade.cpp) runs every run's displacement, then surface
// (its lights compiled in), then atmosphere kernels, and records the hider's passes
// over the shaded batch, all in one submit. Two batches take turns: one is diced on
// the host while the other runs on the device. A batch that keeps its grids (for the
// previewer) holds every batch's buffers after it ran, bucket by bucket, so that the
// frame can be shaded, hidden and filtered again over them (replayBucket).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "render/frame_stats.h"
#include "render/hider.h"
#include "render/kernel_cache.h"
#include "render/split.h"
#include "shade/param_records.h"
#include "shade/print_buffer.h"
#include "texture/map_store.h"
#include "vk/device_timer.h"

namespace slvk {

class GridBatch {
  struct Slot;  // one batch's device buffers, and its submission while it runs

 public:
  // A batch holds up to kGrids grids and kPoints points, packed one after another:
  // small grids (a primitive of a few pixels is a grid of a few points) share a batch
  // by the thousand, since each batch costs submits, barriers and waits. 128 grids of
  // points: the two slots' planes took 25 MB more at 512 (a quarter of the bench
  // scenes' peak) and the frames no less time; at 64 the frames took 3-5% longer.
  static constexpr uint32_t kGrids = 4096;
  static constexpr uint32_t kPoints = 128 * abi::kGridMaxPoints;
  static_assert(kPoints <= (1u << abi::kMicropolygonGridShift) &&
                    kGrids <= (1u << (32 - abi::kMicropolygonGridShift)),
                "hide.comp's micropolygon entries: first point | grid << 17");
  // A bucket's first batch: small, so that the depths of the nearest grids (they come
  // first) are there to cull behind before most of the bucket is diced. Each batch
  // after it holds twice as many, up to kGrids.
  static constexpr uint32_t kFirstGrids = 32;

  // Slots of batches no longer kept, for later batches to reuse: their memory is
  // touched already (fresh memory is slow, see buckets.cpp).
  using SpareSlots = std::vector<std::unique_ptr<Slot>>;
  // `params` and `objects`: the frame's record and object buffers (ParamRecords).
  GridBatch(vk::Context& ctx, const FramePlan& plan, vk::Buffer& params, vk::Buffer& objects,
            PrintBuffer& prints, const MapStore& maps, bool keepGrids = false,
            SpareSlots* spares = nullptr);
  // Every slot goes to the spares (when given).
  ~GridBatch();
  bool full() const {
    const Slot* s = slots_[current_].get();
    return s && (s->used == limit_ || s->points + abi::kGridMaxPoints > s->pointCapacity ||
                 s->ranges.size() == kMaxRanges);
  }
  // A new bucket (or the same again: then the grids kept are not of one bucket each,
  // and cannot be replayed): batches start small.
  void beginBucket() {
    limit_ = kFirstGrids;
    if (keep_) kept_.emplace_back();
  }
  // Dices the grid into the next place of the batch (dice.cpp), and marks the hider's
  // coverage tiles its bound reaches.
  void add(GridRef& ref, FrameStats& stats, Hider& hider);
  // Records the batch's shading and the hider's passes over it and submits them
  // (shade.cpp). It does not wait: the next batch is diced into the other of two
  // slots while this one runs, unless printf output must come out in order.
  // Returns printf output of the batches that completed.
  std::string flush(Hider& hider, const KernelCache& kernels, slc::StringTable& strings,
                    FrameStats& stats);
  // Waits for the batches in flight (before the hider's results are read).
  std::string drain(const KernelCache& kernels, slc::StringTable& strings);
  // With keepGrids: the batches of the bucket begun `bucket`-th, shaded again with the
  // instance records as the parameter buffer holds them now, then hidden, in the order
  // they first ran. With `redisplace`, the planes of batches that displace start again
  // as diced (Slot::undisplaced) and displacement runs first; else its results are in
  // the planes. The cull pass does not run (the grids it culled are marked in their
  // records).
  std::string replayBucket(size_t bucket, Hider& hider, const KernelCache& kernels,
                           slc::StringTable& strings, FrameStats& stats, bool redisplace);
  // With keepGrids: every bucket's batches shaded again as replayBucket shades them,
  // not hidden (a recoloured edit, render/recolour_map.h), but for the grids `needed`
  // says no to (batch: bucket by bucket, in order; the grid's first point and count);
  // waits for them.
  // `swap`, when given, runs other surface kernels in place of those the batches ran
  // (the split of an edited parameter: the same kernel recording or replaying its cuts).
  using GridFilter = std::function<bool(size_t batch, uint32_t firstPoint, uint32_t points)>;
  using PipelineSwap = std::map<const vk::ComputePipeline*, vk::ComputePipeline*>;
  std::string reshadeKept(const KernelCache& kernels, slc::StringTable& strings, FrameStats& stats,
                          const GridFilter& needed, const PipelineSwap* swap = nullptr);
  // The first varying plane a kept batch has for a split's cuts (abi::kSplitCacheFloats
  // of them, past the frame's own).
  uint32_t splitPlane() const { return planes_ - (keep_ ? abi::kSplitCacheFloats : 0u); }
  // A kept batch's planes as the host reads them: the hider's tag of its hit records, and
  // its varying planes, `stride` floats apart.
  struct KeptPlanes {
    uint32_t tag;
    const float* var;
    uint32_t stride;
  };
  std::vector<KeptPlanes> keptPlanes(size_t bucket) const;
  size_t keptBuckets() const { return kept_.size(); }
  // Shaders of grids where a loop ran out of its iteration budget (the guard's mark).
  const std::set<const slc::ShaderInterface*>& loopsStopped() const { return loopsStopped_; }
  // Device memory of the slots, kept and current (and of a list of spares).
  size_t deviceBytes() const;
  static size_t slotBytes(const SpareSlots& slots);

 private:
  // A shader run over a range's grids with an instance record of its own.
  struct Stage {
    vk::ComputePipeline* pipeline = nullptr;
    uint32_t base = 0;
    bool operator!=(const Stage& o) const { return pipeline != o.pipeline || base != o.base; }
  };
  // A run of grids shaded by one dispatch: same kernels and same instances. Grids join
  // their run in any order (they come front to back); flush() lays the records out
  // run by run.
  // Its grids share workgroups of kGridMaxPoints lanes, packed by layOut into the
  // range's part of the slot's lane table (prelude.glsl's SLVK_GRID_PACKED): then the
  // push constants' firstGrid is where that part starts, and gridCount its workgroups.
  struct Range {
    vk::ComputePipeline* pipeline;  // the surface kernel
    abi::ShadePush push;
    Stage displace, atmos;
    std::vector<uint32_t> members;  // the slot's grids (Slot::added), in order
  };
  // Ranges in one batch, at most: each has a dispatch, and a workgroup of lanes its
  // packing may leave part empty (the lane table's room, laneTableWords).
  static constexpr size_t kMaxRanges = 256;
  // Lane table words of a slot: best-fit decreasing packing leaves at most one
  // workgroup of a range less than half full, so a range of n points takes at most
  // 2n + 256 lanes.
  static uint32_t laneTableWords(uint32_t grids, uint32_t points) {
    return 2 * points +
           abi::kGridMaxPoints * static_cast<uint32_t>(std::min<size_t>(grids, kMaxRanges));
  }
  // A grid diced into a slot: its record, and what counts it once the batch ran.
  struct Added {
    GridRecord record;
    GridRef* ref;
    uint32_t cull[abi::kCullEntryWords];  // tiles and depth for the cull pass
    uint32_t micropolygons;
  };
  struct Slot {
    // Room for `grids` grids and `points` points (the planes' stride).
    Slot(vk::Context& ctx, uint32_t grids, uint32_t points, uint32_t gridWords, uint32_t planes);
    uint32_t gridCapacity, pointCapacity;
    size_t bytes() const {
      return grids.size() + var.size() + mpEntries.size() + cull.size() + trims->size() +
             (tileList ? tileList->size() : 0) + undisplaced.size() * 4;
    }
    vk::Buffer grids, var;
    // A kept batch that displaces: the planes its displacement shaders write (a flag
    // per plane), and those planes' points as diced, before displacement ran, one after
    // another (a displacement edit replays from them).
    std::vector<uint8_t> displacedPlanes;
    std::vector<uint32_t> undisplaced;
    // The hider's micropolygons (hide.comp): first point | grid << 17, to whole
    // workgroups of 256 with ~0u.
    vk::Buffer mpEntries;
    vk::Buffer cull;  // abi::kCullEntryWords per grid
    // The trim records of its trimmed grids (abi::kTrimHeaderFloats): gathered while
    // dicing, then copied into `trims` (which grows as needed) for the hider.
    std::vector<float> trimData;
    std::unique_ptr<vk::Buffer> trims;
    // The coverage tiles its grids' bounds reach (Hider::reachTiles), and as the list
    // tile_depth.comp runs over (written by layOut).
    std::vector<uint32_t> tileIds;
    std::unique_ptr<vk::Buffer> tileList;
    std::vector<Range> ranges;
    std::vector<Added> added;     // in the order diced (their points in that order)
    std::vector<uint32_t> order;  // `added` in record order, while in flight
    uint32_t used = 0, points = 0, micropolygons = 0;
    vk::Context::Submission inFlight;
    vk::DeviceTimer timer;
    FrameStats* stats = nullptr;  // where its device times go
    // What a kept batch ran (with keepGrids): its micropolygons and the hider's
    // tag; `ranges` stay too. It belongs to the bucket begun last (drain() keeps both
    // slots before the next begins).
    bool holdsBatch = false;
    uint32_t keptMicropolygons = 0, keptGrids = 0, tag = 0;
  };
  Slot& slot() { return *slots_[current_]; }
  void dispatchStage(VkCommandBuffer cmd, Slot& s, Stage Range::*stage);
  // With keepGrids: marks the planes the grid's displacement writes, and saves or
  // restores them (the points diced) around displacement.
  void markDisplacedPlanes(Slot& s, const Shading& j) const;
  void keepUndisplaced(Slot& s, bool restore) const;
  // Every run's surface kernel (lights compiled in), then atmospheres (Ci, Oi before the
  // hider), then the hider's passes over the batch's grids, each timed.
  void recordShadeAndHide(VkCommandBuffer cmd, Slot& s, Hider& hider, uint32_t micropolygons,
                          uint32_t tag, FrameStats& stats);
  void recordShade(VkCommandBuffer cmd, Slot& s, FrameStats& stats);
  // Whether each batch completes before the next is recorded (printf, pooled sets).
  bool oneAtATime(const KernelCache& kernels) const;
  // Writes the records run by run (and the hider's micropolygon starts and the cull
  // entries in the same order), and packs each run's grids into the lane table.
  void layOut(Slot& s);
  // Packs the range's grids (records from `first` on, in member order) into workgroups,
  // best fit, largest first, writing their lanes at `lanes` of the slot's grid buffer;
  // returns the workgroups.
  uint32_t packLanes(Slot& s, const Range& r, uint32_t first, uint32_t lanes);
  // Counts what the batch shaded and culled, once it has run.
  void account(Slot& s, FrameStats& stats);
  std::vector<const vk::Buffer*> buffers(const Slot& s) const;  // a shading dispatch's
  // Waits for the slot's submission and collects its device times.
  void await(Slot& s, FrameStats& stats);
  // await(), then frees what the batch held; returns its printf output.
  std::string complete(Slot& s, const KernelCache& kernels, slc::StringTable& strings);
  // A slot for a batch of up to `grids` grids (a spare one when it fits).
  std::unique_ptr<Slot> makeSlot(uint32_t grids) const;
  // With keepGrids: slot i, once complete, goes to its bucket's kept batches, and the
  // next batch there gets a fresh slot of its size (add()).
  std::string keepSlot(int i, const KernelCache& kernels, slc::StringTable& strings);

  vk::Context& ctx_;
  vk::Buffer& params_;
  vk::Buffer& objects_;
  PrintBuffer& prints_;
  const MapStore& maps_;
  uint32_t gridWords_, planes_;
  const PipelineSwap* swap_ = nullptr;  // reshadeKept's, while it records
  float shutterLength_;                 // motion blur: the grids of moving primitives carry dPdtime
  std::unique_ptr<Slot> slots_[2];
  bool keep_;
  std::vector<std::vector<std::unique_ptr<Slot>>> kept_;  // per bucket begun
  SpareSlots* spares_;
  std::set<const slc::ShaderInterface*> loopsStopped_;
  int current_ = 0;
  uint32_t batchTag_ = 0;
  uint32_t limit_ = kFirstGrids;  // grids in the batch being diced
};

}  // namespace slvk
