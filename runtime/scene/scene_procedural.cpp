// Procedural primitives: expanded now, or kept waiting for a bucket to reach their
// bound (the renderer's render/procedurals.h expands them then, each into a scene of
// its own that starts where the procedural was given).
#include "scene/scene.h"

namespace slvk {

void Scene::procedural(const float bound[6], ExpandProcedural expand) {
  RasterBox box = rasterBox(bound);
  if (!box.visible(options)) return;  // it would reach no bucket
  float detail = box.area();
  // Inside an object definition, a motion block or a solid, or under a transform that
  // moves through more than two times, it is expanded at once: what it makes belongs to
  // them as they stand now.
  if (!inWorld_ || defining_ >= 0 || motion_ || solids_.open() || !ctmInner_.empty()) {
    attributeBegin();
    expand(*this, detail);
    attributeEnd();
    return;
  }
  WaitingProcedural w;
  w.lo = {bound[0], bound[2], bound[4]};
  w.hi = {bound[1], bound[3], bound[5]};
  w.open = ctm_;
  w.close = ctmClose_;
  w.attrs = attrStack_.back();
  w.detail = detail;
  w.where = where;
  w.expand = std::move(expand);
  waiting_.push_back(std::move(w));
  primitivesChanged();
}

std::unique_ptr<Scene> Scene::expandWaiting(size_t i) const {
  const WaitingProcedural& w = waiting_.at(i);
  auto c = std::make_unique<Scene>(shaders_, warn_);
  c->options = options;
  c->where = w.where;
  c->inWorld_ = true;
  c->frame_ = frame_;
  c->policy_ = policy_;
  c->declarations_ = declarations_;
  c->worldToCamera_ = worldToCamera_;
  c->worldToCameraClose_ = worldToCameraClose_;
  c->coordSys_ = coordSys_;
  c->lights_ = lights_;
  c->lightsOff_ = lightsOff_;
  c->objects_ = objects_;
  c->instanceCache_ = instanceCache_;
  c->attrStack_ = {std::make_shared<Attributes>(*w.attrs)};
  c->ctm_ = w.open;
  c->ctmClose_ = w.close;
  c->attributeBegin();
  w.expand(*c, w.detail);
  c->attributeEnd();
  if (c->solids_.open()) {
    c->warn("SolidBegin without SolidEnd in a procedural; the solid is closed");
    while (c->solids_.open()) c->solids_.end();
  }
  c->primitivesChanged();
  return c;
}

}  // namespace slvk
