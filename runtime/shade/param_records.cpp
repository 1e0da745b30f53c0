#include "shade/param_records.h"

#include <algorithm>
#include <cstring>

namespace slvk {

namespace {
void putMatrix(std::vector<uint32_t>& into, uint32_t at, const glm::mat4& m) {
  if (into.size() < at + 16) into.resize(at + 16, 0u);
  std::memcpy(&into[at], &m[0][0], 64);
}
}  // namespace

ParamRecords::ParamRecords(const FrameSpaces& f, slc::StringTable& strings)
    : words_(abi::kFrameCoordSysCount + 1, 0u) {
  putMatrix(words_, abi::kFrameWorldToCurrent, f.worldToCurrent);
  putMatrix(words_, abi::kFrameCurrentToWorld, glm::inverse(f.worldToCurrent));
  putMatrix(words_, abi::kFrameCurrentToScreen, f.currentToScreen);
  putMatrix(words_, abi::kFrameScreenToCurrent, glm::inverse(f.currentToScreen));
  putMatrix(words_, abi::kFrameCurrentToRaster, f.currentToRaster);
  putMatrix(words_, abi::kFrameRasterToCurrent, glm::inverse(f.currentToRaster));
  putMatrix(words_, abi::kFrameCurrentToNdc, f.currentToNdc);
  putMatrix(words_, abi::kFrameNdcToCurrent, glm::inverse(f.currentToNdc));
  std::memcpy(&words_[abi::kFrameNear], &f.near, 4);
  std::memcpy(&words_[abi::kFrameFar], &f.far, 4);
  words_[abi::kFramePerspective] = f.perspective ? 1u : 0u;
  words_[abi::kFrameLoopBudget] = f.loopBudget;
  auto put = [&](uint32_t at, const float* v, int n) { std::memcpy(&words_[at], v, 4 * n); };
  put(abi::kFrameFormat, f.format, 3);
  put(abi::kFrameAspectRatio, &f.aspectRatio, 1);
  put(abi::kFrameCropWindow, f.cropWindow, 4);
  put(abi::kFrameDepthOfField, f.depthOfField, 3);
  put(abi::kFrameShutter, f.shutter, 2);
  float clip[2] = {f.near, f.far};
  put(abi::kFrameClipping, clip, 2);
  put(abi::kFramePixelSamples, f.pixelSamples, 2);
  put(abi::kFrameExposure, f.exposure, 2);
  words_[abi::kFrameCoordSysCount] = static_cast<uint32_t>(f.coordinateSystems.size());
  for (const auto& [name, m] : f.coordinateSystems) {
    uint32_t at = static_cast<uint32_t>(words_.size());
    words_.resize(at + abi::kCoordSysEntryWords, 0u);
    words_[at] = strings.intern(name);
    putMatrix(words_, at + abi::kCoordSysToCurrent, m);
    putMatrix(words_, at + abi::kCoordSysFromCurrent, glm::inverse(m));
  }
}

uint32_t ParamRecords::addObject(const glm::mat4& objectToCurrent, const glm::vec3& Cs,
                                 const glm::vec3& Os) {
  // Primitives of one transform and colour (the polygons of a mesh) share a record.
  std::array<float, 22> key{};
  std::memcpy(key.data(), &objectToCurrent[0][0], 64);
  std::memcpy(key.data() + 16, &Cs[0], 12);
  std::memcpy(key.data() + 19, &Os[0], 12);
  auto [it, added] = objects_.try_emplace(key, static_cast<uint32_t>(objectWords_.size()));
  if (!added) return it->second;
  uint32_t base = it->second;
  objectWords_.resize(base + abi::kObjectRecordWords, 0u);
  putMatrix(objectWords_, base + abi::kObjectToCurrent, objectToCurrent);
  putMatrix(objectWords_, base + abi::kObjectFromCurrent, glm::inverse(objectToCurrent));
  std::memcpy(&objectWords_[base + abi::kObjectCs], &Cs[0], 12);
  std::memcpy(&objectWords_[base + abi::kObjectOs], &Os[0], 12);
  return base;
}

uint32_t ParamRecords::placeInstance(const void* key, const std::vector<uint32_t>& record) {
  auto it = instances_.find(key);
  if (it != instances_.end()) return it->second;
  uint32_t base = static_cast<uint32_t>(words_.size());
  words_.insert(words_.end(), record.begin(), record.end());
  return instances_[key] = base;
}

bool ParamRecords::fitsUniform() const { return words_.size() * 4 <= vk::kUniformRange; }

namespace {
std::unique_ptr<vk::Buffer> uploadWords(vk::Context& ctx, const std::vector<uint32_t>& words,
                                        size_t leastBytes) {
  auto buf = std::make_unique<vk::Buffer>(ctx, std::max(words.size() * 4, leastBytes));
  auto* at = static_cast<uint8_t*>(buf->data());
  if (!words.empty()) std::memcpy(at, words.data(), words.size() * 4);  // (no null)
  std::memset(at + words.size() * 4, 0, buf->size() - words.size() * 4);
  return buf;
}
}  // namespace

std::unique_ptr<vk::Buffer> ParamRecords::upload(vk::Context& ctx) const {
  return uploadWords(ctx, words_, vk::kUniformRange);
}

std::unique_ptr<vk::Buffer> ParamRecords::uploadObjects(vk::Context& ctx) const {
  return uploadWords(ctx, objectWords_, 4);
}

void ParamRecords::setObjectColors(vk::Buffer& objects, uint32_t objectBase, const glm::vec3& Cs,
                                   const glm::vec3& Os) {
  std::memcpy(objects.as<uint32_t>() + objectBase + abi::kObjectCs, &Cs[0], 12);
  std::memcpy(objects.as<uint32_t>() + objectBase + abi::kObjectOs, &Os[0], 12);
}

uint32_t gridRecordWords(size_t lights) {
  return abi::kGridHeaderWords + static_cast<uint32_t>(std::max<size_t>(lights, 1));
}

void writeGridRecord(uint32_t* rec, const GridRecord& g) {
  rec[abi::kGridFirstPoint] = g.firstPoint;
  rec[abi::kGridPointCount] = g.pointCount;
  rec[abi::kGridNu] = g.nu;
  rec[abi::kGridNv] = g.nv;
  rec[abi::kGridSurfaceBase] = g.surfaceBase;
  rec[abi::kGridObjectBase] = g.objectBase;
  size_t lights = g.lightBases ? g.lightBases->size() : 0;
  rec[abi::kGridLightCount] = static_cast<uint32_t>(lights);
  rec[abi::kGridFlags] = g.flags;
  rec[abi::kGridTrim] = g.trim;
  std::memcpy(&rec[abi::kGridTimeFrom], &g.timeFrom, 4);
  std::memcpy(&rec[abi::kGridTimeTo], &g.timeTo, 4);
  rec[abi::kGridSolid] = g.solid;
  for (size_t l = 0; l < lights; ++l) rec[abi::kGridLightBases + l] = (*g.lightBases)[l];
}

abi::ShadePush shadePush(uint32_t stride, uint32_t gridWords, uint32_t firstGrid,
                         uint32_t gridCount, uint32_t surfaceBase,
                         const std::vector<uint32_t>& lightBases, uint32_t kernelId) {
  abi::ShadePush p{};
  p.stride = stride;
  p.gridWords = gridWords;
  p.firstGrid = firstGrid;
  p.gridCount = gridCount;
  p.surfaceBase = surfaceBase;
  p.lightCount = static_cast<uint32_t>(lightBases.size());
  p.kernelId = kernelId;
  for (size_t l = 0; l < lightBases.size() && l < abi::kPushLights; ++l)
    p.lightBase[l] = lightBases[l];
  return p;
}

}  // namespace slvk
