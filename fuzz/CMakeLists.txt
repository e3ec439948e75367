# libFuzzer targets (EEH_FUZZ=ON, clang only). The whole tree is compiled
# with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt); only these targets link the fuzzer runtime. .ci/run runs
# each for a bounded time.
#   fuzz_problem  the problem-file parser           (corpus: fuzz/corpus)
#   fuzz_study    the study-section parser          (corpus: fuzz/corpus-study)
#   fuzz_csv      the irregularity CSV reader       (corpus: fuzz/corpus-csv)
#   fuzz_journal  the study journal reader (resume), a study's and a calibration's (corpus: fuzz/corpus-journal)
#   fuzz_trace    a calibration target's measured-trace CSV reader (corpus: fuzz/corpus-trace)
#   fuzz_report   the report reader of `eeh check`  (corpus: fuzz/corpus-report)
#   fuzz_companion the companion runs an MPI rank imports (corpus: fuzz/corpus-companion)
foreach(t fuzz_problem fuzz_study fuzz_csv fuzz_journal fuzz_trace fuzz_report fuzz_companion)
  add_executable(${t} ${t}.c)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${t} PRIVATE libeeh)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
