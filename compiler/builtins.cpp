#include "builtins.h"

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

std::vector<Builtin> makeTable() {
  std::vector<Builtin> t;
  auto add = [&](const std::string& name, std::initializer_list<const char*> sigs,
                 const std::string& glsl, bool varying = false, uint32_t reads = 0) {
    Builtin b{name, {}, glsl, varying, reads};
    for (const char* s : sigs) b.sigs.push_back(sig(s));
    t.push_back(std::move(b));
  };
  auto G = [](Global g) { return globalBit(g); };
  // Math.
  for (const char* f : {"sin", "cos", "tan", "asin", "acos", "exp", "sqrt", "inversesqrt", "floor",
                        "ceil", "sign", "radians", "degrees"})
    add(f, {"f x(f)"}, f);
  add("abs", {"f x(f)", "T x(T)"}, "abs");
  add("atan", {"f x(f)", "f x(f,f)"}, "atan");
  add("pow", {"f x(f,f)"}, "slvk_pow");
  add("log", {"f x(f)", "f x(f,f)"}, "slvk_log");
  add("mod", {"f x(f,f)"}, "mod");
  add("round", {"f x(f)"}, "slvk_round");
  add("step", {"f x(f,f)"}, "step");
  add("smoothstep", {"f x(f,f,f)"}, "slvk_smoothstep");
  add("min", {"T x(T,T...)"}, "min");
  add("max", {"T x(T,T...)"}, "max");
  add("clamp", {"T x(T,T,T)"}, "clamp");
  add("mix", {"T x(T,T,f)", "T x(T,T,T)"}, "mix");
  // Geometry.
  add("xcomp", {"f x(P)"}, "");
  add("ycomp", {"f x(P)"}, "");
  add("zcomp", {"f x(P)"}, "");
  add("comp", {"f x(c,f)", "f x(P,f)", "f x(m,f,f)"}, "");
  add("length", {"f x(P)"}, "length");
  add("normalize", {"P x(P)"}, "slvk_normalize");
  add("distance", {"f x(p,p)"}, "distance");
  add("faceforward", {"v x(P,P)", "v x(P,P,P)"}, "", false, G(Global::Ng));
  add("reflect", {"v x(P,P)"}, "reflect");
  add("refract", {"v x(P,P,f)"}, "refract");
  add("ptlined", {"f x(p,p,p)"}, "slvk_ptlined");
  add("transform", {"p x(s,p)", "p x(s,s,p)", "p x(m,p)", "p x(s,m,p)"}, "");
  add("vtransform", {"v x(s,v)", "v x(s,s,v)", "v x(m,v)", "v x(s,m,v)"}, "");
  add("ntransform", {"n x(s,n)", "n x(s,s,n)", "n x(m,n)", "n x(s,m,n)"}, "");
  add("depth", {"f x(p)"}, "");
  add("determinant", {"f x(m)"}, "determinant");
  // Derivatives over the grid.
  auto deriv = [&](const std::string& name, std::initializer_list<const char*> sigs) {
    add(name, sigs, "", true);
    t.back().neighbours = true;
  };
  deriv("Du", {"T x(T)"});
  deriv("Dv", {"T x(T)"});
  deriv("Deriv", {"T x(T,f)"});
  deriv("area", {"f x(p)"});
  deriv("calculatenormal", {"n x(p)"});
  deriv("filterstep", {"f x(f,f)", "f x(f,f,s,f)", "f x(f,f,f)", "f x(f,f,f,s,f)"});
  // The noise family, one signature per argument form and result type.
  auto poly = [&](const std::string& name, std::initializer_list<const char*> forms,
                  std::initializer_list<const char*> rets, bool varying) {
    Builtin b{name, {}, "", varying, 0};
    b.polyReturn = true;
    for (const char* r : rets)
      for (const char* f : forms) b.sigs.push_back(sig(std::string(r) + " x(" + f + ")"));
    t.push_back(std::move(b));
  };
  poly("noise", {"f", "f,f", "p", "p,f"}, {"f", "c", "p", "v"}, false);
  poly("pnoise", {"f,f", "f,f,f,f", "p,p", "p,f,p,f"}, {"f", "c", "p", "v"}, false);
  poly("cellnoise", {"f", "f,f", "p", "p,f"}, {"f", "c", "p", "v"}, false);
  poly("random", {""}, {"f", "c", "p"}, true);
  // Colours and components.
  add("ctransform", {"c x(s,c)", "c x(s,s,c)"}, "");
  auto setter = [&](const std::string& name, std::initializer_list<const char*> sigs) {
    add(name, sigs, "");
    t.back().outputs = 1u;
  };
  setter("setxcomp", {"0 x(P,f)"});
  setter("setycomp", {"0 x(P,f)"});
  setter("setzcomp", {"0 x(P,f)"});
  setter("setcomp", {"0 x(c,f,f)", "0 x(P,f,f)", "0 x(m,f,f,f)"});
  add("fresnel", {"0 x(v,n,f,f,f)", "0 x(v,n,f,f,f,v,v)"}, "slvk_fresnel");
  t.back().outputs = (1u << 3) | (1u << 4) | (1u << 5) | (1u << 6);
  add("rotate", {"p x(p,f,p,p)", "m x(m,f,v)"}, "slvk_rotate");
  add("translate", {"m x(m,v)"}, "slvk_translate");
  add("scale", {"m x(m,p)"}, "slvk_scale");
  // Message passing and information: a float, 1 when the value was found; the value
  // goes to the output argument.
  for (const char* name : {"lightsource", "surface", "displacement", "atmosphere", "incident",
                           "opposite", "attribute", "option", "rendererinfo"}) {
    add(name, {"f x(s,T)", "f x(s,s)", "f x(s,m)"}, "");
    t.back().outputs = 1u << 1;
  }
  add("shadername", {"s x()", "s x(s)"}, "");
  add("printf", {"0 x(s)"}, "", true);  // checked by the checker: any arguments
  add("match", {"f x(s,s)"}, "");
  // Shading: ambient() sums the ambient lights bound to the surface.
  add("ambient", {"c x()"}, "", true);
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
    return "float|color|point|vector|normal";
  };
  std::string out = word(s.ret) + " " + b.name + "(";
  for (size_t i = 0; i < s.params.size(); ++i) out += (i ? ", " : "") + word(s.params[i]);
  if (s.variadic) out += ", ...";
  return out + ")";
}

}  // namespace slc
