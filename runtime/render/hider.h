#pragma once
// The hider of a frame (and of the next, when its buffers fit), bucket by bucket: a
// bucket's tile of pixels is filtered from the samples of its region (the tile with a
// margin of the filter's half width). Per sample it keeps the nearest opaque hit
// (64-bit atomicMin on depth and hit id, then the winner writes its float colour and
// output variables) and a list of transparent fragments, which the resolve pass sorts
// and composites front to back.
//
// Device memory is bounded by the largest region: per sample 8 bytes of key, 4 of list
// head, 16 of rgba in full float (or packed into the key) and 4 per output variable
// channel, plus the fragment pool, which starts empty (and the heads absent) unless the
// scene's Opacity is below one, and grows when a bucket overflows it (the bucket is
// then redone).
#include <future>
#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "core/filters.h"
#include "geom/dicer.h"
#include "render/filter_kernel.h"
#include "render/frame_stats.h"
#include "vk/context.h"
#include "vk/device_timer.h"

namespace slvk {

struct PixelRect {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  bool overlaps(float lx, float ly, float hx, float hy) const {
    return hx >= static_cast<float>(x0) && hy >= static_cast<float>(y0) &&
           lx < static_cast<float>(x0 + w) && ly < static_cast<float>(y0 + h);
  }
};

struct HiderSettings {
  glm::mat4 toRaster{1.f};
  float near = 1e-4f, far = 1e30f;
  int samplesX = 2, samplesY = 2;
  uint32_t filterType = 3;  // the index of core/filters.h
  float filterWidth[2] = {2, 2};
  std::vector<int> aovPlanes;  // varying planes sampled as output variables
  // Full-float colour per sample (a second pass per batch); else the colour is packed
  // into the sample key as RGB9E5, enough for 8-bit output. Output variables need it.
  bool fullFloat = true;
  // Some primitive's Opacity is below one: start with a pool of a fragment per four
  // samples, rather than growing it (and redoing a bucket) at the first overflow.
  bool expectTransparency = false;
  // Depth of field: the lens radius in camera units (0: a pinhole) and 1 / focal distance.
  float lensRadius = 0, invFocus = 0;
  // Motion blur: the shutter's length (close - open) when some primitive moves, else 0
  // (every sample at the opening).
  float shutterLength = 0;
  // Some NuPatch is trimmed: its grids' hits test the trim (the general kernel).
  bool trimmed = false;
  // Some Points are particles (geom::ParticleSet): the kernels draw discs.
  bool particles = false;
  // The frame's solids (FramePlan::solidPrograms): their surfaces are fragments, which the
  // resolve pass keeps where they bound the solids' results (the general kernel).
  std::vector<uint32_t> solids;
  uint32_t seed = 0x5eed;
  // Occlusion culling: grids behind the farthest opaque sample of every coverage tile
  // they reach are not shaded or hidden (Option "hider" "occlusion").
  bool occlusion = true;
};

// Whether the settings that the primitives decide (trims, particles, solids, expected
// transparency, motion) are the same: a bucket can go on with either.
inline bool sameHiderKernels(const HiderSettings& a, const HiderSettings& b) {
  return a.trimmed == b.trimmed && a.particles == b.particles && a.solids == b.solids &&
         a.expectTransparency == b.expectTransparency && a.shutterLength == b.shutterLength;
}

// The hider's kernels, built once and shared by the frames of a renderer.
struct HiderKernels {
  std::unique_ptr<vk::ComputePipeline> cull, tileDepth;
  // The resolve kernel, built when a bucket first has transparent fragments (on the
  // renderer's thread).
  vk::ComputePipeline& resolveKernel(vk::Context& ctx);
  // The hider kernels (hide.comp), each built when first used, from any thread: the
  // depth pass of opaque micropolygons into packed samples, the general one (fragments,
  // the write pass of full-float samples), the general one with a lens point per sample
  // (depth of field), and that with a time per sample too (motion blur).
  enum class Hide { Opaque, General, Sampled, Moving };
  // `features`: kTrims, the trim test in every hit (SLVK_HIDE_TRIM), for frames with
  // trim curves; kParticles, the discs of particles (SLVK_HIDE_PARTICLES). The kernels of
  // other frames do not carry that code (each slowed every sample's path).
  // kRecord (with Hide::Opaque): the record pass of a kept frame (SLVK_HIDE_RECORD).
  static constexpr uint32_t kTrims = 1, kParticles = 2, kRecord = 4;
  vk::ComputePipeline& hide(vk::Context& ctx, Hide which, uint32_t features = 0);
  // The kernels every frame needs (on two threads).
  void build(vk::Context& ctx);
  // The filter kernel of a variant, built when a frame first uses it (from any thread).
  vk::ComputePipeline& filter(vk::Context& ctx, const FilterVariant& v);

 private:
  struct Lazy {
    std::once_flag built;
    std::unique_ptr<vk::ComputePipeline> pipeline;
  };
  Lazy hides_[4][8];
  std::unique_ptr<vk::ComputePipeline> resolve;
  std::mutex filterLock_;
  std::map<FilterVariant, std::unique_ptr<vk::ComputePipeline>> filters_;
};

class Hider {
 public:
  // `maxRegion` is the largest region of any bucket of the frame.
  // Time of clearing (the host's), resolving and filtering (the device's) goes to `device`.
  Hider(vk::Context& ctx, HiderKernels& kernels, const HiderSettings& settings, int maxRegionW,
        int maxRegionH, vk::DeviceTimer& timer, FrameStats::Device& device);
  ~Hider();
  // Whether this hider's buffers serve a frame of these settings and largest region;
  // then newFrame() starts it on them (their memory is touched already: fresh memory
  // is slow, see buckets.cpp).
  bool fits(const HiderSettings& s, int maxRegionW, int maxRegionH) const;
  void newFrame(const HiderSettings& s);
  // Between buckets of a frame: settings that the primitives decide (a procedural's
  // expansion brought trims, particles, solids, transparency or motion), on the same
  // buffers and the same counts of the frame.
  void changeSettings(const HiderSettings& s);

  // Pixel margins of a tile's region (the filter's reach).
  static int marginX(const HiderSettings& s);
  static int marginY(const HiderSettings& s);
  // Bytes of device memory per sample (keys, heads, channels).
  static size_t bytesPerSample(const HiderSettings& s);

  // Starts a bucket: clears the fragment pool, and the samples unless finish() did.
  void begin(const PixelRect& region, const PixelRect& tile);
  // Records both passes over a shaded batch of grids (their records and varying planes,
  // the micropolygon entries of hide.comp, the trim records of trimmed grids), and the
  // tile-depth pass over the batch's tile list (abi::kTileListHeaderWords, then the
  // tiles, as listTiles() wrote them).
  void record(VkCommandBuffer cmd, const vk::Buffer& grids, const vk::Buffer& var,
              const vk::Buffer& mpEntries, const vk::Buffer& trims, const vk::Buffer& tileList,
              uint32_t micropolygons, uint32_t stride, uint32_t gridWords, uint32_t batchTag);
  void resetDescriptors();

  // Occlusion culling. The coverage tiles a raster bound reaches in the region, as
  // first x | y << 16 and last; false when it reaches none.
  bool tileSpan(const geom::RasterBound& b, uint32_t& first, uint32_t& last) const;
  // Coverage: the tiles of a span (tileSpan's first and last) are reached. Those that no
  // grid of the batch `batch` reached before are appended to `list`, the batch's tiles.
  // The host marks them from the grids' raster bounds, which hold every micropolygon
  // but displaced ones (those mark their own in the hider; marking per micropolygon
  // there cost 5% of its time); a tile reached by a bound but by no micropolygon costs
  // the filter and the clear a tile of misses.
  void reachTiles(uint32_t first, uint32_t last, uint32_t batch, std::vector<uint32_t>& list);
  // The tiles of a batch hidden again (a replayed bucket) are reached again.
  void reachTiles(const std::vector<uint32_t>& list);
  // The batch's tile list as tile_depth.comp's indirect dispatch reads it, into `buffer`
  // (grown as needed).
  static void listTiles(vk::Context& ctx, const std::vector<uint32_t>& list,
                        std::unique_ptr<vk::Buffer>& buffer);
  // The depth bits a grid is culled behind (its nearest depth, a little nearer than
  // rounding in the hider's interpolation can take it).
  static uint32_t cullDepth(float nearZ);
  // The bound lies behind the farthest opaque sample of every tile it reaches, by the
  // depths of the batches the device has hidden so far (an answer that is safe at any
  // time: the depths only come nearer).
  bool occluded(const geom::RasterBound& b) const;
  // Records the cull pass over a batch's grids (before they are shaded): `entries`
  // holds abi::kCullEntryWords per grid (tileSpan and cullDepth).
  void recordCull(VkCommandBuffer cmd, const vk::Buffer& grids, const vk::Buffer& entries,
                  uint32_t gridCount, uint32_t gridWords);
  bool occlusion() const { return settings_.occlusion; }
  const HiderSettings& settings() const { return settings_; }

  // After the bucket's batches: false when transparent fragments overflowed the pool;
  // the pool has then grown (if it could) and the bucket must be rendered again.
  bool poolHeld();
  bool poolCanGrow() const;
  // No fragment pool: every micropolygon hidden so far was opaque (a transparent one
  // overflows the empty pool, and poolHeld() then says so).
  bool opaqueOnly() const { return poolCapacity_ == 0; }
  // The hider kernel the buckets use now, and the features it carries.
  HiderKernels::Hide hideKernel() const;
  uint32_t hideFeatures() const;
  // Resolves and filters the bucket; per tile pixel: rgba, z, the output variables.
  void finish(std::vector<float>& tilePixels);

  // The record pass (a kept frame's recolouring, render/recolour_map.h): after each
  // batch's depth pass, the winner of every sample writes its record (hide.comp's
  // SLVK_HIDE_RECORD) into the colour buffer. Only frames of packed, opaque samples
  // through a pinhole, without output variables, trims or particles can record.
  bool canRecordHits() const;
  void recordHits(bool on);
  bool recordingHits() const { return recordHits_; }
  // The bucket's samples on the host, once its batches completed: keys (sample_keys.glsl,
  // packed) and, when recorded, their records (4 words each); sample (a, b) of region
  // pixel (x, y) is ((y * region.w + x) * samplesY + b) * samplesX + a.
  struct Samples {
    const uint64_t* keys;
    const uint32_t* records;
    PixelRect region, tile;
    const HiderSettings* settings;
  };
  Samples samples() const;
  size_t deviceBytes() const;
  uint32_t fragmentsDropped() const { return dropped_; }
  // Micropolygons of the frame's buckets that the hider culled behind the coverage tiles'
  // depths (hide.comp's behindTiles).
  long long micropolygonsCulled() const { return culled_; }

 private:
  void allocatePool(uint32_t capacity);
  // The frame's pool, list heads and kernels for settings_.
  void startFrame();
  // The list heads are there: a pool was expected, or has grown.
  bool hasLists() const { return heads_->size() >= maxSamples_ * 4; }
  // Clears the samples on the host, every one or those of the coverage tiles the bucket
  // marked, timed as the clear stage.
  void clearSamples(bool everySample);
  void clearTouchedTiles();

  vk::Context& ctx_;
  HiderSettings settings_;
  PixelRect region_, tile_;
  HiderKernels& kernels_;
  vk::DeviceTimer& timer_;
  FrameStats::Device& device_;
  std::unique_ptr<vk::Buffer> keys_, colors_, aovs_, heads_, pool_, pixels_;
  std::unique_ptr<vk::Buffer> touched_;  // coverage tiles (abi::kCoverageTileShift)
  // Occlusion: each tile's farthest opaque depth bits (host-visible: the host culls by
  // them).
  std::unique_ptr<vk::Buffer> tileDepth_;
  std::vector<uint32_t> listedBy_;      // per tile: 1 + the last batch that listed it
  std::unique_ptr<vk::Buffer> solids_;  // settings_.solids, for the resolve pass
  // The tiles a bucket's resolve pass covers (the coverage tiles it reached), and their
  // list as its indirect dispatch reads it.
  std::vector<uint32_t> resolveList_;
  std::unique_ptr<vk::Buffer> resolveTiles_;
  int tilesX_ = 0;  // in the current region
  size_t maxSamples_ = 0;
  int maxRegionW_ = 0, maxRegionH_ = 0;
  uint32_t poolCapacity_ = 0;  // 0 until transparency is expected or met
  // Every key and list head of the buffers is clear: finish() clears the bucket's
  // region behind its filter, so begin() need not.
  bool clean_ = false;
  bool recordHits_ = false;
  uint32_t dropped_ = 0;
  long long culled_ = 0;
  // The frame's filter kernel without a resolve pass, built while the first bucket is
  // diced and shaded.
  std::future<void> filterReady_;
  // The general hider kernel when the settings need it from the start.
  std::future<void> hideReady_;
};

}  // namespace slvk
