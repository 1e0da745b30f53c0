#pragma once
// The bucket stage: the hider's settings for the options, the crop window's pixels and
// the tiles (buckets) they are rendered in, each with its region of samples.
#include <vector>

#include "image/image.h"
#include "render/frame_plan.h"
#include "render/hider.h"

namespace slvk {

// The hider's settings: samples, filter, lens, output variables (whose channels
// `img` gets), full-float or packed colour.
HiderSettings hiderSettings(const FrameScenes& scenes, const FramePlan& plan, RenderedImage& img);

// Pixels x with ceil(xres * xmin) <= x < ceil(xres * xmax) (RI spec 3.2, CropWindow).
PixelRect cropRect(const Options& o);

// The buckets: tiles of the crop window in rows. One tile when its samples fit the
// budget (nothing is shaded twice), else square tiles that do; Option "limits"
// "bucketsize" picks the size.
std::vector<PixelRect> planTiles(const PixelRect& crop, const Options& o, const HiderSettings& hs);

// A tile's region: the tile and the samples its filter reaches, inside the frame.
PixelRect regionOf(const PixelRect& tile, const Options& o, const HiderSettings& hs);

}  // namespace slvk
