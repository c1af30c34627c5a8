#include "common/sl/source.h"

namespace reyes::sl {

int CompileLog::file_index(const std::string& path) {
  for (size_t i = 0; i < files_.size(); ++i)
    if (files_[i] == path) return static_cast<int>(i);
  files_.push_back(path);
  return static_cast<int>(files_.size() - 1);
}

std::string CompileLog::where(const SrcLoc& at) const {
  const std::string& f = at.file < static_cast<int>(files_.size()) ? files_[at.file] : "<shader>";
  return f + ":" + std::to_string(at.line) + ":" + std::to_string(at.col);
}

void CompileLog::error(const SrcLoc& at, const std::string& msg) {
  // One error per position: a cascade from the same place says nothing new.
  for (const SlMessage& m : messages_)
    if (m.error && m.text.rfind(where(at) + ":", 0) == 0) return;
  messages_.push_back({true, where(at) + ": error: " + msg});
  ++errors_;
}

void CompileLog::warning(const SrcLoc& at, const std::string& msg) {
  messages_.push_back({false, where(at) + ": warning: " + msg});
}

std::string CompileLog::first_error() const {
  for (const SlMessage& m : messages_)
    if (m.error) return m.text;
  return {};
}

}  // namespace reyes::sl
