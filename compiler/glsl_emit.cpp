// Kernels from checked shaders: the shader, its lights and the hider's view of the
// globals assembled into one compute kernel (the emitter's stage files: emitter.h).
#include "glsl_emit.h"

#include "emitter.h"

namespace slc {

int lightKernelLPlane() { return globalInfo(Global::I).plane; }

namespace {

std::string loadGlobals(const CompiledShader& cs, const std::string& pre,
                        const KernelVariant& variant) {
  std::ostringstream o;
  uint32_t need = cs.globalsRead | cs.globalsWritten;
  // I is P - E with the eye at the origin of current (camera) space.
  if (need & globalBit(Global::I)) need |= globalBit(Global::P);
  for (int g = 0; g < kGlobalCount; ++g) {
    const GlobalInfo& gi = globalInfo(Global(g));
    std::string name = pre + gi.name;
    bool read = (cs.globalsRead >> g) & 1u;
    if (!((need >> g) & 1u)) continue;
    Global G = Global(g);
    if (G == Global::E) {
      o << "  " << name << " = vec3(0.0);\n";
    } else if (G == Global::I) {
      // Perspective: from the eye at the origin; orthographic: along the view axis.
      o << "  " << name << " = slvk_pw(SLVK_FRAME_PERSPECTIVE) != 0u ? " << pre
        << "P : vec3(0.0, 0.0, " << pre << "P.z);\n";
    } else if (G == Global::ncomps) {
      o << "  " << name << " = 3.0;\n";
    } else if (G == Global::time || G == Global::dtime) {
      o << "  " << name << " = 0.0;\n";
    } else if (G == Global::L || G == Global::Cl || G == Global::Ol || G == Global::Ps) {
      o << "  " << name << " = vec3(0.0);\n";
    } else if ((!read || cs.cls == ShaderClass::Surface) && G == Global::Ci) {
      // A surface's Ci starts black and its Oi opaque (nothing is diced into them: what
      // the planes held is another grid's); an atmosphere reads the surface's.
      o << "  " << name << " = vec3(0.0);\n";
    } else if ((!read || cs.cls == ShaderClass::Surface) && G == Global::Oi) {
      o << "  " << name << " = vec3(1.0);\n";
    } else if (variant.uniformColors && (G == Global::Cs || G == Global::Os)) {
      o << "  " << name << " = slvk_opv(slvk_obase + "
        << (G == Global::Cs ? "SLVK_OBJECT_CS" : "SLVK_OBJECT_OS") << ");\n";
    } else if (variant.ngIsN && G == Global::Ng) {
      o << "  " << name << " = slvk_load3(" << globalInfo(Global::N).plane << "u);\n";
    } else if (gi.plane >= 0) {
      o << "  " << name << " = slvk_load" << (componentCount(gi.type) == 3 ? "3" : "1") << "("
        << gi.plane << "u);\n";
    }
  }
  return o.str();
}

}  // namespace

// Inserts the generated helpers where the declarations end; a kernel that prints
// declares the printf buffer (binding 3).
std::string withHelpers(std::string text, size_t at,
                        const std::map<std::string, std::string>& helpers, bool prints,
                        bool maps = false) {
  std::string h;
  for (const auto& [name, code] : helpers) h += code;
  text.insert(at, h);
  if (prints) text.insert(text.find('\n') + 1, "#define SLVK_PRINT 1\n");
  // A kernel that reads maps binds the map table and texels (bindings 5 and 4).
  if (maps) text.insert(text.find('\n') + 1, "#define SLVK_MAPS 1\n");
  return text;
}

// The compiled shader behind an interface (kernels are emitted from its syntax tree).
static const CompiledShader& withSource(const ShaderInterface& s) {
  auto* cs = dynamic_cast<const CompiledShader*>(&s);
  if (!cs) throw std::runtime_error("shader '" + s.name + "' has no source to build kernels from");
  return *cs;
}

KernelSource emitInstanceInitKernel(const ShaderInterface& iface, StringTable& strings) {
  const CompiledShader& shader = withSource(iface);
  std::ostringstream o;
  o << kGlslVersionLine << "// slvk instance initialisation for " << className(shader.cls) << " '"
    << shader.name << "': evaluates parameter defaults once per instance\n";
  o << "layout(local_size_x = 1) in;\n#define SLVK_PARAMS_WRITABLE 1\n";
  o << prelude::glsl() << "\n";
  std::map<std::string, std::string> helpers;
  KernelSource ks;
  Emitter em(shader, "g_", "slvk_sbase", strings, nullptr, {});
  em.helpers_ = &helpers;
  em.prints_ = &ks.prints;
  o << em.declarations();
  size_t helperPos = o.tellp();
  o << "vec3 slvk_ambient() { return vec3(0.0); }\n";
  // Code that calls functions first, then the functions it needs.
  std::string init = em.loadParams("slvk_sbase", true);
  init += em.hoistedInit("slvk_sbase");
  o << em.functions();
  o << "void main() {\n  slvk_sbase = slvk_pc.surfaceBase;\n  slvk_lbase = slvk_sbase;\n"
       "  slvk_obase = 0u;\n  slvk_rec = 0u;\n  slvk_pt = 0u;\n";
  o << init;
  o << "}\n";
  ks.glsl = withHelpers(o.str(), helperPos, helpers, !ks.prints.empty());
  return ks;
}

namespace {
// Each shader's index among the distinct shaders of the list (in first-seen order).
std::vector<int> distinctIndex(const std::vector<const CompiledShader*>& list,
                               std::vector<const CompiledShader*>& distinct) {
  std::vector<int> index;
  for (const CompiledShader* l : list) {
    auto it = std::find(distinct.begin(), distinct.end(), l);
    if (it == distinct.end()) it = distinct.insert(distinct.end(), l);
    index.push_back(static_cast<int>(it - distinct.begin()));
  }
  return index;
}

bool takesDerivatives(const Function& f, int depth = 0) {
  if (f.usesDerivatives) return true;
  if (depth > 64) return false;
  for (const Function* c : f.callees)
    if (c && takesDerivatives(*c, depth + 1)) return true;
  return false;
}
}  // namespace

int splitFloats(const ShaderInterface& iface,
                const std::vector<const ShaderInterface*>& lightIfaces, const std::string& param,
                int maxFloats) {
  std::vector<const CompiledShader*> lights;
  for (const ShaderInterface* l : lightIfaces) lights.push_back(&withSource(*l));
  return splitShader(withSource(iface), lights, param, maxFloats).floats;
}

KernelSource emitKernel(const ShaderInterface& iface,
                        const std::vector<const ShaderInterface*>& lightIfaces,
                        StringTable& strings, const KernelVariant& variant) {
  const CompiledShader& shader = withSource(iface);
  std::vector<const CompiledShader*> lights;
  for (const ShaderInterface* l : lightIfaces) lights.push_back(&withSource(*l));
  KernelSource ks;
  std::ostringstream o;
  o << kGlslVersionLine;
  o << "// slvk kernel for " << className(shader.cls) << " '" << shader.name << "'";
  if (!lights.empty()) {
    o << " with lights";
    for (auto* l : lights) o << " " << l->name;
  }
  // A workgroup per grid, or grids packed into workgroups by a lane table (prelude.glsl's
  // SLVK_GRID_PACKED, which the runtime specialises).
  o << "\nlayout(local_size_x = " << abi::kGridMaxPoints << ") in;\n";
  if (lights.size() > static_cast<size_t>(abi::kPushLights)) o << "#define SLVK_LIGHTS_IN_GRID 1\n";
  o << prelude::glsl() << "\n";
  std::map<std::string, std::string> helpers;
  size_t helperPos = o.tellp();

  // The surface's globals and parameters come first: lights may read them (surface()).
  bool isLightAlone = shader.cls == ShaderClass::Light;
  std::string surfacePre = isLightAlone ? "l0_" : "g_";
  std::vector<const CompiledShader*> lightTypes;
  std::vector<int> typeOfAll = distinctIndex(lights, lightTypes);
  Emitter surfaceEm(shader, surfacePre, "slvk_sbase", strings, &lights, typeOfAll);
  surfaceEm.helpers_ = &helpers;
  surfaceEm.prints_ = &ks.prints;
  if (!isLightAlone) {
    o << "// " << className(shader.cls) << " shader '" << shader.name << "'\n";
    o << surfaceEm.declarations();
  }

  // Distinct light shaders, each compiled once as a function.
  std::vector<const CompiledShader*> types;
  std::vector<int> typeOf = shader.cls == ShaderClass::Light ? distinctIndex({&shader}, types)
                                                             : distinctIndex(lights, types);
  for (size_t k = 0; k < types.size(); ++k) {
    const CompiledShader& l = *types[k];
    std::string pre = "l" + std::to_string(k) + "_";
    Emitter em(l, pre, "slvk_lbase", strings, nullptr, {});
    em.helpers_ = &helpers;
    em.prints_ = &ks.prints;
    if (shader.cls == ShaderClass::Surface) em.surface_ = &shader;
    o << "// light shader '" << l.name << "'\n";
    o << em.declarations() << "bool " << pre << "lit;\n";
    std::string lightBody = em.shaderBody(pre + "body");
    std::string lightParams = em.loadParams("base");
    o << em.functions();
    o << lightBody;
    o << "bool slvk_light_" << k
      << "(uint base, vec3 Ps, out vec3 L, out vec3 Cl, out vec3 Ol) {\n";
    o << "  slvk_lbase = base;\n";
    // Only what the light reads is set: this runs per light, per illuminance.
    uint32_t lightUses = l.globalsRead | l.globalsWritten;
    for (int g = 0; g < kGlobalCount; ++g) {
      if (!((lightUses >> g) & 1u)) continue;
      Global G = Global(g);
      if (G == Global::Ps || G == Global::L || G == Global::Cl || G == Global::Ol) continue;
      Base gt = globalInfo(G).type;
      o << "  " << pre << globalInfo(G).name << " = ";
      if (G == Global::P)
        o << "slvk_xpt(slvk_pm(base), vec3(0.0));\n";  // the light's origin
      else if (G == Global::I)  // the eye's direction to the lit point (an extension)
        o << "slvk_pw(SLVK_FRAME_PERSPECTIVE) != 0u ? Ps : vec3(0.0, 0.0, Ps.z);\n";
      else if (G == Global::Ns)  // the lit point's normal, as diced or displaced
        o << "slvk_load3(" << globalInfo(Global::N).plane << "u);\n";
      else
        o << (gt == Base::Float ? "0.0" : "vec3(0.0)") << ";\n";
    }
    o << "  " << pre << "Ps = Ps;\n  " << pre << "L = vec3(0.0);\n  " << pre
      << "Cl = vec3(0.0);\n  " << pre << "Ol = vec3(1.0);\n  " << pre
      << "lit = " << (l.ambientLight ? "true" : "false") << ";\n";
    o << lightParams;
    o << "  " << pre << "body();\n";
    o << "  L = " << pre << "L;\n  Cl = " << pre << "Cl;\n  Ol = " << pre << "Ol;\n";
    o << "  return " << pre << "lit;\n}\n\n";
  }

  bool isLight = shader.cls == ShaderClass::Light;
  std::string pre = isLight ? "l0_" : "g_";
  if (isLight) {
    // The light alone: evaluate it at each point's P.
    o << "void main() {\n  slvk_begin();\n";
    o << "  vec3 L, Cl, Ol;\n";
    o << "  bool lit = slvk_light_0(slvk_sbase, slvk_load3(" << globalInfo(Global::P).plane
      << "u), L, Cl, Ol);\n";
    o << "  if (!lit) Cl = vec3(0.0);\n";
    o << "  slvk_store3(" << globalInfo(Global::Ci).plane << "u, Cl);\n";
    o << "  slvk_store3(" << globalInfo(Global::Oi).plane << "u, Ol);\n";
    o << "  slvk_store3(" << lightKernelLPlane() << "u, L);\n}\n";
    ks.glsl = withHelpers(o.str(), helperPos, helpers, !ks.prints.empty(), shader.usesMaps);
    ks.usesMaps = shader.usesMaps;
    return ks;
  }
  // The emission of a light function needs its parameters' types; reuse that path.
  Emitter& em = surfaceEm;
  ShaderSplit split;
  if (variant.split != KernelVariant::Split::None) {
    split = splitShader(shader, lights, variant.splitParam, abi::kSplitCacheFloats);
    em.split_ = &split;
    em.splitRecord_ = variant.split == KernelVariant::Split::Record;
    em.splitPlane_ = variant.splitPlane;
  }
  // lightsource() reads light values after each light's own evaluation: no cache then.
  bool cacheLights = shader.usesIlluminance && !shader.usesLightsource &&
                     !(shader.globalsWritten & globalBit(Global::P));
  em.cacheLightsAtP_ = cacheLights;
  // Lights that take derivatives exchange values across the grid: they must run where
  // every point runs them, which the light cache at the start of the kernel does.
  for (const CompiledShader* l : lights) {
    if (!l->program.shader || !takesDerivatives(*l->program.shader)) continue;
    if (l->ambientLight || !cacheLights || !em.illuminanceAllAtP())
      throw std::runtime_error(
          "light shader '" + l->name +
          "' takes derivatives: slvk runs such lights only for "
          "illuminance at P, in surfaces that do not call lightsource() or move P, and not as "
          "ambient lights");
  }
  if (cacheLights)
    for (size_t j = 0; j < lights.size(); ++j)
      if (!lights[j]->ambientLight)
        o << "vec3 slvk_lc_L_" << j << ", slvk_lc_Cl_" << j << ", slvk_lc_Ol_" << j
          << ";\nbool slvk_lc_lit_" << j << ";\n";
  // ambient(): the sum of the ambient lights' Cl.
  o << "vec3 slvk_ambient() {\n  vec3 C = vec3(0.0);\n";
  for (size_t j = 0; j < lights.size(); ++j)
    if (lights[j]->ambientLight)
      o << "  { vec3 L, Cl, Ol; slvk_light_" << typeOf[j] << "(slvk_light_base(" << j
        << "u), g_P, L, Cl, Ol); C += Cl; }\n";
  o << "  return C;\n}\n";
  std::string body = em.shaderBody("slvk_body");
  std::string params = em.loadParams("slvk_sbase", false, &variant);
  o << em.functions();
  o << body;
  o << "void main() {\n  slvk_begin();\n";
  o << loadGlobals(shader, pre, variant);
  o << params;
  bool omni = false;
  for (const CompiledShader* l : lights) omni |= l->omniSolar;
  if (cacheLights && omni)  // the surface normal, facing the eye
    o << "  { vec3 n = slvk_load3(" << globalInfo(Global::N).plane << "u), p = slvk_load3("
      << globalInfo(Global::P).plane
      << "u); slvk_solar_axis = slvk_normalize(dot(n, p) > 0.0 ? -n : n); }\n";
  if (cacheLights)
    for (size_t j = 0; j < lights.size(); ++j)
      if (!lights[j]->ambientLight)
        o << "  slvk_lc_lit_" << j << " = slvk_light_" << typeOf[j] << "(slvk_light_base(" << j
          << "u), " << pre << "P, slvk_lc_L_" << j << ", slvk_lc_Cl_" << j << ", slvk_lc_Ol_" << j
          << ");\n";
  o << "  slvk_body();\n";
  for (int g = 0; g < kGlobalCount; ++g) {
    const GlobalInfo& gi = globalInfo(Global(g));
    bool out = (shader.globalsWritten >> g) & 1u;
    Global G = Global(g);
    // Surfaces always produce Ci and Oi, even when they leave them untouched.
    if ((shader.cls == ShaderClass::Surface || shader.cls == ShaderClass::Volume) &&
        (G == Global::Ci || G == Global::Oi))
      out = true;
    if (!out || gi.plane < 0) continue;
    o << "  slvk_store" << (componentCount(gi.type) == 3 ? "3" : "1") << "(" << gi.plane << "u, "
      << pre << gi.name << ");\n";
  }
  // Output parameters the hider samples as output variables.
  for (const auto& [name, plane] : variant.outputPlanes) {
    int idx = shader.paramIndex(name);
    if (idx < 0) continue;
    const ParamInfo& p = shader.params[static_cast<size_t>(idx)];
    int comps = componentCount(p.type.base);
    if (!p.output || p.type.isArray() || (comps != 1 && comps != 3) ||
        p.type.base == Base::String || p.type.base == Base::Matrix)
      continue;
    o << "  slvk_store" << comps << "(" << plane << "u, "
      << em.paramSymbol(static_cast<size_t>(idx)) << ");\n";
  }
  o << "}\n";
  for (auto& w : em.warnings) ks.warnings.push_back(w);
  ks.usesMaps = shader.usesMaps;
  for (const CompiledShader* l : lights) ks.usesMaps |= l->usesMaps;
  ks.glsl = withHelpers(o.str(), helperPos, helpers, !ks.prints.empty(), ks.usesMaps);
  return ks;
}

}  // namespace slc
