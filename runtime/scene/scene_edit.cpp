// The previewer's edits of a kept scene: a new camera, new parameter values, lights
// switched on and off (scene.h).
#include <cstring>
#include <map>

#include "scene/scene.h"
#include "shade/instance_record.h"
#include "shade/shader_library.h"
#include "slvk_abi.h"

namespace slvk {

namespace {

glm::mat4 shaderToCurrent(const Instance& inst) {
  glm::mat4 m;
  std::memcpy(&m[0][0], &inst.record[abi::kInstanceToCurrent], 64);
  return m;
}

// The instance again, with `params` and shader space `toCurrent`.
std::shared_ptr<const Instance> rebuild(const Instance& old, const ParamList& params,
                                        const glm::mat4& toCurrent, slc::StringTable& strings,
                                        const std::function<void(const std::string&)>& warn) {
  auto inst = std::make_shared<Instance>(old);
  inst->params = params;
  inst->record = buildInstanceRecord(*old.shader, params, toCurrent, strings, warn);
  return inst;
}

}  // namespace

void Scene::remapInstances(const std::function<std::shared_ptr<const Instance>(
                               const std::shared_ptr<const Instance>&, int)>& f) {
  // Once per instance and light: two lights with the same values share an instance
  // (the scene's cache), and an edit of one must not reach the other.
  std::map<std::pair<const Instance*, int>, std::shared_ptr<const Instance>> done;
  auto map = [&](const std::shared_ptr<const Instance>& i,
                 int light) -> std::shared_ptr<const Instance> {
    if (!i) return i;
    auto& slot = done[{i.get(), light}];
    if (!slot) slot = f(i, light);
    return slot;
  };
  for (size_t h = 0; h < lights_.size(); ++h)
    lights_[h].instance = map(lights_[h].instance, static_cast<int>(h));
  for (size_t h = 0; h < lightsOff_.size(); ++h)
    lightsOff_[h] = map(lightsOff_[h], static_cast<int>(h));
  if (options.imager) options.imager = map(options.imager, -1);
  std::map<const Attributes*, std::shared_ptr<const Attributes>> attrs;
  auto remapped = [&](const std::shared_ptr<const Attributes>& from) {
    auto& a = attrs[from.get()];
    if (!a) {
      auto copy = std::make_shared<Attributes>(*from);
      copy->surface = map(copy->surface, -1);
      copy->displacement = map(copy->displacement, -1);
      copy->atmosphere = map(copy->atmosphere, -1);
      a = copy;
    }
    return a;
  };
  for (Primitive& p : prims_) p.attrs = remapped(p.attrs);
  // What the waiting procedurals will make starts from their attributes.
  for (WaitingProcedural& w : waiting_) w.attrs = remapped(w.attrs);
}

void Scene::moveCamera(const glm::mat4& newWorldToCamera) {
  // Old camera space to the new one.
  glm::mat4 delta = newWorldToCamera * glm::inverse(worldToCamera_);
  PlacementsMoved moved(delta);
  for (Primitive& p : prims_) {
    p.placement = moved(p.placement);
    if (p.motion) {
      auto m = std::make_shared<Primitive::Motion>(*p.motion);
      m->closeObjectToCamera = delta * m->closeObjectToCamera;
      p.motion = std::move(m);
    }
  }
  for (WaitingProcedural& w : waiting_) w.open = delta * w.open, w.close = delta * w.close;
  for (auto& [name, m] : coordSys_) m = delta * m;
  worldToCamera_ = newWorldToCamera;
  auto w = [&](const std::string& m) { warn(m); };
  remapInstances(
      [&](const std::shared_ptr<const Instance>& i, int) -> std::shared_ptr<const Instance> {
        return rebuild(*i, i->params, delta * shaderToCurrent(*i), shaders_.strings(), w);
      });
}

int Scene::editInstances(const std::function<bool(const Instance&, int light)>& pick,
                         const ParamList& params) {
  int changed = 0;
  auto w = [&](const std::string& m) { warn(m); };
  remapInstances(
      [&](const std::shared_ptr<const Instance>& i, int light) -> std::shared_ptr<const Instance> {
        if (!pick(*i, light)) return i;
        ParamList merged = i->params;
        for (const ParamValue& p : params) {
          bool replaced = false;
          for (ParamValue& q : merged)
            if (q.name == p.name) q = p, replaced = true;
          if (!replaced) merged.push_back(p);
        }
        ++changed;
        return rebuild(*i, merged, shaderToCurrent(*i), shaders_.strings(), w);
      });
  return changed;
}

int Scene::replaceShader(const std::string& name,
                         std::shared_ptr<const slc::ShaderInterface> shader) {
  int changed = 0;
  auto w = [&](const std::string& m) { warn(m); };
  remapInstances(
      [&](const std::shared_ptr<const Instance>& i, int) -> std::shared_ptr<const Instance> {
        if (i->shader->name != name || i->shader->cls != shader->cls) return i;
        auto inst = std::make_shared<Instance>(*i);
        inst->shader = shader;
        inst->record =
            buildInstanceRecord(*shader, i->params, shaderToCurrent(*i), shaders_.strings(), w);
        ++changed;
        return inst;
      });
  return changed;
}

void Scene::setLightOn(int handle, bool on) {
  if (handle < 0 || handle >= static_cast<int>(lights_.size())) return;
  size_t h = static_cast<size_t>(handle);
  if (lightsOff_.size() < lights_.size()) lightsOff_.resize(lights_.size());
  if (!on && lights_[h].instance)
    lightsOff_[h] = std::move(lights_[h].instance), lights_[h].instance = nullptr;
  if (on && lightsOff_[h]) lights_[h].instance = std::move(lightsOff_[h]), lightsOff_[h] = nullptr;
}

bool Scene::lightOn(int handle) const {
  return handle >= 0 && handle < static_cast<int>(lights_.size()) &&
         lights_[static_cast<size_t>(handle)].instance != nullptr;
}

}  // namespace slvk
