#pragma once
// The standard library's signatures (RISpec 3.2 chapter 15), as the checker sees them.
// Each overload names the VM implementation that runs it (`impl`); the VM reads its
// operands' types, so one implementation serves every type an overload family covers.
#include <string>
#include <vector>

#include "common/sl/types.h"

namespace reyes::sl {

struct BuiltinArg {
  Base base = Base::Float;
  bool array = false;   // an array of any length
  bool output = false;  // written by the call
};

enum BuiltinFlags : unsigned {
  kVaryingResult = 1,   // varying even with uniform arguments (random, Du, lighting)
  kVariadic = 2,        // more arguments may follow (texture options, printf values)
  kSpaceArgs = 4,       // leading string arguments name coordinate or colour spaces
};

struct Builtin {
  std::string name;
  Base ret = Base::Void;
  std::vector<BuiltinArg> args;
  unsigned flags = 0;
  std::string impl;
};

// Every overload, in table order (exact matches are tried before conversions).
const std::vector<Builtin>& builtins();

}  // namespace reyes::sl
