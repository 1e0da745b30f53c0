#include "render/buckets.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/filters.h"
#include "scene/aov.h"

namespace slvk {

namespace {

// Device memory the samples of one bucket may take, and the most one binding holds.
// Small buckets cost grids shaded twice at their edges; large ones cost memory first
// touched (on lavapipe, whose device memory is the host's, 2 ns a byte on the project's
// machine: the teapot's 83 MB took 0.19 s to clear before its first bucket). 32 MiB is
// 512x512 pixels at 16 opaque samples; the 1024x768 bench scenes, in six tiles of
// 352x384, ran fastest near there.
constexpr size_t kSampleBudget = size_t(32) << 20;
constexpr size_t kBindingBytes = size_t(120) << 20;

}  // namespace

HiderSettings hiderSettings(const FrameScenes& scenes, const FramePlan& plan, RenderedImage& img) {
  const Options& opt = scenes.front()->options;
  HiderSettings hs;
  hs.toRaster = plan.camera.view.toRaster;
  hs.near = opt.near;
  hs.far = opt.far;
  hs.samplesX = opt.samplesX;
  hs.samplesY = opt.samplesY;
  int filter = pixelFilterIndex(opt.filter);
  hs.filterType = filter < 0 ? kDefaultPixelFilter : static_cast<uint32_t>(filter);
  hs.filterWidth[0] = opt.filterWidth[0];
  hs.filterWidth[1] = opt.filterWidth[1];
  hs.lensRadius = plan.camera.view.lensRadius;
  hs.invFocus = plan.camera.view.invFocus;
  hs.shutterLength = plan.camera.view.shutterLength;
  hs.trimmed = anyPrimitive(scenes, [](const Primitive& p) {
    float range[4];
    return p.trimCurves(range) != nullptr;
  });
  for (const Scene* scene : scenes) hs.particles |= scene->hasParticles();
  hs.occlusion = opt.occlusionCulling;
  hs.solids = plan.solidPrograms;
  if (!hs.solids.empty()) hs.expectTransparency = true;  // every solid's surface is a fragment
  for (const auto& d : opt.displays) {
    auto [first, comps] = aovPlanes(d.mode);
    for (const OutputVar& ov : plan.outputVars)
      if (ov.name == d.mode) first = ov.plane, comps = ov.comps;
    if (first < 0 || img.aov(d.mode)) continue;
    img.aovs.push_back({d.mode, comps, {}});
    for (int c = 0; c < comps; ++c) hs.aovPlanes.push_back(first + c);
  }
  // Colour packed into the sample keys is enough for 8-bit files; anything finer, and
  // output variables, take full-float samples.
  hs.fullFloat = !hs.aovPlanes.empty() || opt.quantOne <= 0 || opt.quantMax > 255;
  if (anyPrimitive(scenes, [](const Primitive& p) {
        const glm::vec3& os = p.attrs->opacity;
        return os.r < 1 || os.g < 1 || os.b < 1;
      }))
    hs.expectTransparency = true;
  for (const auto& d : opt.displays) {
    if (d.mode.find('z') != std::string::npos) hs.fullFloat = true;  // a float file
    if (d.ownQuantize && (d.quantOne <= 0 || d.quantMax > 255)) hs.fullFloat = true;
  }
  return hs;
}

PixelRect cropRect(const Options& o) {
  auto edge = [](int res, float f) {
    return std::clamp(static_cast<int>(std::ceil(static_cast<float>(res) * f)), 0, res);
  };
  PixelRect r;
  r.x0 = edge(o.xres, o.crop[0]);
  r.y0 = edge(o.yres, o.crop[2]);
  r.w = std::max(edge(o.xres, o.crop[1]) - r.x0, 1);
  r.h = std::max(edge(o.yres, o.crop[3]) - r.y0, 1);
  return r;
}

std::vector<PixelRect> planTiles(const PixelRect& crop, const Options& o, const HiderSettings& hs) {
  int mx = Hider::marginX(hs), my = Hider::marginY(hs);
  size_t spp = static_cast<size_t>(hs.samplesX * hs.samplesY);
  size_t maxSamples = std::min(kSampleBudget / Hider::bytesPerSample(hs),
                               kBindingBytes / (4 * (4 + hs.aovPlanes.size())));
  int tw = o.bucketSize[0], th = o.bucketSize[1];
  if (tw <= 0 || th <= 0) {
    size_t whole = static_cast<size_t>(crop.w + 2 * mx) * (crop.h + 2 * my) * spp;
    if (whole <= maxSamples) {
      tw = crop.w, th = crop.h;
    } else {
      int side =
          static_cast<int>(std::sqrt(static_cast<double>(maxSamples / spp))) - 2 * std::max(mx, my);
      side = std::max(16, side / 16 * 16);
      // As many tiles across and down as squares of that side need, of equal size (in
      // steps of 16 pixels): no thin tiles at the right and bottom edges.
      auto even = [side](int extent) {
        int count = (extent + side - 1) / side;
        return std::min(side, ((extent + count - 1) / count + 15) / 16 * 16);
      };
      tw = even(crop.w);
      th = even(crop.h);
    }
  }
  std::vector<PixelRect> tiles;
  for (int y = crop.y0; y < crop.y0 + crop.h; y += th)
    for (int x = crop.x0; x < crop.x0 + crop.w; x += tw)
      tiles.push_back(
          {x, y, std::min(tw, crop.x0 + crop.w - x), std::min(th, crop.y0 + crop.h - y)});
  return tiles;
}

PixelRect regionOf(const PixelRect& t, const Options& o, const HiderSettings& hs) {
  int mx = Hider::marginX(hs), my = Hider::marginY(hs);
  PixelRect r;
  r.x0 = std::max(t.x0 - mx, 0);
  r.y0 = std::max(t.y0 - my, 0);
  r.w = std::min(t.x0 + t.w + mx, o.xres) - r.x0;
  r.h = std::min(t.y0 + t.h + my, o.yres) - r.y0;
  return r;
}

}  // namespace slvk
