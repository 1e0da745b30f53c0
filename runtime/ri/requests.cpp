#include "ri/requests.h"

#include <cmath>
#include <cstring>
#include <map>
#include <memory>

#include "core/numbers.h"
#include "image/image_io.h"
#include "scene/demo_scene.h"

namespace slvk {

namespace {

glm::mat4 matrix(const std::vector<float>& m) {
  glm::mat4 r(1.f);
  if (m.size() == 16) std::memcpy(&r[0][0], m.data(), 64);  // RI row-vector = GLM columns
  return r;
}
glm::vec3 vec3(const std::vector<float>& v) { return {v[0], v[1], v[2]}; }
std::vector<int> ints(const std::vector<float>& v) {
  std::vector<int> out;
  out.reserve(v.size());
  for (float f : v) out.push_back(saturatingInt(f));
  return out;
}
geom::BasisMatrix basis(const std::vector<float>& v) {
  geom::BasisMatrix b;
  std::copy(v.begin(), v.end(), b.begin());
  return b;
}
int toInt(float f) { return saturatingInt(f); }

// The Make* requests run when they are read, between frames (a shadow map made from
// the depth pass before it is used); the image process writes the map.
MapWrap wrapMode(Scene& s, const std::string& word) {
  MapWrap w = MapWrap::Black;
  if (!parseMapWrap(word, w))
    s.warn("unknown wrap mode '" + word + "' (periodic, clamp or black); using black");
  return w;
}
void makeMap(Scene& s, MakeMapRequest q) {
  std::string e = image_io::makeMap(q);
  if (!e.empty()) s.error(e);
}
MakeMapRequest mapRequest(MakeMapRequest::Kind kind, std::vector<std::string> inputs,
                          const std::string& output) {
  MakeMapRequest q;
  q.kind = kind;
  q.inputs = std::move(inputs);
  q.output = output;
  return q;
}

using A = const RequestArgs&;
const Request kRequests[] = {
    // Options.
    {"Format", "fff", [](Scene& s, A r) { s.format(toInt(r.f[0]), toInt(r.f[1]), r.f[2]); }},
    {"FrameAspectRatio", "f", [](Scene& s, A r) { s.frameAspectRatio(r.f[0]); }},
    {"ScreenWindow", "q",
     [](Scene& s, A r) { s.screenWindow(r.a[0][0], r.a[0][1], r.a[0][2], r.a[0][3]); }},
    {"CropWindow", "ffff", [](Scene& s, A r) { s.cropWindow(r.f[0], r.f[1], r.f[2], r.f[3]); }},
    {"Projection", "sp", [](Scene& s, A r) { s.projection(r.s[0], r.params); }},
    {"Clipping", "ff", [](Scene& s, A r) { s.clipping(r.f[0], r.f[1]); }},
    {"DepthOfField", "fff", [](Scene& s, A r) { s.depthOfField(r.f[0], r.f[1], r.f[2]); }},
    {"Shutter", "ff", [](Scene& s, A r) { s.shutter(r.f[0], r.f[1]); }},
    {"MotionBegin", "a", [](Scene& s, A r) { s.motionBegin(r.a[0]); }},
    {"MotionEnd", "", [](Scene& s, A) { s.motionEnd(); }},
    {"PixelSamples", "ff", [](Scene& s, A r) { s.pixelSamples(r.f[0], r.f[1]); }},
    {"PixelFilter", "sff", [](Scene& s, A r) { s.pixelFilter(r.s[0], r.f[0], r.f[1]); }},
    {"Exposure", "ff", [](Scene& s, A r) { s.exposure(r.f[0], r.f[1]); }},
    {"Quantize", "sffff",
     [](Scene& s, A r) { s.quantize(r.s[0], r.f[0], r.f[1], r.f[2], r.f[3]); }},
    {"Display", "sssp", [](Scene& s, A r) { s.display(r.s[0], r.s[1], r.s[2], r.params); }},
    {"Hider", "sp",
     [](Scene& s, A r) {
       if (r.s[0] != "hidden")
         s.warn("Hider \"" + r.s[0] + "\" is not known; slvk's hider is \"hidden\"");
     }},
    {"RelativeDetail", "f", [](Scene& s, A r) { s.options.relativeDetail = r.f[0]; }},
    {"Option", "sp", [](Scene& s, A r) { s.option(r.s[0], r.params); }},
    {"Imager", "sp", [](Scene& s, A r) { s.imager(r.s[0], r.params); }},
    {"Declare", "ss", [](Scene& s, A r) { s.declare(r.s[0], r.s[1]); }},
    // Channels are named by the Display modes that use them; the declaration only has
    // to be well formed.
    {"DisplayChannel", "sp",
     [](Scene& s, A r) { s.declare(makeParam(r.s[0]).name, makeParam(r.s[0]).decl); }},
    {"ErrorHandler", "s", [](Scene& s, A r) { s.errorHandler(r.s[0]); }},
    // Maps.
    {"MakeTexture", "sssssffp",
     [](Scene& s, A r) {
       MakeMapRequest q = mapRequest(MakeMapRequest::Kind::Texture, {r.s[0]}, r.s[1]);
       q.smode = wrapMode(s, r.s[2]), q.tmode = wrapMode(s, r.s[3]);
       q.filter = r.s[4], q.swidth = r.f[0], q.twidth = r.f[1];
       makeMap(s, q);
     }},
    {"MakeShadow", "ssp",
     [](Scene& s, A r) { makeMap(s, mapRequest(MakeMapRequest::Kind::Shadow, {r.s[0]}, r.s[1])); }},
    {"MakeLatLongEnvironment", "sssffp",
     [](Scene& s, A r) {
       MakeMapRequest q = mapRequest(MakeMapRequest::Kind::LatLong, {r.s[0]}, r.s[1]);
       q.filter = r.s[2], q.swidth = r.f[0], q.twidth = r.f[1];
       makeMap(s, q);
     }},
    {"MakeCubeFaceEnvironment", "sssssssfsffp",
     [](Scene& s, A r) {
       MakeMapRequest q = mapRequest(MakeMapRequest::Kind::CubeFace,
                                     {r.s[0], r.s[1], r.s[2], r.s[3], r.s[4], r.s[5]}, r.s[6]);
       q.fov = r.f[0], q.filter = r.s[7], q.swidth = r.f[1], q.twidth = r.f[2];
       makeMap(s, q);
     }},
    // Blocks.
    {"FrameBegin", "f", [](Scene& s, A r) { s.frameBegin(toInt(r.f[0])); }},
    {"FrameEnd", "", [](Scene& s, A) { s.frameEnd(); }},
    {"WorldBegin", "", [](Scene& s, A) { s.worldBegin(); }},
    {"WorldEnd", "", [](Scene& s, A) { s.worldEnd(); }},
    {"AttributeBegin", "", [](Scene& s, A) { s.attributeBegin(); }},
    {"AttributeEnd", "", [](Scene& s, A) { s.attributeEnd(); }},
    {"TransformBegin", "", [](Scene& s, A) { s.transformBegin(); }},
    {"TransformEnd", "", [](Scene& s, A) { s.transformEnd(); }},
    {"ObjectBegin", "f", [](Scene& s, A r) { s.objectBegin(toInt(r.f[0])); }},
    {"ObjectEnd", "", [](Scene& s, A) { s.objectEnd(); }},
    {"ObjectInstance", "f", [](Scene& s, A r) { s.objectInstance(toInt(r.f[0])); }},
    {"SolidBegin", "s", [](Scene& s, A r) { s.solidBegin(r.s[0]); }},
    {"SolidEnd", "", [](Scene& s, A) { s.solidEnd(); }},
    // Attributes.
    {"Attribute", "sp", [](Scene& s, A r) { s.attribute(r.s[0], r.params); }},
    {"Color", "v", [](Scene& s, A r) { s.color(vec3(r.a[0])); }},
    {"Opacity", "v", [](Scene& s, A r) { s.opacity(vec3(r.a[0])); }},
    {"TextureCoordinates", "e", [](Scene& s, A r) { s.textureCoordinates(r.a[0].data()); }},
    {"Surface", "sp", [](Scene& s, A r) { s.surface(r.s[0], r.params); }},
    {"Displacement", "sp", [](Scene& s, A r) { s.displacement(r.s[0], r.params); }},
    {"Atmosphere", "sp", [](Scene& s, A r) { s.atmosphere(r.s[0], r.params); }},
    {"Interior", "sp",
     [](Scene& s, A) { s.warn("Interior shaders are not run yet (they need ray tracing); ignored"); }},
    {"Exterior", "sp",
     [](Scene& s, A) { s.warn("Exterior shaders are not run yet (they need ray tracing); ignored"); }},
    {"ShadingRate", "f", [](Scene& s, A r) { s.shadingRate(r.f[0]); }},
    {"ShadingInterpolation", "s", [](Scene& s, A r) { s.shadingInterpolation(r.s[0]); }},
    {"Matte", "f", [](Scene& s, A r) { s.matte(r.f[0] != 0); }},
    {"Bound", "b", [](Scene&, A) {}},  // a hint: slvk bounds every primitive itself
    {"Detail", "b", [](Scene& s, A r) { s.detail(r.a[0].data()); }},
    {"DetailRange", "q",
     [](Scene& s, A r) { s.detailRange(r.a[0][0], r.a[0][1], r.a[0][2], r.a[0][3]); }},
    {"Orientation", "s", [](Scene& s, A r) { s.orientation(r.s[0]); }},
    {"ReverseOrientation", "", [](Scene& s, A) { s.reverseOrientation(); }},
    {"Sides", "f", [](Scene& s, A r) { s.sides(toInt(r.f[0])); }},
    {"Basis", "mfmf",
     [](Scene& s, A r) { s.basis(basis(r.a[0]), toInt(r.f[0]), basis(r.a[1]), toInt(r.f[1])); }},
    // Transformations.
    {"Identity", "", [](Scene& s, A) { s.identity(); }},
    {"Transform", "m", [](Scene& s, A r) { s.transform(matrix(r.a[0])); }},
    {"ConcatTransform", "m", [](Scene& s, A r) { s.concatTransform(matrix(r.a[0])); }},
    {"Translate", "fff", [](Scene& s, A r) { s.translate(r.f[0], r.f[1], r.f[2]); }},
    {"Rotate", "ffff", [](Scene& s, A r) { s.rotate(r.f[0], r.f[1], r.f[2], r.f[3]); }},
    {"Scale", "fff", [](Scene& s, A r) { s.scale(r.f[0], r.f[1], r.f[2]); }},
    {"CoordinateSystem", "s", [](Scene& s, A r) { s.coordinateSystem(r.s[0]); }},
    {"CoordSysTransform", "s", [](Scene& s, A r) { s.coordSysTransform(r.s[0]); }},
    // Geometry.
    {"Polygon", "p", [](Scene& s, A r) { s.polygon(r.params); }},
    {"GeneralPolygon", "ap", [](Scene& s, A r) { s.generalPolygon(ints(r.a[0]), r.params); }},
    {"PointsPolygons", "aap",
     [](Scene& s, A r) { s.pointsPolygons(ints(r.a[0]), ints(r.a[1]), r.params); }},
    {"PointsGeneralPolygons", "aaap",
     [](Scene& s, A r) {
       s.pointsGeneralPolygons(ints(r.a[0]), ints(r.a[1]), ints(r.a[2]), r.params);
     }},
    {"Patch", "sp", [](Scene& s, A r) { s.patch(r.s[0], r.params); }},
    {"Curves", "sasp", [](Scene& s, A r) { s.curves(r.s[0], ints(r.a[0]), r.s[1], r.params); }},
    {"Points", "p", [](Scene& s, A r) { s.particles(r.params); }},
    {"NuPatch", "ffaffffaffp",
     [](Scene& s, A r) {
       s.nuPatch(toInt(r.f[0]), toInt(r.f[1]), r.a[0], r.f[2], r.f[3], toInt(r.f[4]),
                 toInt(r.f[5]), r.a[1], r.f[6], r.f[7], r.params);
     }},
    {"TrimCurve", "aaaaaaaaa",
     [](Scene& s, A r) {
       s.trimCurve(ints(r.a[0]), ints(r.a[1]), r.a[2], r.a[3], r.a[4], ints(r.a[5]), r.a[6],
                   r.a[7], r.a[8]);
     }},
    {"Blobby", "faaSp",
     [](Scene& s, A r) { s.blobby(toInt(r.f[0]), ints(r.a[0]), r.a[1], r.s, r.params); }},
    {"SubdivisionMesh", "saaTp",
     [](Scene& s, A r) {
       s.subdivisionMesh(r.s[0], ints(r.a[0]), ints(r.a[1]), {r.s.begin() + 1, r.s.end()},
                         ints(r.a[2]), ints(r.a[3]), r.a[4], r.params);
     }},
    {"PatchMesh", "sfsfsp",
     [](Scene& s, A r) {
       s.patchMesh(r.s[0], toInt(r.f[0]), r.s[1], toInt(r.f[1]), r.s[2], r.params);
     }},
    {"Sphere", "ffffp",
     [](Scene& s, A r) {
       s.quadric(std::make_shared<geom::Sphere>(r.f[0], r.f[1], r.f[2], r.f[3]), r.params);
     }},
    {"Cylinder", "ffffp",
     [](Scene& s, A r) {
       s.quadric(std::make_shared<geom::Cylinder>(r.f[0], r.f[1], r.f[2], r.f[3]), r.params);
     }},
    {"Paraboloid", "ffffp",
     [](Scene& s, A r) {
       s.quadric(std::make_shared<geom::Paraboloid>(r.f[0], r.f[1], r.f[2], r.f[3]), r.params);
     }},
    {"Cone", "fffp",
     [](Scene& s, A r) {
       s.quadric(std::make_shared<geom::Cone>(r.f[0], r.f[1], r.f[2]), r.params);
     }},
    {"Disk", "fffp",
     [](Scene& s, A r) {
       s.quadric(std::make_shared<geom::Disk>(r.f[0], r.f[1], r.f[2]), r.params);
     }},
    {"Hyperboloid", "vvfp",
     [](Scene& s, A r) {
       s.quadric(std::make_shared<geom::Hyperboloid>(vec3(r.a[0]), vec3(r.a[1]), r.f[0]),
                 r.params);
     }},
    {"Geometry", "sp",
     [](Scene& s, A r) {
       if (r.s[0] == "teapot")
         addTeapot(s);
       else
         s.warn("Geometry \"" + r.s[0] + "\" is not known (slvk knows \"teapot\"); ignored");
     }},
    {"Torus", "fffffp",
     [](Scene& s, A r) {
       s.quadric(std::make_shared<geom::Torus>(r.f[0], r.f[1], r.f[2], r.f[3], r.f[4]),
                 r.params);
     }},
};

}  // namespace

const Request* findRequest(const std::string& name) {
  static const std::map<std::string, const Request*> byName = [] {
    std::map<std::string, const Request*> m;
    for (const Request& r : kRequests) m[r.name] = &r;
    return m;
  }();
  auto it = byName.find(name);
  return it == byName.end() ? nullptr : it->second;
}

void runRequest(const Request& r, Scene& scene, const RequestArgs& args) {
  const char* outer = scene.currentRequest;
  scene.currentRequest = r.name;
  ++scene.requestSerial;
  try {
    r.run(scene, args);
  } catch (...) {
    scene.currentRequest = outer;
    throw;
  }
  scene.currentRequest = outer;
}

std::string nonFiniteArgument(const RequestArgs& args) {
  auto word = [](float f) { return std::string(std::isnan(f) ? "nan" : f > 0 ? "inf" : "-inf"); };
  size_t position = 0;
  for (float f : args.f) {
    ++position;
    if (!std::isfinite(f)) return "argument " + std::to_string(position) + " is " + word(f);
  }
  for (const auto& a : args.a) {
    ++position;
    for (float f : a)
      if (!std::isfinite(f))
        return "array argument " + std::to_string(position) + " holds " + word(f);
  }
  for (const ParamValue& p : args.params)
    for (float f : p.floats)
      if (!std::isfinite(f)) return "parameter \"" + p.name + "\" holds " + word(f);
  return {};
}

size_t arrayKindLength(char kind) {
  switch (kind) {
    case 'v':
      return 3;
    case 'q':
      return 4;
    case 'b':
      return 6;
    case 'e':
      return 8;
    case 'm':
      return 16;
    default:
      return 0;
  }
}

}  // namespace slvk
