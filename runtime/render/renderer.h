#pragma once
// Renders a Scene on a Vulkan context: dice grids in batches, shade them with the
// compiled kernels (lights unrolled), hide the micropolygons into a jittered sample
// buffer, filter to pixels, expose, quantise and write the image.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/hider.h"
#include "render/scene.h"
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

struct RenderedImage {
  int width = 0, height = 0;     // the crop window's pixels
  int originX = 0, originY = 0;  // its place in the full frame
  std::vector<float> rgba;       // filtered and premultiplied, before exposure and quantisation
  std::vector<float> z;          // the nearest opaque depth per pixel, FLT_MAX where empty
  struct Channel {
    std::string name;  // the display mode that asked for it ("N", "s", ...)
    int comps = 0;
    std::vector<float> data;
  };
  std::vector<Channel> aovs;
  const Channel* aov(const std::string& name) const {
    for (const auto& c : aovs)
      if (c.name == name) return &c;
    return nullptr;
  }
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

// One display's channels (by its mode), with exposure and quantisation with dither
// for colour, written through OpenImageIO to `path`. Returns an error or "".
std::string writeImage(const RenderedImage& img, const Options& opt, const Options::Display& d,
                       const std::string& path);

}  // namespace slvk
