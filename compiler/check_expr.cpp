// Expressions: types and promotions, operators, casts, assignments, globals used.
#include <algorithm>
#include <cstdio>

#include "checker.h"

namespace slc {

namespace {
// A literal index, written n or -n: its value.
bool literalNumber(const Expr& e, double& value) {
  if (e.kind == ExprKind::Number) return value = e.number, true;
  if (e.kind == ExprKind::Unary && e.name == "-" && e.kids[0]->kind == ExprKind::Number)
    return value = -e.kids[0]->number, true;
  return false;
}
std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

void Checker::markGlobal(const Symbol* s, bool write, SourceLoc loc) {
  if (!s || s->kind != SymKind::Global) return;
  Global g = static_cast<Global>(s->global);
  bool inShader = currentFunction_ && currentFunction_->shaderClass != ShaderClass::None;
  if (write) {
    if (!classWrites(cls_, g))
      d_.error(loc, std::string("a ") + className(cls_) + " shader cannot write '" + s->name + "'");
    cs_.globalsWritten |= globalBit(g);
  } else {
    if (cls_ == ShaderClass::Imager && (g == Global::s || g == Global::t)) {
      // Not an imager variable in RI spec 3.2, but older renderers offered it and
      // imagers use it: the pixel's position in NDC.
      if (!imagerStWarned_)
        d_.warning(loc, std::string("'") + s->name +
                            "' is not an imager variable in RI spec 3.2; slvk gives the "
                            "pixel's NDC coordinate");
      imagerStWarned_ = true;
    } else if (cls_ == ShaderClass::Light && g == Global::I) {
      // BMRT and PRMan lights read I: the view's direction to the lit point.
      extension(loc, "'I' in a light shader");
    } else if (cls_ == ShaderClass::Light && g == Global::Ns) {
      // PRMan and BMRT lights read Ns: the normal of the surface being lit.
      extension(loc, "'Ns' in a light shader");
    } else if (!classReads(cls_, g)) {
      d_.error(loc, std::string("'") + s->name + "' is not available in " + className(cls_) +
                        " shaders");
    }
    cs_.globalsRead |= globalBit(g);
    if (currentFunction_ && s->varying) currentFunction_->readsVarying = true;
  }
  // L and Cl exist only inside the light statements; check that in the shader body.
  if (inShader && (g == Global::L || g == Global::Cl || g == Global::Ol)) {
    if (cls_ == ShaderClass::Surface && illumDepth_ == 0)
      d_.error(loc, "'" + s->name + "' can be used only inside an illuminance statement");
    if (cls_ == ShaderClass::Light && g == Global::L && lightDepth_ == 0)
      d_.error(loc, "'L' can be used only inside illuminate or solar");
  }
}

void Checker::error(Expr& e, const std::string& msg) {
  d_.error(e.loc, msg);
  e.type = T(Base::Error);
}

void Checker::checkExpr(Expr& e) {
  switch (e.kind) {
    case ExprKind::Number:
      e.type = T(Base::Float);
      e.varying = false;
      break;
    case ExprKind::String:
      e.type = T(Base::String);
      e.varying = false;
      st_.intern(e.name);
      if (std::find(cs_.strings.begin(), cs_.strings.end(), e.name) == cs_.strings.end())
        cs_.strings.push_back(e.name);
      break;
    case ExprKind::Ident: {
      Symbol* s = lookup(e.name);
      if (!s) {
        error(e, "unknown identifier '" + e.name + "'" + suggest(e.name));
        return;
      }
      e.sym = s;
      e.type = s->type;
      e.varying = s->varying;
      markGlobal(s, false, e.loc);
      break;
    }
    case ExprKind::Index: {
      checkExpr(*e.kids[0]);
      checkExpr(*e.kids[1]);
      const Type& bt = e.kids[0]->type;
      if (bt.base == Base::Error) {
        e.type = bt;
        return;
      }
      if (bt.base == Base::String && channelAllowed_) {
        // texture("map"[1], ...): the channel to start from.
        e.type = bt;
        e.varying = e.kids[0]->varying;
        return;
      }
      if (!bt.isArray() && (isPointLike(bt.base) || bt.base == Base::Color)) {
        // p[1], Cs[0]: a component, as comp() gives it.
        extension(e.loc, "indexing a " + typeName(bt) + " with []");
        if (e.kids[1]->type.base != Base::Float)
          error(*e.kids[1], "a component index must be a float");
        e.type = T(Base::Float);
        e.varying = e.kids[0]->varying || e.kids[1]->varying;
        break;
      }
      if (!bt.isArray()) {
        error(e, "'[]' needs an array, not " + typeName(bt));
        return;
      }
      if (e.kids[1]->type.base != Base::Float) error(*e.kids[1], "an array index must be a float");
      if (double k; bt.arrayLen > 0 && literalNumber(*e.kids[1], k) && (k < 0 || k >= bt.arrayLen))
        error(*e.kids[1], "index " + formatNumber(k) + " is out of range for " + typeName(bt) +
                              " (0 to " + std::to_string(bt.arrayLen - 1) + ")");
      e.type = bt.element();
      e.varying = e.kids[0]->varying || e.kids[1]->varying;
      break;
    }
    case ExprKind::Call:
      checkCall(e);
      break;
    case ExprKind::Unary: {
      checkExpr(*e.kids[0]);
      const Type& t = e.kids[0]->type;
      e.varying = e.kids[0]->varying;
      if (t.base == Base::Error) {
        e.type = t;
      } else if (e.name == "!") {
        if (t.base != Base::Bool && t.base != Base::Float)
          error(e, "'!' needs a relation, not " + typeName(t));
        else
          e.type = T(Base::Bool);
      } else if (!isNumeric(t.base) && t.base != Base::Matrix) {
        error(e, "cannot negate a " + typeName(t));
      } else {
        e.type = t;
      }
      break;
    }
    case ExprKind::Binary:
      checkBinary(e);
      break;
    case ExprKind::Ternary: {
      bool vary = conditionVarying(*e.kids[0]);
      {
        Flow flow(*this, vary, mayVary(*e.kids[0]), nullptr, &e);
        checkExpr(*e.kids[1]);
        checkExpr(*e.kids[2]);
      }
      e.varying = e.kids[0]->varying || e.kids[1]->varying || e.kids[2]->varying;
      Type a = e.kids[1]->type, b = e.kids[2]->type;
      if (convertible(b, a) && a.base != Base::Float)
        e.type = a;
      else if (convertible(a, b))
        e.type = b;
      else
        error(e,
              "the branches of '?:' have different types: " + typeName(a) + " and " + typeName(b));
      if (e.type.base == Base::Triple) e.type = T(Base::Point);
      break;
    }
    case ExprKind::Assign:
      checkAssign(e);
      break;
    case ExprKind::Tuple: {
      bool vary = false;
      for (auto& k : e.kids) {
        checkExpr(*k);
        vary |= k->varying;
        if (k->type.base != Base::Float && k->type.base != Base::Error)
          error(*k, "tuple components must be floats, not " + typeName(k->type));
      }
      e.varying = vary;
      e.type = T(e.kids.size() == 16 ? Base::Matrix : Base::Triple);
      break;
    }
    case ExprKind::Cast:
      checkCast(e);
      break;
    case ExprKind::ArrayInit:
      error(e, "a {...} initialiser can only initialise an array");
      break;
  }
}

void Checker::checkCast(Expr& e) {
  Expr& x = *e.kids[0];
  x.hint = e.castType;
  checkExpr(x);
  if (e.hasSpace) checkExpr(*e.kids[1]);
  e.varying = x.varying;
  Base to = e.castType.base;
  Base from = x.type.base;
  e.type = e.castType;
  if (from == Base::Error) return;
  if (e.hasSpace) {
    const std::string& space = e.kids[1]->name;
    static const char* spaces[] = {"rgb", "hsv", "hsl", "xyz", "XYZ", "xyY", "YIQ"};
    if (to == Base::Color && e.kids[1]->kind == ExprKind::String &&
        std::find(std::begin(spaces), std::end(spaces), space) == std::end(spaces))
      d_.error(e.kids[1]->loc,
               "unknown colour space '" + space + "' (known: rgb hsv hsl xyz xyY YIQ)");
    if (to == Base::Float || to == Base::String)
      error(e, "a " + typeName(e.castType) + " cast cannot name a space");
    if (to == Base::Matrix && from != Base::Float && from != Base::Matrix)
      error(e, "a matrix with a space needs a float or 16 floats");
  }
  if (from == to) return;
  if (to == Base::Float && from == Base::Bool) return;
  if (to == Base::String || from == Base::String || to == Base::Float) {
    error(e, "cannot cast " + typeName(x.type) + " to " + typeName(e.castType));
    return;
  }
  if (!convertible(x.type, e.castType) && !(isTriple(from) && isTriple(to)))
    error(e, "cannot cast " + typeName(x.type) + " to " + typeName(e.castType));
}

Type Checker::arithmetic(Expr& e, const Type& a, const Type& b) {
  const std::string& op = e.name;
  if (a.isArray() || b.isArray()) {
    error(e, "operator '" + op + "' does not apply to arrays");
    return T(Base::Error);
  }
  Base x = a.base, y = b.base;
  if ((x == Base::Bool && (isNumeric(y) || y == Base::Bool)) || (y == Base::Bool && isNumeric(x))) {
    // (s > 0.5) + 1: a comparison counts as 0 or 1.
    extension(e.loc, "a comparison in arithmetic");
    if (x == Base::Bool) x = Base::Float;
    if (y == Base::Bool) y = Base::Float;
    if (x == Base::Float && y == Base::Float) return T(Base::Float);
    return x == Base::Float ? b : a;
  }
  if (x == Base::Matrix || y == Base::Matrix) {
    if (x == Base::Matrix && y == Base::Matrix && (op == "*" || op == "/")) return a;
    if ((x == Base::Float || y == Base::Float) && op != "-" && op != "+") return T(Base::Matrix);
    error(e, "operator '" + op + "' cannot combine " + typeName(a) + " and " + typeName(b));
    return T(Base::Error);
  }
  if (!isNumeric(x) || !isNumeric(y)) {
    error(e, "operator '" + op + "' cannot combine " + typeName(a) + " and " + typeName(b));
    return T(Base::Error);
  }
  if (x == Base::Float) return b;
  if (y == Base::Float) return a;
  if (x == Base::Triple) return b;
  if (y == Base::Triple) return a;
  if ((x == Base::Color) != (y == Base::Color)) {
    error(e, "operator '" + op + "' cannot combine " + typeName(a) + " and " + typeName(b));
    return T(Base::Error);
  }
  if (x == y) return (x == Base::Point && op == "-") ? T(Base::Vector) : a;
  if (x == Base::Point || y == Base::Point) return T(Base::Point);
  return T(Base::Vector);
}

void Checker::checkBinary(Expr& e) {
  checkExpr(*e.kids[0]);
  // The right side of && and || runs only where the left side allows.
  bool logical = e.name == "&&" || e.name == "||";
  {
    Flow flow(*this, logical && e.kids[0]->varying, logical && mayVary(*e.kids[0]), nullptr, &e);
    checkExpr(*e.kids[1]);
  }
  const Type a = e.kids[0]->type, b = e.kids[1]->type;
  e.varying = e.kids[0]->varying || e.kids[1]->varying;
  if (a.base == Base::Error || b.base == Base::Error) {
    e.type = T(Base::Error);
    return;
  }
  const std::string& op = e.name;
  if (op == "&&" || op == "||") {
    for (auto* k : {e.kids[0].get(), e.kids[1].get()})
      if (k->type.base != Base::Bool && k->type.base != Base::Float)
        error(*k, "'" + op + "' needs relations, not " + typeName(k->type));
    e.type = T(Base::Bool);
    return;
  }
  if (op == "==" || op == "!=") {
    bool ok = convertible(a, b) || convertible(b, a) || (isTriple(a.base) && isTriple(b.base));
    if (!ok || a.isArray())
      error(e, "cannot compare " + typeName(a) + " and " + typeName(b));
    else
      e.type = T(Base::Bool);
    return;
  }
  if (op == "<" || op == ">" || op == "<=" || op == ">=") {
    if (a.base != Base::Float || b.base != Base::Float)
      error(e, "operator '" + op + "' compares floats, not " + typeName(a) + " and " + typeName(b));
    else
      e.type = T(Base::Bool);
    return;
  }
  if (op == ".") {
    if (!isTriple(a.base) || !isTriple(b.base) || a.isArray() || b.isArray())
      error(e, "'.' (dot product) needs two points, vectors, normals or colours, not " +
                   typeName(a) + " and " + typeName(b));
    else
      e.type = T(Base::Float);
    return;
  }
  if (op == "^") {
    if (!isTriple(a.base) || !isTriple(b.base) || a.base == Base::Color || b.base == Base::Color ||
        a.isArray() || b.isArray())
      error(e, "'^' (cross product) needs two points, vectors or normals, not " + typeName(a) +
                   " and " + typeName(b));
    else
      e.type = T(Base::Vector);
    return;
  }
  e.type = arithmetic(e, a, b);
}

void Checker::checkLvalue(Expr& lhs, Expr& rhs, SourceLoc loc) {
  Expr* base = &lhs;
  while (base->kind == ExprKind::Index) base = base->kids[0].get();
  Symbol* s = base->sym;
  if (!s) return;
  ++s->writes;
  if (s->kind == SymKind::Constant) d_.error(loc, "cannot assign to the constant " + s->name);
  if (s->kind == SymKind::Global) markGlobal(s, true, loc);
  if (!s->varying && !s->maybeVarying) {
    // random() takes the storage of what it is assigned to: a uniform variable gets
    // one value per grid.
    if (rhs.varying && &rhs != &lhs && canBeUniform(rhs)) makeUniform(rhs);
    bool needsVarying =
        rhs.varying || varyingDepth_ > 0 || (lhs.kind == ExprKind::Index && lhs.kids[1]->varying);
    if (needsVarying && s->kind == SymKind::Local) {
      // A uniform local: the next compile declares it varying (with a warning).
      std::tuple<int, int, int> key{s->loc.file, s->loc.line, s->loc.col};
      if (std::find(cs_.demoteRequests.begin(), cs_.demoteRequests.end(), key) ==
          cs_.demoteRequests.end())
        cs_.demoteRequests.push_back(key);
      return;
    }
    if (rhs.varying)
      d_.error(loc, "cannot assign a varying value to uniform variable '" + s->name + "'");
    else if (varyingDepth_ > 0)
      d_.error(loc,
               "cannot assign to uniform variable '" + s->name + "' under a varying condition");
    else if (lhs.kind == ExprKind::Index && lhs.kids[1]->varying)
      d_.error(loc, "cannot index uniform array '" + s->name + "' with a varying index");
  }
}

void Checker::checkAssign(Expr& e) {
  Expr& lhs = *e.kids[0];
  Expr& rhs = *e.kids[1];
  // A plain "x = ..." does not read x.
  uint32_t readBefore = cs_.globalsRead;
  checkExpr(lhs);
  if (e.name == "=" && lhs.kind == ExprKind::Ident) cs_.globalsRead = readBefore;
  rhs.hint = lhs.type.element();
  checkExpr(rhs);
  e.type = lhs.type;
  e.varying = lhs.varying || rhs.varying;
  if (lhs.type.base == Base::Error || rhs.type.base == Base::Error) return;
  if (e.name == "=") {
    expectConvertible(rhs, lhs.type, "assignment to '" + lhsName(lhs) + "'");
  } else {
    Expr tmp;
    tmp.kind = ExprKind::Binary;
    tmp.loc = e.loc;
    tmp.name = e.name.substr(0, 1);
    Type r = arithmetic(tmp, lhs.type, rhs.type);
    if (tmp.type.base == Base::Error && r.base == Base::Error) {
      d_.error(e.loc, "operator '" + e.name + "' cannot combine " + typeName(lhs.type) + " and " +
                          typeName(rhs.type));
    } else if (!convertible(r, lhs.type)) {
      d_.error(e.loc, "type mismatch: '" + e.name + "' gives " + typeName(r) +
                          " which cannot be stored in " + typeName(lhs.type));
    }
  }
  checkLvalue(lhs, rhs, e.loc);
}

std::string Checker::lhsName(const Expr& e) {
  const Expr* b = &e;
  while (b->kind == ExprKind::Index) b = b->kids[0].get();
  return b->name;
}

}  // namespace slc
