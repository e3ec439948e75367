# libFuzzer target for the problem-file parser (EEH_FUZZ=ON, clang only).
# The whole tree is compiled with -fsanitize=fuzzer-no-link,address,undefined
# (top-level CMakeLists.txt); only this target links the fuzzer runtime.
add_executable(fuzz_problem fuzz_problem.c)
target_link_libraries(fuzz_problem PRIVATE libeeh)
target_link_options(fuzz_problem PRIVATE -fsanitize=fuzzer,address,undefined)
