#include "shade/kernel_runner.h"

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "compiler.h"
#include "globals.h"
#include "shade/instance_record.h"
#include "shade/kernel_pipeline.h"
#include "shade/param_records.h"

namespace slvk {

KernelRunner::KernelRunner(vk::Context& ctx, slc::StringTable& strings,
                           const slc::ShaderInterface& shader,
                           const std::vector<const slc::ShaderInterface*>& lights, uint32_t grids,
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
  grid_ = std::make_unique<vk::Buffer>(
      ctx, static_cast<VkDeviceSize>(grids) * gridRecordWords(lights.size()) * 4);
  var_ = std::make_unique<vk::Buffer>(
      ctx, static_cast<VkDeviceSize>(slc::globalPlaneCount()) * points() * 4);
  noMaps_ = std::make_unique<vk::Buffer>(ctx, 64);  // an empty map table
  std::memset(noMaps_->data(), 0, 64);
  mapTexels_ = mapTable_ = noMaps_.get();
  std::memset(var_->data(), 0, var_->size());
  setInstances({}, std::vector<ParamList>(lights.size()));
}

KernelRunner::~KernelRunner() = default;

void KernelRunner::setKernelSource(const std::string& glsl) {
  glsl_ = glsl;
  pipe_ = buildPipeline(ctx_, glsl_, "the kernel of '" + shader_.name + "'", kShadeBuffers,
                        sizeof(abi::ShadePush), shadeSpecialisation(false, recordsUniform_),
                        shadeBindings());
}

void KernelRunner::setRecordsUniform(bool uniform) {
  recordsUniform_ = uniform;
  setKernelSource(glsl_);
}

void KernelRunner::setMaps(const vk::Buffer& texels, const vk::Buffer& table) {
  mapTexels_ = &texels;
  mapTable_ = &table;
}

float* KernelRunner::plane(int p) { return var_->as<float>() + static_cast<size_t>(p) * points(); }

void KernelRunner::setInstances(const ParamList& shader, const std::vector<ParamList>& lights,
                                const std::function<void(const std::string&)>& warnTo) {
  FrameSpaces frame;
  frame.perspective = perspective_;
  ParamRecords records(frame, strings_);
  glm::mat4 id(1.f);
  auto warn = [&](const std::string& m) {
    if (!warnTo) throw std::runtime_error(m);
    warnTo(m);
  };
  objectBase_ = records.addObject(id, Cs_, Os_);
  // Each instance gets a record of its own (the same light shader may come twice).
  auto place = [&](const slc::ShaderInterface& s, const ParamList& p, const void* key) {
    return records.placeInstance(key, buildInstanceRecord(s, p, id, strings_, warn));
  };
  surfaceBase_ = place(shader_, shader, &shader);
  lightBases_.clear();
  for (size_t i = 0; i < lights_.size(); ++i)
    lightBases_.push_back(
        place(*lights_[i], i < lights.size() ? lights[i] : ParamList{}, &lights_[i]));
  params_ = records.upload(ctx_);
  objects_ = records.uploadObjects(ctx_);
  std::vector<std::pair<const slc::ShaderInterface*, uint32_t>> todo{{&shader_, surfaceBase_}};
  for (size_t i = 0; i < lights_.size(); ++i) todo.emplace_back(lights_[i], lightBases_[i]);
  init_.run(*params_, todo);
  uint32_t words = gridRecordWords(lights_.size());
  uint32_t* g = grid_->as<uint32_t>();
  std::memset(g, 0, static_cast<size_t>(grids_) * words * 4);
  for (uint32_t i = 0; i < grids_; ++i) {
    GridRecord r;
    r.firstPoint = i * abi::kGridMaxPoints;
    r.pointCount = abi::kGridMaxPoints;
    r.nu = r.nv = 16;
    r.surfaceBase = surfaceBase_;
    r.objectBase = objectBase_;
    r.lightBases = &lightBases_;
    writeGridRecord(g + static_cast<size_t>(i) * words, r);
  }
}

bool KernelRunner::loopStopped() const {
  const uint32_t* g = grid_->as<uint32_t>();
  uint32_t words = gridRecordWords(lights_.size());
  for (uint32_t i = 0; i < grids_; ++i)
    if (g[static_cast<size_t>(i) * words + abi::kGridFlags] & abi::kGridFlagLoopStopped)
      return true;
  return false;
}

void KernelRunner::setUniformColors(const glm::vec3& Cs, const glm::vec3& Os) {
  Cs_ = Cs;
  Os_ = Os;
  ParamRecords::setObjectColors(*objects_, objectBase_, Cs_, Os_);
}

double KernelRunner::run(int reps) {
  abi::ShadePush push =
      shadePush(points(), gridRecordWords(lights_.size()), 0, grids_, surfaceBase_, lightBases_, 0);
  auto t0 = std::chrono::steady_clock::now();
  ctx_.run([&](VkCommandBuffer cmd) {
    for (int r = 0; r < reps; ++r) {
      pipe_->dispatch(cmd,
                      {grid_.get(), params_.get(), var_.get(), &print_.buffer(), mapTexels_,
                       mapTable_, var_.get(), grid_.get(), objects_.get(), params_.get()},
                      &push, grids_);
      vk::Context::computeBarrier(cmd);
    }
  });
  pipe_->resetDescriptors();
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  printed_ += print_.flush({&sites_}, strings_);
  return seconds;
}

}  // namespace slvk
