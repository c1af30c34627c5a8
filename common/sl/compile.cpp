#include "common/sl/compile.h"

#include <filesystem>

#include "common/sl/check.h"
#include "common/sl/lexer.h"
#include "common/sl/lower.h"
#include "common/sl/parser.h"
#include "common/sl/preprocess.h"
#include "common/sl/uniformity.h"

namespace reyes::sl {

std::string CompileResult::first_error() const {
  for (const SlMessage& m : messages)
    if (m.error) return m.text;
  return {};
}

namespace {

CompileResult finish(const std::string& text, const std::string& name, CompileLog& log) {
  CompileResult out;
  std::vector<Token> tokens = lex(text, name, log);
  ShaderFile file = parse(tokens, log);
  if (log.error_count() == 0) {
    std::unique_ptr<CheckedShader> checked = check(std::move(file), log);
    if (log.error_count() == 0) {
      std::unique_ptr<Program> p = lower(*checked, log);
      if (log.error_count() == 0) {
        infer_uniformity(*p, log);
        for (size_t i = 0; i < log.file_count(); ++i) p->files.push_back(log.file(static_cast<int>(i)));
        out.program = std::move(p);
      }
    }
  }
  out.messages = log.messages();
  return out;
}

}  // namespace

CompileResult compile_file(const std::string& path, const std::vector<std::string>& include_dirs) {
  PreprocessInput in;
  std::error_code ec;
  // The preprocessor names files by canonical path; so do the messages of the later stages.
  const std::filesystem::path canon = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  in.path = ec ? path : canon.string();
  in.include_dirs = include_dirs;
  PreprocessResult pp = preprocess(in);
  CompileLog log;
  log.file_index(in.path);
  if (!pp.ok) {
    CompileResult out;
    for (const std::string& e : pp.errors) out.messages.push_back({true, e});
    out.files = pp.included_files;
    return out;
  }
  for (const std::string& w : pp.warnings)
    if (w.find("End of input with no newline") == std::string::npos)  // harmless, and common
      log.plain_warning(w);
  CompileResult out = finish(pp.text, in.path, log);
  out.files = pp.included_files;
  return out;
}

CompileResult compile_text(const std::string& text, const std::string& name) {
  CompileLog log;
  CompileResult out = finish(text, name, log);
  out.files = {name};
  return out;
}

}  // namespace reyes::sl
