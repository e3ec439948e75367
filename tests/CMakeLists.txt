# Every tests/<room>/test_*.c is one executable and one ctest test, linked
# against libeeh and Check. Tests that drive the binary get EEH_BIN.
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)
# LAPACK (Debian liblapack-dev): dense eigen/linear solves as independent
# references in the physics tests; the library itself does not use it.
find_package(LAPACK REQUIRED)
file(GLOB_RECURSE EEH_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.c)
foreach(src ${EEH_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE EEH_BIN="$<TARGET_FILE:eeh>"
    EEH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EEH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp_${name}")
  target_link_libraries(${name} PRIVATE libeeh PkgConfig::CHECK LAPACK::LAPACK)
  add_dependencies(${name} eeh)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600" TIMEOUT 900)
endforeach()

# Script tests (tests/scripts/NAME.sh EEH SOURCE_DIR TMP): exit 0 pass,
# 77 skip, else fail.
file(GLOB EEH_SCRIPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*.sh)
foreach(sh ${EEH_SCRIPT_TESTS})
  get_filename_component(name ${sh} NAME_WE)
  add_test(NAME test_${name} COMMAND bash ${sh} $<TARGET_FILE:eeh> ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/tmp_${name})
  set_tests_properties(test_${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endforeach()
