#include "view.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <glm/gtc/matrix_transform.hpp>

namespace slview {

bool parseEdit(const std::string& text, Edit& out, std::string& error) {
  size_t a = text.find(':'), b = a == std::string::npos ? a : text.find(':', a + 1);
  size_t eq = text.find('=', b == std::string::npos ? 0 : b);
  if (a == std::string::npos || b == std::string::npos || eq == std::string::npos) {
    error = "an edit is class:name:parameter=value (surface:plastic:Ks=0.9, light:2:on=0), not '" +
            text + "'";
    return false;
  }
  out.cls = text.substr(0, a);
  out.target = text.substr(a + 1, b - a - 1);
  out.param = text.substr(b + 1, eq - b - 1);
  out.value = text.substr(eq + 1);
  static const char* classes[] = {"surface", "displacement", "atmosphere", "imager", "light"};
  if (std::find(std::begin(classes), std::end(classes), out.cls) == std::end(classes)) {
    error = "unknown shader class '" + out.cls +
            "' in an edit (surface, displacement, atmosphere, imager or light)";
    return false;
  }
  return true;
}

View::View(slvk::Renderer& renderer, std::unique_ptr<slvk::Scene> scene)
    : renderer_(renderer), scene_(std::move(scene)) {
  ribWorldToCamera_ = scene_->worldToCamera();
  // The scene's bound in world space, for orbiting and framing.
  glm::vec3 lo(1e30f), hi(-1e30f);
  glm::mat4 toWorld = glm::inverse(ribWorldToCamera_);
  for (const auto& p : scene_->primitives()) {
    slvk::geom::Bound b = p.surface->bound();
    if (b.lo.x > b.hi.x) continue;
    for (int k = 0; k < 8; ++k) {
      glm::vec3 c((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z);
      glm::vec3 w = glm::vec3(toWorld * p.objectToCamera() * glm::vec4(c, 1.f));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
  }
  if (lo.x <= hi.x) {
    centre_ = 0.5f * (lo + hi);
    radius_ = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  }
}

std::string View::apply(const Edit& e) {
  slvk::Scene& s = *scene_;
  if (e.cls == "light" && e.param == "on") {
    bool found = false;
    for (size_t h = 0; h < s.lights().size(); ++h)
      if (std::to_string(s.lights()[h].id) == e.target) {
        s.setLightOn(static_cast<int>(h), e.value != "0" && e.value != "off");
        found = true;
      }
    return found ? "" : "no light with handle " + e.target;
  }
  slvk::ParamValue p = slvk::makeParam(e.param);
  // Numbers (comma-separated for colours and points), else a string.
  bool numbers = !e.value.empty();
  for (size_t at = 0; at <= e.value.size() && numbers;) {
    size_t comma = e.value.find(',', at);
    if (comma == std::string::npos) comma = e.value.size();
    std::string word = e.value.substr(at, comma - at);
    char* end = nullptr;
    float v = std::strtof(word.c_str(), &end);
    if (word.empty() || !end || *end)
      numbers = false;
    else
      p.floats.push_back(v);
    at = comma + 1;
  }
  if (!numbers) p.floats.clear(), p.strings = {e.value};
  slc::ShaderClass cls = e.cls == "surface"        ? slc::ShaderClass::Surface
                         : e.cls == "displacement" ? slc::ShaderClass::Displacement
                         : e.cls == "atmosphere"   ? slc::ShaderClass::Volume
                         : e.cls == "imager"       ? slc::ShaderClass::Imager
                                                   : slc::ShaderClass::Light;
  std::string error;
  int changed = s.editInstances(
      [&](const slvk::Instance& inst, int light) {
        if (inst.shader->cls != cls) return false;
        if (cls == slc::ShaderClass::Light)  // `light` is a handle of s.lights()
          return light >= 0 &&
                 std::to_string(s.lights()[static_cast<size_t>(light)].id) == e.target;
        if (inst.shader->name != e.target) return false;
        int idx = inst.shader->paramIndex(e.param);
        if (idx < 0) {
          error = "shader '" + e.target + "' has no parameter '" + e.param + "'";
          return false;
        }
        return true;
      },
      {p});
  if (!error.empty()) return error;
  if (changed == 0)
    return "no " + e.cls + (e.cls == "light" ? " with handle " : " shader ") + e.target +
           " in the scene";
  return "";
}

void View::setCamera(const glm::mat4& move) {
  move_ = move;
  scene_->moveCamera(move_ * ribWorldToCamera_);
}

void View::orbit(float yaw, float pitch) {
  glm::vec3 pivot = glm::vec3(move_ * ribWorldToCamera_ * glm::vec4(centre_, 1.f));
  glm::mat4 r = glm::rotate(glm::mat4(1.f), pitch, glm::vec3(1, 0, 0)) *
                glm::rotate(glm::mat4(1.f), yaw, glm::vec3(0, 1, 0));
  setCamera(glm::translate(glm::mat4(1.f), pivot) * r * glm::translate(glm::mat4(1.f), -pivot) *
            move_);
}

void View::pan(float dx, float dy) {
  setCamera(glm::translate(glm::mat4(1.f), glm::vec3(dx, dy, 0)) * move_);
}

void View::dolly(float dz) {
  setCamera(glm::translate(glm::mat4(1.f), glm::vec3(0, 0, dz)) * move_);
}

void View::frameAll() {
  glm::vec3 pivot = glm::vec3(move_ * ribWorldToCamera_ * glm::vec4(centre_, 1.f));
  float halfFov = 0.5f * glm::radians(std::clamp(scene_->options.fov, 1.f, 170.f));
  float dist = scene_->options.perspective ? radius_ / std::sin(halfFov) : pivot.z;
  setCamera(glm::translate(glm::mat4(1.f), glm::vec3(0, 0, dist) - pivot) * move_);
}

void View::resetCamera() { setCamera(glm::mat4(1.f)); }

slvk::RenderedImage View::render(bool preview) {
  slvk::Options saved = scene_->options;
  if (preview) {
    scene_->options.samplesX = scene_->options.samplesY = 1;
    scene_->options.shadingRateScale = 4.f;
  }
  slvk::RenderedImage img = renderer_.render(*scene_, "");
  scene_->options = saved;
  return img;
}

std::vector<uint8_t> View::displayPixels(const slvk::RenderedImage& img, const slvk::Options& opt) {
  std::vector<uint8_t> px(static_cast<size_t>(img.width) * img.height * 4);
  for (size_t i = 0; i < px.size() / 4; ++i)
    for (int c = 0; c < 4; ++c) {
      float v = img.rgba[i * 4 + static_cast<size_t>(c)];
      if (c < 3) v = std::pow(std::max(0.f, v * opt.gain), 1.f / opt.gamma);
      px[i * 4 + static_cast<size_t>(c)] =
          static_cast<uint8_t>(std::clamp(std::round(v * 255.f), 0.f, 255.f));
    }
  return px;
}

}  // namespace slview
