cmake_minimum_required(VERSION 3.18)
project(eeh VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# -Werror belongs to CI (.ci/build turns it on when CI is set; .ci/run sets
# CI=1): an install with a newer compiler should not fail on its new warnings.
option(EEH_WERROR "Treat warnings as errors (CI)" OFF)
option(EEH_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(EEH_FUZZ "Build the libFuzzer target (clang)" OFF)
option(EEH_SHARED "Build the shared library libeeh.so next to the static libeeh.a" ON)
option(EEH_MPI "Build with MPI (Open MPI, Debian libopenmpi-dev): studies spread their evaluations over the ranks of mpirun" OFF)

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

set(EEH_SUNDIALS_MIN 6.4)
set(EEH_NLOPT_MIN 2.7)
include(GNUInstallDirs)
find_package(SUNDIALS ${EEH_SUNDIALS_MIN} REQUIRED COMPONENTS cvode)
find_package(NLopt ${EEH_NLOPT_MIN} REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
find_package(Threads REQUIRED)
find_package(LAPACK REQUIRED) # dsygv: lever natural frequencies (src/model/lever.c)
if(EEH_MPI)
  # only this build needs MPI: the default build neither finds nor links it
  find_package(MPI REQUIRED COMPONENTS C)
  add_compile_definitions(EEH_MPI=1)
endif()

# The library: every source under src/ except the CLI, compiled once
# (position-independent) into an object library that makes both libeeh.a
# (target libeeh: the eeh binary, tests, benchmarks and fuzzers link it, as
# they use internal headers under src/) and libeeh.so (target libeeh_shared,
# EEH_SHARED; it exports only the functions of the public headers).
# The study layer (src/study/): study.c is the table of study kinds (the one
# place naming optimize | scan | pareto | calibrate); core/ is what every kind
# uses (spec, engine, backend, backend_mpi, scenario, overrides, load, reread,
# output, the report writer, multistart: the starts in lockstep; the NLopt
# driver is core/search.c);
# kinds/ is one kind per file group (X.c, X_report.c, X_check.c), which uses
# core/ only. The glob takes every folder.
file(GLOB_RECURSE EEH_LIB_SOURCES CONFIGURE_DEPENDS src/*.c)
list(FILTER EEH_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
set(EEH_DEPS SUNDIALS::cvode NLopt::nlopt PkgConfig::INIH PkgConfig::JANSSON Threads::Threads LAPACK::LAPACK m)
if(EEH_MPI)
  # the MPI backend (src/study/core/backend_mpi.c) exists only in this build
  list(APPEND EEH_DEPS MPI::MPI_C)
else()
  list(FILTER EEH_LIB_SOURCES EXCLUDE REGEX "/src/study/core/backend_mpi\\.c$")
endif()
configure_file(include/eeh/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/eeh/version.h @ONLY)
set(EEH_PUBLIC_INCLUDES $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(eeh_objects OBJECT ${EEH_LIB_SOURCES})
set_target_properties(eeh_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(eeh_objects PUBLIC ${EEH_PUBLIC_INCLUDES} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(eeh_objects PRIVATE EEH_VERSION="${PROJECT_VERSION}")
# Installed problems (src/io/problem_find.c): DATADIR/eeh/problems, found
# from the running binary or libeeh.so by these relative paths (a moved
# prefix still works), then at the configured absolute place.
set(EEH_PROBLEMS_DIR ${CMAKE_INSTALL_DATADIR}/eeh/problems)
file(RELATIVE_PATH _eeh_from_bin /_/${CMAKE_INSTALL_BINDIR} /_/${EEH_PROBLEMS_DIR})
file(RELATIVE_PATH _eeh_from_lib /_/${CMAKE_INSTALL_LIBDIR} /_/${EEH_PROBLEMS_DIR})
target_compile_definitions(eeh_objects PRIVATE EEH_PROBLEMS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/eeh/problems"
  EEH_PROBLEMS_FROM_BINDIR="${_eeh_from_bin}" EEH_PROBLEMS_FROM_LIBDIR="${_eeh_from_lib}")
# The built-in default problem IS problems/fig10b_ei_peak.ini, embedded as
# bytes (src/study/core/load.c), so `eeh optimize` without arguments and the file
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
target_include_directories(eeh_objects PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(eeh_objects PUBLIC ${EEH_DEPS})

add_library(libeeh STATIC $<TARGET_OBJECTS:eeh_objects>)
target_include_directories(libeeh PUBLIC ${EEH_PUBLIC_INCLUDES})
target_link_libraries(libeeh PUBLIC ${EEH_DEPS})
set_target_properties(libeeh PROPERTIES OUTPUT_NAME eeh EXPORT_NAME eeh_static)
set(EEH_LIB_TARGETS libeeh)
if(EEH_SHARED)
  include(cmake/EehExports.cmake)
  file(GLOB EEH_PUBLIC_HEADERS CONFIGURE_DEPENDS include/eeh/*.h)
  set(EEH_VERSION_SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/generated/libeeh.map)
  eeh_write_version_script(${EEH_VERSION_SCRIPT} ${EEH_PUBLIC_HEADERS})
  add_library(libeeh_shared SHARED $<TARGET_OBJECTS:eeh_objects>)
  target_include_directories(libeeh_shared PUBLIC ${EEH_PUBLIC_INCLUDES})
  # Public headers include no third-party header: the dependencies are private.
  target_link_libraries(libeeh_shared PRIVATE ${EEH_DEPS})
  target_link_options(libeeh_shared PRIVATE -Wl,--version-script=${EEH_VERSION_SCRIPT} -Wl,--no-undefined)
  set_property(TARGET libeeh_shared APPEND PROPERTY LINK_DEPENDS ${EEH_VERSION_SCRIPT})
  set_target_properties(libeeh_shared PROPERTIES OUTPUT_NAME eeh EXPORT_NAME eeh
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  list(APPEND EEH_LIB_TARGETS libeeh_shared)
endif()

# The command.
file(GLOB EEH_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
add_executable(eeh ${EEH_CLI_SOURCES})
target_include_directories(eeh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(eeh PRIVATE EEH_VERSION="${PROJECT_VERSION}")
target_link_libraries(eeh PRIVATE libeeh)

# The man page and the bash completion, generated by the command itself
# from its help texts and the parameter registry (src/cli/gendoc.c).
foreach(doc "eeh.1:--man" "eeh.bash-completion:--bash-completion")
  string(REPLACE ":" ";" doc "${doc}")
  list(GET doc 0 file)
  list(GET doc 1 what)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -DEEH=$<TARGET_FILE:eeh> -DWHAT=${what} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${file}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/eeh_gendoc.cmake
    DEPENDS eeh ${CMAKE_CURRENT_SOURCE_DIR}/cmake/eeh_gendoc.cmake
    COMMENT "Generating ${file} from `eeh help ${what}`" VERBATIM)
endforeach()
add_custom_target(eeh_docs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/eeh.1 ${CMAKE_CURRENT_BINARY_DIR}/eeh.bash-completion)

# Installation (`cmake --install build [--prefix DIR]`): the command, both
# libraries, the headers, a CMake package (find_package(eeh) -> eeh::eeh,
# eeh::eeh_static), a pkg-config file (eeh.pc), the man page and the bash
# completion; the Python module with EEH_PYTHON_INSTALL_DIR.
install(TARGETS eeh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${EEH_LIB_TARGETS} EXPORT eehTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/eeh.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/eeh.bash-completion DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME eeh)
install(DIRECTORY include/eeh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/eeh/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/eeh)
# The problems of the source tree (found by name, `eeh problems`) and the
# documentation.
install(DIRECTORY problems/ DESTINATION ${EEH_PROBLEMS_DIR} FILES_MATCHING PATTERN "*.ini")
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")
include(CMakePackageConfigHelpers)
set(EEH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/eeh)
install(EXPORT eehTargets NAMESPACE eeh:: DESTINATION ${EEH_CMAKE_DIR})
configure_package_config_file(cmake/eehConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/eehConfig.cmake
  INSTALL_DESTINATION ${EEH_CMAKE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/eehConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/eehConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/eehConfigVersion.cmake
  DESTINATION ${EEH_CMAKE_DIR})
# eeh.pc finds its prefix from its own place (${pcfiledir}), so it is right
# whatever --prefix the install used.
foreach(d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE ${CMAKE_INSTALL_${d}})
    set(EEH_PC_${d} ${CMAKE_INSTALL_${d}})
  else()
    set(EEH_PC_${d} "\${prefix}/${CMAKE_INSTALL_${d}}")
  endif()
endforeach()
file(RELATIVE_PATH EEH_PC_RELPREFIX /_/${CMAKE_INSTALL_LIBDIR}/pkgconfig /_)
configure_file(cmake/eeh.pc.in ${CMAKE_CURRENT_BINARY_DIR}/eeh.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/eeh.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The Python module python/eeh (ctypes over libeeh.so): copied next to
# the other Python packages of the prefix, with _libpath.py naming the
# installed libeeh.so. EEH_PYTHON: Debian's python3 (/usr/bin) first, for
# the tests and for the install directory (lib/python3/dist-packages under
# /usr, lib/python3.X/dist-packages elsewhere on Debian, site-packages on
# other systems).
find_program(EEH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(EEH_PYTHON NAMES python3)
if(EEH_SHARED AND EEH_PYTHON)
  if(NOT EEH_PYTHON_INSTALL_DIR)
    execute_process(COMMAND ${EEH_PYTHON} -c
      "import sys, sysconfig; print('%d.%d' % sys.version_info[:2]); print('dist-packages' in sysconfig.get_path('purelib'))"
      OUTPUT_VARIABLE _eeh_py OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _eeh_py_rc)
    if(_eeh_py_rc EQUAL 0)
      string(REPLACE "\n" ";" _eeh_py "${_eeh_py}")
      list(GET _eeh_py 0 _eeh_pyver)
      list(GET _eeh_py 1 _eeh_debian)
      if(_eeh_debian STREQUAL "True" AND CMAKE_INSTALL_PREFIX STREQUAL "/usr")
        set(_eeh_pydir lib/python3/dist-packages)
      elseif(_eeh_debian STREQUAL "True")
        set(_eeh_pydir lib/python${_eeh_pyver}/dist-packages)
      else()
        set(_eeh_pydir lib/python${_eeh_pyver}/site-packages)
      endif()
      set(EEH_PYTHON_INSTALL_DIR ${_eeh_pydir} CACHE STRING "Where `cmake --install` puts the Python module (relative to the prefix)")
    endif()
  endif()
  if(EEH_PYTHON_INSTALL_DIR)
    install(DIRECTORY python/eeh DESTINATION ${EEH_PYTHON_INSTALL_DIR} FILES_MATCHING PATTERN "*.py" PATTERN "py.typed"
            PATTERN "__pycache__" EXCLUDE PATTERN "_libpath.py" EXCLUDE)
    install(CODE "
      set(_dir \"\${CMAKE_INSTALL_PREFIX}/${EEH_PYTHON_INSTALL_DIR}\")
      if(IS_ABSOLUTE \"${EEH_PYTHON_INSTALL_DIR}\")
        set(_dir \"${EEH_PYTHON_INSTALL_DIR}\")
      endif()
      file(WRITE \"\$ENV{DESTDIR}\${_dir}/eeh/_libpath.py\"
        \"# written by cmake --install: the libeeh.so this package was installed with\\n\"
        \"LIBRARY = '\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_SONAME_FILE_NAME:libeeh_shared>'\\n\")
      message(STATUS \"Installing: \$ENV{DESTDIR}\${_dir}/eeh/_libpath.py\")")
  endif()
endif()

# The Debian package (`cpack -G DEB` in the build tree gives
# eeh_VERSION_ARCH.deb): what `cmake --install` puts in the prefix, under
# /usr. Its Depends are those dpkg-shlibdeps finds for the binary and
# libeeh.so (SUNDIALS CVODE, NLopt, inih, jansson, LAPACK, libc, ...) plus
# python3 for the module; gnuplot (for the plots) is recommended.
set(CPACK_PACKAGE_NAME eeh)
set(CPACK_PACKAGE_VENDOR "eeh")
set(CPACK_PACKAGE_CONTACT "eeh maintainers <eeh@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "vehicle-track simulation with an elastic-lever electromagnetic energy harvester")
set(CPACK_PACKAGE_DESCRIPTION "eeh simulates a railway vehicle over a track with an elastic-lever electromagnetic energy harvester (EEH) on the rail, and optimises the harvester (NLopt, SUNDIALS). The command eeh, its man page and bash completion, the library libeeh (shared and static, headers, pkg-config file, CMake package), the Python module eeh, the paper's problems (share/eeh/problems) and the documentation.")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox | gnuplot")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-numpy, python3-pandas, python3-scipy, python3-matplotlib")
include(CPack)

enable_testing()
add_subdirectory(tests)
if(EEH_FUZZ)
  add_subdirectory(fuzz)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
