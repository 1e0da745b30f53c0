#include "scene/scene.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>

#include "core/filters.h"
#include "core/memory.h"
#include "core/numbers.h"
#include "geom/curves.h"
#include "geom/particles.h"
#include "geom/triangulate.h"
#include "scene/aov.h"
#include "shade/instance_record.h"
#include "shade/shader_library.h"

namespace slvk {

namespace {

// Display modes: rgb, rgba, z, a and their combinations, or the name of an output
// variable: a global ("N", "P", "s", ...) or a surface shader's output parameter (the
// renderer looks for it).
bool displayModeKnown(const std::string& mode) {
  if (isColorMode(mode) || aovPlanes(mode).first >= 0) return true;
  if (mode.empty() || std::isdigit(static_cast<unsigned char>(mode[0]))) return false;
  for (char c : mode)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

}  // namespace

Scene::Scene(ShaderLibrary& shaders, MessageSink warn) : shaders_(shaders), warn_(std::move(warn)) {
  attrStack_.push_back(std::make_shared<Attributes>());
}

// The positions of a primitive: "P", or "Pw" (homogeneous, divided by w), or "Pz"
// (heights over the unit square, on a grid of `nu` by `nv` points; patches only).
// Rational bicubic patches are approximated by dividing their control points.
std::vector<glm::vec3> primitivePoints(const ParamList& params, int nu, int nv) {
  std::vector<glm::vec3> v;
  if (const ParamValue* p = findParam(params, "P")) {
    for (size_t i = 0; i + 2 < p->floats.size(); i += 3)
      v.emplace_back(p->floats[i], p->floats[i + 1], p->floats[i + 2]);
  } else if (const ParamValue* pw = findParam(params, "Pw")) {
    for (size_t i = 0; i + 3 < pw->floats.size(); i += 4) {
      float w = pw->floats[i + 3] != 0 ? pw->floats[i + 3] : 1.f;
      v.emplace_back(pw->floats[i] / w, pw->floats[i + 1] / w, pw->floats[i + 2] / w);
    }
  } else if (const ParamValue* pz = findParam(params, "Pz"); pz && nu > 1 && nv > 1) {
    for (size_t i = 0; i < pz->floats.size(); ++i) {
      int x = static_cast<int>(i) % nu, y = static_cast<int>(i) / nu;
      v.emplace_back(static_cast<float>(x) / static_cast<float>(nu - 1),
                     static_cast<float>(y) / static_cast<float>(nv - 1), pz->floats[i]);
    }
  }
  return v;
}

glm::mat4 cameraToScreen(const Options& o) {
  if (!o.perspective) return glm::mat4(1.f);
  float f = 1.f / std::tan(glm::radians(o.fov) * 0.5f);
  // Screen (x, y) = f * (x, y) / z; w = z. Depth (z) is kept in raster .z by the hider.
  glm::mat4 m(0.f);
  m[0][0] = f;
  m[1][1] = f;
  m[2][2] = 1.f;
  m[2][3] = 1.f;
  return m;
}

glm::mat4 screenToRaster(const Options& o) {
  float frame = o.frameAspect > 0
                    ? o.frameAspect
                    : static_cast<float>(o.xres) * o.pixelAspect / static_cast<float>(o.yres);
  float l, r, b, t;
  if (o.screenWindowSet) {
    l = o.screen[0], r = o.screen[1], b = o.screen[2], t = o.screen[3];
  } else if (frame >= 1) {
    l = -frame, r = frame, b = -1, t = 1;
  } else {
    l = -1, r = 1, b = -1 / frame, t = 1 / frame;
  }
  glm::mat4 sr(1.f);
  sr[0][0] = static_cast<float>(o.xres) / (r - l);
  sr[3][0] = -l * sr[0][0];
  sr[1][1] = -static_cast<float>(o.yres) / (t - b);
  sr[3][1] = t * static_cast<float>(o.yres) / (t - b);
  return sr;
}

Scene::RasterBox Scene::rasterBox(const glm::vec3& lo, const glm::vec3& hi) const {
  RasterBox box;
  glm::mat4 m = screenToRaster(options) * cameraToScreen(options) * ctm_;
  int behind = 0;
  for (int c = 0; c < 8; ++c) {
    glm::vec4 p((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z, 1.f);
    float z = (ctm_ * p).z;
    if (z > options.far && options.far > 0) ++box.beyond;
    if (options.perspective && z <= options.near) {
      ++behind;
      continue;
    }
    glm::vec4 r = m * p;
    glm::vec2 q(r.x / r.w, r.y / r.w);
    box.lo = glm::min(box.lo, q), box.hi = glm::max(box.hi, q);
  }
  box.crossesEye = behind > 0;
  box.allBehind = behind == 8;
  return box;
}

bool Scene::RasterBox::visible(const Options& o) const {
  if (allBehind || beyond == 8) return false;
  if (crossesEye) return true;
  return hi.x >= 0 && lo.x <= static_cast<float>(o.xres) && hi.y >= 0 &&
         lo.y <= static_cast<float>(o.yres);
}

float Scene::RasterBox::area() const {
  if (crossesEye) return 1e38f;  // RI_INFINITY: as near as can be
  return std::max(0.f, hi.x - lo.x) * std::max(0.f, hi.y - lo.y);
}

void Scene::warn(const std::string& msg) const {
  if (warn_) warn_((where.empty() ? "" : where + ": ") + "warning: " + msg);
}

void Scene::error(const std::string& msg) {
  ++errors_;
  if (policy_ != Policy::Ignore && warn_)
    warn_((where.empty() ? "" : where + ": ") + "error: " + msg);
  if (policy_ == Policy::Abort && !aborted_) {
    aborted_ = true;
    if (warn_) warn_("ErrorHandler \"abort\": the rest of the scene is not rendered");
  }
}

void Scene::errorHandler(const std::string& policy) {
  if (policy == "ignore")
    policy_ = Policy::Ignore;
  else if (policy == "print")
    policy_ = Policy::Print;
  else if (policy == "abort")
    policy_ = Policy::Abort;
  else
    warn("unknown ErrorHandler '" + policy + "', using print");
}

void Scene::frameBegin(int number) {
  frameOptions_.push_back(options);
  frame_ = number;
}

void Scene::frameEnd() {
  if (frameOptions_.empty()) {
    error("FrameEnd without FrameBegin");
    return;
  }
  options = frameOptions_.back();
  frameOptions_.pop_back();
}

Attributes& Scene::attr() {
  // Primitives keep the attributes they were made with: copy before a change.
  auto& top = attrStack_.back();
  if (top.use_count() > 1) top = std::make_shared<Attributes>(*top);
  return *top;
}

void Scene::format(int x, int y, float aspect) {
  if (x <= 0 || y <= 0) {
    warn("Format needs a positive resolution");
    return;
  }
  // The frame's float image alone takes 20 bytes a pixel (rgba and depth).
  if (x > kMaxResolution || y > kMaxResolution ||
      static_cast<double>(x) * y > static_cast<double>(kMaxPixels)) {
    error("Format " + std::to_string(x) + " " + std::to_string(y) + " is past the limits (" +
          std::to_string(kMaxResolution) + " pixels a side, " + std::to_string(kMaxPixels) +
          " in all); keeping " + std::to_string(options.xres) + " " + std::to_string(options.yres));
    return;
  }
  options.xres = x;
  options.yres = y;
  options.pixelAspect = aspect > 0 ? aspect : 1.f;
}

void Scene::projection(const std::string& name, const ParamList& params) {
  if (name == "perspective") {
    options.perspective = true;
    if (auto* fov = findParam(params, "fov"); fov && !fov->floats.empty())
      options.fov = fov->floats[0];
  } else if (name == "orthographic") {
    options.perspective = false;
  } else {
    warn("unknown projection '" + name + "', using orthographic");
    options.perspective = false;
  }
  // The camera transform starts after the projection.
  ctm_ = ctmClose_ = glm::mat4(1.f);
  ctmInner_.clear();
}

void Scene::clipping(float n, float f) {
  if (n <= 0 || f <= n) {
    warn("Clipping needs 0 < near < far");
    return;
  }
  options.near = n;
  options.far = f;
}

void Scene::screenWindow(float l, float r, float b, float t) {
  options.screenWindowSet = true;
  options.screen[0] = l;
  options.screen[1] = r;
  options.screen[2] = b;
  options.screen[3] = t;
}

void Scene::pixelSamples(float x, float y) {
  options.samplesX = std::clamp(saturatingInt(std::round(x)), 1, 16);
  options.samplesY = std::clamp(saturatingInt(std::round(y)), 1, 16);
}

void Scene::pixelFilter(const std::string& name, float xw, float yw) {
  if (pixelFilterIndex(name) < 0) {
    warn("unknown pixel filter '" + name + "', using " + kPixelFilters[kDefaultPixelFilter]);
    options.filter = kPixelFilters[kDefaultPixelFilter];
  } else {
    options.filter = name;
  }
  options.filterWidth[0] = std::max(xw, 0.01f);
  options.filterWidth[1] = std::max(yw, 0.01f);
}

void Scene::display(const std::string& name, const std::string& type, const std::string& mode,
                    const ParamList& params) {
  Options::Display d;
  bool add = !name.empty() && name[0] == '+';
  d.name = add ? name.substr(1) : name;
  d.type = type;
  d.mode = mode;
  // An output variable may be declared inline, as DisplayChannel names it: "float
  // myval", "varying color diffuse"; the name is the mode.
  if (mode.find(' ') != std::string::npos) {
    ParamValue decl = makeParam(mode);
    if (decl.name.empty() || decl.decl.empty())
      warn("display mode '" + mode + "' is not a declaration such as \"float myval\"");
    else
      d.mode = decl.name;
  }
  if (!displayModeKnown(d.mode)) {
    warn("display mode '" + mode + "' is not supported, using rgba");
    d.mode = "rgba";
  }
  for (const ParamValue& p : params) {
    if (p.name == "quantize" && p.floats.size() == 4) {
      d.ownQuantize = true;
      d.quantZero = p.floats[0], d.quantOne = p.floats[1];
      d.quantMin = p.floats[2], d.quantMax = p.floats[3];
    } else if (p.name == "dither" && p.floats.size() == 1) {
      d.dither = std::max(p.floats[0], 0.f);
    } else if (p.name == "quantize" || p.name == "dither") {
      warn("Display \"" + d.name + "\": \"" + p.name + "\" takes " +
           (p.name == "quantize" ? "[zero one min max]" : "one amplitude") + "; ignored");
    }
  }
  if (!add) options.displays.clear();
  options.displays.push_back(d);
}

void Scene::cropWindow(float xmin, float xmax, float ymin, float ymax) {
  xmin = std::clamp(xmin, 0.f, 1.f), xmax = std::clamp(xmax, 0.f, 1.f);
  ymin = std::clamp(ymin, 0.f, 1.f), ymax = std::clamp(ymax, 0.f, 1.f);
  if (xmin >= xmax || ymin >= ymax) {
    warn("CropWindow is empty, ignored");
    return;
  }
  options.crop[0] = xmin, options.crop[1] = xmax, options.crop[2] = ymin, options.crop[3] = ymax;
}

void Scene::option(const std::string& name, const ParamList& params) {
  for (const ParamValue& p : params) {
    std::string key = name + ":" + p.name;
    if (key == "limits:bucketsize" && p.floats.size() >= 2) {
      options.bucketSize[0] = std::clamp(saturatingInt(p.floats[0]), 0, kMaxResolution);
      options.bucketSize[1] = std::clamp(saturatingInt(p.floats[1]), 0, kMaxResolution);
    } else if (key == "hider:occlusion" && !p.floats.empty()) {
      options.occlusionCulling = p.floats[0] != 0;
    } else if (key == "limits:shaderloops" && !p.floats.empty()) {
      options.shaderLoops = std::clamp(saturatingInt(p.floats[0]), 1, 1 << 30);
    } else if (key == "limits:gridsize" && !p.floats.empty()) {
      options.gridSize = std::clamp(saturatingInt(p.floats[0]), 4, 256);
    } else if (key == "limits:texturememory" && !p.floats.empty()) {
      options.textureMemoryKB =
          std::isnan(p.floats[0]) ? 0 : static_cast<size_t>(std::clamp(p.floats[0], 0.f, 1e12f));
    } else if (key == "limits:memory" && !p.floats.empty()) {
      options.memoryLimitMB =
          std::isnan(p.floats[0]) ? 0 : static_cast<size_t>(std::clamp(p.floats[0], 0.f, 1e9f));
    } else if (key == "searchpath:texture" && !p.strings.empty()) {
      options.textureSearchPath = p.strings[0];
    } else if (key == "shadow:bias" && !p.floats.empty()) {
      options.shadowBias = std::max(0.f, p.floats[0]);
    } else if (key == "searchpath:shader" && !p.strings.empty()) {
      shaders_.setSearchPath(p.strings[0]);
    } else {
      warn("Option \"" + name + "\" \"" + p.name + "\" is not known to slvk, ignored");
    }
  }
}

void Scene::attribute(const std::string& name, const ParamList& params) {
  for (const ParamValue& p : params) {
    std::string key = name + ":" + p.name;
    if (key == "displacementbound:sphere" && !p.floats.empty()) {
      attr().displacementBound = std::max(0.f, p.floats[0]);
    } else if (key == "displacementbound:coordinatesystem" && !p.strings.empty()) {
      attr().boundSpace = p.strings[0];
    } else if (name == "identifier") {
      // Names for messages; nothing to render.
    } else {
      warn("Attribute \"" + name + "\" \"" + p.name + "\" is not known to slvk, ignored");
    }
  }
}

void Scene::exposure(float gain, float gamma) {
  options.gain = gain;
  options.gamma = gamma > 0 ? gamma : 1.f;
}

void Scene::quantize(const std::string& type, float one, float mn, float mx, float dither) {
  if (type != "rgba") return;  // "z" quantisation comes with depth output
  options.quantOne = one;
  options.quantMin = mn;
  options.quantMax = mx;
  options.dither = dither;
}

void Scene::worldBegin() {
  if (inWorld_) {
    warn("WorldBegin inside a world block ignored");
    return;
  }
  inWorld_ = true;
  worldToCamera_ = ctm_;
  worldToCameraClose_ = ctmClose_;  // a camera moving in a motion block blurs the world
  coordSys_["world"] = worldToCamera_;
  prims_.clear();
  waiting_.clear();
  primitivesChanged();
}

void Scene::worldEnd() {
  if (!inWorld_) {
    warn("WorldEnd without WorldBegin");
    return;
  }
  inWorld_ = false;
  if (solids_.open()) {
    warn("SolidBegin without SolidEnd at WorldEnd; the solid is closed");
    while (solids_.open()) solids_.end();
  }
  if (render_ && !aborted_) render_(*this);
  prims_.clear();
  waiting_.clear();  // (a procedural of the Ri binding is freed here)
  primitivesChanged();
  lights_.clear();
  attrStack_.resize(1);
  xformStack_.clear();
}

void Scene::attributeBegin() {
  attrStack_.push_back(std::make_shared<Attributes>(*attrStack_.back()));
  xformStack_.push_back({ctm_, ctmClose_, ctmInner_});
}

void Scene::attributeEnd() {
  if (attrStack_.size() <= 1) {
    warn("AttributeEnd without AttributeBegin");
    return;
  }
  attrStack_.pop_back();
  if (!xformStack_.empty()) {
    ctm_ = xformStack_.back().open;
    ctmClose_ = xformStack_.back().close;
    ctmInner_ = std::move(xformStack_.back().inner);
    xformStack_.pop_back();
  }
}

void Scene::transformBegin() { xformStack_.push_back({ctm_, ctmClose_, ctmInner_}); }
void Scene::transformEnd() {
  if (xformStack_.empty()) {
    warn("TransformEnd without TransformBegin");
    return;
  }
  ctm_ = xformStack_.back().open;
  ctmClose_ = xformStack_.back().close;
  ctmInner_ = std::move(xformStack_.back().inner);
  xformStack_.pop_back();
}

// The absolute transforms start from the camera at the time they are for: an Identity
// in a world seen by a moving camera still moves.
void Scene::identity() {
  applyTransform([&](const glm::mat4&, bool close) {
    if (!inWorld_) return glm::mat4(1.f);
    return close ? worldToCameraClose_ : worldToCamera_;
  });
}
void Scene::transform(const glm::mat4& t) {
  applyTransform([&](const glm::mat4&, bool close) {
    if (!inWorld_) return t;
    return (close ? worldToCameraClose_ : worldToCamera_) * t;
  });
}
void Scene::concatTransform(const glm::mat4& t) {
  applyTransform([&](const glm::mat4& m, bool) { return m * t; });
}
void Scene::translate(float x, float y, float z) {
  applyTransform([&](const glm::mat4& m, bool) { return glm::translate(m, {x, y, z}); });
}
void Scene::rotate(float a, float x, float y, float z) {
  if (x == 0 && y == 0 && z == 0) {
    warn("Rotate about a zero axis ignored");
    // Inside a motion block it still holds its time: the axis of no rotation.
    if (motion_) applyTransform([](const glm::mat4& m, bool) { return m; });
    return;
  }
  applyTransform([&](const glm::mat4& m, bool) {
    return glm::rotate(m, glm::radians(a), glm::vec3(x, y, z));
  });
}
void Scene::scale(float x, float y, float z) {
  applyTransform([&](const glm::mat4& m, bool) { return glm::scale(m, {x, y, z}); });
}
void Scene::coordinateSystem(const std::string& name) { coordSys_[name] = ctm_; }

void Scene::coordSysTransform(const std::string& name) {
  if (name == "camera") {
    applyTransform([](const glm::mat4&, bool) { return glm::mat4(1.f); });
  } else if (auto it = coordSys_.find(name); it != coordSys_.end()) {
    glm::mat4 sys = it->second;
    applyTransform([sys](const glm::mat4&, bool) { return sys; });
  } else {
    error("CoordSysTransform: no coordinate system \"" + name + "\"");
  }
}

bool Scene::transformPoints(const std::string& from, const std::string& to,
                            std::vector<glm::vec3>& pts) {
  // Each named space as its matrix to camera space; "object" is the current transform.
  auto toCamera = [&](const std::string& n, glm::mat4& m) {
    if (n == "camera")
      m = glm::mat4(1.f);
    else if (n == "object")
      m = ctm_;
    else if (n == "current")
      m = glm::mat4(1.f);  // slvk's current space is camera space
    else if (auto it = coordSys_.find(n); it != coordSys_.end())
      m = it->second;
    else
      return false;
    return true;
  };
  glm::mat4 a, b;
  if (!toCamera(from, a) || !toCamera(to, b)) return false;
  glm::mat4 m = glm::inverse(b) * a;
  for (auto& p : pts) p = glm::vec3(m * glm::vec4(p, 1.f));
  return true;
}

void Scene::textureCoordinates(const float st[8]) {
  attr().textureCoordinatesSet = true;
  std::copy(st, st + 8, attr().textureCoordinates);
}

void Scene::detail(const float b[6]) {
  Attributes& a = attr();
  a.detailSet = true;
  for (int k = 0; k < 8; ++k)
    a.detailCorners[k] = glm::vec3(
        ctm_ * glm::vec4(b[(k & 1) ? 1 : 0], b[(k & 2) ? 3 : 2], b[(k & 4) ? 5 : 4], 1.f));
}

void Scene::detailRange(float minVisible, float lowerTransition, float upperTransition,
                        float maxVisible) {
  if (!(minVisible <= lowerTransition && lowerTransition <= upperTransition &&
        upperTransition <= maxVisible)) {
    error("DetailRange needs minvisible <= lowertransition <= uppertransition <= maxvisible");
    return;
  }
  Attributes& a = attr();
  a.detailRangeSet = true;
  a.detailRange[0] = minVisible, a.detailRange[1] = lowerTransition;
  a.detailRange[2] = upperTransition, a.detailRange[3] = maxVisible;
}

void Scene::shutter(float open, float close) {
  options.shutter[0] = open;
  options.shutter[1] = close;
}

void Scene::depthOfField(float fstop, float focalLength, float focalDistance) {
  options.fstop = fstop;
  options.focalLength = focalLength;
  options.focalDistance = focalDistance;
}

void Scene::frameAspectRatio(float aspect) {
  if (aspect <= 0) {
    error("FrameAspectRatio must be positive");
    return;
  }
  options.frameAspect = aspect;
}

std::shared_ptr<const Instance> Scene::makeInstance(const std::string& name, slc::ShaderClass cls,
                                                    const ParamList& params) {
  std::string error;
  auto shader = shaders_.find(name, error);
  if (!shader) {
    warn(error);
    return nullptr;
  }
  if (std::string w = shaders_.takeWarnings(name); !w.empty()) {
    while (!w.empty() && w.back() == '\n') w.pop_back();
    warn(w);  // the compiler's warnings, once per shader
  }
  if (shader->cls != cls) {
    warn("shader '" + name + "' is a " + slc::className(shader->cls) + " shader, not a " +
         slc::className(cls) + " shader");
    return nullptr;
  }
  auto t0 = std::chrono::steady_clock::now();
  ++instanceProbes_;
  std::vector<uint32_t> record = buildInstanceRecord(*shader, params, ctm_, shaders_.strings(),
                                                     [&](const std::string& m) { warn(m); });
  // The record holds the shader space and every given value: it is the cache key.
  std::string key =
      name + '\0' + std::string(reinterpret_cast<const char*>(record.data()), record.size() * 4);
  auto& slot = instanceCache_[key];
  if (!slot) {
    auto inst = std::make_shared<Instance>();
    inst->shader = shader;
    inst->record = std::move(record);
    inst->params = params;
    slot = inst;
  }
  instanceSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return slot;
}

void Scene::surface(const std::string& name, const ParamList& params) {
  attr().surface = makeInstance(name, slc::ShaderClass::Surface, params);
}

void Scene::atmosphere(const std::string& name, const ParamList& params) {
  attr().atmosphere = makeInstance(name, slc::ShaderClass::Volume, params);
}

void Scene::imager(const std::string& name, const ParamList& params) {
  options.imager = makeInstance(name, slc::ShaderClass::Imager, params);
}

void Scene::displacement(const std::string& name, const ParamList& params) {
  attr().displacement = makeInstance(name, slc::ShaderClass::Displacement, params);
}

int Scene::lightSource(const std::string& name, const ParamList& params) {
  auto inst = makeInstance(name, slc::ShaderClass::Light, params);
  int handle = static_cast<int>(lights_.size());
  lights_.push_back({inst, handle});  // the front end may give it its own number
  illuminate(handle, inst != nullptr);
  return handle;
}

void Scene::illuminate(int light, bool on) {
  if (light < 0 || light >= static_cast<int>(lights_.size())) {
    warn("Illuminate: no light " + std::to_string(light));
    return;
  }
  auto& v = attr().lightsOn;
  auto it = std::lower_bound(v.begin(), v.end(), light);
  bool present = it != v.end() && *it == light;
  if (on && !present && lights_[static_cast<size_t>(light)].instance) v.insert(it, light);
  if (!on && present) v.erase(it);
}

void Scene::shadingInterpolation(const std::string& type) {
  if (type == "constant" || type == "smooth")
    attr().constantShading = type == "constant";
  else
    warn("unknown shading interpolation '" + type + "'");
}

void Scene::orientation(const std::string& o) {
  // "outside" (= "lh", the default of left-handed camera space) keeps dPdu x dPdv.
  if (o == "outside" || o == "lh")
    attr().flipOrientation = false;
  else if (o == "inside" || o == "rh")
    attr().flipOrientation = true;
  else
    warn("unknown orientation '" + o + "'");
}

void Scene::basis(const geom::BasisMatrix& u, int ustep, const geom::BasisMatrix& v, int vstep) {
  Attributes& a = attr();
  a.ubasis = u;
  a.vbasis = v;
  a.ustep = std::max(1, ustep);
  a.vstep = std::max(1, vstep);
}

std::shared_ptr<const glm::mat4> Scene::currentPlacement() {
  if (!placement_ || *placement_ != ctm_) placement_ = std::make_shared<const glm::mat4>(ctm_);
  return placement_;
}

void Scene::addPrimitive(std::shared_ptr<const geom::Surface> s,
                         std::shared_ptr<const geom::PrimVars> vars) {
  const char* kind = currentRequest ? currentRequest : "primitive";
  Primitive p{std::move(s), nullptr, attrStack_.back(), std::move(vars), kind};
  if (motion_) {
    motionTime(false);
    motion_->prims.back().push_back(std::move(p));
    return;
  }
  placePrimitive(std::move(p));
}

void Scene::placePrimitive(Primitive p, const ShapeAt& shapeAt,
                           const std::vector<float>& shapeTimes) {
  if (defining_ < 0 && !inWorld_) {
    warn("geometry outside WorldBegin/WorldEnd ignored");
    return;
  }
  if (!memoryLeft()) return;
  std::shared_ptr<const SolidLeaf> solid = defining_ >= 0 ? nullptr : currentSolid();
  auto store = [&](Primitive&& q) {
    if (defining_ >= 0) {
      objects_[defining_].prims.push_back(std::move(q));
    } else {
      q.solid = solid;
      prims_.push_back(std::move(q));
    }
  };
  if (ctmInner_.empty() && shapeTimes.empty()) {
    // Most primitives: one stretch, the whole shutter (no copies: a mesh makes many).
    std::shared_ptr<const geom::Surface> atClose = p.surface;
    if (shapeAt) p.surface = shapeAt(0.f), atClose = shapeAt(1.f);
    p.placement = currentPlacement();
    p.motion = nullptr;
    if (atClose != p.surface || ctmClose_ != ctm_)
      p.motion = std::make_shared<Primitive::Motion>(
          Primitive::Motion{std::move(atClose), ctmClose_, {0.f, 1.f}});
    store(std::move(p));
    if (defining_ < 0) primitivesChanged();
    return;
  }
  std::vector<float> cuts{0.f, 1.f};
  for (const auto& key : ctmInner_) cuts.push_back(key.first);
  for (float t : shapeTimes)
    if (t > 0 && t < 1) cuts.push_back(t);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  auto shape = [&](float t) { return shapeAt ? shapeAt(t) : p.surface; };
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    Primitive q = p;
    q.surface = shape(cuts[i]);
    q.placement = std::make_shared<const glm::mat4>(ctmAt(cuts[i]));
    std::shared_ptr<const geom::Surface> closeShape = shape(cuts[i + 1]);
    glm::mat4 closePlace = ctmAt(cuts[i + 1]);
    // One of several stretches moves even where it stands still: it is seen only by the
    // samples of its own times.
    q.motion = std::make_shared<Primitive::Motion>(
        Primitive::Motion{std::move(closeShape), closePlace, {cuts[i], cuts[i + 1]}});
    store(std::move(q));
  }
  if (defining_ < 0) primitivesChanged();
}

void Scene::sphere(float radius, float zmin, float zmax, float thetamax) {
  addPrimitive(std::make_shared<geom::Sphere>(radius, zmin, zmax, thetamax));
}

void Scene::quadric(std::shared_ptr<const geom::Surface> s, const ParamList& params) {
  // A quadric's varying variables sit at its parametric corners.
  auto vars = primVars(params, VarCounts{1, 4, 4, 4}, "quadric");
  Corners c;
  c.varying = c.vertex = c.faceVarying = {0, 1, 2, 3};
  addPrimitive(std::move(s), pickCorners(vars, c));
}

std::vector<VarInput> Scene::primVars(const ParamList& params, const VarCounts& counts,
                                      const std::string& what) {
  auto vars = readPrimVars(params, declarations_, [this](const std::string& m) { warn(m); });
  checkCounts(vars, counts, what, [this](const std::string& m) { warn(m); });
  return vars;
}

void Scene::polygon(const ParamList& params) {
  auto P = primitivePoints(params);
  if (P.size() < 3) {
    warn("Polygon needs \"P\" with at least 3 points");
    return;
  }
  auto vars = primVars(params, VarCounts{1, P.size(), P.size(), P.size()}, "Polygon");
  std::vector<int> vidx(P.size());
  for (size_t i = 0; i < P.size(); ++i) vidx[i] = static_cast<int>(i);
  polygonPoints(P, vars, vidx, 0, 0);
}

void Scene::pointsPolygons(const std::vector<int>& nverts, const std::vector<int>& verts,
                           const ParamList& params) {
  auto P = primitivePoints(params);
  auto vars = primVars(params, VarCounts{nverts.size(), P.size(), P.size(), verts.size()},
                       "PointsPolygons");
  size_t at = 0;
  int face = 0;
  if (defining_ < 0 && inWorld_) prims_.reserve(prims_.size() + nverts.size());  // one growth
  std::vector<glm::vec3> pts;  // a face's, reused (two allocations a face otherwise)
  std::vector<int> vidx;
  for (int n : nverts) {
    if (n < 3 || at + static_cast<size_t>(n) > verts.size()) {
      warn("PointsPolygons: a face needs at least 3 vertices and nverts must match verts");
      return;
    }
    pts.clear();
    for (int k = 0; k < n; ++k) {
      int idx = verts[at + static_cast<size_t>(k)];
      if (idx < 0 || static_cast<size_t>(idx) >= P.size()) {
        warn("PointsPolygons: vertex index " + std::to_string(idx) + " is not in \"P\"");
        return;
      }
      pts.push_back(P[static_cast<size_t>(idx)]);
    }
    vidx.assign(verts.begin() + static_cast<long>(at), verts.begin() + static_cast<long>(at) + n);
    polygonPoints(pts, vars, vidx, static_cast<int>(at), face++);
    at += static_cast<size_t>(n);
  }
}

void Scene::generalLoops(const std::vector<std::vector<glm::vec3>>& loops,
                         const std::vector<VarInput>& vars, const std::vector<int>& vidx, int fv,
                         int face) {
  std::vector<glm::vec3> all;
  for (const auto& l : loops) all.insert(all.end(), l.begin(), l.end());
  auto tris = geom::triangulate(loops);
  if (tris.empty()) {
    warn("GeneralPolygon: the polygon is degenerate or its holes cannot be bridged");
    return;
  }
  glm::vec3 n = geom::newellNormal(loops[0]);  // shared by every triangle
  for (const auto& t : tris) {
    // A triangle's corners (0,0), (1,0), (0,1), (1,1) are its vertices a, b, a, c.
    Corners c;
    c.uniform = face;
    c.varying = c.vertex = {vidx[static_cast<size_t>(t[0])], vidx[static_cast<size_t>(t[1])],
                            vidx[static_cast<size_t>(t[0])], vidx[static_cast<size_t>(t[2])]};
    c.faceVarying = {fv + t[0], fv + t[1], fv + t[0], fv + t[2]};
    addPrimitive(std::make_shared<geom::PolygonTriangle>(all[static_cast<size_t>(t[0])],
                                                         all[static_cast<size_t>(t[1])],
                                                         all[static_cast<size_t>(t[2])], n),
                 pickCorners(vars, c));
  }
}

void Scene::generalPolygon(const std::vector<int>& nverts, const ParamList& params) {
  auto P = primitivePoints(params);
  std::vector<std::vector<glm::vec3>> loops;
  size_t at = 0;
  for (int n : nverts) {
    if (n < 3 || at + static_cast<size_t>(n) > P.size()) {
      warn("GeneralPolygon: loops need at least 3 points each, and nverts must match \"P\"");
      return;
    }
    loops.emplace_back(P.begin() + static_cast<long>(at), P.begin() + static_cast<long>(at + n));
    at += static_cast<size_t>(n);
  }
  auto vars = primVars(params, VarCounts{1, P.size(), P.size(), P.size()}, "GeneralPolygon");
  std::vector<int> vidx(P.size());
  for (size_t i = 0; i < P.size(); ++i) vidx[i] = static_cast<int>(i);
  if (!loops.empty()) generalLoops(loops, vars, vidx, 0, 0);
}

void Scene::pointsGeneralPolygons(const std::vector<int>& nloops, const std::vector<int>& nverts,
                                  const std::vector<int>& verts, const ParamList& params) {
  auto P = primitivePoints(params);
  auto vars = primVars(params, VarCounts{nloops.size(), P.size(), P.size(), verts.size()},
                       "PointsGeneralPolygons");
  size_t loop = 0, at = 0;
  int face = 0;
  for (int nl : nloops) {
    std::vector<std::vector<glm::vec3>> loops;
    std::vector<int> vidx;
    size_t first = at;
    for (int l = 0; l < nl; ++l, ++loop) {
      if (loop >= nverts.size() || nverts[loop] < 3 ||
          at + static_cast<size_t>(nverts[loop]) > verts.size()) {
        warn("PointsGeneralPolygons: nloops, nverts and verts do not match");
        return;
      }
      loops.emplace_back();
      for (int k = 0; k < nverts[loop]; ++k) {
        int idx = verts[at++];
        if (idx < 0 || static_cast<size_t>(idx) >= P.size()) {
          warn("PointsGeneralPolygons: vertex index " + std::to_string(idx) + " is not in \"P\"");
          return;
        }
        loops.back().push_back(P[static_cast<size_t>(idx)]);
        vidx.push_back(idx);
      }
    }
    if (!loops.empty()) generalLoops(loops, vars, vidx, static_cast<int>(first), face);
    ++face;
  }
}

void Scene::objectBegin(int id) {
  if (defining_ >= 0) {
    warn("ObjectBegin inside an object definition ignored");
    return;
  }
  defining_ = id;
  objects_[id] = {ctm_, {}};
}

void Scene::objectEnd() {
  if (defining_ < 0) warn("ObjectEnd without ObjectBegin");
  defining_ = -1;
}

bool Scene::memoryLeft() {
  if (aborted_) return false;
  // Every few thousand primitives, or a few times a second for big ones (reading /proc
  // costs microseconds, the clock nanoseconds).
  constexpr uint32_t kCheckEvery = 4096;
  auto now = std::chrono::steady_clock::now();
  if (++primitivesUnchecked_ < kCheckEvery && now - memoryChecked_ < std::chrono::milliseconds(50))
    return true;
  primitivesUnchecked_ = 0;
  memoryChecked_ = now;
  size_t limit = options.memoryLimitMB ? options.memoryLimitMB << 20 : physicalBytes() / 5 * 4;
  size_t resident = residentBytes();
  if (limit == 0 || resident <= limit) return true;
  error("the scene has reached " + std::to_string(resident >> 20) +
        " MB, past Option \"limits\" \"memory\" (" + std::to_string(limit >> 20) +
        " MB): the rest of it is not read, and nothing is rendered");
  aborted_ = true;
  return false;
}

void Scene::solidBegin(const std::string& operation) {
  std::string e = solids_.begin(operation);
  if (!e.empty()) warn(e);
}

void Scene::solidEnd() {
  std::string e = solids_.end();
  if (!e.empty()) warn(e);
}

std::shared_ptr<const SolidLeaf> Scene::currentSolid() {
  std::string e;
  auto leaf = solids_.leafFor(requestSerial, e);
  if (!e.empty()) warn(e);
  return leaf;
}

void Scene::objectInstance(int id) {
  auto it = objects_.find(id);
  if (it == objects_.end()) {
    warn("ObjectInstance: no object " + std::to_string(id));
    return;
  }
  glm::mat4 toBase = glm::inverse(it->second.base);
  glm::mat4 rel = ctm_ * toBase, relClose = ctmClose_ * toBase;
  primitivesUnchecked_ +=
      static_cast<uint32_t>(std::min<size_t>(it->second.prims.size(), 1u << 20));
  if (!memoryLeft()) return;
  std::shared_ptr<const SolidLeaf> solid = currentSolid();
  PlacementsMoved placed(rel);
  for (const Primitive& p : it->second.prims) {
    Primitive q = p;
    q.solid = solid;
    q.placement = placed(p.placement);
    if (p.moving() || relClose != rel) {
      Primitive::Motion m =
          p.moving() ? *p.motion : Primitive::Motion{p.surface, p.objectToCamera()};
      m.closeObjectToCamera = relClose * m.closeObjectToCamera;
      q.motion = std::make_shared<Primitive::Motion>(std::move(m));
    }
    prims_.push_back(std::move(q));
  }
  primitivesChanged();
}

void Scene::primitivesChanged() {
  static std::atomic<uint64_t> versions{0};
  primitivesVersion_ = ++versions;
}

void Scene::polygonPoints(const std::vector<glm::vec3>& P, const std::vector<VarInput>& vars,
                          const std::vector<int>& vidx, int fv, int face) {
  Corners c;
  c.uniform = face;
  if (P.size() == 4) {
    // A quad dices best as a bilinear patch: corners 0 1 3 2 in patch order.
    c.varying = c.vertex = {vidx[0], vidx[1], vidx[3], vidx[2]};
    c.faceVarying = {fv, fv + 1, fv + 3, fv + 2};
    addPrimitive(
        std::make_shared<geom::BilinearPatch>(std::array<glm::vec3, 4>{P[0], P[1], P[3], P[2]}),
        pickCorners(vars, c));
    return;
  }
  glm::vec3 n = geom::newellNormal(P);  // of the (planar, convex) polygon
  for (size_t i = 1; i + 1 < P.size(); ++i) {
    int k = static_cast<int>(i);
    c.varying = c.vertex = {vidx[0], vidx[i], vidx[0], vidx[i + 1]};
    c.faceVarying = {fv, fv + k, fv, fv + k + 1};
    addPrimitive(std::make_shared<geom::PolygonTriangle>(P[0], P[i], P[i + 1], n),
                 pickCorners(vars, c));
  }
}

void Scene::patch(const std::string& type, const ParamList& params) {
  int side = type == "bicubic" ? 4 : 2;
  auto P = primitivePoints(params, side, side);
  if (type == "bilinear") {
    if (P.size() != 4) {
      warn("bilinear Patch needs 4 points in \"P\", not " + std::to_string(P.size()));
      return;
    }
    auto vars = primVars(params, VarCounts{1, 4, 4, 4}, "Patch");
    Corners c;
    c.varying = c.vertex = c.faceVarying = {0, 1, 2, 3};
    addPrimitive(
        std::make_shared<geom::BilinearPatch>(std::array<glm::vec3, 4>{P[0], P[1], P[2], P[3]}),
        pickCorners(vars, c));
  } else if (type == "bicubic") {
    if (P.size() != 16) {
      warn("bicubic Patch needs 16 points in \"P\", not " + std::to_string(P.size()));
      return;
    }
    std::array<glm::vec3, 16> cp;
    std::copy(P.begin(), P.end(), cp.begin());
    // Varying variables at the 4 corners; vertex ones at the 16 control points.
    auto vars = primVars(params, VarCounts{1, 4, 16, 4}, "Patch");
    static const std::array<int, 16> controls{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    Corners c;
    c.varying = c.faceVarying = {0, 1, 2, 3};
    c.vertex16 = &controls;
    addPrimitive(std::make_shared<geom::BicubicPatch>(cp, attrStack_.back()->ubasis,
                                                      attrStack_.back()->vbasis),
                 pickCorners(vars, c));
  } else {
    warn("unknown patch type '" + type + "'");
  }
}

void Scene::patchMesh(const std::string& type, int nu, const std::string& uwrap, int nv,
                      const std::string& vwrap, const ParamList& params) {
  auto P = primitivePoints(params, nu, nv);
  if (nu <= 0 || nv <= 0 || P.size() != static_cast<size_t>(nu) * static_cast<size_t>(nv)) {
    warn("PatchMesh needs nu*nv = " + std::to_string(nu * nv) + " points in \"P\", got " +
         std::to_string(P.size()));
    return;
  }
  bool uper = uwrap == "periodic", vper = vwrap == "periodic";
  auto at = [&](int i, int j) -> const glm::vec3& {
    return P[static_cast<size_t>(((j % nv + nv) % nv) * nu + ((i % nu) + nu) % nu)];
  };
  auto index = [&](int i, int j, int w, int h) {
    return ((j % h + h) % h) * w + ((i % w) + w) % w;
  };
  if (type == "bilinear") {
    int pu = uper ? nu : nu - 1, pv = vper ? nv : nv - 1;
    auto vars = primVars(params, patchMeshCounts(type, nu, uper, nv, vper), "PatchMesh");
    for (int j = 0; j < pv; ++j)
      for (int i = 0; i < pu; ++i) {
        Corners c;
        c.uniform = j * pu + i;
        c.varying = c.vertex = {index(i, j, nu, nv), index(i + 1, j, nu, nv),
                                index(i, j + 1, nu, nv), index(i + 1, j + 1, nu, nv)};
        c.faceVarying = {4 * c.uniform, 4 * c.uniform + 1, 4 * c.uniform + 2, 4 * c.uniform + 3};
        addPrimitive(std::make_shared<geom::BilinearPatch>(std::array<glm::vec3, 4>{
                         at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)}),
                     pickCorners(vars, c));
      }
    return;
  }
  if (type != "bicubic") {
    warn("unknown patch type '" + type + "'");
    return;
  }
  const Attributes& a = *attrStack_.back();
  int pu = uper ? nu / a.ustep : (nu - 4) / a.ustep + 1;
  int pv = vper ? nv / a.vstep : (nv - 4) / a.vstep + 1;
  if (pu <= 0 || pv <= 0 || (!uper && (nu - 4) % a.ustep) || (!vper && (nv - 4) % a.vstep)) {
    warn("PatchMesh: " + std::to_string(nu) + "x" + std::to_string(nv) +
         " points do not fit the basis steps");
    return;
  }
  int vu = uper ? pu : pu + 1, vv = vper ? pv : pv + 1;
  auto vars = primVars(params, patchMeshCounts(type, nu, uper, nv, vper), "PatchMesh");
  for (int j = 0; j < pv; ++j)
    for (int i = 0; i < pu; ++i) {
      std::array<glm::vec3, 16> cp;
      std::array<int, 16> controls;
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 4; ++c) {
          cp[static_cast<size_t>(b * 4 + c)] = at(i * a.ustep + c, j * a.vstep + b);
          controls[static_cast<size_t>(b * 4 + c)] =
              index(i * a.ustep + c, j * a.vstep + b, nu, nv);
        }
      Corners corners;
      corners.uniform = j * pu + i;
      corners.varying = {index(i, j, vu, vv), index(i + 1, j, vu, vv), index(i, j + 1, vu, vv),
                         index(i + 1, j + 1, vu, vv)};
      corners.faceVarying = {4 * corners.uniform, 4 * corners.uniform + 1, 4 * corners.uniform + 2,
                             4 * corners.uniform + 3};
      corners.vertex16 = &controls;
      addPrimitive(std::make_shared<geom::BicubicPatch>(cp, a.ubasis, a.vbasis),
                   pickCorners(vars, corners));
    }
}

namespace {

// Segments of one curve of n vertices, and the varying values it takes.
int curveSegments(bool cubic, int n, bool periodic, int vstep) {
  if (!cubic) return periodic ? n : n - 1;
  return periodic ? n / vstep : (n - 4) / vstep + 1;
}

}  // namespace

namespace {
// What camera-facing primitives (curves, points) face: the eye in object space, or the
// direction to it (orthographic).
geom::Facing eyeFacing(const glm::mat4& objectToCamera, bool perspective) {
  geom::Facing facing;
  glm::mat4 toObject = glm::inverse(objectToCamera);
  facing.perspective = perspective;
  facing.eye = perspective ? glm::vec3(toObject * glm::vec4(0, 0, 0, 1))
                           : glm::vec3(toObject * glm::vec4(0, 0, -1, 0));
  return facing;
}
}  // namespace

VarCounts Scene::curvesCounts(const std::string& type, const std::vector<int>& nvertices,
                              bool periodic) const {
  bool cubic = type == "cubic";
  int vstep = attrStack_.back()->vstep;
  size_t vertices = 0, varying = 0;
  for (int n : nvertices) {
    int segs = std::max(curveSegments(cubic, n, periodic, vstep), 0);
    vertices += static_cast<size_t>(std::max(n, 0));
    varying += static_cast<size_t>(periodic ? segs : segs + 1);
  }
  return {nvertices.size(), varying, vertices, varying};
}

void Scene::curves(const std::string& type, const std::vector<int>& nvertices,
                   const std::string& wrap, const ParamList& params) {
  if (type != "linear" && type != "cubic") {
    warn("Curves: unknown type '" + type + "' (linear or cubic)");
    return;
  }
  if (wrap != "periodic" && wrap != "nonperiodic") {
    warn("Curves: unknown wrap '" + wrap + "' (periodic or nonperiodic)");
    return;
  }
  bool cubic = type == "cubic", periodic = wrap == "periodic";
  const Attributes& a = *attrStack_.back();
  auto P = primitivePoints(params);
  size_t total = 0;
  for (int n : nvertices) {
    int segs = curveSegments(cubic, n, periodic, a.vstep);
    bool fits = cubic ? (n >= 4 && (periodic ? n % a.vstep == 0 : (n - 4) % a.vstep == 0))
                      : n >= (periodic ? 3 : 2);
    if (segs <= 0 || !fits) {
      warn("Curves: a " + type + " " + wrap + " curve of " + std::to_string(n) +
           " vertices does not fit the basis step " + std::to_string(a.vstep) + "; not drawn");
      return;
    }
    total += static_cast<size_t>(n);
  }
  if (P.size() != total) {
    warn("Curves needs " + std::to_string(total) + " points in \"P\", got " +
         std::to_string(P.size()));
    return;
  }
  VarCounts counts = curvesCounts(type, nvertices, periodic);
  auto vars = primVars(params, counts, "Curves");
  // The widths (object space) and the ribbons' normals, by their class.
  const VarInput *width = nullptr, *normal = nullptr;
  float constantWidth = 1;
  if (const ParamValue* cw = findParam(params, "constantwidth"); cw && !cw->floats.empty())
    constantWidth = cw->floats[0];
  for (const VarInput& v : vars) {
    if (v.name == "width" && v.comps == 1) width = &v;
    if (v.name == "N" && v.comps == 3) normal = &v;
  }
  auto pick = [](const VarInput* var, const std::vector<size_t>& idx) {
    geom::CurveValue cv;
    cv.comps = var->comps;
    for (size_t i : idx)
      for (int c = 0; c < var->comps; ++c)
        cv.values.push_back(
            var->data[i * static_cast<size_t>(var->comps) + static_cast<size_t>(c)]);
    return cv;
  };
  geom::Facing facing = eyeFacing(ctm_, options.perspective);
  const geom::BasisMatrix* basis = cubic ? &a.vbasis : nullptr;
  size_t vertexBase = 0, varyingBase = 0;
  for (size_t c = 0; c < nvertices.size(); ++c) {
    int n = nvertices[c];
    int segs = curveSegments(cubic, n, periodic, a.vstep);
    int nvary = periodic ? segs : segs + 1;
    int controls = cubic ? 4 : 2;
    for (int k = 0; k < segs; ++k) {
      std::vector<glm::vec3> cp;
      std::vector<size_t> vtx;
      std::array<int, 16> vertex16{};
      for (int b = 0; b < controls; ++b) {
        size_t i = vertexBase + static_cast<size_t>((k * (cubic ? a.vstep : 1) + b) % n);
        cp.push_back(P[i]);
        vtx.push_back(i);
        for (int col = 0; col < 4; ++col)
          vertex16[static_cast<size_t>(b * 4 + col)] = static_cast<int>(i);
      }
      std::vector<size_t> ends{varyingBase + static_cast<size_t>(k),
                               varyingBase + static_cast<size_t>((k + 1) % nvary)};
      auto valueOf = [&](const VarInput* var) {
        using C = Declaration::Class;
        if (var->cls == C::Vertex) return pick(var, vtx);
        if (var->cls == C::Varying || var->cls == C::FaceVarying) return pick(var, ends);
        if (var->cls == C::Uniform) return pick(var, {c});
        return pick(var, {0});
      };
      geom::CurveValue w;
      w.values = {constantWidth};
      if (width) w = valueOf(width);
      std::optional<geom::CurveValue> nv;
      if (normal) nv = valueOf(normal);
      Corners corners;
      corners.uniform = static_cast<int>(c);
      corners.varying =
          corners.faceVarying = {static_cast<int>(ends[0]), static_cast<int>(ends[0]),
                                 static_cast<int>(ends[1]), static_cast<int>(ends[1])};
      corners.vertex = {static_cast<int>(vtx.front()), static_cast<int>(vtx.front()),
                        static_cast<int>(vtx.back()), static_cast<int>(vtx.back())};
      if (cubic) corners.vertex16 = &vertex16;
      addPrimitive(std::make_shared<geom::CurveSegment>(std::move(cp), basis, std::move(w),
                                                        std::move(nv), facing),
                   pickCorners(vars, corners));
    }
    vertexBase += static_cast<size_t>(n);
    varyingBase += static_cast<size_t>(nvary);
  }
}

void Scene::particles(const ParamList& params) {
  auto P = primitivePoints(params);
  if (P.empty()) {
    warn("Points needs \"P\"");
    return;
  }
  size_t n = P.size();
  auto vars = primVars(params, VarCounts{1, n, n, n}, "Points");
  const VarInput* width = nullptr;
  for (const VarInput& v : vars)
    if (v.name == "width" && v.comps == 1 && v.data.size() >= n) width = &v;
  float constantWidth = 1;
  if (const ParamValue* cw = findParam(params, "constantwidth"); cw && !cw->floats.empty())
    constantWidth = cw->floats[0];
  geom::Facing facing = eyeFacing(ctm_, options.perspective);
  std::vector<glm::vec3> centres;
  std::vector<float> widths;
  std::vector<int> kept;  // the given points drawn: a point of no size draws nothing
  for (size_t i = 0; i < n; ++i) {
    float w = width ? width->data[i] : constantWidth;
    if (!(w > 0) || !std::isfinite(w)) continue;
    centres.push_back(P[i]);
    widths.push_back(w);
    kept.push_back(static_cast<int>(i));
  }
  if (centres.empty()) return;
  // Particles, shaded once each and drawn as discs by the hider (through the lens, and
  // along their motion). Deforming points (a later time of a motion block) take the
  // order of the block's first time, so that their sets match particle for particle.
  const std::vector<uint32_t>* order = nullptr;
  if (motion_ && motion_->serial != requestSerial && !motion_->prims.empty() &&
      !motion_->prims[0].empty())
    if (const auto* first =
            dynamic_cast<const geom::ParticleSet*>(motion_->prims[0][0].surface.get());
        first && first->size() == centres.size())
      order = &first->order();
  auto set = std::make_shared<geom::ParticleSet>(centres, widths, facing, order);
  particles_ = true;  // (kept past WorldEnd: an object may hold it)
  addPrimitive(set, particleVars(vars, kept, set->order()));
}

VarCounts Scene::patchMeshCounts(const std::string& type, int nu, bool uper, int nv,
                                 bool vper) const {
  size_t points = static_cast<size_t>(std::max(nu, 0)) * static_cast<size_t>(std::max(nv, 0));
  if (type == "bilinear") {
    size_t patches = static_cast<size_t>(std::max(uper ? nu : nu - 1, 0)) *
                     static_cast<size_t>(std::max(vper ? nv : nv - 1, 0));
    return {patches, points, points, 4 * patches};
  }
  const Attributes& a = *attrStack_.back();
  int pu = std::max(uper ? nu / a.ustep : (nu - 4) / a.ustep + 1, 0);
  int pv = std::max(vper ? nv / a.vstep : (nv - 4) / a.vstep + 1, 0);
  // Varying variables sit on the patches' corners: (pu + 1) x (pv + 1) of them, or
  // pu x pv when wrapped; vertex ones on the control points.
  size_t vu = static_cast<size_t>(uper ? pu : pu + 1), vv = static_cast<size_t>(vper ? pv : pv + 1);
  size_t patches = static_cast<size_t>(pu) * static_cast<size_t>(pv);
  return {patches, vu * vv, points, 4 * patches};
}

}  // namespace slvk
