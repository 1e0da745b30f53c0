#pragma once
// The one writer of what the kernels read besides the varying planes (the layouts are
// abi/slvk_abi.h's): the record buffer, with the frame record at word 0 and then the
// instance records; the object buffer, of the object records; grid records; the push
// constants of a shading dispatch. The renderer and the kernel harness both write
// through it.
//
// The two buffers are apart because the kernels read them differently: a dispatch reads
// its instances' records at addresses the same for every lane, which a uniform buffer
// serves with scalar loads (prelude.glsl's slvk_pw), while each grid has its own object.
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "slvk_abi.h"
#include "string_table.h"
#include "vk/context.h"

namespace slvk {

// The spaces of a frame, as matrices from "current" (camera) space.
struct FrameSpaces {
  glm::mat4 worldToCurrent{1.f};
  glm::mat4 currentToScreen{1.f};
  glm::mat4 currentToRaster{1.f};
  glm::mat4 currentToNdc{1.f};
  float near = 0, far = 0;
  bool perspective = true;
  // What option() answers (the spec's table): Format, FrameAspectRatio, CropWindow,
  // DepthOfField, Shutter, Clipping, PixelSamples, Exposure.
  float format[3] = {640, 480, 1}, aspectRatio = 4.f / 3.f, cropWindow[4] = {0, 1, 0, 1};
  float depthOfField[3] = {1e30f, 0, 0}, shutter[2] = {0, 0}, pixelSamples[2] = {2, 2};
  float exposure[2] = {1, 1};
  uint32_t loopBudget = 0;  // Option "limits" "shaderloops" (0: abi::kDefaultLoopBudget)
  // Named coordinate systems: name -> system to current.
  std::vector<std::pair<std::string, glm::mat4>> coordinateSystems;
};

class ParamRecords {
 public:
  ParamRecords(const FrameSpaces& frame, slc::StringTable& strings);
  // An object record: object->current and its inverse, the primitive's uniform Cs, Os;
  // its base in the object buffer.
  uint32_t addObject(const glm::mat4& objectToCurrent, const glm::vec3& Cs, const glm::vec3& Os);
  // An instance record, once per `key` (the same instance shared by many primitives);
  // its base in the record buffer.
  uint32_t placeInstance(const void* key, const std::vector<uint32_t>& record);
  uint32_t instanceBase(const void* key) const { return instances_.at(key); }
  const std::map<const void*, uint32_t>& instances() const { return instances_; }
  const std::vector<uint32_t>& words() const { return words_; }  // the frame's, instances'
  const std::vector<uint32_t>& objectWords() const { return objectWords_; }
  // Whether the kernels may read the records as a uniform buffer: they lie within its
  // reach (vk::kUniformRange), which a few hundred instances fill.
  bool fitsUniform() const;
  // The record words in a new host-visible device buffer, of at least the uniform
  // buffer's reach (the kernels bind that much).
  std::unique_ptr<vk::Buffer> upload(vk::Context& ctx) const;
  // The object words in a new buffer.
  std::unique_ptr<vk::Buffer> uploadObjects(vk::Context& ctx) const;
  // Rewrites an object's uniform colours in an uploaded object buffer.
  static void setObjectColors(vk::Buffer& objects, uint32_t objectBase, const glm::vec3& Cs,
                              const glm::vec3& Os);

 private:
  std::vector<uint32_t> words_, objectWords_;
  std::map<const void*, uint32_t> instances_;
  std::map<std::array<float, 22>, uint32_t> objects_;  // by transform, Cs and Os
};

// Words per grid record for grids with up to `lights` lights.
uint32_t gridRecordWords(size_t lights);

// One grid of a batch: where its points are and what shades it.
struct GridRecord {
  uint32_t firstPoint = 0, pointCount = 0, nu = 0, nv = 0;
  uint32_t surfaceBase = 0, objectBase = 0;
  uint32_t flags = 0;              // abi::kGridFlag*
  uint32_t trim = 0;               // abi::kGridTrim
  float timeFrom = 0, timeTo = 1;  // abi::kGridTimeFrom, kGridTimeTo
  uint32_t solid = 0;              // abi::kGridSolid
  const std::vector<uint32_t>* lightBases = nullptr;
};
void writeGridRecord(uint32_t* rec, const GridRecord& g);

// The push constants of a dispatch shading `gridCount` grids from record `firstGrid`
// (the light bases past abi::kPushLights are read from the grid records).
abi::ShadePush shadePush(uint32_t stride, uint32_t gridWords, uint32_t firstGrid,
                         uint32_t gridCount, uint32_t surfaceBase,
                         const std::vector<uint32_t>& lightBases, uint32_t kernelId);

}  // namespace slvk
