#pragma once
// Lowering: checked syntax tree -> Program. User functions are inlined at each call (RSL
// has no recursion), so every call site gets its own registers and its own uniformity.
// Implicit conversions become explicit instructions; writes to variables become masked
// Copy/ElemSet instructions.
#include <memory>

#include "common/sl/check.h"
#include "common/sl/program.h"

namespace reyes::sl {

std::unique_ptr<Program> lower(const CheckedShader& shader, CompileLog& log);

}  // namespace reyes::sl
