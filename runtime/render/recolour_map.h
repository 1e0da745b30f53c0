#pragma once
// The previewer's fastest edit (Renderer::recolourEdits): a kept frame's pixels as linear
// combinations of its shaded points' Ci. Where every sample's winner is opaque, which
// micropolygon wins a sample does not depend on colour; so an edit of a surface's or a
// light's parameters that leaves every winner opaque changes only the colours, and each
// pixel is the same weighted sum of the same points' new Ci: the filter's weight of each
// sample in its reach times the barycentric weights of its winner's corners, over the
// filter's sum of weights. The map holds those sums per pixel, built once from the
// hider's record pass (hide.comp's SLVK_HIDE_RECORD), and an edit then shades the kept
// grids again and sums, without hiding or filtering.
//
// What it gives differs from hiding and filtering again in two ways: colours are not
// rounded to the packed samples' RGB9E5 (a relative 2^-9, under half of an 8-bit step),
// and where two hits tie in depth the packed keys chose by colour, the map by the old
// one. An edit that makes a winner's corner transparent is refused (apply() is false) and
// the frame is hidden again.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "image/image.h"
#include "render/grid_batch.h"
#include "render/hider.h"
#include "slvk_abi.h"

namespace slvk {

class RecolourMap {
 public:
  // For an image of the crop window's pixels (RenderedImage's width, height, origin).
  RecolourMap(int width, int height, int originX, int originY);
  // Adds a bucket's tile from its samples (recorded) and the kept batches that hid them.
  // False when the map cannot serve the frame: a record names a batch not among them,
  // or the frame has more batches than an entry can name.
  bool addTile(const Hider::Samples& samples, const std::vector<GridBatch::KeptPlanes>& batches);
  // Every pixel's rgba and depth, from the batches' Ci as they hold them now; false
  // (the image untouched) when a corner of a micropolygon that won a sample is no longer
  // opaque. `img` has the map's size.
  bool apply(RenderedImage& img) const;
  // The bytes its entries and per-pixel tables fill; a chunk's reserved tail, which
  // nothing touched, takes no memory and is not counted.
  size_t bytes() const;
  // Whether any of points [first, first + count) of batch `batch` (in the order the
  // tiles added them) colours a pixel or decides visibility: its grid must be shaded.
  bool needs(size_t batch, uint32_t first, uint32_t count) const;

 private:
  // A point of a kept batch: batch << kPointBits | its index in the batch's planes.
  static constexpr uint32_t kPointBits = abi::kMicropolygonGridShift;  // points < 2^17
  struct Entry {
    uint32_t point;
    float weight;
  };
  class TileBuilder;  // recolour_map.cpp: a tile's rows, on one thread

  int width_, height_, originX_, originY_;
  std::vector<GridBatch::KeptPlanes> batches_;
  // Per batch, the points whose opacity decides visibility (the four corners of every
  // micropolygon that won a sample), as a bit per point while building.
  std::vector<std::vector<uint64_t>> guards_;
  // Entries by chunk (a half tile's, as one thread built them); per pixel, its chunk,
  // its first entry there and how many.
  std::vector<std::vector<Entry>> chunks_;
  std::vector<uint32_t> chunk_, first_, count_;
  std::vector<float> alpha_, depth_;  // per pixel, as the filter gives them
  bool broken_ = false;
};

}  // namespace slvk
