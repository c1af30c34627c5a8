#pragma once
// Checker: resolves names, types every expression, picks overloads (library and user
// functions, return-type hints from casts), and checks statements against their context
// (break levels, light statements per shader type, assignable targets). Uniform/varying is
// inferred later, on the lowered program.
#include <deque>
#include <memory>

#include "common/sl/ast.h"

namespace reyes::sl {

struct CheckedShader {
  ShaderFile file;
  std::deque<VarSym> symbols;            // every declared variable; the tree points here
  std::vector<VarSym*> globals;          // the shader's global variables (P, N, Ci, ...)
};

// The shader global variables and their types (RISpec 3.2 chapter 13).
struct GlobalVar {
  const char* name;
  Base base;
  bool varying;
};
const std::vector<GlobalVar>& global_variables();

// Takes the parsed file; errors and warnings go to `log`.
std::unique_ptr<CheckedShader> check(ShaderFile file, CompileLog& log);

// Conversion cost from one type to another: 0 exact, larger is worse, -1 impossible.
int conversion_cost(const Type& from, const Type& to);

}  // namespace reyes::sl
