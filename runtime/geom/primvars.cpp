#include "geom/primvars.h"

namespace slvk {

std::vector<VarInput> readPrimVars(const ParamList& params, const DeclarationTable& declarations,
                                   const std::function<void(const std::string&)>& warn) {
  std::vector<VarInput> out;
  for (const ParamValue& p : params) {
    if (p.name == "P" || p.name == "Pw" || p.name == "Pz") continue;
    if (p.name == "Np") {
      // A polygon's normal: one per face.
      out.push_back({"N", 3, VarInput::Class::Uniform, p.floats, 'n'});
      continue;
    }
    Declaration d = declarations.lookup(p.name, p.decl);
    if (!d.known()) {
      warn("primitive variable \"" + p.name + "\" has no declaration; ignored");
      continue;
    }
    int comps = d.interpolatedComps();
    VarInput::Class cls = d.cls;
    if (comps == 0) {
      warn("primitive variable \"" + p.name +
           "\": only float, color, point, vector and normal "
           "variables are interpolated; ignored");
      continue;
    }
    if (p.name == "st" && comps == 2) {
      // st: two interleaved floats, s then t.
      VarInput s{"s", 1, cls, {}}, t{"t", 1, cls, {}};
      for (size_t i = 0; i + 1 < p.floats.size(); i += 2) {
        s.data.push_back(p.floats[i]);
        t.data.push_back(p.floats[i + 1]);
      }
      out.push_back(std::move(s));
      out.push_back(std::move(t));
      continue;
    }
    out.push_back({p.name, comps, cls, p.floats, d.space()});
  }
  return out;
}

void checkCounts(std::vector<VarInput>& vars, const VarCounts& counts, const std::string& what,
                 const std::function<void(const std::string&)>& warn) {
  std::vector<VarInput> kept;
  for (VarInput& v : vars) {
    size_t want = counts.of(v.cls) * static_cast<size_t>(v.comps);
    if (v.data.size() != want) {
      warn(what + ": primitive variable \"" + v.name + "\" needs " + std::to_string(want) +
           " values, not " + std::to_string(v.data.size()) + "; ignored");
      continue;
    }
    kept.push_back(std::move(v));
  }
  vars = std::move(kept);
}

namespace {

// Each variable as one surface's PrimVar, its values from fill(variable, values).
template <class Fill>
std::shared_ptr<const geom::PrimVars> eachVar(const std::vector<VarInput>& vars, Fill fill) {
  if (vars.empty()) return nullptr;
  auto out = std::make_shared<geom::PrimVars>();
  for (const VarInput& v : vars) {
    geom::PrimVar pv{v.name, v.comps, {}, v.space};
    fill(v, pv.values);
    out->push_back(std::move(pv));
  }
  return out;
}

}  // namespace

std::shared_ptr<const geom::PrimVars> particleVars(const std::vector<VarInput>& vars,
                                                   const std::vector<int>& kept,
                                                   const std::vector<uint32_t>& order) {
  return eachVar(vars, [&](const VarInput& v, std::vector<float>& values) {
    using C = VarInput::Class;
    size_t n = static_cast<size_t>(v.comps);
    if (v.cls == C::Constant || v.cls == C::Uniform) {
      values.assign(v.data.begin(), v.data.begin() + static_cast<long>(n));
      return;
    }
    values.reserve(order.size() * n);
    for (uint32_t i : order) {
      size_t at = static_cast<size_t>(kept[i]) * n;
      values.insert(values.end(), v.data.begin() + static_cast<long>(at),
                    v.data.begin() + static_cast<long>(at + n));
    }
  });
}

std::shared_ptr<const geom::PrimVars> pickCorners(const std::vector<VarInput>& vars,
                                                  const Corners& c) {
  return eachVar(vars, [&](const VarInput& v, std::vector<float>& values) {
    using C = VarInput::Class;
    size_t n = static_cast<size_t>(v.comps);
    auto put = [&](int index) {
      for (size_t k = 0; k < n; ++k) values.push_back(v.data[static_cast<size_t>(index) * n + k]);
    };
    if (v.cls == C::Vertex && c.vertex16) {
      for (int i : *c.vertex16) put(i);
    } else if (v.cls == C::Vertex && c.controls) {
      for (int i : *c.controls) put(i);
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
  });
}

}  // namespace slvk
