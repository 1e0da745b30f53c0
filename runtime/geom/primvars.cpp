#include "geom/primvars.h"

#include <map>
#include <sstream>

namespace slvk {

namespace {

struct Decl {
  VarInput::Class cls = VarInput::Class::Uniform;
  int comps = 0;  // 0: not a numeric type slvk interpolates
  bool known = false;
  char space = 0;
};

Decl parseDecl(const std::string& text) {
  Decl d;
  std::istringstream ss(text);
  std::string w;
  using C = VarInput::Class;
  while (ss >> w) {
    int n = 1;
    if (size_t b = w.find('['); b != std::string::npos) {
      n = std::atoi(w.c_str() + b + 1);
      w = w.substr(0, b);
    }
    if (w == "constant")
      d.cls = C::Constant;
    else if (w == "uniform")
      d.cls = C::Uniform;
    else if (w == "varying")
      d.cls = C::Varying;
    else if (w == "vertex")
      d.cls = C::Vertex;
    else if (w == "facevarying")
      d.cls = C::FaceVarying;
    else if (w == "float" || w == "integer" || w == "int")
      d.comps = n, d.known = true;
    else if (w == "color")
      d.comps = 3 * n, d.known = true;
    else if (w == "point" || w == "vector" || w == "normal")
      d.comps = 3 * n, d.known = true, d.space = n == 1 ? w[0] : 0;
    else if (w == "string" || w == "matrix" || w == "hpoint")
      d.known = true;
  }
  return d;
}

const std::map<std::string, std::string>& standardDecls() {
  static const std::map<std::string, std::string> table = {
      {"N", "varying normal"}, {"Cs", "varying color"}, {"Os", "varying color"},
      {"s", "varying float"},  {"t", "varying float"},  {"st", "varying float[2]"}};
  return table;
}

}  // namespace

std::vector<VarInput> readPrimVars(
    const ParamList& params, const std::function<const std::string*(const std::string&)>& declared,
    const std::function<void(const std::string&)>& warn) {
  std::vector<VarInput> out;
  for (const ParamValue& p : params) {
    if (p.name == "P" || p.name == "Pw" || p.name == "Pz") continue;
    if (p.name == "Np") {
      // A polygon's normal: one per face.
      out.push_back({"N", 3, VarInput::Class::Uniform, p.floats, 'n'});
      continue;
    }
    Decl d = parseDecl(p.decl);
    if (!d.known) {
      if (const std::string* text = declared(p.name)) d = parseDecl(*text);
    }
    if (!d.known) {
      auto it = standardDecls().find(p.name);
      if (it != standardDecls().end()) d = parseDecl(it->second);
    }
    if (!d.known) {
      warn("primitive variable \"" + p.name + "\" has no declaration; ignored");
      continue;
    }
    if (d.comps == 0) {
      warn("primitive variable \"" + p.name +
           "\": only float, color, point, vector and normal "
           "variables are interpolated; ignored");
      continue;
    }
    if (p.name == "st" && d.comps == 2) {
      // st: two interleaved floats, s then t.
      VarInput s{"s", 1, d.cls, {}}, t{"t", 1, d.cls, {}};
      for (size_t i = 0; i + 1 < p.floats.size(); i += 2) {
        s.data.push_back(p.floats[i]);
        t.data.push_back(p.floats[i + 1]);
      }
      out.push_back(std::move(s));
      out.push_back(std::move(t));
      continue;
    }
    out.push_back({p.name, d.comps, d.cls, p.floats, d.space});
  }
  return out;
}

void checkCounts(std::vector<VarInput>& vars, const VarCounts& counts, const std::string& what,
                 const std::function<void(const std::string&)>& warn) {
  using C = VarInput::Class;
  std::vector<VarInput> kept;
  for (VarInput& v : vars) {
    size_t n = v.cls == C::Constant  ? 1
               : v.cls == C::Uniform ? counts.uniform
               : v.cls == C::Varying ? counts.varying
               : v.cls == C::Vertex  ? counts.vertex
                                     : counts.faceVarying;
    size_t want = n * static_cast<size_t>(v.comps);
    if (v.data.size() != want) {
      warn(what + ": primitive variable \"" + v.name + "\" needs " + std::to_string(want) +
           " values, not " + std::to_string(v.data.size()) + "; ignored");
      continue;
    }
    kept.push_back(std::move(v));
  }
  vars = std::move(kept);
}

std::shared_ptr<const geom::PrimVars> pickCorners(const std::vector<VarInput>& vars,
                                                  const Corners& c) {
  if (vars.empty()) return nullptr;
  auto out = std::make_shared<geom::PrimVars>();
  using C = VarInput::Class;
  for (const VarInput& v : vars) {
    geom::PrimVar pv{v.name, v.comps, {}, v.space};
    size_t n = static_cast<size_t>(v.comps);
    auto put = [&](int index) {
      for (size_t k = 0; k < n; ++k)
        pv.values.push_back(v.data[static_cast<size_t>(index) * n + k]);
    };
    if (v.cls == C::Vertex && c.vertex16) {
      for (int i : *c.vertex16) put(i);
    } else {
      for (int k = 0; k < 4; ++k) {
        switch (v.cls) {
          case C::Constant:
            put(0);
            break;
          case C::Uniform:
            put(c.uniform);
            break;
          case C::Varying:
            put(c.varying[static_cast<size_t>(k)]);
            break;
          case C::Vertex:
            put(c.vertex[static_cast<size_t>(k)]);
            break;
          case C::FaceVarying:
            put(c.faceVarying[static_cast<size_t>(k)]);
            break;
        }
      }
    }
    out->push_back(std::move(pv));
  }
  return out;
}

}  // namespace slvk
