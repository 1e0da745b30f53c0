#pragma once
// Renders a Scene on a Vulkan context: dice grids in batches, shade them with the
// compiled kernels (lights unrolled), hide the micropolygons into a jittered sample
// buffer, filter to pixels, expose, quantise and write the image.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "image/image.h"
#include "render/hider.h"
#include "scene/scene.h"
#include "shade/instance_init.h"
#include "shade/print_buffer.h"
#include "vk/context.h"

namespace slvk {

struct FrameStats {
  double diceSeconds = 0, shadeSeconds = 0, compileSeconds = 0, filterSeconds = 0, totalSeconds = 0;
  long long grids = 0, points = 0, micropolygons = 0;
  // Buckets, and grids shaded again because they reach into more than one bucket.
  int buckets = 0, bucketRetries = 0;
  long long gridsReshaded = 0;
  size_t hiderBytes = 0;  // device memory of the sample buffers
  uint32_t fragmentsDropped = 0;
  int kernelsBuilt = 0, kernelProbes = 0;
  // The paper's elaborated instances: records completed on the device per frame.
  int instancesElaborated = 0;
  double elaborateSeconds = 0;
};

class Renderer {
 public:
  Renderer(vk::Context& ctx, ShaderLibrary& shaders);
  ~Renderer();
  // Renders and returns the filtered image and writes the displays; `outputPath`, when
  // not empty, replaces the main display's file name.
  RenderedImage render(const Scene& scene, const std::string& outputPath);
  const FrameStats& stats() const { return stats_; }
  // Called with the fraction of primitives done, after each batch (for progress bars).
  std::function<void(double)> progress;
  // Where printf output goes (stdout unless replaced).
  std::function<void(const std::string&)> printOutput;
  // Whether render() writes the displays' files (tests and benchmarks turn it off).
  bool writeFiles = true;
  // Messages (warnings) from the last frame.
  std::vector<std::string> messages;

 private:
  struct Kernel;
  Kernel& kernel(const slc::CompiledShader& surface,
                 const std::vector<const slc::CompiledShader*>& lights,
                 const slc::KernelVariant& variant);
  void applyImager(const Instance& imager, RenderedImage& img, int fullWidth, int fullHeight);

  vk::Context& ctx_;
  ShaderLibrary& shaders_;
  std::map<std::string, std::unique_ptr<Kernel>> kernels_;
  HiderKernels hiderKernels_;
  InstanceInitializer instances_;
  PrintBuffer prints_;
  FrameStats stats_;
};

}  // namespace slvk
