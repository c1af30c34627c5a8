# libFuzzer target for the RIB tokenizer, parser and scene builder (configure with
# -DREYES_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14; run by tests/fuzz/run_fuzz.sh).
add_executable(rib_fuzzer rib_fuzzer.cpp)
target_link_libraries(rib_fuzzer PRIVATE reyes_core)
target_link_options(rib_fuzzer PRIVATE -fsanitize=fuzzer)
