// The C binding over the same Scene the RIB reader drives: RiBegin makes a Vulkan
// context, a shader library and a renderer; each RiWorldEnd renders to the Display.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "ri/ri.h"
#include "scene/scene.h"
#include "shade/shader_library.h"
#include "vk/context.h"

RtBasis RiBezierBasis = {{-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 3, 0, 0}, {1, 0, 0, 0}};
RtBasis RiBSplineBasis = {{-1.f / 6, 3.f / 6, -3.f / 6, 1.f / 6},
                          {3.f / 6, -6.f / 6, 3.f / 6, 0},
                          {-3.f / 6, 0, 3.f / 6, 0},
                          {1.f / 6, 4.f / 6, 1.f / 6, 0}};
RtBasis RiCatmullRomBasis = {
    {-0.5f, 1.5f, -1.5f, 0.5f}, {1, -2.5f, 2, -0.5f}, {-0.5f, 0, 0.5f, 0}, {0, 1, 0, 0}};
RtBasis RiHermiteBasis = {{2, 1, -2, 1}, {-3, -2, 3, -1}, {0, 1, 0, 0}, {1, 0, 0, 0}};
RtBasis RiPowerBasis = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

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

struct RiState {
  slvk::vk::Context ctx;
  slvk::ShaderLibrary shaders;
  slvk::Renderer renderer{ctx, shaders};
  slvk::Scene scene{shaders, [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); }};
  std::map<std::string, std::string> declared;
  std::map<RtLightHandle, int> lights;
  std::vector<std::unique_ptr<int>> handles;
  RiState() {
    scene.setRenderer([this](const slvk::Scene& s) {
      renderer.render(s, "");
      for (auto& m : renderer.messages) std::fprintf(stderr, "slvk: %s\n", m.c_str());
    });
  }
};
std::unique_ptr<RiState> g;

slvk::Scene* scene() {
  if (!g) {
    std::fprintf(stderr, "slvk: warning: Ri call before RiBegin ignored\n");
    return nullptr;
  }
  g->scene.where = "<Ri>";
  return &g->scene;
}

// "[class] type[n]": the number of floats (or strings) one value holds, and whether
// the value is per vertex.
struct Decl {
  int per = 1;
  bool isString = false;
  bool isInt = false;  // RtInt values, converted to floats
  bool perVertex = false;
  bool known = false;
};
Decl parseDecl(const std::string& text) {
  Decl d;
  std::istringstream ss(text);
  std::string w;
  while (ss >> w) {
    int n = 1;
    size_t b = w.find('[');
    if (b != std::string::npos) {
      n = std::atoi(w.c_str() + b + 1);
      w = w.substr(0, b);
    }
    if (w == "varying" || w == "vertex" || w == "facevarying")
      d.perVertex = true;
    else if (w == "uniform" || w == "constant")
      d.perVertex = false;
    else if (w == "float")
      d.per = n, d.known = true;
    else if (w == "integer" || w == "int")
      d.per = n, d.isInt = true, d.known = true;
    else if (w == "color" || w == "point" || w == "vector" || w == "normal")
      d.per = 3 * n, d.known = true;
    else if (w == "hpoint")
      d.per = 4 * n, d.known = true;
    else if (w == "matrix")
      d.per = 16 * n, d.known = true;
    else if (w == "string")
      d.per = n, d.isString = true, d.known = true;
  }
  return d;
}

Decl standardDecl(const std::string& name) {
  static const std::map<std::string, std::string> table = {{"P", "vertex point"},
                                                           {"N", "varying normal"},
                                                           {"Cs", "varying color"},
                                                           {"Os", "varying color"},
                                                           {"s", "varying float"},
                                                           {"t", "varying float"},
                                                           {"st", "varying float[2]"},
                                                           {"Pw", "vertex hpoint"},
                                                           {"fov", "float"},
                                                           // Options and attributes slvk knows.
                                                           {"bucketsize", "integer[2]"},
                                                           {"gridsize", "integer"},
                                                           {"shader", "string"},
                                                           {"sphere", "float"},
                                                           {"coordinatesystem", "string"},
                                                           {"name", "string"}};
  auto it = table.find(name);
  return it == table.end() ? Decl{} : parseDecl(it->second);
}

slvk::ParamList convert(RtInt n, RtToken tokens[], RtPointer values[], int vertices,
                        const slc::CompiledShader* shader) {
  slvk::ParamList list;
  for (RtInt i = 0; i < n; ++i) {
    if (!tokens[i]) break;
    slvk::ParamValue p = slvk::makeParam(tokens[i]);
    Decl d = parseDecl(p.decl);
    if (!d.known && g) {
      auto it = g->declared.find(p.name);
      if (it != g->declared.end()) d = parseDecl(it->second);
    }
    if (!d.known && shader) {
      int idx = shader->paramIndex(p.name);
      if (idx >= 0) {
        const auto& info = shader->params[static_cast<size_t>(idx)];
        d.known = true;
        d.isString = info.type.base == slc::Base::String;
        d.per = slc::componentCount(info.type.base) * std::max(1, info.type.arrayLen);
      }
    }
    if (!d.known) d = standardDecl(p.name);
    if (!d.known) {
      std::fprintf(stderr, "slvk: warning: parameter \"%s\" has no declaration; ignored\n",
                   p.name.c_str());
      continue;
    }
    int count = d.per * (d.perVertex ? std::max(vertices, 1) : 1);
    if (d.isString) {
      auto* s = static_cast<RtString*>(values[i]);
      for (int k = 0; k < count; ++k) p.strings.emplace_back(s[k] ? s[k] : "");
    } else if (d.isInt) {
      auto* k = static_cast<RtInt*>(values[i]);
      for (int j = 0; j < count; ++j) p.floats.push_back(static_cast<float>(k[j]));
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

glm::mat4 toMat(RtMatrix m) {
  glm::mat4 r;
  std::memcpy(&r[0][0], m, 64);  // RI row-vector matrices are GLM column matrices
  return r;
}

slvk::geom::BasisMatrix toBasis(RtBasis b) {
  slvk::geom::BasisMatrix m;
  std::memcpy(m.data(), b, 64);
  return m;
}

const slc::CompiledShader* findShader(const char* name) {
  std::string err;
  return g ? g->shaders.find(name, err).get() : nullptr;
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
  if (g && name && declaration) g->declared[name] = declaration;
  return const_cast<RtToken>(name);
}

RtVoid RiFrameBegin(RtInt number) {
  if (auto* s = scene()) s->frameBegin(number);
}
RtVoid RiFrameEnd(void) {
  if (auto* s = scene()) s->frameEnd();
}
RtVoid RiCropWindow(RtFloat xmin, RtFloat xmax, RtFloat ymin, RtFloat ymax) {
  if (auto* s = scene()) s->cropWindow(xmin, xmax, ymin, ymax);
}
RtVoid RiOption(RtToken name, ...) {
  SLVK_VARARGS(name, RiOptionV(name, n, toks.data(), vals.data()));
}
RtVoid RiOptionV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (auto* s = scene(); s && name) s->option(name, convert(n, t, v, 1, nullptr));
}
RtVoid RiAttribute(RtToken name, ...) {
  SLVK_VARARGS(name, RiAttributeV(name, n, toks.data(), vals.data()));
}
RtVoid RiAttributeV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (auto* s = scene(); s && name) s->attribute(name, convert(n, t, v, 1, nullptr));
}
// The standard handlers are told apart by address: the scene applies the policy.
RtVoid RiErrorIgnore(RtInt, RtInt, char*) {}
RtVoid RiErrorPrint(RtInt, RtInt, char*) {}
RtVoid RiErrorAbort(RtInt, RtInt, char*) {}
RtVoid RiErrorHandler(RtErrorHandler handler) {
  auto* s = scene();
  if (!s) return;
  if (handler == RiErrorIgnore)
    s->errorHandler("ignore");
  else if (handler == RiErrorAbort)
    s->errorHandler("abort");
  else
    s->errorHandler("print");
}

RtVoid RiFormat(RtInt x, RtInt y, RtFloat a) {
  if (auto* s = scene()) s->format(x, y, a);
}
RtVoid RiProjection(RtToken name, ...) {
  SLVK_VARARGS(name, RiProjectionV(name, n, toks.data(), vals.data()));
}
RtVoid RiProjectionV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (auto* s = scene()) s->projection(name ? name : "", convert(n, t, v, 1, nullptr));
}
RtVoid RiClipping(RtFloat n, RtFloat f) {
  if (auto* s = scene()) s->clipping(n, f);
}
RtVoid RiScreenWindow(RtFloat l, RtFloat r, RtFloat b, RtFloat t) {
  if (auto* s = scene()) s->screenWindow(l, r, b, t);
}
RtVoid RiPixelSamples(RtFloat x, RtFloat y) {
  if (auto* s = scene()) s->pixelSamples(x, y);
}
RtVoid RiPixelFilter(RtFilterFunc f, RtFloat xw, RtFloat yw) {
  auto* s = scene();
  if (!s) return;
  const char* name = f == RiBoxFilter          ? "box"
                     : f == RiTriangleFilter   ? "triangle"
                     : f == RiCatmullRomFilter ? "catmull-rom"
                     : f == RiSincFilter       ? "sinc"
                                               : "gaussian";
  if (f != RiGaussianFilter && name == std::string("gaussian"))
    s->warn("RiPixelFilter: user filter functions are not supported, using gaussian");
  s->pixelFilter(name, xw, yw);
}
RtVoid RiExposure(RtFloat gain, RtFloat gamma) {
  if (auto* s = scene()) s->exposure(gain, gamma);
}
RtVoid RiQuantize(RtToken type, RtInt one, RtInt mn, RtInt mx, RtFloat d) {
  if (auto* s = scene()) s->quantize(type ? type : "", float(one), float(mn), float(mx), d);
}
RtVoid RiDisplay(const char* name, RtToken type, RtToken mode, ...) {
  SLVK_VARARGS(mode, RiDisplayV(name, type, mode, n, toks.data(), vals.data()));
}
RtVoid RiDisplayV(const char* name, RtToken type, RtToken mode, RtInt, RtToken[], RtPointer[]) {
  if (auto* s = scene())
    s->display(name ? name : "ri.tif", type ? type : "file", mode ? mode : "rgba");
}
RtVoid RiShadingRate(RtFloat r) {
  if (auto* s = scene()) s->shadingRate(r);
}
RtVoid RiWorldBegin(void) {
  if (auto* s = scene()) s->worldBegin();
}
RtVoid RiWorldEnd(void) {
  if (auto* s = scene()) s->worldEnd();
}
RtVoid RiAttributeBegin(void) {
  if (auto* s = scene()) s->attributeBegin();
}
RtVoid RiAttributeEnd(void) {
  if (auto* s = scene()) s->attributeEnd();
}
RtVoid RiTransformBegin(void) {
  if (auto* s = scene()) s->transformBegin();
}
RtVoid RiTransformEnd(void) {
  if (auto* s = scene()) s->transformEnd();
}
RtVoid RiIdentity(void) {
  if (auto* s = scene()) s->identity();
}
RtVoid RiTransform(RtMatrix m) {
  if (auto* s = scene()) s->transform(toMat(m));
}
RtVoid RiConcatTransform(RtMatrix m) {
  if (auto* s = scene()) s->concatTransform(toMat(m));
}
RtVoid RiTranslate(RtFloat x, RtFloat y, RtFloat z) {
  if (auto* s = scene()) s->translate(x, y, z);
}
RtVoid RiRotate(RtFloat a, RtFloat x, RtFloat y, RtFloat z) {
  if (auto* s = scene()) s->rotate(a, x, y, z);
}
RtVoid RiScale(RtFloat x, RtFloat y, RtFloat z) {
  if (auto* s = scene()) s->scale(x, y, z);
}
RtVoid RiCoordinateSystem(RtToken space) {
  if (auto* s = scene(); s && space) s->coordinateSystem(space);
}
RtVoid RiColor(RtColor c) {
  if (auto* s = scene()) s->color({c[0], c[1], c[2]});
}
RtVoid RiOpacity(RtColor c) {
  if (auto* s = scene()) s->opacity({c[0], c[1], c[2]});
}
RtVoid RiSurface(RtToken name, ...) {
  SLVK_VARARGS(name, RiSurfaceV(name, n, toks.data(), vals.data()));
}
RtVoid RiSurfaceV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (auto* s = scene(); s && name) s->surface(name, convert(n, t, v, 1, findShader(name)));
}
RtVoid RiDisplacement(RtToken name, ...) {
  SLVK_VARARGS(name, RiDisplacementV(name, n, toks.data(), vals.data()));
}
RtVoid RiDisplacementV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (auto* s = scene(); s && name) s->displacement(name, convert(n, t, v, 1, findShader(name)));
}
RtVoid RiAtmosphere(RtToken name, ...) {
  SLVK_VARARGS(name, RiAtmosphereV(name, n, toks.data(), vals.data()));
}
RtVoid RiAtmosphereV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (auto* s = scene(); s && name) s->atmosphere(name, convert(n, t, v, 1, findShader(name)));
}
RtVoid RiImager(RtToken name, ...) {
  SLVK_VARARGS(name, RiImagerV(name, n, toks.data(), vals.data()));
}
RtVoid RiImagerV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  if (auto* s = scene(); s && name) s->imager(name, convert(n, t, v, 1, findShader(name)));
}
RtLightHandle RiLightSource(RtToken name, ...) {
  SLVK_VARARGS(name, return RiLightSourceV(name, n, toks.data(), vals.data()));
}
RtLightHandle RiLightSourceV(RtToken name, RtInt n, RtToken t[], RtPointer v[]) {
  auto* s = scene();
  if (!s || !name) return nullptr;
  int id = s->lightSource(name, convert(n, t, v, 1, findShader(name)));
  g->handles.push_back(std::make_unique<int>(id));
  RtLightHandle h = g->handles.back().get();
  g->lights[h] = id;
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
  if (auto* s = scene(); s && space) s->coordSysTransform(space);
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
  const float st[8] = {s1, t1, s2, t2, s3, t3, s4, t4};
  if (auto* s = scene()) s->textureCoordinates(st);
}
RtVoid RiFrameAspectRatio(RtFloat aspect) {
  if (auto* s = scene()) s->frameAspectRatio(aspect);
}
RtVoid RiDetail(RtBound bound) {
  if (auto* s = scene(); s && bound) s->detail(bound);
}
RtVoid RiDetailRange(RtFloat minvis, RtFloat lowtran, RtFloat uptran, RtFloat maxvis) {
  if (auto* s = scene()) s->detailRange(minvis, lowtran, uptran, maxvis);
}
RtVoid RiRelativeDetail(RtFloat relativedetail) {
  if (auto* s = scene()) s->options.relativeDetail = relativedetail;
}
RtVoid RiShutter(RtFloat open, RtFloat close) {
  if (auto* s = scene()) s->shutter(open, close);
}
RtVoid RiDepthOfField(RtFloat fstop, RtFloat focallength, RtFloat focaldistance) {
  if (auto* s = scene()) s->depthOfField(fstop, focallength, focaldistance);
}
RtVoid RiIlluminate(RtLightHandle light, RtBoolean on) {
  auto* s = scene();
  if (!s) return;
  auto it = g->lights.find(light);
  if (it == g->lights.end()) {
    s->warn("RiIlluminate: unknown light handle");
    return;
  }
  s->illuminate(it->second, on != 0);
}
RtVoid RiBasis(RtBasis u, RtInt us, RtBasis v, RtInt vs) {
  if (auto* s = scene()) s->basis(toBasis(u), us, toBasis(v), vs);
}
RtVoid RiOrientation(RtToken o) {
  if (auto* s = scene(); s && o) s->orientation(o);
}
RtVoid RiSides(RtInt n) {
  if (auto* s = scene()) s->sides(n);
}
RtVoid RiMatte(RtBoolean on) {
  if (auto* s = scene()) s->matte(on != 0);
}
RtVoid RiShadingInterpolation(RtToken type) {
  if (auto* s = scene(); s && type) s->shadingInterpolation(type);
}
RtVoid RiReverseOrientation(void) {
  if (auto* s = scene()) s->reverseOrientation();
}
RtVoid RiSphere(RtFloat r, RtFloat zmin, RtFloat zmax, RtFloat tmax, ...) {
  SLVK_VARARGS(tmax, RiSphereV(r, zmin, zmax, tmax, n, toks.data(), vals.data()));
}
RtVoid RiSphereV(RtFloat r, RtFloat zmin, RtFloat zmax, RtFloat tmax, RtInt, RtToken[],
                 RtPointer[]) {
  if (auto* s = scene()) s->sphere(r, zmin, zmax, tmax);
}
RtVoid RiPolygon(RtInt nv, ...) { SLVK_VARARGS(nv, RiPolygonV(nv, n, toks.data(), vals.data())); }
RtVoid RiPolygonV(RtInt nv, RtInt n, RtToken t[], RtPointer v[]) {
  if (auto* s = scene()) s->polygon(convert(n, t, v, nv, nullptr));
}
RtVoid RiPatch(RtToken type, ...) {
  SLVK_VARARGS(type, RiPatchV(type, n, toks.data(), vals.data()));
}
RtVoid RiPatchV(RtToken type, RtInt n, RtToken t[], RtPointer v[]) {
  auto* s = scene();
  if (!s || !type) return;
  int verts = std::strcmp(type, "bicubic") == 0 ? 16 : 4;
  s->patch(type, convert(n, t, v, verts, nullptr));
}
RtVoid RiPatchMesh(RtToken type, RtInt nu, RtToken uwrap, RtInt nv, RtToken vwrap, ...) {
  SLVK_VARARGS(vwrap, RiPatchMeshV(type, nu, uwrap, nv, vwrap, n, toks.data(), vals.data()));
}
RtVoid RiPatchMeshV(RtToken type, RtInt nu, RtToken uwrap, RtInt nv, RtToken vwrap, RtInt n,
                    RtToken t[], RtPointer v[]) {
  auto* s = scene();
  if (!s || !type || !uwrap || !vwrap) return;
  s->patchMesh(type, nu, uwrap, nv, vwrap, convert(n, t, v, nu * nv, nullptr));
}

}  // extern "C"
