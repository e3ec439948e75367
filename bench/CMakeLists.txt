# Benchmarks: plain executables, not ctests (no timed unit tests).
add_executable(bench_eeh bench_eeh.c)
target_include_directories(bench_eeh PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bench_eeh PRIVATE libeeh)
