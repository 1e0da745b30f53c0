#pragma once
// The scene as the Ri calls build it: options, the attribute and transform stacks,
// shader instances, lights and primitives, rendered at WorldEnd.
#include <array>
#include <chrono>
#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/declarations.h"
#include "core/params.h"
#include "geom/primvars.h"
#include "geom/surface.h"
#include "geom/trim.h"
#include "scene/solids.h"
#include "shader_interface.h"
#include "string_table.h"

namespace slvk {

class ShaderLibrary;
class Renderer;

// The largest Format taken (an error past it keeps the one before): a side, and the
// pixels in all (the frame's float image is 20 bytes a pixel: 5 GB at this limit).
inline constexpr int kMaxResolution = 65536;
inline constexpr long long kMaxPixels = 1ll << 28;

struct Options {
  int xres = 640, yres = 480;
  float pixelAspect = 1.f;
  float frameAspect = 0.f;  // FrameAspectRatio; 0: xres * pixelAspect / yres
  bool perspective = false;
  float fov = 90.f;
  float near = 1e-4f, far = 1e30f;
  bool screenWindowSet = false;
  float screen[4] = {-1, 1, -1, 1};  // left right bottom top
  int samplesX = 2, samplesY = 2;
  float shadingRateScale = 1.f;  // multiplies every ShadingRate (the previewer's first images)
  std::string filter = "gaussian";
  float filterWidth[2] = {2, 2};
  float gain = 1.f, gamma = 1.f;
  float quantOne = 255, quantMin = 0, quantMax = 255, dither = 0.5f;
  // Display: the first is the main image; "+name" adds more (other modes, AOVs).
  struct Display {
    std::string name = "slvk.tif", type = "file", mode = "rgba";
    // Its own quantisation (parameters "quantize" [zero one min max] and "dither"
    // [amplitude], as PRMan's displays take them), else Quantize "rgba"'s.
    bool ownQuantize = false;
    float quantZero = 0, quantOne = 0, quantMin = 0, quantMax = 0;
    float dither = -1;  // < 0: Quantize's
  };
  std::vector<Display> displays{Display{}};
  float crop[4] = {0, 1, 0, 1};  // CropWindow xmin xmax ymin ymax (NDC)
  bool occlusionCulling = true;  // Option "hider" "occlusion"
  int bucketSize[2] = {0, 0};    // Option "limits" "bucketsize"; 0: as large as memory allows
  int gridSize = 256;            // Option "limits" "gridsize": points per grid (at most 256)
  int shaderLoops = 0;  // Option "limits" "shaderloops": iterations per loop and point (0: 50000)
  size_t textureMemoryKB = 0;  // Option "limits" "texturememory"; 0: the device's limit
  // Option "limits" "memory" (MB): the resident memory the process may reach while the
  // scene is read, past which the rest is not read or rendered (an error, not the
  // machine's out-of-memory killer); 0: 80% of the machine's physical memory.
  size_t memoryLimitMB = 0;
  std::string textureSearchPath;  // Option "searchpath" "texture": folders for relative map names
  float shadowBias = 0;           // Option "shadow" "bias": added to every shadow() bias
  // Shutter: the times of motion blur's samples (shading is at the opening); open ==
  // close renders no motion. DepthOfField: a pinhole while fstop is infinite.
  float shutter[2] = {0, 0};
  float fstop = 1e30f, focalLength = 0, focalDistance = 0;
  float relativeDetail = 1.f;                     // RelativeDetail: scales every detail estimate
  std::shared_ptr<const struct Instance> imager;  // runs over the filtered pixels
};

// Camera space to screen space (x and y over w = z in perspective) and screen space to
// raster pixels, by the options: the renderer's camera and the scene's own estimates
// (Blobby's resolution, procedurals' detail) share them.
glm::mat4 cameraToScreen(const Options& o);
// The positions of a primitive: "P", or "Pw" (homogeneous, divided by w), or "Pz"
// (heights over the unit square, on a grid of `nu` by `nv` points; patches only).
std::vector<glm::vec3> primitivePoints(const ParamList& params, int nu = 0, int nv = 0);
glm::mat4 screenToRaster(const Options& o);

// A shader with its parameter values: the paper's "instance".
struct Instance {
  std::shared_ptr<const slc::ShaderInterface> shader;
  std::vector<uint32_t> record;  // the instance record the kernels read
  ParamList params;              // as given (the imager re-binds them per frame)
};

struct Attributes {
  glm::vec3 color{1.f};
  glm::vec3 opacity{1.f};
  std::shared_ptr<const Instance> surface;
  std::shared_ptr<const Instance> displacement;
  std::shared_ptr<const Instance> atmosphere;
  std::vector<int> lightsOn;  // light handles, ascending
  float shadingRate = 1.f;
  geom::BasisMatrix ubasis = geom::bezierBasis(), vbasis = geom::bezierBasis();
  int ustep = 3, vstep = 3;
  bool flipOrientation = false;
  int sides = 2;
  bool matte = false;
  // TrimCurve: the loops that trim the NuPatches that follow (null: none).
  std::shared_ptr<const geom::TrimCurves> trim;
  bool constantShading = false;  // ShadingInterpolation "constant" (else "smooth")
  // Level of detail: the Detail bound (camera space corners) and the DetailRange.
  bool detailSet = false, detailRangeSet = false;
  glm::vec3 detailCorners[8];
  float detailRange[4] = {0, 0, 1e38f, 1e38f};
  // TextureCoordinates: s and t at the parametric corners (0,0), (1,0), (0,1), (1,1).
  bool textureCoordinatesSet = false;
  float textureCoordinates[8] = {0, 0, 1, 0, 0, 1, 1, 1};
  // Attribute "displacementbound": how far displacement may move points, in `boundSpace`.
  float displacementBound = 0.f;
  std::string boundSpace = "object";
};

struct Primitive {
  std::shared_ptr<const geom::Surface> surface;
  // Object to camera space, shared by the primitives placed under one transform (a
  // mesh's million triangles held 64 bytes of matrix each, where the pointer is 16).
  std::shared_ptr<const glm::mat4> placement;
  const glm::mat4& objectToCamera() const { return *placement; }
  std::shared_ptr<const Attributes> attrs;
  std::shared_ptr<const geom::PrimVars> vars;  // may be null
  const char* kind = "primitive";              // the request that made it ("Sphere", "Blobby", ...)
  // Motion blur: where it moves (null when it does not), apart so that the many still
  // primitives of a mesh stay small.
  struct Motion {
    // The surface and placement at the end of its stretch (the two above are at its
    // start).
    std::shared_ptr<const geom::Surface> closeSurface;
    glm::mat4 closeObjectToCamera{1.f};
    // Its stretch of the shutter (0 the opening, 1 the close): a motion of more than two
    // times is a primitive per stretch between them, each seen by the samples of its
    // own times.
    float timeWindow[2] = {0, 1};
  };
  std::shared_ptr<const Motion> motion = nullptr;
  bool moving() const { return motion != nullptr; }
  // The trim curves that cut it (a NuPatch span under TrimCurve), with the knot range
  // its (u, v) spans; null for the others.
  const geom::TrimCurves* trimCurves(float knotRange[4]) const {
    return attrs->trim && surface->parameterRange(knotRange) ? attrs->trim.get() : nullptr;
  }
  // The primitive solid it bounds (SolidBegin "primitive"); null for plain surfaces.
  std::shared_ptr<const SolidLeaf> solid = nullptr;
};

// Placements moved by one matrix, each shared placement once, so that the primitives
// that shared one share the moved one (ObjectInstance, moveCamera).
class PlacementsMoved {
 public:
  explicit PlacementsMoved(const glm::mat4& by) : by_(by) {}
  std::shared_ptr<const glm::mat4> operator()(const std::shared_ptr<const glm::mat4>& from) {
    auto& to = moved_[from.get()];
    if (!to) to = std::make_shared<const glm::mat4>(by_ * *from);
    return to;
  }

 private:
  glm::mat4 by_;
  std::map<const glm::mat4*, std::shared_ptr<const glm::mat4>> moved_;
};

struct Light {
  std::shared_ptr<const Instance> instance;
  int id = -1;  // the front end's handle (a RIB LightSource's number), else its index
};

// Reports of the renderer: warnings name where they came from.
using MessageSink = std::function<void(const std::string&)>;

class Scene {
 public:
  Scene(ShaderLibrary& shaders, MessageSink warn);

  Options options;
  // Where the current call comes from ("scene.rib:12"), for messages.
  std::string where;

  // Options.
  void format(int x, int y, float aspect);
  void projection(const std::string& name, const ParamList& params);
  void clipping(float n, float f);
  void screenWindow(float l, float r, float b, float t);
  void pixelSamples(float x, float y);
  void pixelFilter(const std::string& name, float xw, float yw);
  void shadingRate(float r) { attr().shadingRate = r; }
  void display(const std::string& name, const std::string& type, const std::string& mode,
               const ParamList& params = {});
  void exposure(float gain, float gamma);
  void quantize(const std::string& type, float one, float mn, float mx, float dither);
  void cropWindow(float xmin, float xmax, float ymin, float ymax);
  // FrameBegin/FrameEnd: options set inside a frame are restored at its end.
  void frameBegin(int number);
  void frameEnd();
  int frameNumber() const { return frame_; }
  // Declare: the type of a parameter or primitive variable name ("uniform float").
  void declare(const std::string& name, const std::string& decl) {
    declarations_.declare(name, decl);
  }
  const DeclarationTable& declarations() const { return declarations_; }
  // ErrorHandler "ignore" | "print" | "abort": what error() does. After an abort the
  // rest of the scene is not read and nothing more renders.
  void errorHandler(const std::string& policy);
  void error(const std::string& msg);
  bool aborted() const { return aborted_; }
  // The memory guard (Options::memoryLimitMB), looked at every few thousand primitives
  // (and by the RIB reader inside long arrays): false once the scene has passed it (said
  // once, at `where`; the scene is then aborted).
  bool memoryLeft();
  int errorCount() const { return errors_; }
  void option(const std::string& name, const ParamList& params);
  void attribute(const std::string& name, const ParamList& params);
  // Structure.
  void worldBegin();
  void worldEnd();
  void attributeBegin();
  void attributeEnd();
  void transformBegin();
  void transformEnd();
  // Transforms (column-vector matrices; RenderMan's row-vector arrays are transposed).
  void identity();
  void transform(const glm::mat4& m);
  void concatTransform(const glm::mat4& m);
  void translate(float x, float y, float z);
  void rotate(float angleDeg, float x, float y, float z);
  void scale(float x, float y, float z);
  void coordinateSystem(const std::string& name);
  void coordSysTransform(const std::string& name);
  // Points from one named space to another (RiTransformPoints); false if unknown.
  bool transformPoints(const std::string& from, const std::string& to, std::vector<glm::vec3>& p);
  void textureCoordinates(const float st[8]);
  void frameAspectRatio(float aspect);
  void shutter(float open, float close);
  // Detail: the object-space bound (xmin xmax ymin ymax zmin zmax) whose raster area is
  // the detail; DetailRange: the details at which what follows is drawn.
  void detail(const float bound[6]);
  void detailRange(float minVisible, float lowerTransition, float upperTransition,
                   float maxVisible);
  void depthOfField(float fstop, float focalLength, float focalDistance);
  // Motion blocks (scene_motion.cpp): each request inside is the state at one of the
  // times. Transforms move what follows them; primitives given once per time deform
  // (same topology at each). The renderer sees positions at the shutter's opening and
  // close and at every time of the block between (linear between times), a primitive
  // per stretch; times past the two ends keep the nearest end.
  void motionBegin(const std::vector<float>& times);
  void motionEnd();
  bool inMotionBlock() const { return motion_.has_value(); }
  // Solid modelling (scene/solids.h): the primitives inside SolidBegin "primitive" bound
  // one solid; "union", "intersection" and "difference" combine the solids inside them.
  void solidBegin(const std::string& operation);
  void solidEnd();
  // Attributes.
  void color(const glm::vec3& c) { attr().color = c; }
  void opacity(const glm::vec3& c) { attr().opacity = c; }
  void surface(const std::string& name, const ParamList& params);
  void displacement(const std::string& name, const ParamList& params);
  void atmosphere(const std::string& name, const ParamList& params);
  void imager(const std::string& name, const ParamList& params);
  int lightSource(const std::string& name, const ParamList& params);
  void illuminate(int light, bool on);
  void basis(const geom::BasisMatrix& u, int ustep, const geom::BasisMatrix& v, int vstep);
  void reverseOrientation() { attr().flipOrientation = !attr().flipOrientation; }
  void orientation(const std::string& o);
  void sides(int n) { attr().sides = n == 1 ? 1 : 2; }
  void matte(bool on) { attr().matte = on; }
  void shadingInterpolation(const std::string& type);
  // Geometry.
  void sphere(float radius, float zmin, float zmax, float thetamax);
  // The other quadrics; any of them as a parametric surface, with its variables.
  void quadric(std::shared_ptr<const geom::Surface> s, const ParamList& params = {});
  void polygon(const ParamList& params);
  // Convex polygons sharing vertices: nverts[i] indices into "P" per face.
  void pointsPolygons(const std::vector<int>& nverts, const std::vector<int>& verts,
                      const ParamList& params);
  // Concave polygons with holes: nverts per loop, the first loop the outline.
  void generalPolygon(const std::vector<int>& nverts, const ParamList& params);
  void pointsGeneralPolygons(const std::vector<int>& nloops, const std::vector<int>& nverts,
                             const std::vector<int>& verts, const ParamList& params);
  // Retained geometry: primitives between objectBegin and objectEnd are kept, then
  // placed by each objectInstance with the current transform.
  void objectBegin(int id);
  void objectEnd();
  void objectInstance(int id);
  void patch(const std::string& type, const ParamList& params);
  void patchMesh(const std::string& type, int nu, const std::string& uwrap, int nv,
                 const std::string& vwrap, const ParamList& params);
  // Curves "linear" or "cubic" (the v basis and step), "periodic" or "nonperiodic",
  // widths from "width" or "constantwidth", ribbons across "N" where given.
  void curves(const std::string& type, const std::vector<int>& nvertices, const std::string& wrap,
              const ParamList& params);
  VarCounts curvesCounts(const std::string& type, const std::vector<int>& nvertices,
                         bool periodic) const;
  // Where an object-space box under the current transform lands in raster space.
  struct RasterBox {
    glm::vec2 lo{1e30f}, hi{-1e30f};  // of the corners in front of the eye
    bool crossesEye = false;          // some corner at or behind the near plane
    bool allBehind = false;
    int beyond = 0;  // corners past the far plane
    // Whether it can reach the frame.
    bool visible(const Options& o) const;
    // RenderMan's detail: its raster area (RI_INFINITY when it crosses the eye plane).
    float area() const;
  };
  RasterBox rasterBox(const glm::vec3& lo, const glm::vec3& hi) const;
  // The same of a RenderMan bound: xmin xmax ymin ymax zmin zmax.
  RasterBox rasterBox(const float bound[6]) const {
    return rasterBox({bound[0], bound[2], bound[4]}, {bound[1], bound[3], bound[5]});
  }
  // SubdivisionMesh: "catmull-clark" as bicubic patches of its limit surface
  // (geom/subdivision.h), "bilinear" as its polygons; tags with their counts (two per
  // tag, RenderMan's nargs) and integer and float arguments.
  void subdivisionMesh(const std::string& scheme, const std::vector<int>& nverts,
                       const std::vector<int>& verts, const std::vector<std::string>& tags,
                       const std::vector<int>& nargs, const std::vector<int>& intargs,
                       const std::vector<float>& floatargs, const ParamList& params);
  // NuPatch: a NURBS surface (geom/nurbs.h), a surface per span.
  void nuPatch(int nu, int uorder, const std::vector<float>& uknot, float umin, float umax, int nv,
               int vorder, const std::vector<float>& vknot, float vmin, float vmax,
               const ParamList& params);
  // TrimCurve: loops of NURBS curves in (u, v) for the NuPatches that follow
  // (geom/trim.h); no loops removes the trim.
  void trimCurve(const std::vector<int>& ncurves, const std::vector<int>& order,
                 const std::vector<float>& knot, const std::vector<float>& min,
                 const std::vector<float>& max, const std::vector<int>& n,
                 const std::vector<float>& u, const std::vector<float>& v,
                 const std::vector<float>& w);
  // The counts of a NuPatch's values by class (segments, their corners, control points).
  VarCounts nuPatchCounts(int nu, int uorder, int nv, int vorder) const;
  // Blobby: an implicit surface (geom/blobby.h), polygonised by its size on the screen;
  // varying and vertex values (one per leaf) blended by the leaves' fields.
  void blobby(int nleaf, const std::vector<int>& code, const std::vector<float>& floats,
              const std::vector<std::string>& strings, const ParamList& params);
  // Procedural primitives (scene_procedural.cpp). `expand` adds the procedural's
  // primitives to the scene it is given, in an attribute block of its own, with the
  // bound's raster area as the detail. A bound outside the frame is never expanded. In
  // the world, outside object definitions, motion blocks and solids, the procedural
  // waits for the renderer (render/procedurals.h), which expands it into a scene of its
  // own once a bucket reaches its bound with nothing drawn in front of it; elsewhere it
  // is expanded now.
  using ExpandProcedural = std::function<void(Scene& into, float detail)>;
  void procedural(const float bound[6], ExpandProcedural expand);
  struct WaitingProcedural {
    glm::vec3 lo, hi;       // its object-space bound
    glm::mat4 open, close;  // the transform at the shutter's opening and close
    std::shared_ptr<const Attributes> attrs;
    float detail = 0;
    std::string where;  // the request, for messages
    ExpandProcedural expand;
  };
  const std::vector<WaitingProcedural>& waitingProcedurals() const { return waiting_; }
  // The waiting procedural `i` expanded into a scene of its own: this scene's options,
  // lights, coordinate systems, declarations, objects and instances, in the world, with
  // the attributes and transform the procedural was given.
  std::unique_ptr<Scene> expandWaiting(size_t i) const;
  // RenderMan's Points: a disc per point of "P", of diameter "width" (varying) or
  // "constantwidth" (1 by default), facing the eye (geom::ParticleSet).
  void particles(const ParamList& params);
  // How many values of each class a patch mesh takes under the current basis steps.
  VarCounts patchMeshCounts(const std::string& type, int nu, bool uperiodic, int nv,
                            bool vperiodic) const;

  // The request running now (set by the front ends, ri/requests.h), which names the
  // primitives it adds (FrameStats::byKind), and a count of the requests run (a motion
  // block takes each request for one of its times).
  const char* currentRequest = nullptr;
  uint64_t requestSerial = 0;
  // What WorldEnd renders; the renderer is set by the host (slrender, tests).
  void setRenderer(std::function<void(const Scene&)> r) { render_ = std::move(r); }
  const std::vector<Primitive>& primitives() const { return prims_; }
  // Some primitive made so far is a particle set (the hider's kernels then draw discs).
  bool hasParticles() const { return particles_; }
  ShaderLibrary& shaderLibrary() const { return shaders_; }
  // Changes whenever a primitive is added or the list cleared, to a number no other
  // list of primitives had in this process (a copy of the scene keeps it): two scenes
  // of the same version hold the same geometry (the previewer's kept grids).
  uint64_t primitivesVersion() const { return primitivesVersion_; }
  const std::vector<Light>& lights() const { return lights_; }
  const glm::mat4& worldToCamera() const { return worldToCamera_; }
  const std::map<std::string, glm::mat4>& coordinateSystems() const { return coordSys_; }
  void warn(const std::string& msg) const;
  // The paper's instance cache: a shader with the same parameter values (and shader
  // space) is one instance.
  int instanceProbes() const { return instanceProbes_; }
  int instanceMisses() const { return static_cast<int>(instanceCache_.size()); }
  double instanceSeconds() const { return instanceSeconds_; }
  bool inWorld() const { return inWorld_; }

  // Edits of a scene kept past its WorldEnd (a copy made in the render callback), for
  // the previewer (scene_edit.cpp). Each rebuilds the instances it touches, in their own
  // shader spaces, so a render of the edited copy equals a render of a RIB that said so.
  // The camera: every primitive, coordinate system and instance re-expressed in it.
  void moveCamera(const glm::mat4& newWorldToCamera);
  // `params` over the parameters of every instance that `pick` chooses (`light` is the
  // light's handle, or -1); returns how many instances changed.
  int editInstances(const std::function<bool(const Instance&, int light)>& pick,
                    const ParamList& params);
  // Every instance of the shader named `name` made again with `shader` (reloaded),
  // with the same parameters; returns how many.
  int replaceShader(const std::string& name, std::shared_ptr<const slc::ShaderInterface> shader);
  // A light switched off leaves the scene until switched on again.
  void setLightOn(int handle, bool on);
  // The front end's own number for a light (for the previewer's light:N edits).
  void setLightId(int handle, int id) {
    if (handle >= 0 && handle < static_cast<int>(lights_.size()))
      lights_[static_cast<size_t>(handle)].id = id;
  }
  bool lightOn(int handle) const;

 private:
  Attributes& attr();
  // Every transform request: `op` maps the transform at the shutter's opening (close
  // false) or close to the new one; inside a motion block the results are one time's,
  // applied at MotionEnd.
  void applyTransform(const std::function<glm::mat4(const glm::mat4&, bool close)>& op);
  // A primitive made by the current request, as it stands (placed, moving with the
  // transform), into the object being defined or the world: a primitive per stretch of
  // the shutter between the times of its transform and of its shape (`shapeAt`, at
  // shutter times in [0, 1], with `shapeTimes` inside; none: it keeps its shape).
  using ShapeAt = std::function<std::shared_ptr<const geom::Surface>(float)>;
  void placePrimitive(Primitive p, const ShapeAt& shapeAt = {},
                      const std::vector<float>& shapeTimes = {});
  void addPrimitive(std::shared_ptr<const geom::Surface> s,
                    std::shared_ptr<const geom::PrimVars> vars = nullptr);
  std::vector<VarInput> primVars(const ParamList& params, const VarCounts& counts,
                                 const std::string& what);
  // A convex face: vidx are its vertices' indices (varying, vertex), fv its first
  // face-varying index, face its uniform index.
  void polygonPoints(const std::vector<glm::vec3>& P, const std::vector<VarInput>& vars,
                     const std::vector<int>& vidx, int fv, int face);
  void generalLoops(const std::vector<std::vector<glm::vec3>>& loops,
                    const std::vector<VarInput>& vars, const std::vector<int>& vidx, int fv,
                    int face);
  std::shared_ptr<const Instance> makeInstance(const std::string& name, slc::ShaderClass cls,
                                               const ParamList& params);
  // Replaces every reference to an instance (attributes, lights, imager) by f(it), once
  // per instance.
  void remapInstances(const std::function<std::shared_ptr<const Instance>(
                          const std::shared_ptr<const Instance>&, int light)>& f);
  std::vector<std::shared_ptr<const Instance>> lightsOff_;  // by handle: lights switched off

  ShaderLibrary& shaders_;
  MessageSink warn_;
  std::vector<std::shared_ptr<Attributes>> attrStack_;
  // The current transform at the shutter's opening, and at its close (the same unless a
  // motion block moved it); the stacks keep both.
  struct Placement {
    glm::mat4 open, close;
    std::vector<std::pair<float, glm::mat4>> inner;
  };
  std::vector<Placement> xformStack_;
  glm::mat4 ctm_{1.f}, ctmClose_{1.f};
  std::shared_ptr<const glm::mat4> placement_;  // ctm_ when it was last placed
  std::shared_ptr<const glm::mat4> currentPlacement();
  glm::mat4 worldToCamera_{1.f}, worldToCameraClose_{1.f};
  // Times of the current transform strictly inside the shutter (0 its opening, 1 its
  // close), when a motion block of more than two times placed it; sorted.
  std::vector<std::pair<float, glm::mat4>> ctmInner_;
  // The transform at shutter time t in [0, 1]: linear between its times.
  glm::mat4 ctmAt(float t) const;
  // The open motion block: its times, and each time's request (transforms or primitives).
  struct MotionBlock {
    std::vector<float> times;
    uint64_t serial = ~0ull;  // the request of the latest time
    const char* request = nullptr;
    bool transforms = false;
    bool mixed = false;  // requests of different kinds: an error at MotionEnd
    std::vector<std::array<glm::mat4, 2>> placements;  // per time: the transform at open, close
    std::vector<std::vector<Primitive>> prims;         // per time: the request's primitives
  };
  std::optional<MotionBlock> motion_;
  SolidBuilder solids_;
  bool particles_ = false;
  uint32_t primitivesUnchecked_ = 0;
  std::chrono::steady_clock::time_point memoryChecked_{};
  // The solid a primitive placed now bounds (placePrimitive, objectInstance).
  std::shared_ptr<const SolidLeaf> currentSolid();
  // Inside a motion block: the time the current request gives (placements or prims
  // .back()), the next one when the request is new.
  void motionTime(bool transform);
  bool inWorld_ = false;
  std::vector<Primitive> prims_;
  std::vector<WaitingProcedural> waiting_;
  uint64_t primitivesVersion_ = 0;
  void primitivesChanged();
  std::vector<Light> lights_;
  std::map<std::string, glm::mat4> coordSys_;  // system -> camera
  std::function<void(const Scene&)> render_;
  std::map<std::string, std::shared_ptr<const Instance>> instanceCache_;
  struct ObjectDef {
    glm::mat4 base;  // the transform at ObjectBegin
    std::vector<Primitive> prims;
  };
  std::map<int, ObjectDef> objects_;
  int defining_ = -1;
  std::vector<Options> frameOptions_;
  int frame_ = 0;
  DeclarationTable declarations_;
  enum class Policy { Ignore, Print, Abort } policy_ = Policy::Print;
  bool aborted_ = false;
  int errors_ = 0;
  int instanceProbes_ = 0;
  double instanceSeconds_ = 0;
};

}  // namespace slvk
