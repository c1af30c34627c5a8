#pragma once
// Parser: tokens -> syntax tree (recursive descent over the RISpec 3.2 grammar, with the
// operator precedence that shader compilers use in practice: `.` binds tighter than `*`
// and `/`, which bind tighter than `^`, which binds tighter than `+` and `-`).
#include <vector>

#include "common/sl/ast.h"
#include "common/sl/lexer.h"

namespace reyes::sl {

// Syntax errors go to `log` ("file:line:col: error: expected ..."); the parser recovers at
// the next statement so that one run reports several.
ShaderFile parse(const std::vector<Token>& tokens, CompileLog& log);

}  // namespace reyes::sl
