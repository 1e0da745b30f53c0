#include "render/frame_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "globals.h"
#include "render/kernel_cache.h"
#include "scene/aov.h"
#include "shade/shader_library.h"

namespace slvk {

bool anyPrimitive(const FrameScenes& scenes, const std::function<bool(const Primitive&)>& is) {
  for (const Scene* s : scenes)
    for (const Primitive& p : s->primitives())
      if (is(p)) return true;
  return false;
}

Camera cameraOf(const FrameScenes& scenes) {
  const Scene& scene = *scenes.front();
  const Options& o = scene.options;
  glm::mat4 toScreen = cameraToScreen(o), sr = screenToRaster(o);
  glm::mat4 ndc(1.f);  // raster -> NDC
  ndc[0][0] = 1.f / static_cast<float>(o.xres);
  ndc[1][1] = 1.f / static_cast<float>(o.yres);

  Camera c;
  c.spaces.worldToCurrent = scene.worldToCamera();
  c.spaces.currentToScreen = toScreen;
  c.spaces.currentToRaster = sr * toScreen;
  c.spaces.currentToNdc = ndc * c.spaces.currentToRaster;
  c.spaces.near = o.near;
  c.spaces.far = o.far;
  c.spaces.perspective = o.perspective;
  c.spaces.format[0] = float(o.xres), c.spaces.format[1] = float(o.yres);
  c.spaces.format[2] = o.pixelAspect;
  c.spaces.aspectRatio = o.frameAspect > 0
                             ? o.frameAspect
                             : float(o.xres) * o.pixelAspect / float(std::max(o.yres, 1));
  std::copy(o.crop, o.crop + 4, c.spaces.cropWindow);
  c.spaces.depthOfField[0] = o.fstop, c.spaces.depthOfField[1] = o.focalLength;
  c.spaces.depthOfField[2] = o.focalDistance;
  std::copy(o.shutter, o.shutter + 2, c.spaces.shutter);
  c.spaces.pixelSamples[0] = float(o.samplesX), c.spaces.pixelSamples[1] = float(o.samplesY);
  c.spaces.exposure[0] = o.gain, c.spaces.exposure[1] = o.gamma;
  c.spaces.loopBudget = static_cast<uint32_t>(o.shaderLoops);
  for (const auto& sys : scene.coordinateSystems()) c.spaces.coordinateSystems.push_back(sys);
  c.view.toRaster = c.spaces.currentToRaster;
  c.view.near = o.near;
  c.view.far = o.far;
  c.view.width = o.xres;
  c.view.height = o.yres;
  if (o.perspective && o.fstop < 1e29f && o.fstop > 0 && o.focalLength > 0 && o.focalDistance > 0) {
    c.view.lensRadius = o.focalLength / (2.f * o.fstop);
    c.view.invFocus = 1.f / o.focalDistance;
  }
  if (o.shutter[1] > o.shutter[0] &&
      anyPrimitive(scenes, [](const Primitive& p) { return p.moving(); }))
    c.view.shutterLength = o.shutter[1] - o.shutter[0];
  return c;
}

namespace {

// Whether two primitives' variables have the same names and sizes, in order (then
// bindPrimVars binds them alike, unless they give values).
bool sameVariableNames(const geom::PrimVars* a, const geom::PrimVars* b) {
  size_t na = a ? a->size() : 0, nb = b ? b->size() : 0;
  if (na != nb) return false;
  for (size_t i = 0; i < na; ++i)
    if ((*a)[i].name != (*b)[i].name || (*a)[i].comps != (*b)[i].comps) return false;
  return true;
}

// Binds a primitive's variables: Cs and Os make the colours per point, N replaces the
// diced normal (Ng stays geometric), and the others feed the shaders' parameters of
// their name. Varying parameters read them per point from a plane of their own; a
// uniform float or color parameter of the surface takes a value that is the same at
// every corner through a copy of the instance record made for the primitive.
void bindPrimVars(const geom::PrimVars& vars, Shading& j, std::map<std::string, int>& userPlaneOf,
                  int& planes, std::list<Instance>& overridden) {
  Instance* copy = nullptr;
  for (const geom::PrimVar& var : vars) {
    if (var.name == "Cs" || var.name == "Os") {
      j.variant.uniformColors = false;
      continue;
    }
    if (var.name == "N") {
      j.variant.ngIsN = false;
      continue;
    }
    if (var.name == "s" || var.name == "t") continue;
    bool perPoint = false;
    for (const Instance* inst : {j.surface, j.displacement, j.atmosphere}) {
      if (!inst) continue;
      const slc::ShaderInterface& sh = *inst->shader;
      int idx = sh.paramIndex(var.name);
      if (idx < 0) continue;
      const slc::ParamInfo& pi = sh.params[static_cast<size_t>(idx)];
      int comps = slc::componentCount(pi.type.base);
      bool numeric = pi.type.base != slc::Base::String && pi.type.base != slc::Base::Matrix;
      if (!numeric || pi.type.isArray() || comps != var.comps) continue;
      if (pi.varying) {
        perPoint = true;
        continue;
      }
      j.ownValues = true;
      // One value for the primitive: four corners alike, or a particle set's one.
      size_t given = var.values.size() / static_cast<size_t>(comps);
      bool same = given == 4 || given == 1;
      for (size_t k = 1; same && k < given; ++k)
        for (int c = 0; c < comps; ++c)
          same &= var.values[k * static_cast<size_t>(comps) + static_cast<size_t>(c)] ==
                  var.values[static_cast<size_t>(c)];
      bool colorOrFloat = pi.type.base == slc::Base::Float || pi.type.base == slc::Base::Color;
      if (inst != j.surface || !same || !colorOrFloat) continue;
      if (!copy) {
        overridden.push_back(*j.surface);
        copy = &overridden.back();
        j.surface = copy;
      }
      std::memcpy(&copy->record[pi.offset], var.values.data(), 4 * static_cast<size_t>(comps));
      copy->record[abi::kInstanceGivenMask + static_cast<uint32_t>(idx) / 32] |= 1u << (idx % 32);
    }
    if (!perPoint) continue;
    std::string key = var.name + ":" + std::to_string(var.comps);
    auto it = userPlaneOf.find(key);
    if (it == userPlaneOf.end()) {
      it = userPlaneOf.emplace(key, planes).first;
      planes += var.comps;
    }
    j.variant.paramPlanes.emplace_back(var.name, it->second);
    j.userPlanes.emplace_back(var.name, it->second);
  }
  std::sort(j.variant.paramPlanes.begin(), j.variant.paramPlanes.end());
}

// The output parameter `mode` names in some surface shader of the scene: its channels.
int outputComps(const FrameScenes& scenes, const std::string& mode) {
  for (const Scene* scene : scenes)
    for (const auto& p : scene->primitives()) {
      const Instance* s = p.attrs->surface.get();
      if (!s) continue;
      int idx = s->shader->paramIndex(mode);
      if (idx < 0) continue;
      const slc::ParamInfo& pi = s->shader->params[static_cast<size_t>(idx)];
      int comps = slc::componentCount(pi.type.base);
      if (pi.output && !pi.type.isArray() && (comps == 1 || comps == 3) &&
          pi.type.base != slc::Base::String && pi.type.base != slc::Base::Matrix)
        return comps;
    }
  return 0;
}

uint32_t gridFlags(const Attributes& a) {
  return (a.sides == 1 ? abi::kGridFlagOneSided : 0u) |
         (a.flipOrientation ? abi::kGridFlagFlipped : 0u) | (a.matte ? abi::kGridFlagMatte : 0u) |
         (a.constantShading ? abi::kGridFlagConstant : 0u);
}

std::string shaderKey(const char* tag, const Instance* inst) {
  return inst ? tag + std::to_string(reinterpret_cast<uintptr_t>(inst->shader.get())) : "";
}

}  // namespace

FramePlan planFrame(const FrameScenes& scenes, ShaderLibrary& shaders,
                    std::vector<std::string>& messages) {
  FramePlan plan;
  const Options& opt = scenes.front()->options;
  plan.camera = cameraOf(scenes);
  plan.records = std::make_unique<ParamRecords>(plan.camera.spaces, shaders.strings());
  std::string err;
  auto fallback = shaders.find("defaultsurface", err);
  if (!fallback) throw std::runtime_error("the default surface shader is missing: " + err);
  plan.defaultSurface = std::make_shared<Instance>();
  plan.defaultSurface->shader = fallback;
  plan.defaultSurface->record.assign(fallback->recordWords, 0u);
  glm::mat4 id(1.f);
  std::memcpy(&plan.defaultSurface->record[abi::kInstanceToCurrent], &id[0][0], 64);
  std::memcpy(&plan.defaultSurface->record[abi::kInstanceFromCurrent], &id[0][0], 64);

  // User variables' planes follow the globals' (one set for the frame), then outputs'.
  plan.planes = slc::globalPlaneCount();
  for (const auto& d : opt.displays) {
    if (aovPlanes(d.mode).first >= 0 || isColorMode(d.mode)) continue;
    bool seen = false;
    for (const auto& o : plan.outputVars) seen |= o.name == d.mode;
    if (seen) continue;
    OutputVar ov{d.mode, outputComps(scenes, d.mode), -1};
    if (ov.comps == 0) {
      messages.push_back("display mode '" + d.mode +
                         "' is neither a global variable nor an output parameter of a surface "
                         "shader in the scene; '" +
                         d.name + "' is not written");
      continue;
    }
    ov.plane = plan.planes;
    plan.planes += ov.comps;
    plan.outputVars.push_back(ov);
  }

  std::map<std::string, int> userPlaneOf;
  bool coloursDisplayed = false;
  bool motionDisplayed = false;
  for (const auto& d : opt.displays) {
    coloursDisplayed |= d.mode == "Cs" || d.mode == "Os";
    motionDisplayed |= d.mode == "dPdtime";
  }
  ParamRecords& rec = *plan.records;
  auto place = [&](const Instance* inst) { return rec.placeInstance(inst, inst->record); };
  // The last primitive's shading and group, which the next one shares when its
  // attributes and variables' names are the same (the polygons of a mesh).
  const Primitive* last = nullptr;
  std::vector<Job>* lastGroup = nullptr;
  std::map<const SolidTree*, uint32_t> solidTrees;  // where each tree's program starts
  auto solidWord = [&](const Primitive& p) -> uint32_t {
    if (!p.solid || p.solid->tree->program.empty()) return 0;
    auto [at, added] = solidTrees.try_emplace(p.solid->tree.get(),
                                              static_cast<uint32_t>(plan.solidPrograms.size()));
    if (added) {
      const std::vector<uint32_t>& ops = p.solid->tree->program;
      plan.solidPrograms.push_back(static_cast<uint32_t>(ops.size()));
      plan.solidPrograms.insert(plan.solidPrograms.end(), ops.begin(), ops.end());
    }
    return (at->second + 1) << abi::kSolidTreeShift | static_cast<uint32_t>(p.solid->leaf)
                                                          << abi::kSolidLeafShift;
  };
  for (uint32_t si = 0; si < scenes.size(); ++si)
    for (const auto& p : scenes[si]->primitives()) {
      if (last && p.attrs == last->attrs && !lastGroup->back().shading->ownValues &&
          sameVariableNames(p.vars.get(), last->vars.get())) {
        lastGroup->push_back({&p,
                              rec.addObject(p.objectToCamera(), p.attrs->color, p.attrs->opacity),
                              lastGroup->back().shading, solidWord(p), si});
        last = &p;
        continue;
      }
      Shading& j = plan.shadings.emplace_back();
      j.surface = p.attrs->surface ? p.attrs->surface.get() : plan.defaultSurface.get();
      j.displacement = p.attrs->displacement.get();
      j.atmosphere = p.attrs->atmosphere.get();
      // Cs and Os come from the object record, unless a display samples their planes.
      j.variant.uniformColors = !coloursDisplayed;
      j.variant.ngIsN = true;
      if (p.vars) bindPrimVars(*p.vars, j, userPlaneOf, plan.planes, plan.overridden);
      const slc::ShaderInterface& surf = *j.surface->shader;
      j.readsDPdtime = motionDisplayed;
      for (const Instance* i : {j.surface, j.displacement, j.atmosphere})
        if (i && (i->shader->globalsRead & slc::globalBit(slc::Global::dPdtime)))
          j.readsDPdtime = true;
      for (const OutputVar& ov : plan.outputVars) {
        int idx = surf.paramIndex(ov.name);
        bool has = idx >= 0 && surf.params[static_cast<size_t>(idx)].output &&
                   slc::componentCount(surf.params[static_cast<size_t>(idx)].type.base) == ov.comps;
        if (has)
          j.variant.outputPlanes.emplace_back(ov.name, ov.plane);
        else
          for (int c = 0; c < ov.comps; ++c) j.zeroPlanes.push_back(ov.plane + c);
      }
      std::string key = std::to_string(reinterpret_cast<uintptr_t>(&surf)) + "|" +
                        variantKey(j.variant) + shaderKey("/d", j.displacement) +
                        shaderKey("/a", j.atmosphere);
      // Lights are compiled into the kernel only when the surface looks at them.
      if (surf.usesIlluminance || surf.usesAmbient) {
        for (int h : p.attrs->lightsOn) {
          const Instance* li = scenes[si]->lights()[static_cast<size_t>(h)].instance.get();
          if (!li) continue;
          j.lights.push_back(li);
          key += "," + std::to_string(reinterpret_cast<uintptr_t>(li->shader.get()));
        }
      }
      plan.maxLights = std::max(plan.maxLights, j.lights.size());
      j.surfaceBase = place(j.surface);
      if (j.displacement) j.displacementBase = place(j.displacement);
      if (j.atmosphere) j.atmosphereBase = place(j.atmosphere);
      for (auto* l : j.lights) j.lightBases.push_back(place(l));
      j.flags = gridFlags(*p.attrs) | (j.displacement ? abi::kGridFlagDisplaced : 0u);
      lastGroup = &plan.groups[key];
      lastGroup->push_back({&p, rec.addObject(p.objectToCamera(), p.attrs->color, p.attrs->opacity),
                            &j, solidWord(p), si});
      last = &p;
    }
  return plan;
}

}  // namespace slvk
