// RSL text of an expression, for shader info and sltell (defaults that are expressions).
#include <cstdio>

#include "ast.h"

namespace slc {

std::string exprText(const Expr& e) {
  auto list = [&](size_t from = 0) {
    std::string s;
    for (size_t i = from; i < e.kids.size(); ++i)
      s += (i > from ? ", " : "") + exprText(*e.kids[i]);
    return s;
  };
  switch (e.kind) {
    case ExprKind::Number: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", e.number);
      return buf;
    }
    case ExprKind::String:
      return "\"" + e.name + "\"";
    case ExprKind::Ident:
      return e.name;
    case ExprKind::Index:
      return exprText(*e.kids[0]) + "[" + exprText(*e.kids[1]) + "]";
    case ExprKind::Call:
      return e.name + "(" + list() + ")";
    case ExprKind::Unary:
      return e.name + exprText(*e.kids[0]);
    case ExprKind::Binary:
      return "(" + exprText(*e.kids[0]) + " " + e.name + " " + exprText(*e.kids[1]) + ")";
    case ExprKind::Ternary:
      return "(" + exprText(*e.kids[0]) + " ? " + exprText(*e.kids[1]) + " : " +
             exprText(*e.kids[2]) + ")";
    case ExprKind::Assign:
      return exprText(*e.kids[0]) + " " + e.name + " " + exprText(*e.kids[1]);
    case ExprKind::Tuple:
      return "(" + list() + ")";
    case ExprKind::Cast:
      return typeName(e.castType) + (e.hasSpace ? " " + exprText(*e.kids[1]) : "") + " " +
             exprText(*e.kids[0]);
    case ExprKind::ArrayInit:
      return "{" + list() + "}";
  }
  return "";
}

}  // namespace slc
