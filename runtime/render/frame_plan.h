#pragma once
// Stage 1 of a frame, the plan: the camera's spaces, the parameter records (frame,
// objects, instances), the output variables' planes, and the primitives grouped by the
// kernels that shade them (jobs). Nothing here touches the device.
#include <deque>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "geom/dicer.h"
#include "glsl_emit.h"
#include "render/kernel_cache.h"
#include "scene/scene.h"
#include "shade/param_records.h"
#include "vk/context.h"

namespace slvk {

// The camera of the options: its spaces for the kernels and the view for dicing.
struct Camera {
  FrameSpaces spaces;
  geom::View view;
};
// `scenes`: the frame's scene, then those its procedurals made (render/procedurals.h);
// the first one's options and camera are the frame's.
using FrameScenes = std::vector<const Scene*>;
// Whether some primitive of the scenes is one `is` picks.
bool anyPrimitive(const FrameScenes& scenes, const std::function<bool(const Primitive&)>& is);
Camera cameraOf(const FrameScenes& scenes);

// A display mode that names a surface shader's output parameter: a plane range, which
// the shaders having it store into and the other primitives' grids leave at zero.
struct OutputVar {
  std::string name;
  int comps = 0, plane = -1;
};

// What shades primitives of the same attributes (and variables of the same names): the
// polygons of a mesh share one.
struct Shading {
  const Instance* surface = nullptr;
  const Instance* displacement = nullptr;  // may be null
  const Instance* atmosphere = nullptr;    // may be null
  std::vector<const Instance*> lights;
  uint32_t surfaceBase = 0, displacementBase = 0, atmosphereBase = 0;
  std::vector<uint32_t> lightBases;
  uint32_t flags = 0;  // abi::kGridFlag*
  // What the primitive's variables let the kernels assume, and where user variables go.
  slc::KernelVariant variant;
  std::vector<std::pair<std::string, int>> userPlanes;
  std::vector<int> zeroPlanes;  // output variables this primitive's shader does not have
  bool readsDPdtime = false;    // a shader or a display reads it: still grids write zeros
  // Set when the kernels are bound (null: the job's kernels could not be built).
  vk::ComputePipeline *pipeline = nullptr, *displacePipe = nullptr, *atmosPipe = nullptr;
  uint32_t kernelId = 0;
  // Its primitives' variables give it values (a uniform one overrides a parameter),
  // so another primitive cannot share it.
  bool ownValues = false;
};

// A primitive with what shades it.
struct Job {
  const Primitive* prim = nullptr;
  uint32_t objectBase = 0;
  Shading* shading = nullptr;  // owned by the plan
  uint32_t solid = 0;          // abi::kGridSolid of its grids
  uint32_t scene = 0;          // its primitive's scene: an index into the FrameScenes
};

struct FramePlan {
  Camera camera;
  std::unique_ptr<ParamRecords> records;
  // Jobs by kernel: (surface shader, variant, displacement, atmosphere, light shaders).
  std::map<std::string, std::vector<Job>> groups;
  std::deque<Shading> shadings;
  std::vector<OutputVar> outputVars;
  int planes = 0;  // varying planes per point: the globals', user variables', outputs'
  // The programs of the frame's solids (abi::kSolidTreeShift), for the resolve pass.
  std::vector<uint32_t> solidPrograms;
  size_t maxLights = 0;
  // Instances the plan made: the default surface, and copies for primitives whose
  // uniform variables override parameters.
  std::shared_ptr<Instance> defaultSurface;
  std::list<Instance> overridden;
};

FramePlan planFrame(const FrameScenes& scenes, ShaderLibrary& shaders,
                    std::vector<std::string>& messages);
inline FramePlan planFrame(const Scene& scene, ShaderLibrary& shaders,
                           std::vector<std::string>& messages) {
  return planFrame(FrameScenes{&scene}, shaders, messages);
}

}  // namespace slvk
