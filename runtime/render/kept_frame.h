#pragma once
// A frame kept for the previewer (Renderer::keepGrids): its diced and shaded batches on
// the device, its parameter records, and what decides whether a later frame may be
// shaded, hidden and filtered again over them instead of being planned, split and
// diced. It may when the scene holds the same primitives and the new plan lays out the
// same records with the same words, except inside instance records: a parameter edit.
// An edit of a displacement's parameters replays from displacement (the batches that
// displace keep their planes as diced); a camera move, a light switched or a shader
// reloaded changes other words, kernels or grids.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "render/frame_plan.h"
#include "render/frame_stats.h"
#include "render/grid_batch.h"
#include "render/hider.h"
#include "render/recolour_map.h"

namespace slvk {

struct KeptFrame {
  std::shared_ptr<vk::Buffer> params;  // elaborated: replays rewrite the edited records
  std::shared_ptr<vk::Buffer> objects;
  std::unique_ptr<GridBatch> batches;  // per bucket, in the order of `tiles`
  std::vector<PixelRect> tiles;
  HiderSettings hider;
  FrameStats stats;  // what the frame counted when it was rendered in full
  // The plan's identity: records as planned (before elaboration), the instance records
  // in them, the kernels' groups, and the options the split read.
  struct Span {
    uint32_t base = 0, size = 0;
    const slc::ShaderInterface* shader = nullptr;
  };
  std::vector<uint32_t> words, objectWords;
  std::vector<Span> instances;  // by base
  std::vector<std::pair<std::string, size_t>> groups;
  uint64_t primitivesVersion = 0;
  float shadingRateScale = 1, relativeDetail = 1, filterWidth[2] = {0, 0};
  int gridSize = 0;
  // The pixels as sums of the batches' points (Renderer::recolourEdits), from the last
  // replay that recorded them; none until then.
  std::unique_ptr<RecolourMap> recolour;
  // The surface shader and parameter whose split (slc::KernelVariant::Split) the last
  // recoloured edit recorded or replayed: the kept batches' cache planes (from plane
  // splitPlane on) hold its cuts. Empty: none.
  const slc::ShaderInterface* splitShader = nullptr;
  std::string splitParam;
};

// The one parameter of one surface shader that an edit changed, in every instance it
// changed (the records against the kept frame's words), or "" when it changed anything
// else: then `shader` is null.
std::string editedSurfaceParameter(const KeptFrame& kept, const FramePlan& plan,
                                   const std::vector<KeptFrame::Span>& edited,
                                   const slc::ShaderInterface*& shader);

// The plan's identity, as KeptFrame keeps it.
void describePlan(const FramePlan& plan, const Scene& scene, KeptFrame& into);

// Whether shading a plan's grids again gives what shading them once gave: the surfaces
// and atmospheres write no global variable but Ci and Oi (which a surface starts as
// black and opaque), so what they read is as dicing and displacement left it.
bool reshadeable(const FramePlan& plan);

// The instance records of `plan` whose words differ from the kept frame's, when the
// kept grids serve the plan (else false): the same primitives, options, groups and
// records, but for words inside instance records. `redisplace`: one of them is a
// displacement's. That needs a kept frame that culled nothing: the edit may uncover
// what the displaced surfaces hid, and culled grids are not in the kept batches.
bool editedInstances(const KeptFrame& kept, const FramePlan& plan, const Scene& scene,
                     const HiderSettings& hider, const std::vector<PixelRect>& tiles,
                     std::vector<KeptFrame::Span>& edited, bool& redisplace);

}  // namespace slvk
