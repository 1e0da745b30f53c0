#include "ri/rib_reader.h"

#include <zlib.h>

#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/glm.hpp>
#include <map>
#include <sstream>

namespace slvk {

namespace {

// Reads a RIB file, gzip-compressed or not (zlib reads both).
bool loadRibFile(const std::string& path, std::string& text) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return false;
  char buf[1 << 16];
  int n;
  while ((n = gzread(f, buf, sizeof buf)) > 0) text.append(buf, static_cast<size_t>(n));
  bool ok = n == 0;
  gzclose(f);
  return ok;
}

// A RIB argument: a number, a string, or an array of either.
struct Arg {
  enum Kind { Number, String, NumArray, StrArray } kind;
  float number = 0;
  std::string str;
  std::vector<float> nums;
  std::vector<std::string> strs;
  int line = 0;
};

class RibReader {
 public:
  RibReader(Scene& scene, std::string name, const std::string& text)
      : scene_(scene), name_(std::move(name)), text_(text) {}

  int run() {
    std::string request;
    int requestLine = 0;
    std::vector<Arg> args;
    while (true) {
      skipSpace();
      if (pos_ >= text_.size()) break;
      char c = text_[pos_];
      if (scene_.aborted()) break;
      if (std::isalpha(static_cast<unsigned char>(c))) {
        std::string word = readWord();
        if (!request.empty()) execute(request, requestLine, args);
        request = word;
        requestLine = line_;
        args.clear();
        continue;
      }
      Arg a;
      a.line = line_;
      if (!readArg(a)) continue;
      if (request.empty()) {
        error(a.line, "value outside any request ignored");
        continue;
      }
      args.push_back(std::move(a));
    }
    if (!request.empty()) execute(request, requestLine, args);
    return errors_;
  }

 private:
  void error(int line, const std::string& msg) {
    ++errors_;
    scene_.where = name_ + ":" + std::to_string(line);
    scene_.error(msg);
  }
  void skipSpace() {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }
  std::string readWord() {
    size_t s = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
      ++pos_;
    return text_.substr(s, pos_ - s);
  }
  bool readString(std::string& out) {
    int startLine = line_;
    ++pos_;
    while (pos_ < text_.size() && text_[pos_] != '"') {
      char c = text_[pos_++];
      if (c == '\n') ++line_;
      if (c == '\\' && pos_ < text_.size()) {
        char e = text_[pos_++];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
        continue;
      }
      out += c;
    }
    if (pos_ >= text_.size()) {
      error(startLine, "unterminated string");
      return false;
    }
    ++pos_;
    return true;
  }
  bool readNumber(float& v) {
    const char* s = text_.c_str() + pos_;
    char* end = nullptr;
    v = std::strtof(s, &end);
    if (end == s) return false;
    pos_ += static_cast<size_t>(end - s);
    return true;
  }
  bool readArg(Arg& a) {
    char c = text_[pos_];
    if (c == '"') {
      a.kind = Arg::String;
      return readString(a.str);
    }
    if (c == '[') {
      ++pos_;
      a.kind = Arg::NumArray;
      bool any = false;
      while (true) {
        skipSpace();
        if (pos_ >= text_.size()) {
          error(a.line, "unterminated array");
          return false;
        }
        if (text_[pos_] == ']') {
          ++pos_;
          return true;
        }
        if (text_[pos_] == '"') {
          std::string s;
          if (!readString(s)) return false;
          if (any && a.kind == Arg::NumArray) error(line_, "array mixes strings and numbers");
          a.kind = Arg::StrArray;
          a.strs.push_back(s);
        } else {
          float v;
          if (!readNumber(v)) {
            error(line_, std::string("unexpected '") + text_[pos_] + "' in array");
            ++pos_;
            continue;
          }
          if (a.kind == Arg::StrArray) error(line_, "array mixes strings and numbers");
          a.nums.push_back(v);
        }
        any = true;
      }
    }
    float v;
    if (readNumber(v)) {
      a.kind = Arg::Number;
      a.number = v;
      return true;
    }
    error(line_, std::string("unexpected character '") + c + "'");
    ++pos_;
    return false;
  }

  // ---- argument helpers
  struct Call {
    RibReader& r;
    const std::string& name;
    int line;
    std::vector<Arg>& args;
    size_t next = 0;
    bool ok = true;
    float num() {
      if (next < args.size() && args[next].kind == Arg::Number) return args[next++].number;
      if (next < args.size() && args[next].kind == Arg::NumArray && args[next].nums.size() == 1)
        return args[next++].nums[0];
      fail("a number");
      return 0;
    }
    std::string str() {
      if (next < args.size() && args[next].kind == Arg::String) return args[next++].str;
      if (next < args.size() && args[next].kind == Arg::StrArray && args[next].strs.size() == 1)
        return args[next++].strs[0];
      fail("a string");
      return {};
    }
    std::vector<float> nums(size_t n) {
      std::vector<float> v;
      if (next < args.size() && args[next].kind == Arg::NumArray) {
        v = args[next++].nums;
      } else {
        while (v.size() < n && next < args.size() && args[next].kind == Arg::Number)
          v.push_back(args[next++].number);
      }
      if (n && v.size() != n) fail(std::to_string(n) + " numbers");
      return v;
    }
    ParamList params() {
      ParamList list;
      while (next < args.size()) {
        if (args[next].kind != Arg::String) {
          fail("a parameter name");
          return list;
        }
        ParamValue p = makeParam(args[next++].str);
        if (next >= args.size()) {
          fail("a value for parameter \"" + p.name + "\"");
          return list;
        }
        Arg& v = args[next++];
        switch (v.kind) {
          case Arg::Number:
            p.floats.push_back(v.number);
            break;
          case Arg::String:
            p.strings.push_back(v.str);
            break;
          case Arg::NumArray:
            p.floats = v.nums;
            break;
          case Arg::StrArray:
            p.strings = v.strs;
            break;
        }
        list.push_back(std::move(p));
      }
      return list;
    }
    void fail(const std::string& what) {
      if (ok) r.error(line, name + " expects " + what + " as argument " + std::to_string(next + 1));
      ok = false;
    }
  };

  static glm::mat4 matrix(const std::vector<float>& m) {
    glm::mat4 r(1.f);
    if (m.size() == 16) std::memcpy(&r[0][0], m.data(), 64);  // RI row-vector = GLM columns
    return r;
  }

  bool basisByName(const std::string& n, geom::BasisMatrix& b) {
    if (n == "bezier")
      b = geom::bezierBasis();
    else if (n == "b-spline" || n == "bspline")
      b = geom::bsplineBasis();
    else if (n == "catmull-rom")
      b = geom::catmullRomBasis();
    else if (n == "hermite")
      b = geom::hermiteBasis();
    else if (n == "power")
      b = geom::powerBasis();
    else
      return false;
    return true;
  }

  void execute(const std::string& req, int line, std::vector<Arg>& args) {
    scene_.where = name_ + ":" + std::to_string(line);
    if (!recording_.empty()) {
      if (req == "ArchiveEnd")
        recording_.clear();
      else
        archives_[recording_].push_back({req, line, args});
      return;
    }
    if (motion_ == 2 && req != "MotionEnd") {
      if (!motionWarned_)
        scene_.warn(
            "motion blur is not rendered yet: each MotionBegin block takes its first "
            "time sample");
      motionWarned_ = true;
      return;
    }
    if (motion_ == 1 && req != "MotionEnd") motion_ = 2;
    Call c{*this, req, line, args};
    Scene& s = scene_;
    if (req == "ArchiveEnd") {
      error(line, "ArchiveEnd without ArchiveBegin");
      return;
    }
    if (req == "Format") {
      float x = c.num(), y = c.num(), a = c.num();
      if (c.ok) s.format(static_cast<int>(x), static_cast<int>(y), a);
    } else if (req == "Projection") {
      std::string n = c.str();
      ParamList p = c.params();
      if (c.ok) s.projection(n, p);
    } else if (req == "Clipping") {
      float n = c.num(), f = c.num();
      if (c.ok) s.clipping(n, f);
    } else if (req == "ScreenWindow") {
      auto v = c.nums(4);
      if (c.ok) s.screenWindow(v[0], v[1], v[2], v[3]);
    } else if (req == "PixelSamples") {
      float x = c.num(), y = c.num();
      if (c.ok) s.pixelSamples(x, y);
    } else if (req == "PixelFilter") {
      std::string n = c.str();
      float x = c.num(), y = c.num();
      if (c.ok) s.pixelFilter(n, x, y);
    } else if (req == "ShadingRate") {
      float r = c.num();
      if (c.ok) s.shadingRate(r);
    } else if (req == "Display") {
      std::string n = c.str(), t = c.str(), m = c.str();
      c.params();
      if (c.ok) s.display(n, t, m);
    } else if (req == "Exposure") {
      float g = c.num(), gm = c.num();
      if (c.ok) s.exposure(g, gm);
    } else if (req == "Quantize") {
      std::string t = c.str();
      float one = c.num(), mn = c.num(), mx = c.num(), d = c.num();
      if (c.ok) s.quantize(t, one, mn, mx, d);
    } else if (req == "WorldBegin") {
      s.worldBegin();
    } else if (req == "WorldEnd") {
      s.worldEnd();
    } else if (req == "FrameBegin") {
      float n = c.num();
      if (c.ok) s.frameBegin(static_cast<int>(n));
    } else if (req == "FrameEnd") {
      s.frameEnd();
    } else if (req == "CropWindow") {
      float x0 = c.num(), x1 = c.num(), y0 = c.num(), y1 = c.num();
      if (c.ok) s.cropWindow(x0, x1, y0, y1);
    } else if (req == "Option" || req == "Attribute") {
      std::string n = c.str();
      ParamList p = c.params();
      if (c.ok) req == "Option" ? s.option(n, p) : s.attribute(n, p);
    } else if (req == "Declare") {
      std::string n = c.str(), d = c.str();
      if (c.ok) s.declare(n, d);
    } else if (req == "ErrorHandler") {
      std::string n = c.str();
      if (c.ok) s.errorHandler(n);
    } else if (req == "DisplayChannel") {
      // Channels are named by the Display modes that use them; the declaration only
      // has to be well formed.
      std::string n = c.str();
      c.params();
      if (c.ok) s.declare(makeParam(n).name, makeParam(n).decl);
    } else if (req == "AttributeBegin") {
      s.attributeBegin();
    } else if (req == "AttributeEnd") {
      s.attributeEnd();
    } else if (req == "TransformBegin") {
      s.transformBegin();
    } else if (req == "TransformEnd") {
      s.transformEnd();
    } else if (req == "Identity") {
      s.identity();
    } else if (req == "Translate") {
      float x = c.num(), y = c.num(), z = c.num();
      if (c.ok) s.translate(x, y, z);
    } else if (req == "Rotate") {
      float a = c.num(), x = c.num(), y = c.num(), z = c.num();
      if (c.ok) s.rotate(a, x, y, z);
    } else if (req == "Scale") {
      float x = c.num(), y = c.num(), z = c.num();
      if (c.ok) s.scale(x, y, z);
    } else if (req == "ConcatTransform" || req == "Transform") {
      auto m = c.nums(16);
      if (c.ok) {
        if (req == "Transform")
          s.transform(matrix(m));
        else
          s.concatTransform(matrix(m));
      }
    } else if (req == "CoordinateSystem") {
      std::string n = c.str();
      if (c.ok) s.coordinateSystem(n);
    } else if (req == "Color" || req == "Opacity") {
      auto v = c.nums(3);
      if (c.ok) {
        if (req == "Color")
          s.color({v[0], v[1], v[2]});
        else
          s.opacity({v[0], v[1], v[2]});
      }
    } else if (req == "Surface" || req == "Displacement" || req == "Atmosphere" ||
               req == "Imager") {
      std::string n = c.str();
      ParamList p = c.params();
      if (c.ok) {
        if (req == "Surface")
          s.surface(n, p);
        else if (req == "Displacement")
          s.displacement(n, p);
        else if (req == "Atmosphere")
          s.atmosphere(n, p);
        else
          s.imager(n, p);
      }
    } else if (req == "Interior" || req == "Exterior") {
      c.str();
      c.params();
      if (c.ok) s.warn(req + " shaders are not run yet (they need ray tracing); ignored");
    } else if (req == "AreaLightSource") {
      // The area's geometry is not sampled: the light acts as an ordinary light source,
      // as the spec allows for renderers without area lights.
      std::string n = c.str();
      int id = static_cast<int>(c.num());
      ParamList p = c.params();
      if (c.ok) {
        s.warn("AreaLightSource \"" + n + "\" is treated as a LightSource (no area sampling)");
        lightIds_[id] = s.lightSource(n, p);
      }
    } else if (req == "CoordSysTransform") {
      std::string n = c.str();
      if (c.ok) s.coordSysTransform(n);
    } else if (req == "TextureCoordinates") {
      std::vector<float> v = c.nums(8);
      if (c.ok) s.textureCoordinates(v.data());
    } else if (req == "FrameAspectRatio") {
      float a = c.num();
      if (c.ok) s.frameAspectRatio(a);
    } else if (req == "Bound") {
      c.nums(6);  // a hint: slvk bounds every primitive itself
    } else if (req == "Hider") {
      std::string n = c.str();
      c.params();
      if (c.ok && n != "hidden")
        s.warn("Hider \"" + n + "\" is not known; slvk's hider is \"hidden\"");
    } else if (req == "Shutter") {
      float a = c.num(), b = c.num();
      if (c.ok) s.shutter(a, b);
    } else if (req == "DepthOfField") {
      // DepthOfField with no arguments turns it off.
      if (args.empty()) {
        s.depthOfField(1e30f, 0, 0);
      } else {
        float f = c.num(), l = c.num(), d = c.num();
        if (c.ok) s.depthOfField(f, l, d);
      }
    } else if (req == "MotionBegin") {
      c.nums(0);
      if (c.ok) motion_ = 1;
    } else if (req == "MotionEnd") {
      if (motion_ == 0) error(line, "MotionEnd without MotionBegin");
      motion_ = 0;
    } else if (req == "ArchiveBegin") {
      std::string n = c.str();
      c.params();
      if (c.ok) {
        recording_ = n;
        archives_[n].clear();
      }
    } else if (req == "LightSource") {
      std::string n = c.str();
      int id = static_cast<int>(c.num());
      ParamList p = c.params();
      if (c.ok) lightIds_[id] = s.lightSource(n, p);
    } else if (req == "Illuminate") {
      int id = static_cast<int>(c.num());
      bool on = c.num() != 0;
      if (c.ok) {
        auto it = lightIds_.find(id);
        if (it == lightIds_.end())
          error(line, "Illuminate: no light with id " + std::to_string(id));
        else
          s.illuminate(it->second, on);
      }
    } else if (req == "Sphere") {
      float r = c.num(), zmin = c.num(), zmax = c.num(), t = c.num();
      ParamList p = c.params();
      if (c.ok) s.quadric(std::make_shared<geom::Sphere>(r, zmin, zmax, t), p);
    } else if (req == "Cylinder" || req == "Paraboloid") {
      float a = c.num(), b = c.num(), d = c.num(), t = c.num();
      ParamList p = c.params();
      if (c.ok) {
        if (req == "Cylinder")
          s.quadric(std::make_shared<geom::Cylinder>(a, b, d, t), p);
        else
          s.quadric(std::make_shared<geom::Paraboloid>(a, b, d, t), p);
      }
    } else if (req == "Cone" || req == "Disk") {
      float h = c.num(), r = c.num(), t = c.num();
      ParamList p = c.params();
      if (c.ok) {
        if (req == "Cone")
          s.quadric(std::make_shared<geom::Cone>(h, r, t), p);
        else
          s.quadric(std::make_shared<geom::Disk>(h, r, t), p);
      }
    } else if (req == "Hyperboloid") {
      std::vector<float> p1, p2;
      if (c.next < args.size() && args[c.next].kind == Arg::NumArray) {
        p1 = c.nums(3);
        p2 = c.nums(3);
      } else {
        for (int k = 0; k < 3; ++k) p1.push_back(c.num());
        for (int k = 0; k < 3; ++k) p2.push_back(c.num());
      }
      float t = c.num();
      ParamList p = c.params();
      if (c.ok)
        s.quadric(std::make_shared<geom::Hyperboloid>(glm::vec3(p1[0], p1[1], p1[2]),
                                                      glm::vec3(p2[0], p2[1], p2[2]), t),
                  p);
    } else if (req == "Torus") {
      float R = c.num(), r = c.num(), p0 = c.num(), p1 = c.num(), t = c.num();
      ParamList p = c.params();
      if (c.ok) s.quadric(std::make_shared<geom::Torus>(R, r, p0, p1, t), p);
    } else if (req == "GeneralPolygon") {
      auto nv = c.nums(0);
      ParamList p = c.params();
      if (c.ok) s.generalPolygon(std::vector<int>(nv.begin(), nv.end()), p);
    } else if (req == "PointsGeneralPolygons") {
      auto nl = c.nums(0), nv = c.nums(0), vi = c.nums(0);
      ParamList p = c.params();
      if (c.ok)
        s.pointsGeneralPolygons(std::vector<int>(nl.begin(), nl.end()),
                                std::vector<int>(nv.begin(), nv.end()),
                                std::vector<int>(vi.begin(), vi.end()), p);
    } else if (req == "PointsPolygons") {
      auto nv = c.nums(0), vi = c.nums(0);
      ParamList p = c.params();
      if (c.ok) {
        std::vector<int> nverts(nv.begin(), nv.end()), verts(vi.begin(), vi.end());
        s.pointsPolygons(nverts, verts, p);
      }
    } else if (req == "ObjectBegin") {
      int id = static_cast<int>(c.num());
      if (c.ok) s.objectBegin(id);
    } else if (req == "ObjectEnd") {
      s.objectEnd();
    } else if (req == "ObjectInstance") {
      int id = static_cast<int>(c.num());
      if (c.ok) s.objectInstance(id);
    } else if (req == "ReadArchive") {
      std::string file = c.str();
      if (c.ok) {
        auto it = archives_.find(file);
        if (it == archives_.end()) {
          readArchive(file, line);
        } else if (replaying_ > 32) {
          error(line, "ReadArchive nested too deeply");
        } else {
          // An archive defined in this file by ArchiveBegin: play its requests back.
          ++replaying_;
          std::vector<Recorded> calls = it->second;
          for (Recorded& r : calls) execute(r.req, r.line, r.args);
          --replaying_;
        }
      }
    } else if (req == "Polygon") {
      ParamList p = c.params();
      if (c.ok) s.polygon(p);
    } else if (req == "Patch") {
      std::string t = c.str();
      ParamList p = c.params();
      if (c.ok) s.patch(t, p);
    } else if (req == "PatchMesh") {
      std::string t = c.str();
      int nu = static_cast<int>(c.num());
      std::string uw = c.str();
      int nv = static_cast<int>(c.num());
      std::string vw = c.str();
      ParamList p = c.params();
      if (c.ok) s.patchMesh(t, nu, uw, nv, vw, p);
    } else if (req == "Basis") {
      geom::BasisMatrix bm[2];
      int step[2];
      for (int k = 0; k < 2; ++k) {
        if (c.next < args.size() && args[c.next].kind == Arg::String) {
          std::string n = c.str();
          if (!basisByName(n, bm[k])) {
            error(line, "unknown basis '" + n + "'");
            return;
          }
        } else {
          auto m = c.nums(16);
          if (c.ok) std::copy(m.begin(), m.end(), bm[k].begin());
        }
        step[k] = static_cast<int>(c.num());
      }
      if (c.ok) s.basis(bm[0], step[0], bm[1], step[1]);
    } else if (req == "ReverseOrientation") {
      s.reverseOrientation();
    } else if (req == "Orientation") {
      std::string o = c.str();
      if (c.ok) s.orientation(o);
    } else if (req == "Matte") {
      float on = c.num();
      if (c.ok) s.matte(on != 0);
    } else if (req == "ShadingInterpolation") {
      std::string t = c.str();
      if (c.ok) s.shadingInterpolation(t);
    } else if (req == "Sides") {
      float n = c.num();
      if (c.ok) s.sides(static_cast<int>(n));
    } else if (req == "ColorSamples") {
      error(line, "ColorSamples: slvk colours have 3 components (rgb); ignored");
      return;
    } else if (req == "Detail") {
      std::vector<float> b = c.nums(6);
      if (c.ok) s.detail(b.data());
    } else if (req == "DetailRange") {
      std::vector<float> r = c.nums(4);
      if (c.ok) s.detailRange(r[0], r[1], r[2], r[3]);
    } else if (req == "RelativeDetail") {
      float r = c.num();
      if (c.ok) s.options.relativeDetail = r;
    } else if (req == "version") {
      return;
    } else {
      error(line, "unknown RIB request '" + req + "' ignored");
    }
    if (c.ok && c.next < args.size() && req != "version")
      error(line, req + ": " + std::to_string(args.size() - c.next) + " extra argument(s) ignored");
  }

  // ReadArchive: the file relative to this one, read into the same scene and light ids.
  void readArchive(const std::string& file, int line) {
    namespace fs = std::filesystem;
    fs::path p =
        fs::path(file).is_absolute() ? fs::path(file) : fs::path(name_).parent_path() / file;
    if (depth_ > 32) {
      error(line, "ReadArchive nested too deeply");
      return;
    }
    std::string text;
    if (!loadRibFile(p.string(), text)) {
      error(line, "ReadArchive: cannot read '" + p.string() + "'");
      return;
    }
    RibReader inner(scene_, p.string(), text);
    inner.lightIds_ = lightIds_;
    inner.depth_ = depth_ + 1;
    errors_ += inner.run();
    lightIds_ = inner.lightIds_;
  }

  Scene& scene_;
  std::string name_;
  const std::string& text_;
  int depth_ = 0;
  size_t pos_ = 0;
  int line_ = 1;
  int errors_ = 0;
  std::map<int, int> lightIds_;
  // Inside MotionBegin/MotionEnd: 1 before the first request, 2 after it (the later
  // time samples are skipped: no motion blur yet).
  int motion_ = 0;
  bool motionWarned_ = false;
  // ArchiveBegin "name" ... ArchiveEnd: the requests recorded for ReadArchive "name".
  struct Recorded {
    std::string req;
    int line;
    std::vector<Arg> args;
  };
  std::string recording_;
  std::map<std::string, std::vector<Recorded>> archives_;
  int replaying_ = 0;
};

}  // namespace

int readRibText(Scene& scene, const std::string& name, const std::string& text) {
  return RibReader(scene, name, text).run();
}

int readRib(Scene& scene, const std::string& path) {
  std::string text;
  if (!loadRibFile(path, text)) {
    scene.where = path;
    scene.warn("cannot open RIB file");
    return 1;
  }
  return readRibText(scene, path, text);
}

}  // namespace slvk
