#pragma once
// The C preprocessor stage of the Shading Language compiler: runs mcpp (libmcpp, standard
// mode) over a .sl file, expanding #include, #define and #if and removing comments. The
// text keeps line markers, each `#line N "/absolute/file"` (meaning: the next line is line N
// of that file), at every include, every return to the including file and wherever lines were
// dropped, so the lexer can map every line back to its file and line. `#pragma` lines other
// than mcpp's own are kept for the compiler. Diagnostics are "file:line: message"; the
// files read are listed, exact and absolute, for the farm bundle.
//
// Search order for #include "x": the including file's folder, then include_dirs in order;
// for #include <x>: include_dirs only. No system folders are searched. __REYES__ is 1.
// As in mcpp's standard mode, a lone apostrophe even in a skipped group (#if 0) is an error.
// Safe to call from any thread (calls into mcpp are serialised).
#include <string>
#include <utility>
#include <vector>

namespace reyes::sl {

struct PreprocessInput {
  std::string path;  // the .sl file (its folder is searched first for #include "x")
  std::vector<std::string> include_dirs;  // then these, in order (the shader search path, -I)
  std::vector<std::pair<std::string, std::string>> defines;  // -D name=value
};

struct PreprocessResult {
  bool ok = false;
  std::string text;  // preprocessed source; keeps line markers of the form  #line N "file"
  std::vector<std::string> errors;    // each "file:line: message" (mcpp's diagnostics, reformatted)
  std::vector<std::string> warnings;  // same form
  // Absolute paths of every file read, the main file first, no duplicates.
  std::vector<std::string> included_files;
};

PreprocessResult preprocess(const PreprocessInput& in);

}  // namespace reyes::sl
