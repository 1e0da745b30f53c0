#pragma once
// The typed syntax tree of RSL: expressions, statements, functions and shaders.
#include <memory>
#include <string>
#include <vector>

#include "shader_interface.h"
#include "source.h"
#include "types.h"

namespace slc {

struct Symbol;
struct Builtin;
struct Function;

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

enum class ExprKind {
  Number,
  String,
  Ident,
  Index,     // kids[0][kids[1]]
  Call,      // name(kids...)
  Unary,     // op kids[0]
  Binary,    // kids[0] op kids[1]
  Ternary,   // kids[0] ? kids[1] : kids[2]
  Assign,    // kids[0] op kids[1]; op is = += -= *= /=
  Tuple,     // (a, b, c) or 16 values
  Cast,      // castType [space] kids[0]; space is kids[1] when present
  ArrayInit  // {a, b, c}
};

struct Expr {
  ExprKind kind;
  SourceLoc loc;
  std::string name;  // identifier, call name, operator, string value
  double number = 0;
  std::vector<ExprPtr> kids;
  int height = 1;  // levels of the tree from here down (the parser bounds it)
  Type castType;
  bool hasSpace = false;
  // Filled by the checker.
  Type type;
  bool varying = false;
  Symbol* sym = nullptr;
  const Builtin* builtin = nullptr;
  Function* func = nullptr;
  int overload = -1;  // which signature of a builtin matched
  // ?: && || whose branches take derivatives under a varying condition: both sides are
  // evaluated and the result selected, so every point reaches the barriers.
  bool masked = false;
  Type hint;                   // the type the context wants (casts, assignments): picks the
                               // result type of noise(), random(), ...
  bool uniformRandom = false;  // random() for a uniform variable: one value per grid
  // A map lookup where neighbours cannot be read (light statements): its footprint is
  // blur and width alone.
  bool mapSharp = false;
};

struct Stmt;
using StmtPtr = std::unique_ptr<Stmt>;

enum class Storage { Default, Uniform, Varying };

struct VarDecl {
  std::string name;
  SourceLoc loc;
  Type type;
  Storage storage = Storage::Default;
  bool output = false;
  bool isExtern = false;
  ExprPtr init;
  Symbol* sym = nullptr;
};

enum class StmtKind {
  Block,
  Expr,
  Decl,
  If,
  While,
  For,
  Break,
  Continue,
  Return,
  Illuminance,
  Illuminate,
  Solar,
  FuncDef,
  Empty
};

struct Stmt {
  StmtKind kind;
  SourceLoc loc;
  std::vector<StmtPtr> body;   // block statements; [0] then, [1] else; loop body
  std::vector<ExprPtr> exprs;  // conditions, for-parts, light statement arguments
  std::vector<VarDecl> decls;  // declarations
  int level = 1;               // break n / continue n
  // A varying if or loop that contains derivatives: compiled as predicated code, so
  // that barriers stay in uniform control flow.
  bool masked = false;
  std::shared_ptr<Function> func;  // nested function definitions
};

struct Function {
  std::string name;
  SourceLoc loc;
  Type ret;
  ShaderClass shaderClass = ShaderClass::None;  // None: a function, else a shader
  std::vector<VarDecl> params;
  StmtPtr body;
  bool fromBuiltinLibrary = false;
  // Filled by the checker.
  bool checked = false;
  bool checking = false;  // its body is being checked: a call to it now is recursion
  bool usesIlluminance = false;
  bool usesLightStatement = false;
  bool readsVarying = false;
  bool usesDerivatives = false;  // contains a neighbour-reading builtin (has barriers)
  // Locals of enclosing functions this nested function reaches through extern (or
  // through the nested functions it calls): they become hidden inout parameters.
  std::vector<Symbol*> externs;
  std::vector<Function*> callees;  // reads a
                                   // varying global (directly or through calls)
  std::string glslName;
};

// The expression as RSL source text (normalised spacing and parentheses).
std::string exprText(const Expr& e);

struct Program {
  std::vector<std::shared_ptr<Function>> functions;  // in source order
  std::shared_ptr<Function> shader;                  // the one shader definition
  // What the optimiser took out of the tree, kept alive for the checker's tables.
  std::vector<ExprPtr> foldedAway;
  std::vector<StmtPtr> removed;
};

}  // namespace slc
