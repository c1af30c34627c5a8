#pragma once
// Uniformity inference over a lowered program: a register is varying if a varying value
// reaches it, or if a variable is written under varying control flow (a varying if or
// loop condition, a break/continue/return taken by some points only, a light loop).
// Everything else is uniform and is computed once per grid. Iterates to a fixed point.
#include "common/sl/program.h"
#include "common/sl/source.h"

namespace reyes::sl {

void infer_uniformity(Program& p, CompileLog& log);

}  // namespace reyes::sl
