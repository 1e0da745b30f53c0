#include "shade/kernel_runner.h"

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "compiler.h"
#include "globals.h"
#include "shade/instance_record.h"
#include "slvk_abi.h"

namespace slvk {

KernelRunner::KernelRunner(vk::Context& ctx, slc::StringTable& strings,
                           const slc::CompiledShader& shader,
                           const std::vector<const slc::CompiledShader*>& lights, uint32_t grids,
                           bool perspective, const slc::KernelVariant& variant)
    : ctx_(ctx),
      strings_(strings),
      shader_(shader),
      lights_(lights),
      grids_(grids),
      perspective_(perspective),
      init_(ctx, strings),
      print_(ctx) {
  auto src = slc::emitKernel(shader, lights, strings, variant);
  sites_ = src.prints;
  setKernelSource(src.glsl);
  uint32_t words =
      abi::kGridHeaderWords + static_cast<uint32_t>(std::max<size_t>(lights.size(), 1));
  grid_ = std::make_unique<vk::Buffer>(ctx, static_cast<VkDeviceSize>(grids) * words * 4);
  var_ = std::make_unique<vk::Buffer>(
      ctx, static_cast<VkDeviceSize>(slc::globalPlaneCount()) * points() * 4);
  std::memset(var_->data(), 0, var_->size());
  setInstances({}, std::vector<ParamList>(lights.size()));
}

KernelRunner::~KernelRunner() = default;

void KernelRunner::setKernelSource(const std::string& glsl) {
  glsl_ = glsl;
  std::vector<uint32_t> spv;
  std::string log;
  if (!slc::glslToSpirv(glsl_, spv, log))
    throw std::runtime_error("kernel does not compile:\n" + log);
  pipe_ = std::make_unique<vk::ComputePipeline>(ctx_, spv, 4, sizeof(abi::ShadePush));
}

float* KernelRunner::plane(int p) { return var_->as<float>() + static_cast<size_t>(p) * points(); }

void KernelRunner::setInstances(const ParamList& shader, const std::vector<ParamList>& lights) {
  std::vector<uint32_t> w(abi::kFrameCoordSysCount + 1, 0u);
  glm::mat4 id(1.f);
  for (uint32_t at = 0; at < 128; at += 16) std::memcpy(&w[at], &id[0][0], 64);
  w[abi::kFramePerspective] = perspective_ ? 1u : 0u;
  auto warn = [](const std::string& m) { throw std::runtime_error(m); };
  uint32_t objectBase = static_cast<uint32_t>(w.size());
  w.resize(w.size() + abi::kObjectRecordWords);
  std::memcpy(&w[objectBase + abi::kObjectCs], &Cs_[0], 12);
  std::memcpy(&w[objectBase + abi::kObjectOs], &Os_[0], 12);
  std::memcpy(&w[objectBase], &id[0][0], 64);
  std::memcpy(&w[objectBase + 16], &id[0][0], 64);
  auto place = [&](const slc::CompiledShader& s, const ParamList& p) {
    uint32_t base = static_cast<uint32_t>(w.size());
    auto rec = buildInstanceRecord(s, p, id, strings_, warn);
    w.insert(w.end(), rec.begin(), rec.end());
    return base;
  };
  uint32_t surfaceBase = place(shader_, shader);
  std::vector<uint32_t> lightBases;
  for (size_t i = 0; i < lights_.size(); ++i)
    lightBases.push_back(place(*lights_[i], i < lights.size() ? lights[i] : ParamList{}));
  surfaceBase_ = surfaceBase;
  objectBase_ = objectBase;
  lightBases_ = lightBases;
  params_ = std::make_unique<vk::Buffer>(ctx_, w.size() * 4);
  std::memcpy(params_->data(), w.data(), w.size() * 4);
  std::vector<std::pair<const slc::CompiledShader*, uint32_t>> todo{{&shader_, surfaceBase}};
  for (size_t i = 0; i < lights_.size(); ++i) todo.emplace_back(lights_[i], lightBases[i]);
  init_.run(*params_, todo);
  uint32_t words =
      abi::kGridHeaderWords + static_cast<uint32_t>(std::max<size_t>(lights_.size(), 1));
  uint32_t* g = grid_->as<uint32_t>();
  for (uint32_t i = 0; i < grids_; ++i) {
    uint32_t* r = g + static_cast<size_t>(i) * words;
    std::memset(r, 0, words * 4);
    r[abi::kGridFirstPoint] = i * 256;
    r[abi::kGridPointCount] = 256;
    r[abi::kGridNu] = 16;
    r[abi::kGridNv] = 16;
    r[abi::kGridSurfaceBase] = surfaceBase;
    r[abi::kGridObjectBase] = objectBase;
    r[abi::kGridLightCount] = static_cast<uint32_t>(lights_.size());
    for (size_t l = 0; l < lightBases.size(); ++l) r[abi::kGridLightBases + l] = lightBases[l];
  }
}

void KernelRunner::setUniformColors(const glm::vec3& Cs, const glm::vec3& Os) {
  Cs_ = Cs;
  Os_ = Os;
  std::memcpy(params_->as<uint32_t>() + objectBase_ + abi::kObjectCs, &Cs_[0], 12);
  std::memcpy(params_->as<uint32_t>() + objectBase_ + abi::kObjectOs, &Os_[0], 12);
}

double KernelRunner::run(int reps) {
  uint32_t words =
      abi::kGridHeaderWords + static_cast<uint32_t>(std::max<size_t>(lights_.size(), 1));
  abi::ShadePush push{};
  push.stride = points();
  push.gridWords = words;
  push.gridCount = grids_;
  push.surfaceBase = surfaceBase_;
  push.objectBase = objectBase_;
  push.lightCount = static_cast<uint32_t>(lightBases_.size());
  for (size_t l = 0; l < lightBases_.size() && l < static_cast<size_t>(abi::kPushLights); ++l)
    push.lightBase[l] = lightBases_[l];
  auto t0 = std::chrono::steady_clock::now();
  ctx_.run([&](VkCommandBuffer cmd) {
    for (int r = 0; r < reps; ++r) {
      pipe_->dispatch(cmd, {grid_.get(), params_.get(), var_.get(), &print_.buffer()}, &push,
                      grids_);
      vk::Context::computeBarrier(cmd);
    }
  });
  pipe_->resetDescriptors();
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  printed_ += print_.flush({&sites_}, strings_);
  return seconds;
}

}  // namespace slvk
