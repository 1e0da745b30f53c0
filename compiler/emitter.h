#pragma once
// The GLSL emitter's state, shared by its stage files: emit_program.cpp (declarations,
// parameter loads, functions), emit_stmt.cpp (plain statements), emit_masked.cpp
// (predicated code and returns), emit_illuminance.cpp (illuminance, illuminate, solar),
// emit_expr.cpp (expressions, casts, spaces), emit_call.cpp (calls and builtins);
// glsl_emit.cpp assembles kernels from them. Private to the compiler: glsl_emit.h is
// its interface.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "builtins.h"
#include "compiler.h"
#include "globals.h"
#include "glsl_emit.h"
#include "prelude_sources.h"
#include "sema.h"
#include "slvk_abi.h"
#include "split.h"

namespace slc {

// A GLSL float literal.
std::string num(double v);

// Emits the GLSL of one program (the shader and its functions) with a name prefix,
// so that a surface and the lights compiled into its kernel do not collide.
class Emitter {
 public:
  Emitter(const CompiledShader& cs, std::string prefix, std::string ibase, StringTable& st,
          const std::vector<const CompiledShader*>* lights, std::vector<int> lightTypes)
      : cs_(cs),
        pre_(std::move(prefix)),
        ibase_(std::move(ibase)),
        st_(st),
        lights_(lights),
        lightTypes_(std::move(lightTypes)) {}

  std::string globalName(int g) const { return pre_ + globalInfo(Global(g)).name; }
  std::string symName(const Symbol* s) const {
    if (s->kind == SymKind::Global) return globalName(s->global);
    if (s->kind == SymKind::Constant) return s->glsl;
    return pre_ + s->glsl;
  }

  // Module-scope declarations of globals and parameters.
  std::string declarations() const;
  static std::string decl(const Type& t, const std::string& name);

  // Is the default of parameter i the same for every point and primitive (it reads no
  // global variable, no "object" space and no parameter that is not)? Such defaults
  // are evaluated once per instance by the initialisation kernel.
  bool defaultPerInstance(size_t i) const { return cs_.params[i].perInstanceDefault; }

  const HoistedDecl* hoistedOf(const VarDecl& v) const;
  std::string loadWord(const Type& t, const std::string& w) const;

  // The init kernel computes the hoisted declarations after the parameters.
  std::string hoistedInit(const std::string& base);

  std::string loadValue(const ParamInfo& p, const std::string& base, int k) const;

  // Parameter `i` from the record at `base`: in a shading kernel a per-instance
  // default is already in the record; other defaults are evaluated here when the
  // parameter was not given. The initialisation kernel (init = true) evaluates the
  // per-instance defaults and writes them into the record.
  std::string loadParams(const std::string& base, bool init = false,
                         const KernelVariant* variant = nullptr);

  std::string paramSymbol(size_t i) const { return symName(cs_.paramSources[i].sym); }

  // Does every illuminance of the shader (and its functions) gather at P itself?
  bool illuminanceAllAtP() const;

  static int planeOf(const KernelVariant& v, const ParamInfo& p);

  // GLSL functions for every user/library function the shader uses (callees first).
  // GLSL functions for the user/library functions the shader uses, with prototypes
  // first so that definition order does not matter. A function with unsized array
  // parameters gets one copy per combination of lengths it is called with; call it
  // after the code that calls functions has been emitted.
  std::string functions();

  // The GLSL declaration of a parameter or local, sizing unsized arrays from the copy
  // being emitted.
  std::string declOf(const Type& t, const Symbol* sym) const;
  int lengthOf(const Expr& array) const;
  std::string variantName(const Function* f, const std::vector<int>& lens) const;

  std::string shaderBody(const std::string& name);

  std::vector<std::string> warnings;

  // What the builtin table's emit rows use (builtins.cpp): the expressions, the
  // program emitted and the names it writes.
  const CompiledShader& shader() const { return cs_; }
  const std::string& prefix() const { return pre_; }
  StringTable& strings() { return st_; }
  const CompiledShader* boundSurface() const { return surface_; }
  // Argument i of a call converted to t; every argument with the call's type standing
  // for the signature's generic letters (T, P), floats for f.
  std::string argAs(const Expr& call, size_t i, const Type& t) { return conv(*call.kids[i], t); }
  std::vector<std::string> genericArgs(const Expr& call, const Type& t);

 private:
  void line(const std::string& s);
  std::string tmp(const char* what) { return pre_ + "t" + std::to_string(counter_++) + "_" + what; }

  static std::string zero(const Type& t);

 public:
  // ---- statements
  void stmt(const Stmt& s);
  // ---- predicated returns: a body with a return inside predicated code runs as a
  // whole under a mask of the points that have not returned yet; a return records the
  // value for its points and clears them from every mask that is open.
  static bool returnInMasked(const Stmt& s, bool inside);
  struct ReturnMode {
    std::string live, result;
  };
  std::vector<ReturnMode> returns_;
  std::vector<std::string> openMasks_;  // mask variables of the enclosing predicated code

  void predicatedReturns(const Stmt& body, const Type& ret);

  void maskedReturn(const Stmt& s);

  // ---- predicated code (varying control flow around derivatives)
  // mask_ names the bool of the points a statement acts for; inside predicated loops
  // each loop has the points still looping (run) and those active in this iteration
  // (iter, cleared by continue and break).
  struct MaskedLoop {
    std::string run, iter;
    bool lightLoop;  // an illuminance body: break/continue are the light loop's
  };
  std::vector<MaskedLoop> mloops_;
  std::string mask_;

  std::string activeMask() const;
  static bool hasLoopExit(const Stmt& s);
  static std::string select(const std::string& m, const std::string& a, const std::string& b);

  // An assignment, a call with outputs, or any other expression statement, for the
  // active points only. Values are computed everywhere (barriers inside stay uniform).
  void maskedExprStmt(const Expr& e);

  void maskedStmt(const Stmt& s);

  // Loops and illuminance bodies, innermost last, for break n / continue n: a
  // multi-level exit sets the target's flag and leaves each loop on the way out.
  struct LoopFrame {
    std::string brk, cont;
    bool illuminance;
    std::vector<std::pair<size_t, bool>> pending;  // (frame index, is break) set inside
  };
  std::vector<LoopFrame> loops_;

  void loopExit(bool isBreak, int level);

  // After a loop: act on the flags that its body set for enclosing loops.
  void endLoop();
  void afterLoop(const LoopFrame& f);

  void branch(const Stmt& s);
  void loopGuard(const std::string& counter);

  // illuminance: the body runs once per non-ambient light, unrolled in light order.
  // The arguments of an illuminance: ([category,] position [, axis, angle]).
  static size_t illuminancePosition(const Stmt& s);
  static bool isGlobalP(const Expr& e);

  // What both forms of illuminance start with: a block holding the position and the
  // cone, and the category test of each light.
  struct IlluminanceHead {
    std::string pos, axis, cosA;
    bool cone = false;
    std::string categoryMask;  // empty: every light
    bool exclude = false;      // "-name": the lights not in the category
  };
  IlluminanceHead illuminanceHead(const Stmt& s);
  // Light j's category test, or "" when the illuminance takes every light.
  std::string categoryTest(const IlluminanceHead& h, int j) const;

  void illuminance(const Stmt& s);

  // An illuminance whose body takes derivatives: every point runs the body for every
  // light, its writes predicated on the point being lit (light, category and cone),
  // so the body's barriers stay in uniform control flow. The lights are the
  // iterations of a predicated loop: break and continue clear the point's flags.
  void maskedIlluminance(const Stmt& s);

  // illuminate/solar in a light: set L and mark the point lit inside the cone.
  void lightStatement(const Stmt& s);

  // ---- expressions
  std::string cond(const Expr& e);
  std::string conv(const Expr& e, const Type& to) { return convert(expr(e), e.type, to); }
  static std::string convert(const std::string& s, const Type& from, const Type& to);

  // A space name as a matrix expression to or from "current".
  std::string spaceMatrix(const Expr& space, bool toCurrent);
  static std::string applyMatrix(const std::string& m, const std::string& v, Base kind);
  static std::string combine(const std::string& a, const std::string& b);

  std::string expr(const Expr& e);

  std::string cast(const Expr& e);

  // printf: a record per printing point, in a buffer the host prints from after the
  // batch, in point order. Lanes that only repeat the grid's last point stay silent.
  std::string printfCall(const Expr& e);

  // A helper per (value type, count) evaluates the spline in any basis.
  std::string spline(const Expr& e);

  // lightsource("name", out v) inside an illuminance body reads the current light's
  // parameter (given, default or output); surface("name", out v) in a light reads the
  // surface's. Found: the value goes to v and the call is 1; else 0 and v is untouched.
  // The other shader types and the attribute/option tables are not bound yet: 0.
  std::string messagePassing(const Expr& e);

  // The id of a colour space (fixed ids, see string_table.h) as GLSL.
  std::string colorSpaceId(const Expr& space);
  std::string colorToRgb(const Expr& space, const std::string& v);

  std::string binary(const Expr& e);

  std::string args(const Expr& e, size_t from = 0);

 public:
  std::string call(const Expr& e);

 private:
  const CompiledShader& cs_;
  std::string pre_;
  std::string ibase_;
  StringTable& st_;
  const std::vector<const CompiledShader*>* lights_;
  std::vector<int> lightTypes_;
  std::string* out_ = nullptr;
  int indent_ = 0;
  int counter_ = 0;
  const Function* fn_ = nullptr;

 public:
  // Copies of functions with unsized array parameters: lengths per parameter symbol
  // while one is emitted, and the copies calls asked for.
  std::map<const Symbol*, int> arrayLens_;
  std::vector<std::pair<Function*, std::vector<int>>> requests_;
  std::set<std::string> requested_;

  // The light whose unrolled illuminance body is being emitted (-1: none), and for a
  // light shader the surface it is compiled with (for surface()).
  int currentLight_ = -1;
  const CompiledShader* surface_ = nullptr;
  std::vector<PrintSite>* prints_ = nullptr;  // the kernel's printf sites
  // Helper functions generated on demand (name -> GLSL), shared by a kernel's emitters.
  std::map<std::string, std::string>* helpers_ = nullptr;

 private:
 public:
  // Lights seen from P are evaluated once per kernel when P is never written: every
  // illuminance(P, ...) (diffuse, specular, ...) then reuses them.
  bool cacheLightsAtP_ = false;
  // The split by an edited parameter (split.h): its cuts are stored from varying plane
  // splitPlane_ on (record) or loaded from there (replay).
  const ShaderSplit* split_ = nullptr;
  bool splitRecord_ = false;
  int splitPlane_ = 0;

 private:
  // A cut's value: computed and stored, or loaded.
  std::string cutValue(const Expr& e, int first);
  bool inCut_ = false;
};

}  // namespace slc
