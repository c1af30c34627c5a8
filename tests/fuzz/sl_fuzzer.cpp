// libFuzzer entry point for the shading-language compiler front end: any bytes as shader
// source (no preprocessing: libmcpp keeps global state), through lex, parse, check, lower
// and uniformity inference; when a program results it runs once in the VM on a tiny grid.
// A crash, a sanitizer report, a leak, a hang or an allocation over libFuzzer's
// -rss_limit_mb is a bug: bad source must end as compile errors, a program, or a
// ShaderError at run time (a loop past its limit). The same path replays the kept inputs
// of tests/fuzz/regressions-sl/ in tests/fuzz_regressions_test.cpp.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tests/fuzz/sl_run_once.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 16)) return -1;  // shaders are small; keep the corpus so
  reyes::fuzz::compile_and_run_once(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
