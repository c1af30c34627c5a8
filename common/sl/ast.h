#pragma once
// The syntax tree of one shader source file, as the parser builds it. The checker fills in
// the fields marked "checked" (types, resolved symbols, chosen overloads).
#include <memory>
#include <string>
#include <vector>

#include "common/sl/source.h"
#include "common/sl/types.h"

namespace reyes::sl {

struct Expr;
struct Stmt;
struct FuncDef;
using ExprPtr = std::unique_ptr<Expr>;
using StmtPtr = std::unique_ptr<Stmt>;

enum class SymKind { Global, ShaderParam, FuncParam, Local };

// A declared variable. Owned by the checker's symbol table; the tree points at it.
struct VarSym {
  std::string name;
  Type type;
  SymKind kind = SymKind::Local;
  bool output = false;
  SrcLoc at;
  const FuncDef* owner = nullptr;  // the function (or shader) whose scope declares it
};

enum class ExprKind {
  Number,   // number
  String,   // str
  Var,      // name
  Index,    // kids: array, index
  Call,     // name, kids: arguments
  Cast,     // cast_to (and space, if has_space), kids: operand
  Tuple,    // kids: 3 or 16 components, "(a, b, c)"
  Unary,    // op "-" or "!", kids: operand
  Binary,   // op, kids: left, right
  Ternary,  // kids: condition, then, else
  Assign,   // op "=", "+=", ...; kids: target, value
  IncDec,   // op "++"/"--", postfix; kids: target
};

struct Builtin;

struct Expr {
  ExprKind kind = ExprKind::Number;
  SrcLoc at;
  std::string name;  // variable or function name, or the operator
  std::string str;   // string literal, or the space name of a cast
  double number = 0;
  Base cast_to = Base::Void;
  bool has_space = false;
  bool postfix = false;
  int depth = 1;  // of the tree below and including this node (bounded by the parser)
  std::vector<ExprPtr> kids;

  // checked
  Type type;
  VarSym* sym = nullptr;                // Var
  const Builtin* builtin = nullptr;     // Call of a library function
  const FuncDef* func = nullptr;        // Call of a user function
};

enum class StmtKind {
  Block, Decl, Expr, If, While, For, Break, Continue, Return,
  Illuminance, Illuminate, Solar, Function, Empty
};

struct DeclItem {
  std::string name;
  SrcLoc at;
  int array_len = 0;
  ExprPtr init;                     // scalar initializer
  std::vector<ExprPtr> array_init;  // {a, b, c}
  VarSym* sym = nullptr;            // checked
};

struct Stmt {
  StmtKind kind = StmtKind::Empty;
  SrcLoc at;
  // If: [cond]; While: [cond]; For: [init, cond, step] (null where absent); Expr: [expr];
  // Return: [value] or []; Illuminance: [category or null, position, axis or null,
  // angle or null]; Illuminate: [position, axis or null, angle or null]; Solar: [axis or
  // null, angle or null].
  std::vector<ExprPtr> exprs;
  std::vector<StmtPtr> body;  // Block: statements; If: then [, else]; loops and light blocks: body
  // Decl
  Type decl_type;
  bool is_extern = false;
  bool is_output = false;
  std::vector<DeclItem> items;
  int level = 1;  // Break, Continue
  std::unique_ptr<FuncDef> func;  // Function (a nested function definition)
};

struct Param {
  std::string name;
  SrcLoc at;
  Type type;
  bool output = false;
  ExprPtr init;                     // shader parameters: the default
  std::vector<ExprPtr> array_init;
  VarSym* sym = nullptr;  // checked
};

enum class ShaderKind { None, Surface, Light, Displacement, Volume, Imager, Transformation };

inline const char* shader_kind_name(ShaderKind k) {
  switch (k) {
    case ShaderKind::Surface: return "surface";
    case ShaderKind::Light: return "light";
    case ShaderKind::Displacement: return "displacement";
    case ShaderKind::Volume: return "volume";
    case ShaderKind::Imager: return "imager";
    case ShaderKind::Transformation: return "transformation";
    case ShaderKind::None: break;
  }
  return "function";
}

struct FuncDef {
  std::string name;
  SrcLoc at;
  ShaderKind shader = ShaderKind::None;  // None for a function
  Type ret;                              // functions only
  std::vector<Param> params;
  StmtPtr body;
  const FuncDef* parent = nullptr;  // the enclosing function of a nested function (checked)
};

struct ShaderFile {
  std::vector<std::unique_ptr<FuncDef>> functions;  // top-level functions, in order
  std::unique_ptr<FuncDef> shader;                  // the shader (null if the file has none)
};

}  // namespace reyes::sl
