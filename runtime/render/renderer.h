#pragma once
// Renders a Scene on a Vulkan context as a sequence of stages, each a unit of its own:
// plan (frame_plan), split and bound (split), buckets (buckets), then per bucket dice
// (dice.cpp), shade (shade.cpp), hide, resolve and filter (hider), and last the imager
// (imager) and the displays (image/write_image). With keepGrids, the renderer keeps
// the last frames' diced batches on the device (kept_frame.h), and a frame that differs
// only in parameter values is shaded, hidden and filtered again over them.
#include <atomic>
#include <functional>
#include <future>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "image/image.h"
#include "render/frame_plan.h"
#include "render/frame_stats.h"
#include "render/grid_batch.h"
#include "render/hider.h"
#include "render/kernel_cache.h"
#include "render/procedurals.h"
#include "render/split.h"
#include "scene/scene.h"
#include "shade/instance_init.h"
#include "shade/print_buffer.h"
#include "texture/map_store.h"
#include "vk/context.h"

namespace slvk {

// A frame planned, elaborated on the device and split into grids.
struct PreparedFrame {
  const Scene* scene = nullptr;
  FramePlan plan;
  std::shared_ptr<vk::Buffer> params;   // the frame's and instances' records, elaborated
  std::shared_ptr<vk::Buffer> objects;  // the object records
  std::vector<GridRef> grids;
  // The procedurals that wait for a bucket to reach them, nearest first.
  std::vector<FrameProcedurals::Waiting> procedurals;
};

class GridBatch;
struct KeptFrame;

// Thrown by Renderer::render when its stop flag was set (between grids or buckets):
// the frame is given up, and no display of it written.
struct RenderStopped : std::runtime_error {
  RenderStopped() : std::runtime_error("the render was stopped") {}
};

class Renderer {
 public:
  Renderer(vk::Context& ctx, ShaderLibrary& shaders);
  ~Renderer();
  // Renders and returns the filtered image and writes the displays; `outputPath`, when
  // not empty, replaces the main display's file name.
  RenderedImage render(const Scene& scene, const std::string& outputPath);
  // The stages up to the grids (plan, elaborate, split) of the scenes so far, and those
  // after them, which plan the frame again whenever a bucket expands procedurals.
  std::unique_ptr<PreparedFrame> prepare(const FrameProcedurals& scenes);
  RenderedImage renderPrepared(std::unique_ptr<PreparedFrame>& frame, FrameProcedurals& scenes,
                               const std::string& outputPath);
  const FrameStats& stats() const { return stats_; }
  // Device memory of the kept grids and their spare slots (keepGrids).
  size_t keptBytes() const;
  // Host memory of the kept frames' recolouring maps (recolourEdits).
  size_t recolourBytes() const;
  // Called with the fraction of primitives done, after each batch (for progress bars).
  std::function<void(double)> progress;
  // Where printf output goes (stdout unless replaced).
  std::function<void(const std::string&)> printOutput;
  // Whether render() writes the displays' files (tests and benchmarks turn it off).
  bool writeFiles = true;
  // The previewer's re-shading: keep the diced grids of the last two frames (a preview
  // and a final one) on the device, and render a frame that differs from one of them
  // only in parameter values of surface, atmosphere, light or imager instances by
  // shading, hiding and filtering those grids again: no planning of grids, splitting
  // or dicing (FrameStats::replayed). Anything else renders in full.
  bool keepGrids = false;
  // With keepGrids, the previewer's fastest edits: a replayed frame records each
  // sample's winner, and the next edit whose winners all stay opaque is the kept grids
  // shaded again and summed into pixels by that record (render/recolour_map.h), with
  // no hiding or filtering (FrameStats::recoloured). Colours are then not rounded to
  // the packed samples' RGB9E5, so the image differs from a fresh render within that.
  bool recolourEdits = false;
  // Read between grids and buckets (set from a signal handler, say): when true, the
  // frame stops with RenderStopped.
  const std::atomic<bool>* stop = nullptr;
  // Messages (warnings) from the last frame.
  std::vector<std::string> messages;

 private:
  // Dices, shades and hides every grid reaching into the bucket's region, again with
  // a larger fragment pool when its transparent layers overflowed. The waiting
  // procedurals that the region reaches, with nothing drawn in front of them, go to
  // `reached`; once they are expanded, the bucket goes on with the grids of the scenes
  // from `fromScene` on (what they made) over the samples it has.
  void renderBucket(PreparedFrame& frame, GridBatch& batch, Hider& hider, const PixelRect& region,
                    const PixelRect& tile, double done, double of,
                    std::vector<FrameProcedurals::Waiting>& reached, uint32_t fromScene = 0);
  void print(const std::string& text);
  // The maps the plan's instances name, on the device.
  void prepareMaps(const FramePlan& plan, const Scene& scene);
  // The frame's image through its hider, bucket by bucket (`bucket` hides a bucket's
  // grids; false: give up the frame), then the imager and the displays.
  using BucketFn = std::function<bool(size_t index, Hider& hider, const PixelRect& region,
                                      const PixelRect& tile)>;
  bool renderBuckets(const Scene& scene, const FramePlan& plan, const HiderSettings& hs,
                     const std::vector<PixelRect>& tiles, RenderedImage& img,
                     const std::string& outputPath, const BucketFn& bucket);
  // The image's size and camera, its channels cleared; and its last steps: non-finite
  // values made 0, the imager, the displays.
  void beginImage(const FramePlan& plan, const PixelRect& crop, RenderedImage& img);
  void finishImage(const Scene& scene, RenderedImage& img, const std::string& outputPath);
  // A frame over kept grids; false when none serves the scene (or it met transparency).
  bool replay(const Scene& scene, const std::string& outputPath, RenderedImage& img);
  // The kept grids shaded again and summed by the kept frame's map (recolourEdits);
  // false when a winner turned transparent.
  bool recolour(KeptFrame& k, const Scene& scene, const FramePlan& plan,
                const std::string& outputPath, RenderedImage& img,
                const slc::ShaderInterface* splitShader, const std::string& splitParam);
  // The kernels of `shader`'s groups in `plan` split by `param` (recording or replaying
  // its cuts from plane `plane` on), by the whole kernels they stand for; empty when the
  // split caches nothing or cannot be built.
  GridBatch::PipelineSwap splitKernels(const FramePlan& plan, const slc::ShaderInterface& shader,
                                       const std::string& param, bool record, uint32_t plane);

  vk::Context& ctx_;
  ShaderLibrary& shaders_;
  KernelCache kernels_;
  HiderKernels hiderKernels_;
  // The hider's kernels build on another thread from construction on, while the scene
  // is read and the first frame planned; the first frame waits for them.
  std::future<void> hiderKernelsReady_;
  InstanceInitializer instances_;
  MapStore maps_;
  PrintBuffer prints_;
  vk::DeviceTimer timer_;
  FrameStats stats_;
  // The last frame's hider, whose buffers the next frame reuses when they fit.
  std::unique_ptr<Hider> hider_;
  // With keepGrids: the slots of batches no longer kept, then the frames kept, the
  // latest first (whose slots go to the spares when they go).
  GridBatch::SpareSlots spareSlots_;
  std::vector<std::unique_ptr<KeptFrame>> kept_;
  bool keptThisFrame_ = false;
};

}  // namespace slvk
