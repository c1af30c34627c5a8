# libFuzzer target for the RIB tokenizer, parser and scene builder (configure with
# -DREYES_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14; run by tests/fuzz/run_fuzz.sh).
add_executable(rib_fuzzer rib_fuzzer.cpp)
target_link_libraries(rib_fuzzer PRIVATE reyes_core)
target_link_options(rib_fuzzer PRIVATE -fsanitize=fuzzer)

# libFuzzer target for the shading-language compiler (lex, parse, check, lower) and one VM
# run of what it produces (run by .ci/run after the RIB fuzzer).
add_executable(sl_fuzzer sl_fuzzer.cpp)
target_link_libraries(sl_fuzzer PRIVATE reyes_core)
target_link_options(sl_fuzzer PRIVATE -fsanitize=fuzzer)
