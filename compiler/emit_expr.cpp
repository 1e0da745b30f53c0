// Expressions: operators, conversions, casts, spaces and colour spaces.
#include "emitter.h"

namespace slc {

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "(1.0/0.0)" : "(-1.0/0.0)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string Emitter::cond(const Expr& e) {
  std::string s = expr(e);
  if (e.type.base == Base::Float) return "(" + s + " != 0.0)";
  return s;
}

std::string Emitter::convert(const std::string& s, const Type& from, const Type& to) {
  Base f = from.base, t = to.base;
  if (f == t || from.isArray()) return s;
  if (f == Base::Float && isTriple(t)) return "vec3(" + s + ")";
  if (f == Base::Float && t == Base::Matrix) return "mat4(" + s + ")";
  if (f == Base::Bool && t == Base::Float) return "float(" + s + ")";
  if (f == Base::Float && t == Base::Bool) return "(" + s + " != 0.0)";
  return s;
}

std::string Emitter::spaceMatrix(const Expr& space, bool toCurrent) {
  if (space.kind == ExprKind::String) {
    const std::string& n = space.name;
    if (n == "current" || n == "camera") return "";
    if (n == "world")
      return toCurrent ? "slvk_pm(SLVK_FRAME_WORLD_TO_CURRENT)"
                       : "slvk_pm(SLVK_FRAME_CURRENT_TO_WORLD)";
    if (n == "object")
      return toCurrent ? "slvk_opm(slvk_obase + SLVK_OBJECT_TO_CURRENT)"
                       : "slvk_opm(slvk_obase + SLVK_OBJECT_FROM_CURRENT)";
    if (n == "shader")
      return toCurrent ? "slvk_pm(" + ibase_ + " + SLVK_INSTANCE_TO_CURRENT)"
                       : "slvk_pm(" + ibase_ + " + SLVK_INSTANCE_FROM_CURRENT)";
    if (n == "screen")
      return toCurrent ? "slvk_pm(SLVK_FRAME_SCREEN_TO_CURRENT)"
                       : "slvk_pm(SLVK_FRAME_CURRENT_TO_SCREEN)";
    if (n == "raster")
      return toCurrent ? "slvk_pm(SLVK_FRAME_RASTER_TO_CURRENT)"
                       : "slvk_pm(SLVK_FRAME_CURRENT_TO_RASTER)";
    if (n == "NDC")
      return toCurrent ? "slvk_pm(SLVK_FRAME_NDC_TO_CURRENT)"
                       : "slvk_pm(SLVK_FRAME_CURRENT_TO_NDC)";
    return std::string(toCurrent ? "slvk_to_cur(" : "slvk_from_cur(") +
           std::to_string(st_.intern(n)) + "u, " + ibase_ + ")";
  }
  return std::string(toCurrent ? "slvk_to_cur(" : "slvk_from_cur(") + expr(space) + ", " + ibase_ +
         ")";
}

std::string Emitter::applyMatrix(const std::string& m, const std::string& v, Base kind) {
  if (m.empty()) return v;
  if (kind == Base::Point) return "slvk_xpt(" + m + ", " + v + ")";
  if (kind == Base::Normal) return "slvk_xnrm(" + m + ", " + v + ")";
  return "slvk_xvec(" + m + ", " + v + ")";
}

std::string Emitter::combine(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return "(" + a + " * " + b + ")";
}

std::string Emitter::cutValue(const Expr& e, int first) {
  std::string plane = std::to_string(splitPlane_ + first) + "u";
  bool one = cutFloats(e.type) == 1, isBool = e.type.base == Base::Bool;
  if (!splitRecord_) {
    std::string v = std::string(one ? "slvk_load1(" : "slvk_load3(") + plane + ")";
    return isBool ? "(" + v + " > 0.5)" : v;
  }
  inCut_ = true;
  std::string v = expr(e);
  inCut_ = false;
  std::string t = tmp("cut");
  line(glslType(e.type) + " " + t + " = " + v + ";");
  line(std::string(one ? "slvk_store1(" : "slvk_store3(") + plane + ", " +
       (isBool ? "(" + t + " ? 1.0 : 0.0)" : t) + ");");
  return t;
}

std::string Emitter::expr(const Expr& e) {
  if (split_ && !inCut_)
    if (auto it = split_->cuts.find(&e); it != split_->cuts.end()) return cutValue(e, it->second);
  switch (e.kind) {
    case ExprKind::Number:
      if (e.type.base == Base::Bool) return e.number != 0 ? "true" : "false";  // folded
      return num(e.number);
    case ExprKind::String:
      return std::to_string(st_.intern(e.name)) + "u";
    case ExprKind::Ident:
      return symName(e.sym);
    case ExprKind::Index: {
      int len = lengthOf(*e.kids[0]);
      return expr(*e.kids[0]) + "[clamp(int(" + expr(*e.kids[1]) + "), 0, " +
             std::to_string(len - 1) + ")]";
    }
    case ExprKind::Unary:
      if (e.name == "!") return "(!" + cond(*e.kids[0]) + ")";
      return "(-" + expr(*e.kids[0]) + ")";
    case ExprKind::Binary:
      return binary(e);
    case ExprKind::Ternary:
      if (e.masked)  // both sides everywhere: a side may hold a barrier
        return "slvk_sel(" + cond(*e.kids[0]) + ", " + conv(*e.kids[1], e.type) + ", " +
               conv(*e.kids[2], e.type) + ")";
      return "(" + cond(*e.kids[0]) + " ? " + conv(*e.kids[1], e.type) + " : " +
             conv(*e.kids[2], e.type) + ")";
    case ExprKind::Assign: {
      std::string lhs = expr(*e.kids[0]);
      const Type& lt = e.kids[0]->type;
      if (e.name == "=") return "(" + lhs + " = " + conv(*e.kids[1], lt) + ")";
      std::string op = e.name.substr(0, 1);
      std::string rhs = expr(*e.kids[1]);
      if (lt.base == Base::Matrix && op == "/")
        return "(" + lhs + " = " + lhs + " * inverse(" + convert(rhs, e.kids[1]->type, lt) + "))";
      return "(" + lhs + " " + e.name + " " + rhs + ")";
    }
    case ExprKind::Tuple: {
      std::string s = e.kids.size() == 16 ? "mat4(" : "vec3(";
      for (size_t i = 0; i < e.kids.size(); ++i) s += (i ? ", " : "") + expr(*e.kids[i]);
      return s + ")";
    }
    case ExprKind::Cast:
      return cast(e);
    case ExprKind::Call:
      return call(e);
    case ExprKind::ArrayInit:
      return "0.0";
  }
  return "0.0";
}

std::string Emitter::cast(const Expr& e) {
  const Expr& x = *e.kids[0];
  std::string v = conv(x, e.castType);
  if (x.type.base == Base::Bool && e.castType.base == Base::Float) return "float(" + expr(x) + ")";
  if (!e.hasSpace) return v;
  Base to = e.castType.base;
  if (to == Base::Color) return colorToRgb(*e.kids[1], v);
  if (to == Base::Matrix) {
    std::string m = spaceMatrix(*e.kids[1], false);
    // matrix "space" m: m interpreted in that space, returned relative to current.
    return m.empty() ? v : "(" + v + " * " + m + ")";
  }
  return applyMatrix(spaceMatrix(*e.kids[1], true), v, to);
}

std::string Emitter::colorSpaceId(const Expr& space) {
  if (space.kind == ExprKind::String) return std::to_string(st_.intern(space.name)) + "u";
  return expr(space);
}

std::string Emitter::colorToRgb(const Expr& space, const std::string& v) {
  if (space.kind == ExprKind::String && space.name == "rgb") return v;
  return "slvk_to_rgb(" + colorSpaceId(space) + ", " + v + ")";
}

std::string Emitter::binary(const Expr& e) {
  const Expr& a = *e.kids[0];
  const Expr& b = *e.kids[1];
  const std::string& op = e.name;
  if (op == "&&" || op == "||") {
    if (e.masked)
      return std::string(op == "&&" ? "slvk_and(" : "slvk_or(") + cond(a) + ", " + cond(b) + ")";
    return "(" + cond(a) + " " + op + " " + cond(b) + ")";
  }
  if (op == ".") return "dot(" + expr(a) + ", " + expr(b) + ")";
  if (op == "^") return "cross(" + expr(a) + ", " + expr(b) + ")";
  if (op == "==" || op == "!=") {
    Type t = a.type.base == Base::Float ? b.type : a.type;
    return "(" + conv(a, t) + " " + op + " " + conv(b, t) + ")";
  }
  if (a.type.base == Base::Matrix && b.type.base == Base::Matrix && op == "/")
    return "(" + expr(a) + " * inverse(" + expr(b) + "))";
  if (b.type.base == Base::Matrix && a.type.base == Base::Float && op == "/")
    return "(" + expr(a) + " * inverse(" + expr(b) + "))";
  if (a.type.base == Base::Matrix && b.type.base == Base::Matrix && op == "*")
    return "(" + expr(b) + " * " + expr(a) + ")";  // row-vector order of RSL
  if ((a.type.base == Base::Matrix) != (b.type.base == Base::Matrix))
    return "(" + expr(a) + " " + op + " " + expr(b) + ")";
  // Componentwise arithmetic; GLSL broadcasts a float against a vec3. A comparison
  // counts as 0 or 1 (an extension).
  auto operand = [&](const Expr& x) {
    return x.type.base == Base::Bool ? "float(" + cond(x) + ")" : expr(x);
  };
  return "(" + operand(a) + " " + op + " " + operand(b) + ")";
}

std::string Emitter::args(const Expr& e, size_t from) {
  std::string s;
  for (size_t i = from; i < e.kids.size(); ++i) s += (i > from ? ", " : "") + expr(*e.kids[i]);
  return s;
}

}  // namespace slc
