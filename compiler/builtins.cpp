#include "builtins.h"

#include <algorithm>
#include <cmath>

#include "checker.h"
#include "emitter.h"
#include "globals.h"

namespace slc {

namespace {

Signature sig(const std::string& text) {
  // "T mix(T,T,f)" -> ret T, params T T f; "T min(T,T...)" is variadic.
  Signature s;
  size_t sp = text.find(' ');
  s.ret = text.substr(0, sp);
  size_t open = text.find('(');
  std::string params = text.substr(open + 1, text.size() - open - 2);
  if (params.size() >= 3 && params.substr(params.size() - 3) == "...") {
    s.variadic = true;
    params.resize(params.size() - 3);
  }
  size_t pos = 0;
  while (pos < params.size()) {
    size_t comma = params.find(',', pos);
    if (comma == std::string::npos) comma = params.size();
    s.params.push_back(params.substr(pos, comma - pos));
    pos = comma + 1;
  }
  return s;
}

Builtin& findIn(std::vector<Builtin>& t, const std::string& name) {
  for (Builtin& b : t)
    if (b.name == name) return b;
  throw std::logic_error("no builtin " + name);
}

using Fold = std::optional<double>;
using Args = const std::vector<double>&;

// One-argument folds of the standard functions.
template <double (*F)(double)>
Fold fold1(Args a) {
  if (a.size() != 1) return std::nullopt;
  return F(a[0]);
}

// Emitting helpers shared by several rows.
std::string emitGeneric(Emitter& em, const Expr& e) {  // mix, clamp, abs, normalize
  auto v = em.genericArgs(e, e.type);
  std::string s = e.builtin->glsl + "(";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s + ")";
}
std::string emitMinMax(Emitter& em, const Expr& e) {
  auto v = em.genericArgs(e, e.type);
  std::string s = v[0];
  for (size_t i = 1; i < v.size(); ++i) s = e.name + "(" + s + ", " + v[i] + ")";
  return s;
}
Fold foldMin(Args a) {
  if (a.size() < 2) return std::nullopt;
  return *std::min_element(a.begin(), a.end());
}
Fold foldMax(Args a) {
  if (a.size() < 2) return std::nullopt;
  return *std::max_element(a.begin(), a.end());
}
std::string emitComponent(Emitter& em, const Expr& e) {  // xcomp, ycomp, zcomp
  return em.expr(*e.kids[0]) + "." + e.name.substr(0, 1);
}
std::string emitSetComponent(Emitter& em, const Expr& e) {  // setxcomp, ...
  return "(" + em.expr(*e.kids[0]) + "." + e.name.substr(3, 1) + " = " +
         em.argAs(e, 1, T(Base::Float)) + ")";
}
// Derivatives take floats or points, as the call's type says.
std::string emitDerivative(Emitter& em, const Expr& e) {  // Du, Dv, area, calculatenormal
  return "slvk_" + e.name + "(" +
         em.argAs(e, 0, e.type.base == Base::Float ? T(Base::Float) : T(Base::Point)) + ")";
}
// noise, pnoise, cellnoise, random: slvk_noise or slvk_vnoise by the result type.
std::string emitPolyReturn(Emitter& em, const Expr& e) {
  const Signature& sig = e.builtin->sigs[static_cast<size_t>(e.overload)];
  std::string fn = std::string(e.type.base == Base::Float ? "slvk_" : "slvk_v") +
                   (e.uniformRandom ? "u" + e.name : e.name);
  std::string s = fn + "(";
  for (size_t i = 0; i < e.kids.size(); ++i)
    s += (i ? ", " : "") + em.argAs(e, i, sig.params[i] == "f" ? T(Base::Float) : T(Base::Point));
  return s + ")";
}
std::string emitTransform(Emitter& em, const Expr& e) {  // transform, vtransform, ntransform
  Base kind = e.name == "transform"    ? Base::Point
              : e.name == "vtransform" ? Base::Vector
                                       : Base::Normal;
  // (A float argument stands for the point of three of it, as RSL promotes it.)
  std::string v = em.argAs(e, e.kids.size() - 1, T(kind));
  std::string m;
  const Expr& a0 = *e.kids[0];
  if (e.kids.size() == 2) {
    m = a0.type.base == Base::Matrix ? em.expr(a0) : em.spaceMatrix(a0, false);
  } else {
    const Expr& a1 = *e.kids[1];
    std::string second = a1.type.base == Base::Matrix ? em.expr(a1) : em.spaceMatrix(a1, false);
    m = Emitter::combine(second, em.spaceMatrix(a0, true));
  }
  return Emitter::applyMatrix(m, v, kind);
}
// Space names given as literals must be known spaces.
void checkTransform(Checker& c, Expr& e) {
  for (auto& a : e.kids)
    if (a->kind == ExprKind::String) c.strings().intern(a->name);
}
bool surfaceOrVolume(Checker& c) {
  return c.shaderClass() == ShaderClass::Surface || c.shaderClass() == ShaderClass::Volume;
}
void checkConstantName(Checker& c, Expr& e) {
  if (e.kids[0]->kind != ExprKind::String)
    c.error(*e.kids[0], e.name + "() needs the name as a string constant");
}
std::string emitMessage(Emitter& em, const Expr& e) { return em.messagePassing(e); }

std::vector<Builtin> makeTable() {
  std::vector<Builtin> t;
  auto add = [&](const std::string& name, std::initializer_list<const char*> sigs,
                 const std::string& glsl, bool varying = false, uint32_t reads = 0) -> Builtin& {
    Builtin b{name, {}, glsl, varying, reads};
    for (const char* s : sigs) b.sigs.push_back(sig(s));
    t.push_back(std::move(b));
    return t.back();
  };
  auto G = [](Global g) { return globalBit(g); };
  // Math.
  add("sin", {"f x(f)"}, "sin").fold = fold1<std::sin>;
  add("cos", {"f x(f)"}, "cos").fold = fold1<std::cos>;
  add("tan", {"f x(f)"}, "tan").fold = fold1<std::tan>;
  add("asin", {"f x(f)"}, "asin").fold = [](Args a) -> Fold {
    if (a.size() != 1 || std::abs(a[0]) > 1) return std::nullopt;
    return std::asin(a[0]);
  };
  add("acos", {"f x(f)"}, "acos").fold = [](Args a) -> Fold {
    if (a.size() != 1 || std::abs(a[0]) > 1) return std::nullopt;
    return std::acos(a[0]);
  };
  add("exp", {"f x(f)"}, "exp").fold = fold1<std::exp>;
  add("sqrt", {"f x(f)"}, "sqrt").fold = [](Args a) -> Fold {
    if (a.size() != 1 || a[0] < 0) return std::nullopt;
    return std::sqrt(a[0]);
  };
  add("inversesqrt", {"f x(f)"}, "inversesqrt").fold = [](Args a) -> Fold {
    if (a.size() != 1 || a[0] <= 0) return std::nullopt;
    return 1 / std::sqrt(a[0]);
  };
  add("floor", {"f x(f)"}, "floor").fold = fold1<std::floor>;
  add("ceil", {"f x(f)"}, "ceil").fold = fold1<std::ceil>;
  add("sign", {"f x(f)"}, "sign").fold = [](Args a) -> Fold {
    if (a.size() != 1) return std::nullopt;
    return a[0] > 0 ? 1.0 : a[0] < 0 ? -1.0 : 0.0;
  };
  add("radians", {"f x(f)"}, "radians").fold = [](Args a) -> Fold {
    if (a.size() != 1) return std::nullopt;
    return a[0] * M_PI / 180;
  };
  add("degrees", {"f x(f)"}, "degrees").fold = [](Args a) -> Fold {
    if (a.size() != 1) return std::nullopt;
    return a[0] * 180 / M_PI;
  };
  {
    Builtin& b = add("abs", {"f x(f)", "T x(T)"}, "abs");
    b.fold = fold1<std::fabs>;
    b.emit = emitGeneric;
  }
  add("atan", {"f x(f)", "f x(f,f)"}, "atan").fold = [](Args a) -> Fold {
    if (a.size() == 1) return std::atan(a[0]);
    if (a.size() == 2) return std::atan2(a[0], a[1]);
    return std::nullopt;
  };
  {
    // pow(colour, float | colour): an extension, componentwise.
    Builtin& b = add("pow", {"f x(f,f)", "c x(c,f)", "c x(c,c)"}, "slvk_pow");
    b.check = [](Checker& c, Expr& e) {
      if (e.type.base == Base::Color) c.extension(e.loc, "pow() of a colour");
    };
  }
  findIn(t, "pow").fold = [](Args a) -> Fold {
    if (a.size() != 2 || !(a[0] > 0 || (a[0] == 0 && a[1] > 0))) return std::nullopt;
    return std::pow(a[0], a[1]);
  };
  add("log", {"f x(f)", "f x(f,f)"}, "slvk_log").fold = [](Args a) -> Fold {
    if (a.size() == 1 && a[0] > 0) return std::log(a[0]);
    if (a.size() == 2 && a[0] > 0 && a[1] > 0 && a[1] != 1) return std::log(a[0]) / std::log(a[1]);
    return std::nullopt;
  };
  add("mod", {"f x(f,f)"}, "mod").fold = [](Args a) -> Fold {
    if (a.size() != 2 || a[1] == 0) return std::nullopt;
    return a[0] - a[1] * std::floor(a[0] / a[1]);
  };
  add("round", {"f x(f)"}, "slvk_round").fold = fold1<std::round>;
  add("step", {"f x(f,f)"}, "step").fold = [](Args a) -> Fold {
    if (a.size() != 2) return std::nullopt;
    return a[1] < a[0] ? 0.0 : 1.0;
  };
  add("smoothstep", {"f x(f,f,f)"}, "slvk_smoothstep").fold = [](Args a) -> Fold {
    if (a.size() != 3) return std::nullopt;
    if (a[2] < a[0]) return 0.0;
    if (a[2] >= a[1]) return 1.0;
    double u = (a[2] - a[0]) / (a[1] - a[0]);
    return u * u * (3 - 2 * u);
  };
  {
    Builtin& b = add("min", {"T x(T,T...)"}, "min");
    b.fold = foldMin;
    b.emit = emitMinMax;
  }
  {
    Builtin& b = add("max", {"T x(T,T...)"}, "max");
    b.fold = foldMax;
    b.emit = emitMinMax;
  }
  {
    Builtin& b = add("clamp", {"T x(T,T,T)"}, "clamp");
    b.fold = [](Args a) -> Fold {
      if (a.size() != 3) return std::nullopt;
      return std::min(std::max(a[0], a[1]), a[2]);
    };
    b.emit = emitGeneric;
  }
  {
    Builtin& b = add("mix", {"T x(T,T,f)", "T x(T,T,T)"}, "mix");
    b.fold = [](Args a) -> Fold {
      if (a.size() != 3) return std::nullopt;
      return a[0] * (1 - a[2]) + a[1] * a[2];
    };
    b.emit = emitGeneric;
  }
  // Geometry.
  add("xcomp", {"f x(P)"}, "").emit = emitComponent;
  add("ycomp", {"f x(P)"}, "").emit = emitComponent;
  add("zcomp", {"f x(P)"}, "").emit = emitComponent;
  add("comp", {"f x(c,f)", "f x(P,f)", "f x(m,f,f)"}, "").emit = [](Emitter& em,
                                                                    const Expr& e) -> std::string {
    // GLSL holds RSL's row-vector matrix transposed: element (r, c) is m[r][c].
    if (e.kids[0]->type.base == Base::Matrix)
      return em.expr(*e.kids[0]) + "[clamp(int(" + em.expr(*e.kids[1]) + "), 0, 3)][clamp(int(" +
             em.expr(*e.kids[2]) + "), 0, 3)]";
    return em.expr(*e.kids[0]) + "[clamp(int(" + em.expr(*e.kids[1]) + "), 0, 2)]";
  };
  add("length", {"f x(P)"}, "length");
  add("normalize", {"P x(P)"}, "slvk_normalize").emit = emitGeneric;
  add("distance", {"f x(p,p)"}, "distance");
  add("faceforward", {"v x(P,P)", "v x(P,P,P)"}, "", false, G(Global::Ng)).emit =
      [](Emitter& em, const Expr& e) {
        std::string nref = e.kids.size() == 3 ? em.expr(*e.kids[2]) : em.prefix() + "Ng";
        return "faceforward(" + em.expr(*e.kids[0]) + ", " + em.expr(*e.kids[1]) + ", " + nref +
               ")";
      };
  add("reflect", {"v x(P,P)"}, "reflect");
  add("refract", {"v x(P,P,f)"}, "refract");
  add("ptlined", {"f x(p,p,p)"}, "slvk_ptlined");
  for (const char* name : {"transform", "vtransform", "ntransform"}) {
    std::string k = name[0] == 't' ? "p" : std::string(1, name[0]);
    Builtin& b = add(name, {}, "");
    for (const char* form : {"s,X", "s,s,X", "m,X", "s,m,X"}) {
      std::string f = form;
      f.replace(f.find('X'), 1, k);
      b.sigs.push_back(sig(k + " x(" + f + ")"));
    }
    b.check = checkTransform;
    b.emit = emitTransform;
  }
  add("depth", {"f x(p)"}, "").emit = [](Emitter& em, const Expr& e) {
    return "((" + em.expr(*e.kids[0]) +
           ".z - slvk_pf(SLVK_FRAME_NEAR)) / (slvk_pf(SLVK_FRAME_FAR) - "
           "slvk_pf(SLVK_FRAME_NEAR)))";
  };
  add("determinant", {"f x(m)"}, "determinant");
  // Derivatives over the grid.
  auto deriv = [&](const std::string& name, std::initializer_list<const char*> sigs) -> Builtin& {
    Builtin& b = add(name, sigs, "", true);
    b.neighbours = true;
    return b;
  };
  deriv("Du", {"T x(T)"}).emit = emitDerivative;
  deriv("Dv", {"T x(T)"}).emit = emitDerivative;
  deriv("Deriv", {"T x(T,f)"}).emit = [](Emitter& em, const Expr& e) {
    return "slvk_Deriv(" +
           em.argAs(e, 0, e.type.base == Base::Float ? T(Base::Float) : T(Base::Point)) + ", " +
           em.argAs(e, 1, T(Base::Float)) + ")";
  };
  deriv("area", {"f x(p)"}).emit = emitDerivative;
  deriv("calculatenormal", {"n x(p)"}).emit = emitDerivative;
  deriv("filterstep", {"f x(f,f)", "f x(f,f,s,f)", "f x(f,f,f)", "f x(f,f,f,s,f)"}).emit =
      [](Emitter& em, const Expr& e) {
        // filterstep(edge, s1 [, s2] [, "width", w]): other options are not known.
        size_t values =
            e.kids.size() >= 4 || (e.kids.size() == 3 && e.kids[2]->type.base != Base::String)
                ? (e.kids.size() == 3 || e.kids.size() == 5 ? 3 : 2)
                : 2;
        std::string width = "1.0";
        if (e.kids.size() > values) width = em.argAs(e, values + 1, T(Base::Float));
        std::string s = "slvk_filterstep(" + em.argAs(e, 0, T(Base::Float)) + ", " +
                        em.argAs(e, 1, T(Base::Float));
        if (values == 3) s += ", " + em.argAs(e, 2, T(Base::Float));
        return s + ", " + width + ")";
      };
  // The noise family, one signature per argument form and result type.
  auto poly = [&](const std::string& name, std::initializer_list<const char*> forms,
                  std::initializer_list<const char*> rets, bool varying) {
    Builtin b{name, {}, "", varying, 0};
    b.polyReturn = true;
    b.emit = emitPolyReturn;
    for (const char* r : rets)
      for (const char* f : forms) b.sigs.push_back(sig(std::string(r) + " x(" + f + ")"));
    t.push_back(std::move(b));
  };
  poly("noise", {"f", "f,f", "p", "p,f"}, {"f", "c", "p", "v"}, false);
  poly("pnoise", {"f,f", "f,f,f,f", "p,p", "p,f,p,f"}, {"f", "c", "p", "v"}, false);
  poly("cellnoise", {"f", "f,f", "p", "p,f"}, {"f", "c", "p", "v"}, false);
  poly("random", {""}, {"f", "c", "p"}, true);
  // Colours and components.
  add("ctransform", {"c x(s,c)", "c x(s,s,c)"}, "").emit = [](Emitter& em, const Expr& e) {
    if (e.kids.size() == 2)
      return "slvk_from_rgb(" + em.colorSpaceId(*e.kids[0]) + ", " +
             em.argAs(e, 1, T(Base::Color)) + ")";
    return "slvk_from_rgb(" + em.colorSpaceId(*e.kids[1]) + ", " +
           em.colorToRgb(*e.kids[0], em.argAs(e, 2, T(Base::Color))) + ")";
  };
  auto setter = [&](const std::string& name, std::initializer_list<const char*> sigs) -> Builtin& {
    Builtin& b = add(name, sigs, "");
    b.outputs = 1u;
    return b;
  };
  setter("setxcomp", {"0 x(P,f)"}).emit = emitSetComponent;
  setter("setycomp", {"0 x(P,f)"}).emit = emitSetComponent;
  setter("setzcomp", {"0 x(P,f)"}).emit = emitSetComponent;
  setter("setcomp", {"0 x(c,f,f)", "0 x(P,f,f)", "0 x(m,f,f,f)"}).emit = [](Emitter& em,
                                                                            const Expr& e) {
    if (e.kids[0]->type.base == Base::Matrix)
      return "(" + em.expr(*e.kids[0]) + "[clamp(int(" + em.expr(*e.kids[1]) +
             "), 0, 3)][clamp(int(" + em.expr(*e.kids[2]) +
             "), 0, 3)] = " + em.argAs(e, 3, T(Base::Float)) + ")";
    return "(" + em.expr(*e.kids[0]) + "[clamp(int(" + em.expr(*e.kids[1]) +
           "), 0, 2)] = " + em.argAs(e, 2, T(Base::Float)) + ")";
  };
  {
    Builtin& b = add("fresnel", {"0 x(v,n,f,f,f)", "0 x(v,n,f,f,f,v,v)"}, "slvk_fresnel");
    b.outputs = (1u << 3) | (1u << 4) | (1u << 5) | (1u << 6);
    b.emit = [](Emitter& em, const Expr& e) {
      std::string s = "slvk_fresnel(" + em.argAs(e, 0, T(Base::Vector)) + ", " +
                      em.argAs(e, 1, T(Base::Normal)) + ", " + em.argAs(e, 2, T(Base::Float)) +
                      ", " + em.expr(*e.kids[3]) + ", " + em.expr(*e.kids[4]);
      if (e.kids.size() == 7)
        return s + ", " + em.expr(*e.kids[5]) + ", " + em.expr(*e.kids[6]) + ")";
      return s + ", slvk_fresnel_R, slvk_fresnel_T)";
    };
  }
  add("rotate", {"p x(p,f,p,p)", "m x(m,f,v)"}, "slvk_rotate");
  add("translate", {"m x(m,v)"}, "slvk_translate");
  add("scale", {"m x(m,p)"}, "slvk_scale");
  // Message passing and information: a float, 1 when the value was found; the value
  // goes to the output argument.
  for (const char* name : {"lightsource", "surface", "displacement", "atmosphere", "incident",
                           "opposite", "attribute", "option", "rendererinfo"}) {
    Builtin& b = add(name, {"f x(s,T)", "f x(s,s)", "f x(s,m)"}, "");
    b.outputs = 1u << 1;
    b.emit = emitMessage;
    std::string n = name;
    if (n == "option") b.sigs.push_back(sig("f x(s,a)"));  // "Format" float[3], ...
    if (n == "surface" || n == "attribute" || n == "option" || n == "rendererinfo")
      b.check = checkConstantName;
  }
  findIn(t, "lightsource").check = [](Checker& c, Expr& e) {
    c.shader().usesLightsource = true;
    if (!surfaceOrVolume(c))
      c.error(e, "lightsource() is available only in surface and volume shaders");
    checkConstantName(c, e);
  };
  add("shadername", {"s x()", "s x(s)"}, "").emit = [](Emitter& em, const Expr& e) {
    const CompiledShader& cs = em.shader();
    std::string name = cs.name;
    if (e.kids.size() == 1) {
      const std::string& cls = e.kids[0]->kind == ExprKind::String ? e.kids[0]->name : "";
      if (cls == "surface")
        name = cs.cls == ShaderClass::Surface ? cs.name
               : em.boundSurface()            ? em.boundSurface()->name
                                              : "";
      else if (cls != className(cs.cls))
        name = "";
    }
    return std::to_string(em.strings().intern(name)) + "u";
  };
  add("printf", {"0 x(s)"}, "", true);  // checked by the checker: any arguments
  add("match", {"f x(s,s)"}, "");
  // Maps: checked by checkMapCall, emitted by emitMapCall (emit_maps.cpp).
  for (const char* name : {"texture", "environment", "shadow", "bump", "textureinfo"}) {
    Builtin& b = add(name, {}, "", true);
    b.emit = emitMapCall;
    if (std::string(name) == "textureinfo") b.outputs = 1u << 2;
  }
  // Shading: ambient() sums the ambient lights bound to the surface.
  {
    Builtin& b = add("ambient", {"c x()"}, "", true);
    b.check = [](Checker& c, Expr& e) {
      c.shader().usesAmbient = true;
      if (!surfaceOrVolume(c))
        c.error(e, "ambient() is allowed only in surface and volume shaders");
    };
    b.emit = [](Emitter&, const Expr&) -> std::string { return "slvk_ambient()"; };
  }
  return t;
}

}  // namespace

const std::vector<Builtin>& allBuiltins() {
  static const std::vector<Builtin> table = makeTable();
  return table;
}

const Builtin* findBuiltin(const std::string& name) {
  for (const auto& b : allBuiltins())
    if (b.name == name) return &b;
  return nullptr;
}

std::string signatureText(const Builtin& b, const Signature& s) {
  auto word = [](const std::string& l) -> std::string {
    if (l == "f") return "float";
    if (l == "s") return "string";
    if (l == "c") return "color";
    if (l == "p") return "point";
    if (l == "v") return "vector";
    if (l == "n") return "normal";
    if (l == "m") return "matrix";
    if (l == "P") return "point|vector|normal";
    if (l == "a") return "float[]";
    return "float|color|point|vector|normal";
  };
  std::string out = word(s.ret) + " " + b.name + "(";
  for (size_t i = 0; i < s.params.size(); ++i) out += (i ? ", " : "") + word(s.params[i]);
  if (s.variadic) out += ", ...";
  return out + ")";
}

}  // namespace slc
