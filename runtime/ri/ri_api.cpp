// The C binding over the same Scene the RIB reader drives: RiBegin makes a Vulkan
// context, a shader library and a renderer; each RiWorldEnd renders to the Display.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/bases.h"
#include "render/renderer.h"
#include "ri/procedural.h"
#include "ri/requests.h"
#include "ri/ri.h"
#include "ri/ri_attach.h"
#include "ri/rib_reader.h"
#include "scene/scene.h"
#include "shade/shader_library.h"
#include "vk/context.h"

RtBasis RiBezierBasis = SLVK_BEZIER_BASIS;
RtBasis RiBSplineBasis = SLVK_BSPLINE_BASIS;
RtBasis RiCatmullRomBasis = SLVK_CATMULLROM_BASIS;
RtBasis RiHermiteBasis = SLVK_HERMITE_BASIS;
RtBasis RiPowerBasis = SLVK_POWER_BASIS;

// The filter functions of RI spec 3.2 (the renderer evaluates the same formulas).
RtFloat RiBoxFilter(RtFloat, RtFloat, RtFloat, RtFloat) { return 1; }
RtFloat RiTriangleFilter(RtFloat x, RtFloat y, RtFloat xw, RtFloat yw) {
  return (1 - std::fabs(x) / (xw * 0.5f)) * (1 - std::fabs(y) / (yw * 0.5f));
}
static float catmullRom1(float x) {
  x = std::fabs(x);
  if (x < 1) return 1.5f * x * x * x - 2.5f * x * x + 1;
  if (x < 2) return -0.5f * x * x * x + 2.5f * x * x - 4 * x + 2;
  return 0;
}
RtFloat RiCatmullRomFilter(RtFloat x, RtFloat y, RtFloat xw, RtFloat yw) {
  return catmullRom1(x / (xw * 0.5f) * 2) * catmullRom1(y / (yw * 0.5f) * 2);
}
RtFloat RiGaussianFilter(RtFloat x, RtFloat y, RtFloat xw, RtFloat yw) {
  float a = x / (xw * 0.5f), b = y / (yw * 0.5f);
  return std::exp(-2 * (a * a + b * b));
}
RtFloat RiSincFilter(RtFloat x, RtFloat y, RtFloat xw, RtFloat yw) {
  auto sinc = [](float v) {
    return std::fabs(v) < 1e-5f ? 1.f : std::sin(float(M_PI) * v) / (float(M_PI) * v);
  };
  float wx = 0.5f + 0.5f * std::cos(float(M_PI) * x / (xw * 0.5f));
  float wy = 0.5f + 0.5f * std::cos(float(M_PI) * y / (yw * 0.5f));
  return sinc(x) * sinc(y) * wx * wy;
}

namespace {

// What the binding keeps for the scene its calls act on: the handles it gave out.
struct RiFront {
  slvk::Scene* scene;
  slvk::ShaderLibrary* shaders;
  std::map<RtLightHandle, int> lights;
  std::map<RtObjectHandle, int> objects;
  std::vector<std::unique_ptr<int>> handles;
  // A handle that stays valid while the front lives.
  void* handle(int id) {
    handles.push_back(std::make_unique<int>(id));
    return handles.back().get();
  }
};

struct RiState {
  slvk::vk::Context ctx;
  slvk::ShaderLibrary shaders;
  slvk::Renderer renderer{ctx, shaders};
  slvk::Scene scene{shaders, [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); }};
  RiFront front{&scene, &shaders, {}, {}, {}};
  RiState() {
    scene.setRenderer([this](const slvk::Scene& s) {
      renderer.render(s, "");
      for (auto& m : renderer.messages) std::fprintf(stderr, "slvk: %s\n", m.c_str());
    });
  }
};
std::unique_ptr<RiState> g;
// A scene that a RIB file's DynamicLoad procedural lends the binding (slvk::AttachedRi).
RiFront* attached = nullptr;

RiFront* front() { return attached ? attached : g ? &g->front : nullptr; }

slvk::Scene* scene() {
  RiFront* f = front();
  if (!f) {
    std::fprintf(stderr, "slvk: warning: Ri call before RiBegin ignored\n");
    return nullptr;
  }
  if (!attached) f->scene->where = "<Ri>";
  return f->scene;
}

// Values of each class a request's parameter list holds (RI spec 3.2, section 5).
using Counts = slvk::VarCounts;
const Counts kOne{1, 1, 1, 1};
const Counts kQuadric{1, 4, 4, 4};

// A C parameter list as name-value pairs: each token's declaration (inline, Declare,
// the shader's own parameter, or the standard one) says how many values it points at.
slvk::ParamList convert(RtInt n, RtToken tokens[], RtPointer values[], const Counts& counts,
                        const slc::ShaderInterface* shader = nullptr) {
  using D = slvk::Declaration;
  slvk::ParamList list;
  for (RtInt i = 0; i < n; ++i) {
    if (!tokens[i]) break;
    slvk::ParamValue p = slvk::makeParam(tokens[i]);
    // The shader parameter's own type: strings, or floats by its component count.
    D own;
    if (int idx = shader ? shader->paramIndex(p.name) : -1; idx >= 0) {
      const auto& info = shader->params[static_cast<size_t>(idx)];
      own.type = info.type.base == slc::Base::String ? D::Type::String : D::Type::Float;
      own.arraySize = slc::recordWords(info.type);
    }
    D d = front()->scene->declarations().lookup(p.name, p.decl, &own);
    if (!d.known()) {
      std::fprintf(stderr, "slvk: warning: parameter \"%s\" has no declaration; ignored\n",
                   p.name.c_str());
      continue;
    }
    size_t count = static_cast<size_t>(d.valuesPerItem()) * counts.of(d.cls);
    if (d.type == D::Type::String) {
      auto* s = static_cast<RtString*>(values[i]);
      for (size_t k = 0; k < count; ++k) p.strings.emplace_back(s[k] ? s[k] : "");
    } else if (d.type == D::Type::Integer) {
      auto* k = static_cast<RtInt*>(values[i]);
      for (size_t j = 0; j < count; ++j) p.floats.push_back(static_cast<float>(k[j]));
    } else {
      auto* f = static_cast<RtFloat*>(values[i]);
      p.floats.assign(f, f + count);
    }
    list.push_back(std::move(p));
  }
  return list;
}

// Collects "token", value pairs up to RI_NULL.
void collect(va_list ap, std::vector<RtToken>& t, std::vector<RtPointer>& v) {
  for (;;) {
    RtToken tok = va_arg(ap, RtToken);
    if (!tok) break;
    t.push_back(tok);
    v.push_back(va_arg(ap, RtPointer));
  }
}

#define SLVK_VARARGS(last, call)             \
  std::vector<RtToken> toks;                 \
  std::vector<RtPointer> vals;               \
  va_list ap;                                \
  va_start(ap, last);                        \
  collect(ap, toks, vals);                   \
  va_end(ap);                                \
  RtInt n = static_cast<RtInt>(toks.size()); \
  call

// Runs the request's row of the table the RIB reader runs too (ri/requests.h).
void request(const char* name, slvk::RequestArgs args) {
  auto* s = scene();
  if (!s) return;
  if (const slvk::Request* r = slvk::findRequest(name)) {
    if (std::string bad = slvk::nonFiniteArgument(args); !bad.empty())
      s->error(std::string(name) + ": " + bad + "; ignored");
    else
      slvk::runRequest(*r, *s, args);
  } else
    s->error(std::string("internal: no request row for '") + name + "'");
}
std::string str(const char* s, const char* fallback = "") { return s ? s : fallback; }
std::vector<float> floats(const float* v, size_t n) { return {v, v + n}; }
std::vector<float> ints(const RtInt* v, size_t n) { return {v, v + n}; }
size_t sum(const RtInt* v, RtInt n) {
  size_t s = 0;
  for (RtInt i = 0; i < n; ++i) s += static_cast<size_t>(std::max(v[i], 0));
  return s;
}
size_t maxIndexPlusOne(const RtInt* v, size_t n) {
  RtInt m = -1;
  for (size_t i = 0; i < n; ++i) m = std::max(m, v[i]);
  return static_cast<size_t>(m + 1);
}

const slc::ShaderInterface* findShader(const char* name) {
  std::string err;
  return front() && name ? front()->shaders->find(name, err).get() : nullptr;
}

// A shader request: its parameters typed by the shader's own declarations too.
void shaderRequest(const char* what, RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (!scene() || !name) return;
  slvk::RequestArgs a;
  a.s = {name};
  a.params = convert(n, t, v, kOne, findShader(name));
  request(what, std::move(a));
}
// A geometric request with positional numbers and arrays and its parameter list.
void geometry(const char* name, std::vector<float> f, std::vector<std::vector<float>> arrays,
              const Counts& counts, RtInt n, RtToken t[], RtPointer v[],
              std::vector<std::string> strs = {}) {
  if (!scene()) return;
  slvk::RequestArgs a;
  a.f = std::move(f);
  a.a = std::move(arrays);
  a.s = std::move(strs);
  a.params = convert(n, t, v, counts);
  request(name, std::move(a));
}

}  // namespace

extern "C" {

RtVoid RiBegin(RtToken) {
  if (g) {
    std::fprintf(stderr, "slvk: warning: RiBegin inside RiBegin ignored\n");
    return;
  }
  try {
    g = std::make_unique<RiState>();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slvk: error: %s\n", e.what());
  }
}
RtVoid RiEnd(void) { g.reset(); }
RtToken RiDeclare(const char* name, const char* declaration) {
  if (name && declaration) request("Declare", {{}, {name, declaration}, {}, {}});
  return const_cast<RtToken>(name);
}

RtVoid RiFrameBegin(RtInt number) { request("FrameBegin", {{float(number)}}); }
RtVoid RiFrameEnd(void) { request("FrameEnd", {}); }
RtVoid RiCropWindow(RtFloat xmin, RtFloat xmax, RtFloat ymin, RtFloat ymax) {
  request("CropWindow", {{xmin, xmax, ymin, ymax}});
}
RtVoid RiOption(RtToken name, ...) {
  SLVK_VARARGS(name, RiOptionV(name, n, toks.data(), vals.data()));
}
RtVoid RiOptionV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (scene() && name) request("Option", {{}, {name}, {}, convert(n, t, v, kOne)});
}
RtVoid RiAttribute(RtToken name, ...) {
  SLVK_VARARGS(name, RiAttributeV(name, n, toks.data(), vals.data()));
}
RtVoid RiAttributeV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (scene() && name) request("Attribute", {{}, {name}, {}, convert(n, t, v, kOne)});
}
// The standard handlers are told apart by address: the scene applies the policy.
RtVoid RiErrorIgnore(RtInt, RtInt, char*) {}
RtVoid RiErrorPrint(RtInt, RtInt, char*) {}
RtVoid RiErrorAbort(RtInt, RtInt, char*) {}
RtVoid RiErrorHandler(RtErrorHandler handler) {
  const char* policy = handler == RiErrorIgnore  ? "ignore"
                       : handler == RiErrorAbort ? "abort"
                                                 : "print";
  request("ErrorHandler", {{}, {policy}});
}

RtVoid RiFormat(RtInt x, RtInt y, RtFloat a) { request("Format", {{float(x), float(y), a}}); }
RtVoid RiProjection(RtToken name, ...) {
  SLVK_VARARGS(name, RiProjectionV(name, n, toks.data(), vals.data()));
}
RtVoid RiProjectionV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (scene()) request("Projection", {{}, {str(name)}, {}, convert(n, t, v, kOne)});
}
RtVoid RiClipping(RtFloat n, RtFloat f) { request("Clipping", {{n, f}}); }
RtVoid RiScreenWindow(RtFloat l, RtFloat r, RtFloat b, RtFloat t) {
  request("ScreenWindow", {{}, {}, {{l, r, b, t}}});
}
RtVoid RiPixelSamples(RtFloat x, RtFloat y) { request("PixelSamples", {{x, y}}); }
namespace {
// The name of a standard filter function (RiGaussianFilter, ...); user functions are
// not run: `what` warns and gaussian stands in.
const char* filterName(RtFilterFunc f, const char* what) {
  const char* name = f == RiBoxFilter          ? "box"
                     : f == RiTriangleFilter   ? "triangle"
                     : f == RiCatmullRomFilter ? "catmull-rom"
                     : f == RiSincFilter       ? "sinc"
                                               : "gaussian";
  if (f != RiGaussianFilter && name == std::string("gaussian") && scene())
    scene()->warn(std::string(what) + ": user filter functions are not supported, using gaussian");
  return name;
}
}  // namespace

RtVoid RiPixelFilter(RtFilterFunc f, RtFloat xw, RtFloat yw) {
  if (!scene()) return;
  request("PixelFilter", {{xw, yw}, {filterName(f, "RiPixelFilter")}});
}
// Their parameter lists hold nothing slvk reads.
RtVoid RiMakeTexture(const char* pic, const char* tex, RtToken swrap, RtToken twrap, RtFilterFunc f,
                     RtFloat sw, RtFloat tw, ...) {
  request("MakeTexture",
          {{sw, tw}, {str(pic), str(tex), str(swrap), str(twrap), filterName(f, "RiMakeTexture")}});
}
RtVoid RiMakeShadow(const char* pic, const char* tex, ...) {
  request("MakeShadow", {{}, {str(pic), str(tex)}});
}
RtVoid RiMakeLatLongEnvironment(const char* pic, const char* tex, RtFilterFunc f, RtFloat sw,
                                RtFloat tw, ...) {
  request("MakeLatLongEnvironment",
          {{sw, tw}, {str(pic), str(tex), filterName(f, "RiMakeLatLongEnvironment")}});
}
RtVoid RiMakeCubeFaceEnvironment(const char* px, const char* nx, const char* py, const char* ny,
                                 const char* pz, const char* nz, const char* tex, RtFloat fov,
                                 RtFilterFunc f, RtFloat sw, RtFloat tw, ...) {
  request("MakeCubeFaceEnvironment", {{fov, sw, tw},
                                      {str(px), str(nx), str(py), str(ny), str(pz), str(nz),
                                       str(tex), filterName(f, "RiMakeCubeFaceEnvironment")}});
}
RtVoid RiExposure(RtFloat gain, RtFloat gamma) { request("Exposure", {{gain, gamma}}); }
RtVoid RiQuantize(RtToken type, RtInt one, RtInt mn, RtInt mx, RtFloat d) {
  request("Quantize", {{float(one), float(mn), float(mx), d}, {str(type)}});
}
RtVoid RiDisplay(const char* name, RtToken type, RtToken mode, ...) {
  SLVK_VARARGS(mode, RiDisplayV(name, type, mode, n, toks.data(), vals.data()));
}
RtVoid RiDisplayV(const char* name, RtToken type, RtToken mode, RtInt n, RtToken t[],
                  RtPointer v[]) {
  if (scene())
    request("Display", {{},
                        {str(name, "ri.tif"), str(type, "file"), str(mode, "rgba")},
                        {},
                        convert(n, t, v, kOne)});
}
RtVoid RiHider(RtToken type, ...) {
  SLVK_VARARGS(type, RiHiderV(type, n, toks.data(), vals.data()));
}
RtVoid RiHiderV(RtToken type, RtInt n, RtToken t[], RtPointer v[]) {
  if (scene()) request("Hider", {{}, {str(type, "hidden")}, {}, convert(n, t, v, kOne)});
}
RtVoid RiShadingRate(RtFloat r) { request("ShadingRate", {{r}}); }
RtVoid RiWorldBegin(void) { request("WorldBegin", {}); }
RtVoid RiWorldEnd(void) { request("WorldEnd", {}); }
RtVoid RiAttributeBegin(void) { request("AttributeBegin", {}); }
RtVoid RiAttributeEnd(void) { request("AttributeEnd", {}); }
RtVoid RiTransformBegin(void) { request("TransformBegin", {}); }
RtVoid RiTransformEnd(void) { request("TransformEnd", {}); }
RtObjectHandle RiObjectBegin(void) {
  if (!scene()) return nullptr;
  int id = static_cast<int>(front()->objects.size()) + 1;
  RtObjectHandle h = front()->handle(id);
  front()->objects[h] = id;
  request("ObjectBegin", {{float(id)}});
  return h;
}
RtVoid RiObjectEnd(void) { request("ObjectEnd", {}); }
RtVoid RiSolidBegin(RtToken operation) {
  request("SolidBegin", {{}, {str(operation, "primitive")}});
}
RtVoid RiSolidEnd(void) { request("SolidEnd", {}); }
RtVoid RiObjectInstance(RtObjectHandle h) {
  auto* s = scene();
  if (!s) return;
  auto it = front()->objects.find(h);
  if (it == front()->objects.end())
    s->warn("RiObjectInstance: unknown object handle");
  else
    request("ObjectInstance", {{float(it->second)}});
}
RtVoid RiIdentity(void) { request("Identity", {}); }
RtVoid RiTransform(RtMatrix m) { request("Transform", {{}, {}, {floats(&m[0][0], 16)}}); }
RtVoid RiConcatTransform(RtMatrix m) {
  request("ConcatTransform", {{}, {}, {floats(&m[0][0], 16)}});
}
RtVoid RiTranslate(RtFloat x, RtFloat y, RtFloat z) { request("Translate", {{x, y, z}}); }
RtVoid RiRotate(RtFloat a, RtFloat x, RtFloat y, RtFloat z) { request("Rotate", {{a, x, y, z}}); }
RtVoid RiScale(RtFloat x, RtFloat y, RtFloat z) { request("Scale", {{x, y, z}}); }
RtVoid RiCoordinateSystem(RtToken space) {
  if (space) request("CoordinateSystem", {{}, {space}});
}
RtVoid RiColor(RtColor c) { request("Color", {{}, {}, {floats(c, 3)}}); }
RtVoid RiOpacity(RtColor c) { request("Opacity", {{}, {}, {floats(c, 3)}}); }
RtVoid RiSurface(RtToken name, ...) {
  SLVK_VARARGS(name, RiSurfaceV(name, n, toks.data(), vals.data()));
}
RtVoid RiSurfaceV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  shaderRequest("Surface", name, n, t, v);
}
RtVoid RiDisplacement(RtToken name, ...) {
  SLVK_VARARGS(name, RiDisplacementV(name, n, toks.data(), vals.data()));
}
RtVoid RiDisplacementV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  shaderRequest("Displacement", name, n, t, v);
}
RtVoid RiAtmosphere(RtToken name, ...) {
  SLVK_VARARGS(name, RiAtmosphereV(name, n, toks.data(), vals.data()));
}
RtVoid RiAtmosphereV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  shaderRequest("Atmosphere", name, n, t, v);
}
RtVoid RiImager(RtToken name, ...) {
  SLVK_VARARGS(name, RiImagerV(name, n, toks.data(), vals.data()));
}
RtVoid RiImagerV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  shaderRequest("Imager", name, n, t, v);
}
RtLightHandle RiLightSource(RtToken name, ...) {
  SLVK_VARARGS(name, return RiLightSourceV(name, n, toks.data(), vals.data()));
}
RtLightHandle RiLightSourceV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  auto* s = scene();
  if (!s || !name) return nullptr;
  slvk::ParamList params = convert(n, t, v, kOne, findShader(name));
  if (std::string bad = slvk::nonFiniteArgument({{}, {}, {}, params}); !bad.empty()) {
    s->error("RiLightSource: " + bad + "; ignored");
    return nullptr;
  }
  int id = s->lightSource(name, params);
  RtLightHandle h = front()->handle(id);
  front()->lights[h] = id;
  return h;
}
RtLightHandle RiAreaLightSource(RtToken name, ...) {
  SLVK_VARARGS(name, return RiAreaLightSourceV(name, n, toks.data(), vals.data()));
}
RtLightHandle RiAreaLightSourceV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  // No area sampling: an ordinary light source, as the spec allows.
  return RiLightSourceV(name, n, t, v);
}
RtVoid RiCoordSysTransform(RtToken space) {
  if (space) request("CoordSysTransform", {{}, {space}});
}
RtPoint* RiTransformPoints(RtToken from, RtToken to, RtInt n, RtPoint points[]) {
  auto* s = scene();
  if (!s || !from || !to || n < 0) return nullptr;
  std::vector<glm::vec3> p(static_cast<size_t>(n));
  for (RtInt i = 0; i < n; ++i) p[i] = glm::vec3(points[i][0], points[i][1], points[i][2]);
  if (!s->transformPoints(from, to, p)) return nullptr;
  for (RtInt i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) points[i][k] = p[static_cast<size_t>(i)][k];
  return points;
}
RtVoid RiTextureCoordinates(RtFloat s1, RtFloat t1, RtFloat s2, RtFloat t2, RtFloat s3, RtFloat t3,
                            RtFloat s4, RtFloat t4) {
  request("TextureCoordinates", {{}, {}, {{s1, t1, s2, t2, s3, t3, s4, t4}}});
}
RtVoid RiFrameAspectRatio(RtFloat aspect) { request("FrameAspectRatio", {{aspect}}); }
RtVoid RiBound(RtBound bound) {
  if (bound) request("Bound", {{}, {}, {floats(bound, 6)}});
}
RtVoid RiDetail(RtBound bound) {
  if (bound) request("Detail", {{}, {}, {floats(bound, 6)}});
}
RtVoid RiDetailRange(RtFloat minvis, RtFloat lowtran, RtFloat uptran, RtFloat maxvis) {
  request("DetailRange", {{}, {}, {{minvis, lowtran, uptran, maxvis}}});
}
RtVoid RiRelativeDetail(RtFloat relativedetail) { request("RelativeDetail", {{relativedetail}}); }
RtVoid RiShutter(RtFloat open, RtFloat close) { request("Shutter", {{open, close}}); }
RtVoid RiMotionBeginV(RtInt n, RtFloat times[]) {
  slvk::RequestArgs a;
  a.a.push_back(n > 0 && times ? floats(times, static_cast<size_t>(n)) : std::vector<float>{});
  request("MotionBegin", std::move(a));
}
RtVoid RiMotionBegin(RtInt n, ...) {
  std::vector<RtFloat> times;
  va_list ap;
  va_start(ap, n);
  for (RtInt k = 0; k < n && k < 4096; ++k)
    times.push_back(static_cast<RtFloat>(va_arg(ap, double)));
  va_end(ap);
  RiMotionBeginV(static_cast<RtInt>(times.size()), times.data());
}
RtVoid RiMotionEnd(void) { request("MotionEnd", {}); }
RtVoid RiDepthOfField(RtFloat fstop, RtFloat focallength, RtFloat focaldistance) {
  request("DepthOfField", {{fstop, focallength, focaldistance}});
}
RtVoid RiIlluminate(RtLightHandle light, RtBoolean on) {
  auto* s = scene();
  if (!s) return;
  auto it = front()->lights.find(light);
  if (it == front()->lights.end()) {
    s->warn("RiIlluminate: unknown light handle");
    return;
  }
  s->illuminate(it->second, on != 0);
}
RtVoid RiBasis(RtBasis u, RtInt us, RtBasis v, RtInt vs) {
  request("Basis", {{float(us), float(vs)}, {}, {floats(&u[0][0], 16), floats(&v[0][0], 16)}});
}
RtVoid RiOrientation(RtToken o) {
  if (o) request("Orientation", {{}, {o}});
}
RtVoid RiSides(RtInt n) { request("Sides", {{float(n)}}); }
RtVoid RiMatte(RtBoolean on) { request("Matte", {{on ? 1.f : 0.f}}); }
RtVoid RiShadingInterpolation(RtToken type) {
  if (type) request("ShadingInterpolation", {{}, {type}});
}
RtVoid RiReverseOrientation(void) { request("ReverseOrientation", {}); }

// Geometry: each V form reads its parameter list by the counts of its primitive.
RtVoid RiSphere(RtFloat r, RtFloat zmin, RtFloat zmax, RtFloat tmax, ...) {
  SLVK_VARARGS(tmax, RiSphereV(r, zmin, zmax, tmax, n, toks.data(), vals.data()));
}
RtVoid RiSphereV(RtFloat r, RtFloat zmin, RtFloat zmax, RtFloat tmax, RtInt n, RtToken t[],
                 RtPointer v[]) {
  geometry("Sphere", {r, zmin, zmax, tmax}, {}, kQuadric, n, t, v);
}
RtVoid RiCylinder(RtFloat r, RtFloat zmin, RtFloat zmax, RtFloat tmax, ...) {
  SLVK_VARARGS(tmax, RiCylinderV(r, zmin, zmax, tmax, n, toks.data(), vals.data()));
}
RtVoid RiCylinderV(RtFloat r, RtFloat zmin, RtFloat zmax, RtFloat tmax, RtInt n, RtToken t[],
                   RtPointer v[]) {
  geometry("Cylinder", {r, zmin, zmax, tmax}, {}, kQuadric, n, t, v);
}
RtVoid RiParaboloid(RtFloat rmax, RtFloat zmin, RtFloat zmax, RtFloat tmax, ...) {
  SLVK_VARARGS(tmax, RiParaboloidV(rmax, zmin, zmax, tmax, n, toks.data(), vals.data()));
}
RtVoid RiParaboloidV(RtFloat rmax, RtFloat zmin, RtFloat zmax, RtFloat tmax, RtInt n, RtToken t[],
                     RtPointer v[]) {
  geometry("Paraboloid", {rmax, zmin, zmax, tmax}, {}, kQuadric, n, t, v);
}
RtVoid RiCone(RtFloat height, RtFloat radius, RtFloat tmax, ...) {
  SLVK_VARARGS(tmax, RiConeV(height, radius, tmax, n, toks.data(), vals.data()));
}
RtVoid RiConeV(RtFloat height, RtFloat radius, RtFloat tmax, RtInt n, RtToken t[], RtPointer v[]) {
  geometry("Cone", {height, radius, tmax}, {}, kQuadric, n, t, v);
}
RtVoid RiDisk(RtFloat height, RtFloat radius, RtFloat tmax, ...) {
  SLVK_VARARGS(tmax, RiDiskV(height, radius, tmax, n, toks.data(), vals.data()));
}
RtVoid RiDiskV(RtFloat height, RtFloat radius, RtFloat tmax, RtInt n, RtToken t[], RtPointer v[]) {
  geometry("Disk", {height, radius, tmax}, {}, kQuadric, n, t, v);
}
RtVoid RiHyperboloid(RtPoint p1, RtPoint p2, RtFloat tmax, ...) {
  SLVK_VARARGS(tmax, RiHyperboloidV(p1, p2, tmax, n, toks.data(), vals.data()));
}
RtVoid RiHyperboloidV(RtPoint p1, RtPoint p2, RtFloat tmax, RtInt n, RtToken t[], RtPointer v[]) {
  geometry("Hyperboloid", {tmax}, {floats(p1, 3), floats(p2, 3)}, kQuadric, n, t, v);
}
RtVoid RiTorus(RtFloat rmajor, RtFloat rminor, RtFloat pmin, RtFloat pmax, RtFloat tmax, ...) {
  SLVK_VARARGS(tmax, RiTorusV(rmajor, rminor, pmin, pmax, tmax, n, toks.data(), vals.data()));
}
RtVoid RiTorusV(RtFloat rmajor, RtFloat rminor, RtFloat pmin, RtFloat pmax, RtFloat tmax, RtInt n,
                RtToken t[], RtPointer v[]) {
  geometry("Torus", {rmajor, rminor, pmin, pmax, tmax}, {}, kQuadric, n, t, v);
}
RtVoid RiPolygon(RtInt nv, ...) { SLVK_VARARGS(nv, RiPolygonV(nv, n, toks.data(), vals.data())); }
RtVoid RiPolygonV(RtInt nv, RtInt n, RtToken t[], RtPointer v[]) {
  size_t k = static_cast<size_t>(std::max(nv, 0));
  geometry("Polygon", {}, {}, {1, k, k, k}, n, t, v);
}
RtVoid RiPoints(RtInt npoints, ...) {
  SLVK_VARARGS(npoints, RiPointsV(npoints, n, toks.data(), vals.data()));
}
RtVoid RiPointsV(RtInt npoints, RtInt n, RtToken t[], RtPointer v[]) {
  size_t k = static_cast<size_t>(std::max(npoints, 0));
  geometry("Points", {}, {}, {1, k, k, k}, n, t, v);
}
RtVoid RiGeneralPolygon(RtInt nloops, RtInt nverts[], ...) {
  SLVK_VARARGS(nverts, RiGeneralPolygonV(nloops, nverts, n, toks.data(), vals.data()));
}
RtVoid RiGeneralPolygonV(RtInt nloops, RtInt nverts[], RtInt n, RtToken t[], RtPointer v[]) {
  if (nloops < 0 || !nverts) return;
  size_t k = sum(nverts, nloops);
  geometry("GeneralPolygon", {}, {ints(nverts, static_cast<size_t>(nloops))}, {1, k, k, k}, n, t,
           v);
}
RtVoid RiPointsPolygons(RtInt npolys, RtInt nverts[], RtInt verts[], ...) {
  SLVK_VARARGS(verts, RiPointsPolygonsV(npolys, nverts, verts, n, toks.data(), vals.data()));
}
RtVoid RiPointsPolygonsV(RtInt npolys, RtInt nverts[], RtInt verts[], RtInt n, RtToken t[],
                         RtPointer v[]) {
  if (npolys < 0 || !nverts || !verts) return;
  size_t corners = sum(nverts, npolys), points = maxIndexPlusOne(verts, corners);
  geometry("PointsPolygons", {}, {ints(nverts, static_cast<size_t>(npolys)), ints(verts, corners)},
           {static_cast<size_t>(npolys), points, points, corners}, n, t, v);
}
RtVoid RiPointsGeneralPolygons(RtInt npolys, RtInt nloops[], RtInt nverts[], RtInt verts[], ...) {
  SLVK_VARARGS(
      verts, RiPointsGeneralPolygonsV(npolys, nloops, nverts, verts, n, toks.data(), vals.data()));
}
RtVoid RiPointsGeneralPolygonsV(RtInt npolys, RtInt nloops[], RtInt nverts[], RtInt verts[],
                                RtInt n, RtToken t[], RtPointer v[]) {
  if (npolys < 0 || !nloops || !nverts || !verts) return;
  size_t loops = sum(nloops, npolys);
  size_t corners = sum(nverts, static_cast<RtInt>(loops)), points = maxIndexPlusOne(verts, corners);
  geometry("PointsGeneralPolygons", {},
           {ints(nloops, static_cast<size_t>(npolys)), ints(nverts, loops), ints(verts, corners)},
           {static_cast<size_t>(npolys), points, points, corners}, n, t, v);
}
RtVoid RiPatch(RtToken type, ...) {
  SLVK_VARARGS(type, RiPatchV(type, n, toks.data(), vals.data()));
}
RtVoid RiPatchV(RtToken type, RtInt n, RtToken t[], RtPointer v[]) {
  if (!type) return;
  size_t vertices = std::strcmp(type, "bicubic") == 0 ? 16 : 4;
  geometry("Patch", {}, {}, {1, 4, vertices, 4}, n, t, v, {type});
}
RtVoid RiPatchMesh(RtToken type, RtInt nu, RtToken uwrap, RtInt nv, RtToken vwrap, ...) {
  SLVK_VARARGS(vwrap, RiPatchMeshV(type, nu, uwrap, nv, vwrap, n, toks.data(), vals.data()));
}
RtVoid RiPatchMeshV(RtToken type, RtInt nu, RtToken uwrap, RtInt nv, RtToken vwrap, RtInt n,
                    RtToken t[], RtPointer v[]) {
  auto* s = scene();
  if (!s || !type || !uwrap || !vwrap) return;
  Counts counts = s->patchMeshCounts(type, nu, std::strcmp(uwrap, "periodic") == 0, nv,
                                     std::strcmp(vwrap, "periodic") == 0);
  geometry("PatchMesh", {float(nu), float(nv)}, {}, counts, n, t, v, {type, uwrap, vwrap});
}
RtVoid RiNuPatch(RtInt nu, RtInt uorder, RtFloat uknot[], RtFloat umin, RtFloat umax, RtInt nv,
                 RtInt vorder, RtFloat vknot[], RtFloat vmin, RtFloat vmax, ...) {
  SLVK_VARARGS(vmax, RiNuPatchV(nu, uorder, uknot, umin, umax, nv, vorder, vknot, vmin, vmax, n,
                                toks.data(), vals.data()));
}
RtVoid RiNuPatchV(RtInt nu, RtInt uorder, RtFloat uknot[], RtFloat umin, RtFloat umax, RtInt nv,
                  RtInt vorder, RtFloat vknot[], RtFloat vmin, RtFloat vmax, RtInt n, RtToken t[],
                  RtPointer v[]) {
  auto* s = scene();
  if (!s || !uknot || !vknot || nu < 1 || nv < 1 || uorder < 1 || vorder < 1) return;
  geometry("NuPatch", {float(nu), float(uorder), umin, umax, float(nv), float(vorder), vmin, vmax},
           {floats(uknot, static_cast<size_t>(nu + uorder)),
            floats(vknot, static_cast<size_t>(nv + vorder))},
           s->nuPatchCounts(nu, uorder, nv, vorder), n, t, v);
}
RtVoid RiTrimCurve(RtInt nloops, RtInt ncurves[], RtInt order[], RtFloat knot[], RtFloat min[],
                   RtFloat max[], RtInt n[], RtFloat u[], RtFloat v[], RtFloat w[]) {
  if (nloops < 0 || (nloops > 0 && !ncurves)) return;
  size_t curves = 0, knots = 0, points = 0;
  for (RtInt l = 0; l < nloops; ++l) curves += static_cast<size_t>(std::max(ncurves[l], 0));
  if (curves > 0 && (!order || !knot || !min || !max || !n || !u || !v || !w)) return;
  for (size_t c = 0; c < curves; ++c) {
    knots += static_cast<size_t>(std::max(n[c] + order[c], 0));
    points += static_cast<size_t>(std::max(n[c], 0));
  }
  slvk::RequestArgs a;
  a.a = {ints(ncurves, static_cast<size_t>(nloops)),
         ints(order, curves),
         floats(knot, knots),
         floats(min, curves),
         floats(max, curves),
         ints(n, curves),
         floats(u, points),
         floats(v, points),
         floats(w, points)};
  request("TrimCurve", std::move(a));
}
RtVoid RiProcedural(RtPointer data, RtBound bound, RtProcSubdivFunc subdivfunc,
                    RtProcFreeFunc freefunc) {
  auto* s = scene();
  // The data is freed when the last holder of the procedural lets it go: at once when it
  // is never expanded, else when the scene that keeps it waiting ends its world.
  std::shared_ptr<void> held(data, [freefunc](void* d) {
    if (freefunc) freefunc(d);
  });
  if (!s || !bound || !subdivfunc) return;
  s->procedural(bound, [held, subdivfunc](slvk::Scene& into, float detail) {
    // Expanded later, into a scene of its own: the binding's calls go there meanwhile.
    std::optional<slvk::AttachedRi> attach;
    if (RiFront* f = front(); !f || &into != f->scene) attach.emplace(into, true);
    subdivfunc(held.get(), detail);
  });
}
RtVoid RiProcDelayedReadArchive(RtPointer data, RtFloat) {
  auto* s = scene();
  auto* args = static_cast<RtString*>(data);
  if (s && args && args[0]) slvk::readRib(*s, args[0]);
}
RtVoid RiProcRunProgram(RtPointer data, RtFloat detail) {
  auto* s = scene();
  auto* args = static_cast<RtString*>(data);
  if (!s || !args || !args[0]) return;
  std::string rib, error;
  if (slvk::procedural::runProgram(args[0], detail, str(args[1]), rib, error))
    slvk::readRibText(*s, args[0], rib);
  else
    s->warn("RiProcRunProgram: " + error);
}
RtVoid RiProcDynamicLoad(RtPointer data, RtFloat detail) {
  auto* s = scene();
  auto* args = static_cast<RtString*>(data);
  if (!s || !args || !args[0]) return;
  std::string error;
  if (!slvk::procedural::dynamicLoad(*s, args[0], detail, str(args[1]), error))
    s->warn("RiProcDynamicLoad: " + error);
}
RtVoid RiProcFree(RtPointer data) { std::free(data); }
RtVoid RiBlobby(RtInt nleaf, RtInt ncode, RtInt code[], RtInt nflt, RtFloat flt[], RtInt nstr,
                RtToken str[], ...) {
  SLVK_VARARGS(str,
               RiBlobbyV(nleaf, ncode, code, nflt, flt, nstr, str, n, toks.data(), vals.data()));
}
RtVoid RiBlobbyV(RtInt nleaf, RtInt ncode, RtInt code[], RtInt nflt, RtFloat flt[], RtInt nstr,
                 RtToken str[], RtInt n, RtToken t[], RtPointer v[]) {
  if (nleaf < 0 || ncode <= 0 || !code || nflt < 0 || nstr < 0) return;
  if ((nflt > 0 && !flt) || (nstr > 0 && !str)) return;
  std::vector<std::string> strs;
  for (RtInt i = 0; i < nstr; ++i) strs.emplace_back(str[i] ? str[i] : "");
  size_t leaves = static_cast<size_t>(nleaf);
  geometry("Blobby", {static_cast<float>(nleaf)},
           {ints(code, static_cast<size_t>(ncode)),
            nflt ? floats(flt, static_cast<size_t>(nflt)) : std::vector<float>{}},
           {1, leaves, leaves, leaves}, n, t, v, strs);
}
RtVoid RiSubdivisionMesh(RtToken scheme, RtInt nfaces, RtInt nvertices[], RtInt vertices[],
                         RtInt ntags, RtToken tags[], RtInt nargs[], RtInt intargs[],
                         RtFloat floatargs[], ...) {
  SLVK_VARARGS(floatargs,
               RiSubdivisionMeshV(scheme, nfaces, nvertices, vertices, ntags, tags, nargs, intargs,
                                  floatargs, n, toks.data(), vals.data()));
}
RtVoid RiSubdivisionMeshV(RtToken scheme, RtInt nfaces, RtInt nvertices[], RtInt vertices[],
                          RtInt ntags, RtToken tags[], RtInt nargs[], RtInt intargs[],
                          RtFloat floatargs[], RtInt n, RtToken t[], RtPointer v[]) {
  if (!scheme || nfaces < 0 || !nvertices || !vertices || ntags < 0) return;
  if (ntags > 0 && (!tags || !nargs)) return;
  size_t corners = sum(nvertices, nfaces), points = maxIndexPlusOne(vertices, corners);
  std::vector<std::string> strs{scheme};
  size_t nints = 0, nfloats = 0;
  for (RtInt i = 0; i < ntags; ++i) {
    strs.emplace_back(tags[i] ? tags[i] : "");
    nints += static_cast<size_t>(std::max(nargs[2 * i], 0));
    nfloats += static_cast<size_t>(std::max(nargs[2 * i + 1], 0));
  }
  size_t counts = 2 * static_cast<size_t>(ntags);
  geometry("SubdivisionMesh", {},
           {ints(nvertices, static_cast<size_t>(nfaces)), ints(vertices, corners),
            counts ? ints(nargs, counts) : std::vector<float>{},
            nints ? ints(intargs, nints) : std::vector<float>{},
            nfloats ? floats(floatargs, nfloats) : std::vector<float>{}},
           {static_cast<size_t>(nfaces), points, points, corners}, n, t, v, strs);
}
RtVoid RiCurves(RtToken type, RtInt ncurves, RtInt nvertices[], RtToken wrap, ...) {
  SLVK_VARARGS(wrap, RiCurvesV(type, ncurves, nvertices, wrap, n, toks.data(), vals.data()));
}
RtVoid RiCurvesV(RtToken type, RtInt ncurves, RtInt nvertices[], RtToken wrap, RtInt n, RtToken t[],
                 RtPointer v[]) {
  auto* s = scene();
  if (!s || !type || !wrap || ncurves < 0 || !nvertices) return;
  std::vector<int> counts(nvertices, nvertices + ncurves);
  geometry("Curves", {}, {ints(nvertices, static_cast<size_t>(ncurves))},
           s->curvesCounts(type, counts, std::strcmp(wrap, "periodic") == 0), n, t, v,
           {type, wrap});
}

}  // extern "C"

namespace slvk {

AttachedRi::AttachedRi(Scene& scene, bool keepHandles) : previous_(attached) {
  auto* f = new RiFront{&scene, &scene.shaderLibrary(), {}, {}, {}};
  if (RiFront* now = front(); keepHandles && now)
    f->lights = now->lights, f->objects = now->objects;
  front_ = f;
  attached = f;
}

AttachedRi::~AttachedRi() {
  attached = static_cast<RiFront*>(previous_);
  delete static_cast<RiFront*>(front_);
}

}  // namespace slvk
