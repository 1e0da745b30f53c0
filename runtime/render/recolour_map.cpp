#include "render/recolour_map.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <thread>

#include "core/memory.h"
#include "render/filter_kernel.h"
#include "render/sample_pattern.h"
#include "slvk_abi.h"

namespace slvk {

namespace {

constexpr uint64_t kEmptyKey = ~0ull;  // sample_keys.glsl: no hit
constexpr uint64_t kMatteBit = 1ull << 32;

float bitsToFloat(uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace

RecolourMap::RecolourMap(int width, int height, int originX, int originY)
    : width_(width), height_(height), originX_(originX), originY_(originY) {
  size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  chunk_.assign(pixels, 0);
  first_.assign(pixels, 0);
  count_.assign(pixels, 0);
  alpha_.assign(pixels, 0.f);
  depth_.assign(pixels, FLT_MAX);
}

// Builds pixel rows of one tile into entries of its own. The filter's weight of a sample
// for a pixel is a product of 1-D factors of its offset from the pixel's centre, so each
// sample row's factors for every pixel offset in reach are computed once (a ring of the
// rows in reach), and each pixel's visits are products; its points are summed in a small
// open-addressed table, with the last micropolygon's corners at hand (neighbouring
// samples mostly share one).
class RecolourMap::TileBuilder {
  // A filter's 1-D factor (sample_pattern::filterFactor), tabulated over [0, h) and
  // interpolated (the filters are even): the rows need millions of them.
  class FactorTable {
   public:
    FactorTable(uint32_t type, float h) : h_(h), scale_(static_cast<float>(kSteps) / h) {
      for (int i = 0; i < kSteps; ++i)
        f_[i] = sample_pattern::filterFactor(type, h * static_cast<float>(i) / kSteps, h);
      f_[kSteps] = sample_pattern::filterFactor(type, std::nextafter(h, 0.f), h);  // (h from below)
    }
    // Zero at and past h, as the filter is (it may stop short of zero there).
    float operator()(float d) const {
      if (!(std::abs(d) < h_)) return 0.f;
      float x = std::abs(d) * scale_;
      int i = std::min(static_cast<int>(x), kSteps - 1);
      float t = std::min(x - static_cast<float>(i), 1.f);
      return f_[i] + t * (f_[i + 1] - f_[i]);
    }

   private:
    static constexpr int kSteps = 4096;
    float h_, scale_;
    float f_[kSteps + 1];
  };

 public:
  TileBuilder(RecolourMap& map, const Hider::Samples& v, size_t firstBatch,
              const std::vector<std::pair<uint32_t, uint32_t>>& batchOf)
      : map_(map),
        v_(v),
        s_(*v.settings),
        firstBatch_(firstBatch),
        batchOf_(batchOf),
        fx_(s_.filterType, s_.filterWidth[0] * 0.5f),
        fy_(s_.filterType, s_.filterWidth[1] * 0.5f) {
    sx_ = static_cast<uint32_t>(s_.samplesX), sy_ = static_cast<uint32_t>(s_.samplesY);
    spp_ = sx_ * sy_;
    hx_ = s_.filterWidth[0] * 0.5f, hy_ = s_.filterWidth[1] * 0.5f;
    rx_ = filterReach(s_.filterWidth[0]);
    ry_ = filterReach(s_.filterWidth[1]);
    // Only the strata that can reach the pixel (the others' weights are 0).
    for (int d = -rx_; d <= rx_; ++d)
      for (uint32_t a = 0; a < sx_; ++a)
        if (filterStratumReaches(d, static_cast<int>(a), s_.samplesX, hx_))
          columns_.push_back({d, a});
    for (int e = -ry_; e <= ry_; ++e)
      for (uint32_t b = 0; b < sy_; ++b)
        if (filterStratumReaches(e, static_cast<int>(b), s_.samplesY, hy_))
          strataRows_.push_back({e, b});
    ring_.resize(static_cast<size_t>(2 * ry_ + 1));
    for (size_t b = firstBatch; b < map.batches_.size(); ++b)
      guards.emplace_back(map.batches_[b].stride / 64 + 1, 0ull);
    table_.assign(kTableSize, kFree);
  }

  void rows(int y0, int y1) {
    reserveFresh(entries, static_cast<size_t>(std::max(y1 - y0, 0)) * v_.tile.w * 16);
    for (int y = y0; y < y1 && !broken; ++y)
      for (int x = v_.tile.x0; x < v_.tile.x0 + v_.tile.w; ++x) {
        int ix = x - map_.originX_, iy = y - map_.originY_;
        if (ix < 0 || iy < 0 || ix >= map_.width_ || iy >= map_.height_) continue;
        pixel(x, y, static_cast<size_t>(iy) * map_.width_ + ix);
      }
  }

  std::vector<Entry> entries;                 // first_ of its pixels index these
  std::vector<std::vector<uint64_t>> guards;  // per batch of the tile
  bool broken = false;

 private:
  static constexpr size_t kTableSize = 256;  // a pixel sums far fewer points
  static constexpr uint32_t kFree = ~0u;
  // A sample row: per sample of the region's row (column-major by stratum), the x factor
  // for each pixel offset -rx..rx, the y factor for -ry..ry, and its winner's three
  // corners (points of the map, ~0u for none) with their weights.
  struct Corners {
    uint32_t point[3];
    float weight[3];
  };
  struct Row {
    int qy = -1;
    std::vector<float> fx, fy;
    std::vector<Corners> corners;
  };

  const Row& row(int qy) {
    Row& r = ring_[static_cast<size_t>(qy - v_.region.y0) % ring_.size()];
    if (r.qy == qy) return r;
    r.qy = qy;
    const int rxn = 2 * rx_ + 1, ryn = 2 * ry_ + 1;
    size_t n = static_cast<size_t>(v_.region.w) * spp_;
    r.fx.resize(n * rxn);
    r.fy.resize(n * ryn);
    r.corners.resize(n);
    for (int c = 0; c < v_.region.w; ++c) {
      uint32_t qx = static_cast<uint32_t>(v_.region.x0 + c);
      for (uint32_t k = 0; k < spp_; ++k) {
        float px, py;
        sample_pattern::position(qx, static_cast<uint32_t>(qy), k % sx_, k / sx_, sx_, sy_, s_.seed,
                                 px, py);
        // Offsets from the centre of the sample's own pixel: from the pixel d to its
        // left (d up from it), the sample lies at ox + d.
        float ox = px - (static_cast<float>(qx) + 0.5f), oy = py - (static_cast<float>(qy) + 0.5f);
        size_t i = static_cast<size_t>(c) * spp_ + k;
        for (int d = -rx_; d <= rx_; ++d)
          r.fx[i * rxn + (d + rx_)] = fx_(ox + static_cast<float>(d));
        for (int e = -ry_; e <= ry_; ++e)
          r.fy[i * ryn + (e + ry_)] = fy_(oy + static_cast<float>(e));
        size_t at = (static_cast<size_t>(qy - v_.region.y0) * v_.region.w + c) * spp_ + k;
        uint64_t key = v_.keys[at];
        Corners& cs = r.corners[i];
        cs.point[0] = ~0u;
        if (key != kEmptyKey && (key & kMatteBit) == 0) decode(v_.records + 4 * at, cs);
      }
    }
    return r;
  }

  // A record's three corners (hide.comp's quadCi: triangle A is 00, 10, 11 and B 00,
  // 11, 01), its micropolygon's four marked among the guards.
  void decode(const uint32_t* rec, Corners& cs) {
    if (rec[1] != lastTag_) {
      auto it = std::lower_bound(batchOf_.begin(), batchOf_.end(), std::make_pair(rec[1], 0u));
      if (it == batchOf_.end() || it->first != rec[1]) {
        broken = true;
        return;
      }
      lastTag_ = rec[1], lastBatch_ = it->second;
    }
    uint32_t k00 = rec[0] & ((1u << kPointBits) - 1);
    uint32_t nu = (rec[0] & (abi::kHideRecordTriangleB - 1)) >> abi::kHideRecordNuShift;
    bool triB = (rec[0] & abi::kHideRecordTriangleB) != 0;
    bool constant = (rec[0] & abi::kHideRecordConstant) != 0;
    uint32_t k10 = k00 + 1, k01 = k00 + nu, k11 = k01 + 1;
    if (k11 >= map_.batches_[lastBatch_].stride) {
      broken = true;
      return;
    }
    std::vector<uint64_t>& guard = guards[lastBatch_ - firstBatch_];
    for (uint32_t k : {k00, k10, k01, k11}) guard[k / 64] |= 1ull << (k % 64);
    uint32_t batch = lastBatch_ << kPointBits;
    cs.point[0] = batch | k00;
    cs.point[1] = batch | (constant ? k00 : triB ? k11 : k10);
    cs.point[2] = batch | (constant ? k00 : triB ? k01 : k11);
    cs.weight[1] = bitsToFloat(rec[2]), cs.weight[2] = bitsToFloat(rec[3]);
    cs.weight[0] = 1.f - cs.weight[1] - cs.weight[2];
  }

  // The index in scratch_ of `point`, added with weight 0 when new.
  uint32_t slot(uint32_t point) {
    size_t h = (point * 0x9E3779B1u) >> 24;
    while (true) {
      uint32_t& t = table_[h];
      if (t == kFree) {
        t = static_cast<uint32_t>(scratch_.size());
        used_.push_back(h);
        scratch_.push_back({point, 0.f});
        return t;
      }
      if (scratch_[t].point == point) return t;
      h = (h + 1) & (kTableSize - 1);
    }
  }

  void pixel(int x, int y, size_t p) {
    const PixelRect& r = v_.region;
    const int rxn = 2 * rx_ + 1, ryn = 2 * ry_ + 1;
    float weights = 0, covered = 0;
    uint32_t depthBits = ~0u;
    const Corners* last = nullptr;  // the last winner's corners, and their slots
    uint32_t c0 = 0, c1 = 0, c2 = 0;
    scratch_.clear();
    // The filter's depth: the nearest of the pixel's own samples, matte ones too.
    const uint64_t* own = v_.keys + (static_cast<size_t>(y - r.y0) * r.w + (x - r.x0)) * spp_;
    for (uint32_t k = 0; k < spp_; ++k)
      if (own[k] != kEmptyKey) depthBits = std::min(depthBits, static_cast<uint32_t>(own[k] >> 33));
    for (const auto& [e, b] : strataRows_) {
      int qy = y + e;
      if (qy < r.y0 || qy >= r.y0 + r.h) continue;
      const Row& rowF = row(qy);
      for (const auto& [d, a] : columns_) {
        int qx = x + d;
        if (qx < r.x0 || qx >= r.x0 + r.w) continue;
        size_t i = static_cast<size_t>(qx - r.x0) * spp_ + b * sx_ + a;
        float w = rowF.fx[i * rxn + (d + rx_)] * rowF.fy[i * ryn + (e + ry_)];
        if (w == 0.f) continue;
        weights += w;
        const Corners& cs = rowF.corners[i];
        if (cs.point[0] == ~0u) continue;  // empty or matte: no colour, no alpha
        covered += w;
        if (!last || cs.point[0] != last->point[0] || cs.point[1] != last->point[1] ||
            cs.point[2] != last->point[2]) {
          c0 = slot(cs.point[0]), c1 = slot(cs.point[1]), c2 = slot(cs.point[2]);
          last = &cs;
        }
        scratch_[c0].weight += w * cs.weight[0];
        scratch_[c1].weight += w * cs.weight[1];
        scratch_[c2].weight += w * cs.weight[2];
      }
    }
    for (size_t h : used_) table_[h] = kFree;
    used_.clear();
    map_.first_[p] = static_cast<uint32_t>(entries.size());
    map_.count_[p] = static_cast<uint32_t>(scratch_.size());
    float norm = weights != 0.f ? 1.f / weights : 0.f;
    for (const Entry& en : scratch_) entries.push_back({en.point, en.weight * norm});
    map_.alpha_[p] = covered * norm;
    map_.depth_[p] = depthBits == ~0u ? FLT_MAX : bitsToFloat(depthBits);
  }

  RecolourMap& map_;
  const Hider::Samples& v_;
  const HiderSettings& s_;
  size_t firstBatch_;
  const std::vector<std::pair<uint32_t, uint32_t>>& batchOf_;
  uint32_t sx_, sy_, spp_;
  float hx_, hy_;
  int rx_, ry_;
  FactorTable fx_, fy_;
  // The (pixel offset, stratum) columns and rows of samples in reach of a pixel.
  std::vector<std::pair<int, uint32_t>> columns_, strataRows_;
  std::vector<Row> ring_;
  uint32_t lastTag_ = ~0u, lastBatch_ = 0;  // decode()'s last batch
  std::vector<uint32_t> table_;
  std::vector<size_t> used_;
  std::vector<Entry> scratch_;
};

bool RecolourMap::addTile(const Hider::Samples& v,
                          const std::vector<GridBatch::KeptPlanes>& batches) {
  if (broken_ || !v.records || batches_.size() + batches.size() > (1u << (32 - kPointBits)))
    return !(broken_ = true);
  size_t firstBatch = batches_.size();
  std::vector<std::pair<uint32_t, uint32_t>> batchOf;  // tag, index in batches_
  for (const GridBatch::KeptPlanes& b : batches) {
    batchOf.emplace_back(b.tag, static_cast<uint32_t>(batches_.size()));
    batches_.push_back(b);
    guards_.emplace_back(b.stride / 64 + 1, 0ull);
  }
  std::sort(batchOf.begin(), batchOf.end());
  // The tile's rows in two halves, on two threads.
  int mid = v.tile.y0 + v.tile.h / 2;
  TileBuilder top(*this, v, firstBatch, batchOf), bottom(*this, v, firstBatch, batchOf);
  std::thread other([&] { bottom.rows(mid, v.tile.y0 + v.tile.h); });
  top.rows(v.tile.y0, mid);
  other.join();
  if (top.broken || bottom.broken) return !(broken_ = true);
  // Their entries as chunks of the map, named by their pixels.
  auto append = [&](TileBuilder& b, int y0, int y1) {
    auto chunk = static_cast<uint32_t>(chunks_.size());
    chunks_.push_back(std::move(b.entries));
    for (int y = std::max(y0, originY_); y < std::min(y1, originY_ + height_); ++y)
      for (int x = std::max(v.tile.x0, originX_);
           x < std::min(v.tile.x0 + v.tile.w, originX_ + width_); ++x)
        chunk_[static_cast<size_t>(y - originY_) * width_ + (x - originX_)] = chunk;
    for (size_t i = 0; i < b.guards.size(); ++i)
      for (size_t w = 0; w < b.guards[i].size(); ++w) guards_[firstBatch + i][w] |= b.guards[i][w];
  };
  append(top, v.tile.y0, mid);
  append(bottom, mid, v.tile.y0 + v.tile.h);
  return true;
}

bool RecolourMap::apply(RenderedImage& img) const {
  if (broken_) return false;
  // Every winner still opaque: else the samples it covered may see through it.
  for (size_t b = 0; b < batches_.size(); ++b) {
    const GridBatch::KeptPlanes& kb = batches_[b];
    const float* oi = kb.var + static_cast<size_t>(abi::kPlaneOi) * kb.stride;
    const std::vector<uint64_t>& guard = guards_[b];
    for (size_t w = 0; w < guard.size(); ++w)
      for (uint64_t bits = guard[w]; bits != 0; bits &= bits - 1) {
        size_t p = w * 64 + static_cast<size_t>(__builtin_ctzll(bits));
        if (!(oi[p] >= 1.f && oi[p + kb.stride] >= 1.f && oi[p + 2 * kb.stride] >= 1.f))
          return false;
      }
  }
  size_t pixels = alpha_.size();
  img.rgba.resize(pixels * 4);
  img.z.resize(pixels);
  auto sum = [&](size_t from, size_t to) {
    for (size_t p = from; p < to; ++p) {
      float rgb[3] = {0, 0, 0};
      const Entry* entries = chunks_[chunk_[p]].data() + first_[p];
      for (uint32_t i = 0; i < count_[p]; ++i) {
        const Entry& e = entries[i];
        const GridBatch::KeptPlanes& kb = batches_[e.point >> kPointBits];
        const float* ci = kb.var + static_cast<size_t>(abi::kPlaneCi) * kb.stride +
                          (e.point & ((1u << kPointBits) - 1));
        rgb[0] += e.weight * ci[0];
        rgb[1] += e.weight * ci[kb.stride];
        rgb[2] += e.weight * ci[2 * static_cast<size_t>(kb.stride)];
      }
      float* o = &img.rgba[p * 4];
      o[0] = rgb[0], o[1] = rgb[1], o[2] = rgb[2], o[3] = alpha_[p];
      img.z[p] = depth_[p];
    }
  };
  // Half the pixels on another thread (the device is idle: its shading completed).
  std::thread other(sum, pixels / 2, pixels);
  sum(0, pixels / 2);
  other.join();
  return true;
}

bool RecolourMap::needs(size_t batch, uint32_t first, uint32_t count) const {
  if (batch >= guards_.size()) return true;
  const std::vector<uint64_t>& guard = guards_[batch];
  for (uint32_t p = first; p < first + count;) {
    size_t w = p / 64;
    if (w >= guard.size()) return true;  // (not a point of the batch: shade it)
    uint64_t bits = guard[w] >> (p % 64);
    uint32_t span = std::min(64 - p % 64, first + count - p);
    if (span < 64) bits &= (1ull << span) - 1;
    if (bits != 0) return true;
    p += span;
  }
  return false;
}

size_t RecolourMap::bytes() const {
  size_t guards = 0;
  for (const auto& g : guards_) guards += g.size() * 8;
  size_t entries = 0;
  for (const auto& c : chunks_) entries += c.size() * sizeof(Entry);
  return entries + chunk_.size() * 4 + first_.size() * 4 + count_.size() * 4 + alpha_.size() * 4 +
         depth_.size() * 4 + guards;
}

}  // namespace slvk
