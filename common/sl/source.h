#pragma once
// Source positions and diagnostics of the shading-language compiler. Positions name the
// original file and line (through the preprocessor's #line markers) and the column.
#include <string>
#include <vector>

namespace reyes::sl {

struct SrcLoc {
  int file = 0;  // index into CompileLog::files
  int line = 0;
  int col = 0;
};

struct SlMessage {
  bool error = true;
  std::string text;  // "file:line:col: error: ..." as printed
};

class CompileLog {
 public:
  int file_index(const std::string& path);
  const std::string& file(int i) const { return files_[i]; }
  size_t file_count() const { return files_.size(); }
  std::string where(const SrcLoc& at) const;

  void error(const SrcLoc& at, const std::string& msg);
  void warning(const SrcLoc& at, const std::string& msg);
  void plain_error(const std::string& text) { messages_.push_back({true, text}); ++errors_; }
  void plain_warning(const std::string& text) { messages_.push_back({false, text}); }

  int error_count() const { return errors_; }
  const std::vector<SlMessage>& messages() const { return messages_; }
  std::string first_error() const;

 private:
  std::vector<std::string> files_;
  std::vector<SlMessage> messages_;
  int errors_ = 0;
};

}  // namespace reyes::sl
