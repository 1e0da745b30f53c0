#pragma once
// Renders a Scene on a Vulkan context: dice grids in batches, shade them with the
// compiled kernels (lights unrolled), hide the micropolygons into a jittered sample
// buffer, filter to pixels, expose, quantise and write the image.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/scene.h"
#include "shade/instance_init.h"
#include "shade/print_buffer.h"
#include "vk/context.h"

namespace slvk {

struct FrameStats {
  double diceSeconds = 0, shadeSeconds = 0, compileSeconds = 0, filterSeconds = 0, totalSeconds = 0;
  long long grids = 0, points = 0, micropolygons = 0;
  int kernelsBuilt = 0, kernelProbes = 0;
  // The paper's elaborated instances: records completed on the device per frame.
  int instancesElaborated = 0;
  double elaborateSeconds = 0;
};

struct RenderedImage {
  int width = 0, height = 0;
  std::vector<float> rgba;  // filtered, before exposure and quantisation
};

class Renderer {
 public:
  Renderer(vk::Context& ctx, ShaderLibrary& shaders);
  ~Renderer();
  // Renders and returns the filtered image; writes it when `outputPath` is not empty.
  RenderedImage render(const Scene& scene, const std::string& outputPath);
  const FrameStats& stats() const { return stats_; }
  // Called with the fraction of primitives done, after each batch (for progress bars).
  std::function<void(double)> progress;
  // Where printf output goes (stdout unless replaced).
  std::function<void(const std::string&)> printOutput;
  // Messages (warnings) from the last frame.
  std::vector<std::string> messages;

 private:
  struct Kernel;
  Kernel& kernel(const slc::CompiledShader& surface,
                 const std::vector<const slc::CompiledShader*>& lights);
  vk::ComputePipeline& utilityPipeline(int which);
  void applyImager(const Instance& imager, RenderedImage& img);

  vk::Context& ctx_;
  ShaderLibrary& shaders_;
  std::map<std::string, std::unique_ptr<Kernel>> kernels_;
  std::unique_ptr<vk::ComputePipeline> hide_, filter_;
  InstanceInitializer instances_;
  PrintBuffer prints_;
  FrameStats stats_;
};

// Exposure, quantisation with dither, and OpenImageIO output. Returns an error or "".
std::string writeImage(const RenderedImage& img, const Options& opt, const std::string& path);

}  // namespace slvk
