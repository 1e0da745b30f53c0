#pragma once
// The frame's procedurals that wait for a bucket (Scene::procedural), and the scenes
// their expansions make. A bucket that reaches a waiting procedural's bound with
// nothing drawn in front of it has it expanded, then the bucket is planned and drawn
// again with what it made (renderer.cpp): a procedural whose bound no bucket reaches,
// or that lies behind what the buckets it reaches have drawn, never runs.
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "geom/dicer.h"
#include "scene/scene.h"

namespace slvk {

class FrameProcedurals {
 public:
  struct Waiting {
    const Scene* owner;
    size_t index;  // in owner->waitingProcedurals()
    geom::RasterBound bound;
  };
  explicit FrameProcedurals(const Scene& scene) : scenes_{&scene} {}
  // The scenes whose primitives the frame draws: the frame's own, then the expansions
  // in the order they were made.
  const std::vector<const Scene*>& scenes() const { return scenes_; }
  // Those that wait still, nearest first, with their raster bounds in `view` (over the
  // whole shutter, and the lens's blur): all of them reach the frame.
  std::vector<Waiting> waiting(const geom::View& view) const;
  // Expands them; what they made joins scenes().
  void expand(const std::vector<Waiting>& reached);
  int expanded() const { return static_cast<int>(expanded_.size()); }
  int waitingCount() const;

 private:
  std::vector<const Scene*> scenes_;
  std::vector<std::unique_ptr<Scene>> made_;
  std::set<std::pair<const Scene*, size_t>> expanded_;
};

// The raster bound of an object-space box under `open` and `close`: its corners
// projected, padded by a pixel and by the lens's circle of confusion; the whole plane
// when a corner lies at or behind the near plane.
geom::RasterBound boxRasterBound(const glm::vec3& lo, const glm::vec3& hi, const glm::mat4& open,
                                 const glm::mat4& close, const geom::View& view);

}  // namespace slvk
