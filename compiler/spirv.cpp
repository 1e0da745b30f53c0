// glslang and SPIRV-Tools behind two functions.
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <mutex>
#include <spirv-tools/libspirv.hpp>

#include "compiler.h"

namespace slc {

namespace {
void initGlslang() {
  static std::once_flag once;
  std::call_once(once, [] { glslang::InitializeProcess(); });
}
}  // namespace

bool glslToSpirv(const std::string& glsl, std::vector<uint32_t>& spirv, std::string& log) {
  initGlslang();
  glslang::TShader shader(EShLangCompute);
  const char* src = glsl.c_str();
  shader.setStrings(&src, 1);
  shader.setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_2);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_5);
  EShMessages msgs = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
  if (!shader.parse(GetDefaultResources(), kGlslVersion, false, msgs)) {
    log = shader.getInfoLog();
    return false;
  }
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(msgs)) {
    log = program.getInfoLog();
    return false;
  }
  glslang::SpvOptions opt;
  opt.disableOptimizer = false;
  opt.optimizeSize = false;
  spirv.clear();
  glslang::GlslangToSpv(*program.getIntermediate(EShLangCompute), spirv, &opt);
  return true;
}

bool validateSpirv(const std::vector<uint32_t>& spirv, std::string& log) {
  spvtools::SpirvTools tools(SPV_ENV_VULKAN_1_2);
  log.clear();
  tools.SetMessageConsumer(
      [&](spv_message_level_t, const char*, const spv_position_t& pos, const char* m) {
        log += "spirv-val: word " + std::to_string(pos.index) + ": " + m + "\n";
      });
  return tools.Validate(spirv);
}

}  // namespace slc
