#pragma once
// Splits ASCII RIB text into tokens with line numbers. Gzipped input is inflated first.
#include <string>
#include <string_view>

namespace reyes {

struct RibToken {
  enum class Kind { Number, String, ArrayBegin, ArrayEnd, Name, End, Error };
  Kind kind = Kind::End;
  double number = 0.0;
  std::string text;  // string contents, request name, or error message
  int line = 0;
};

class RibTokenizer {
 public:
  explicit RibTokenizer(std::string text) : text_(std::move(text)) {}
  RibToken next();
  int line() const { return line_; }

 private:
  void skip_space_and_comments();
  RibToken read_string();
  RibToken read_number_or_name();

  std::string text_;
  size_t pos_ = 0;
  int line_ = 1;
};

// Reads a file, inflating it when it starts with the gzip magic. Throws std::runtime_error
// naming the file when it cannot be read or inflated; max_bytes bounds the inflated size.
std::string read_rib_file(const std::string& path, size_t max_bytes);

}  // namespace reyes
