#include "render/imager.h"

#include "globals.h"
#include "shade/kernel_runner.h"

namespace slvk {

std::string applyImager(vk::Context& ctx, slc::StringTable& strings, const Instance& imager,
                        RenderedImage& img, int fullWidth, int fullHeight, const MapStore& maps,
                        std::vector<std::string>& messages) {
  uint32_t n = static_cast<uint32_t>(img.width * img.height);
  uint32_t grids = (n + abi::kGridMaxPoints - 1) / abi::kGridMaxPoints;
  KernelRunner k(ctx, strings, *imager.shader, {}, grids, false);
  // A parameter the imager lacks is a warning, as on any other shader.
  k.setInstances(imager.params, {}, [&](const std::string& m) { messages.push_back(m); });
  k.setMaps(maps.texels(), maps.table());
  uint32_t w = static_cast<uint32_t>(img.width);
  for (uint32_t i = 0; i < n; ++i) {
    const float* px = &img.rgba[static_cast<size_t>(i) * 4];
    float x = static_cast<float>(img.originX + static_cast<int>(i % w)) + 0.5f;
    float y = static_cast<float>(img.originY + static_cast<int>(i / w)) + 0.5f;
    k.plane(abi::kPlaneP)[i] = x;
    k.plane(abi::kPlaneP + 1)[i] = y;
    // s and t (not imager variables in the spec; older imagers read them): NDC.
    k.plane(abi::kPlaneS)[i] = x / static_cast<float>(fullWidth);
    k.plane(abi::kPlaneT)[i] = y / static_cast<float>(fullHeight);
    for (uint32_t c = 0; c < 3; ++c) {
      k.plane(abi::kPlaneCi + c)[i] = px[c];
      k.plane(abi::kPlaneOi + c)[i] = px[3];
    }
    k.plane(abi::kPlaneAlpha)[i] = px[3];
  }
  k.run();
  if (k.loopStopped())
    messages.push_back("imager '" + imager.shader->name +
                       "': a loop ran past its iteration budget at some pixels and was stopped "
                       "there (Option \"limits\" \"shaderloops\" sets it)");
  bool writesAlpha = imager.shader->globalsWritten & slc::globalBit(slc::Global::alpha);
  for (uint32_t i = 0; i < n; ++i) {
    float* px = &img.rgba[static_cast<size_t>(i) * 4];
    for (uint32_t c = 0; c < 3; ++c) px[c] = k.plane(abi::kPlaneCi + c)[i];
    if (writesAlpha) px[3] = k.plane(abi::kPlaneAlpha)[i];
  }
  return k.printed();
}

}  // namespace slvk
