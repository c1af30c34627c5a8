#include "common/rib/rib_request.h"

namespace reyes {

size_t RibValue::size() const {
  switch (kind) {
    case Kind::Number:
    case Kind::String:
      return 1;
    case Kind::NumberArray:
      return numbers.size();
    case Kind::StringArray:
      return strings.size();
  }
  return 0;
}

std::vector<double> RibValue::as_numbers() const {
  if (kind == Kind::Number) return {number};
  if (kind == Kind::NumberArray) return numbers;
  return {};
}

std::vector<std::string> RibValue::as_strings() const {
  if (kind == Kind::String) return {string};
  if (kind == Kind::StringArray) return strings;
  return {};
}

}  // namespace reyes
