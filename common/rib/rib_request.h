#pragma once
// One parsed RIB request: its name, its arguments as typed values, and where it was read.
#include <string>
#include <vector>

#include "common/core/diagnostics.h"

namespace reyes {

struct RibValue {
  enum class Kind { Number, String, NumberArray, StringArray };
  Kind kind = Kind::Number;
  double number = 0.0;
  std::string string;
  std::vector<double> numbers;
  std::vector<std::string> strings;

  bool is_string() const { return kind == Kind::String; }
  bool is_numeric() const { return kind == Kind::Number || kind == Kind::NumberArray; }
  // Number of scalar items (1 for a single number or string).
  size_t size() const;
  // Numeric view: a single number or a number array.
  std::vector<double> as_numbers() const;
  std::vector<std::string> as_strings() const;
};

struct RibRequest {
  std::string name;
  std::vector<RibValue> args;
  SourceLoc loc;
};

// What the parser calls. The scene builder is one target; tests use a recording target.
class RibTarget {
 public:
  virtual ~RibTarget() = default;
  virtual void request(const RibRequest& req) = 0;
  // A syntax error; the target's error policy (ErrorHandler) decides what happens.
  virtual void syntax_error(const SourceLoc& loc, const std::string& message) = 0;
};

}  // namespace reyes
