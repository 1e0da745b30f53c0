#pragma once
// Runs one shader's kernel over grids of caller-filled points, outside a scene: the
// imager stage (render/imager.cpp, over the filtered pixels), the builtin tests and
// the shading benchmarks. Its records are written by shade/param_records, as the
// renderer's are.
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "compiler.h"
#include "core/params.h"
#include "shade/instance_init.h"
#include "shade/print_buffer.h"
#include "shader_interface.h"
#include "slvk_abi.h"
#include "string_table.h"
#include "vk/context.h"

namespace slvk {

class KernelRunner {
 public:
  // Grids of 256 points; the frame record has identity spaces (camera = world).
  KernelRunner(vk::Context& ctx, slc::StringTable& strings, const slc::ShaderInterface& shader,
               const std::vector<const slc::ShaderInterface*>& lights, uint32_t grids,
               bool perspective = true, const slc::KernelVariant& variant = {});
  ~KernelRunner();
  uint32_t points() const { return grids_ * abi::kGridMaxPoints; }
  // After run(): whether a loop ran out of its iteration budget at some point.
  bool loopStopped() const;
  float* plane(int p);  // points() floats
  // Instances: the shader's, then one per light (in the order given above).
  // A parameter the shader lacks goes to `warn` (by default it throws).
  void setInstances(const ParamList& shader, const std::vector<ParamList>& lights,
                    const std::function<void(const std::string&)>& warn = nullptr);
  // The primitive's uniform Cs and Os (kernels of a uniformColors variant read these).
  void setUniformColors(const glm::vec3& Cs, const glm::vec3& Os);
  // Dispatches `reps` times in one submit; returns the seconds the submit took.
  double run(int reps = 1);
  const std::string& glsl() const { return glsl_; }
  // What printf printed during the runs so far (in point order per run).
  const std::string& printed() const { return printed_; }
  // Replaces the compiled kernel by other GLSL over the same buffers (hand-written
  // baselines in benchmarks).
  void setKernelSource(const std::string& glsl);
  // The maps its lookups read (a MapStore's buffers); none until set.
  void setMaps(const vk::Buffer& texels, const vk::Buffer& table);
  // Whether the kernel reads the records as a uniform buffer (the renderer's choice
  // while they fit it, as here; prelude.glsl's SLVK_RECORDS_UNIFORM) or as the storage
  // buffer (a frame of more records). Rebuilds the kernel.
  void setRecordsUniform(bool uniform);

 private:
  vk::Context& ctx_;
  slc::StringTable& strings_;
  const slc::ShaderInterface& shader_;
  std::vector<const slc::ShaderInterface*> lights_;
  uint32_t grids_;
  bool perspective_;
  std::string glsl_;
  std::unique_ptr<vk::ComputePipeline> pipe_;
  bool recordsUniform_ = true;
  std::unique_ptr<vk::Buffer> grid_, params_, objects_, var_;
  uint32_t surfaceBase_ = 0, objectBase_ = 0;
  glm::vec3 Cs_{1.f}, Os_{1.f};
  InstanceInitializer init_;
  PrintBuffer print_;
  std::vector<slc::PrintSite> sites_;
  std::string printed_;
  std::vector<uint32_t> lightBases_;
  std::unique_ptr<vk::Buffer> noMaps_;
  const vk::Buffer *mapTexels_ = nullptr, *mapTable_ = nullptr;
};

}  // namespace slvk
