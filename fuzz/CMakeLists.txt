# libFuzzer targets (EEH_FUZZ=ON, clang only), each with a seed corpus:
#   fuzz_problem  the problem-file parser            fuzz/corpus/
#   fuzz_study    the study-section parser           fuzz/corpus-study/
#   fuzz_csv      the irregularity CSV reader        fuzz/corpus-csv/
# The whole tree is compiled with -fsanitize=fuzzer-no-link,address,undefined
# (top-level CMakeLists.txt); only these targets link the fuzzer runtime.
# .ci/run runs each for a bounded time.
foreach(target fuzz_problem fuzz_study fuzz_csv)
  add_executable(${target} ${target}.c)
  target_link_libraries(${target} PRIVATE libeeh)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
