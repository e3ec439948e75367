cmake_minimum_required(VERSION 3.18)
project(eeh VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(EEH_WERROR "Treat warnings as errors" ON)
option(EEH_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(EEH_FUZZ "Build the libFuzzer target (clang)" OFF)

add_compile_options(-Wall -Wextra)
if(EEH_WERROR)
  add_compile_options(-Werror)
endif()
if(EEH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EEH_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EEH_FUZZ=ON needs clang (CC=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_definitions(_POSIX_C_SOURCE=200809L)

find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode)
find_package(NLopt 2.7 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
find_package(Threads REQUIRED)
find_package(LAPACK REQUIRED) # dsygv: lever natural frequencies (src/model/lever.c)

# The library: every source under src/ except the CLI.
file(GLOB_RECURSE EEH_LIB_SOURCES CONFIGURE_DEPENDS src/*.c)
list(FILTER EEH_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(libeeh ${EEH_LIB_SOURCES})
set_target_properties(libeeh PROPERTIES OUTPUT_NAME eeh)
target_include_directories(libeeh
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(libeeh PRIVATE EEH_VERSION="${PROJECT_VERSION}")
# The built-in default problem IS problems/fig10b_ei_peak.ini, embedded as
# bytes (src/study/check.c), so `eeh optimize` without arguments and the file
# cannot drift apart; re-configured whenever the file changes.
set(EEH_DEFAULT_PROBLEM ${CMAKE_CURRENT_SOURCE_DIR}/problems/fig10b_ei_peak.ini)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${EEH_DEFAULT_PROBLEM})
file(READ ${EEH_DEFAULT_PROBLEM} EEH_DEFAULT_HEX HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," EEH_DEFAULT_HEX "${EEH_DEFAULT_HEX}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/default_problem.h.tmp
  "/* generated from problems/fig10b_ei_peak.ini by CMakeLists.txt */\n"
  "static const unsigned char eeh_default_problem[] = {${EEH_DEFAULT_HEX}};\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/default_problem.h.tmp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/default_problem.h COPYONLY)
# Named parameter sets ([problem] parameter_set = NAME, src/params/sets.c):
# every src/params/sets/NAME.ini, embedded as bytes like the default problem.
file(GLOB EEH_PARAMETER_SETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/params/sets/*.ini)
set(EEH_SETS_TEXT "/* generated from the .ini files of src/params/sets by CMakeLists.txt */\n")
set(EEH_SETS_TABLE "")
foreach(set_file ${EEH_PARAMETER_SETS})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${set_file})
  get_filename_component(set_name ${set_file} NAME_WE)
  file(READ ${set_file} set_hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," set_hex "${set_hex}")
  string(APPEND EEH_SETS_TEXT "static const unsigned char eeh_set_${set_name}[] = {${set_hex}};\n")
  string(APPEND EEH_SETS_TABLE "    {\"${set_name}\", eeh_set_${set_name}, sizeof eeh_set_${set_name}},\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/parameter_sets.h.tmp
  "${EEH_SETS_TEXT}static const struct { const char *name; const unsigned char *text; size_t len; } eeh_sets[] = {\n"
  "${EEH_SETS_TABLE}    {0, 0, 0}};\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/parameter_sets.h.tmp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/parameter_sets.h COPYONLY)
target_include_directories(libeeh PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(libeeh PUBLIC SUNDIALS::cvode NLopt::nlopt PkgConfig::INIH PkgConfig::JANSSON Threads::Threads LAPACK::LAPACK m)

# The command.
file(GLOB EEH_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
add_executable(eeh ${EEH_CLI_SOURCES})
target_include_directories(eeh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(eeh PRIVATE EEH_VERSION="${PROJECT_VERSION}")
target_link_libraries(eeh PRIVATE libeeh)

include(GNUInstallDirs)
install(TARGETS eeh libeeh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/eeh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

enable_testing()
add_subdirectory(tests)
if(EEH_FUZZ)
  add_subdirectory(fuzz)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
