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
# The installed tree used by another project: `cmake --install` into a
# temporary prefix, a consumer program built with find_package(eeh) (shared
# and static) and with pkg-config, and run (tests/install/install_test.sh);
# libeeh.so exports exactly the public headers' functions.
if(EEH_SHARED)
  set(EEH_CONSUMER_FLAGS "")
  set(EEH_PYTHON_TEST "${EEH_PYTHON}")
  if(EEH_SANITIZE)
    # the consumer links the instrumented library; Python cannot load it
    # (the sanitizer runtime must come first), so no Python there
    set(EEH_CONSUMER_FLAGS "-fsanitize=address,undefined")
    set(EEH_PYTHON_TEST "")
  endif()
  add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER} "${EEH_CONSUMER_FLAGS}" "${EEH_PYTHON_TEST}")
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
  # the Debian package (cpack -G DEB), inspected with dpkg-deb, not installed
  add_test(NAME install_deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_deb PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL ON)
  add_test(NAME library_exports COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/exports.sh
           $<TARGET_FILE:libeeh_shared> ${EEH_VERSION_SCRIPT} ${PROJECT_SOURCE_DIR}/docs/library.md
           ${PROJECT_SOURCE_DIR}/src/util/util.h)
endif()

# The Python module (python/eeh, ctypes over the built libeeh.so), with
# Debian's python3; numpy/pandas parts are skipped where not installed.
# Not in sanitizer builds: python3 cannot dlopen an ASan-instrumented library.
if(EEH_SHARED AND EEH_PYTHON AND NOT EEH_SANITIZE)
  add_test(NAME python_module COMMAND ${EEH_PYTHON} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/python
           -p "test_*.py" -v)
  set_tests_properties(python_module PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/python;EEH_LIBRARY=$<TARGET_FILE:libeeh_shared>;EEH_BIN=$<TARGET_FILE:eeh>;EEH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

# The MPI build (-DEEH_MPI=ON, docs/cluster.md): studies under mpirun against
# the threaded run (tests/mpi/*.sh EEH MPIEXEC TMP). Only in that build: the
# default one has no MPI.
if(EEH_MPI)
  foreach(name mpi_same mpi_resume mpi_fault mpi_differs)
    add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/${name}.sh $<TARGET_FILE:eeh>
      ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/tmp_${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  endforeach()
  # the backend itself against the serial one (tests/mpi/mpi_backend.c, no Check: MPI ranks must not fork)
  add_executable(mpi_backend ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_backend.c)
  target_include_directories(mpi_backend PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(mpi_backend PRIVATE libeeh)
  set(EEH_MPI_OVERSUBSCRIBE "")
  if(MPIEXEC_EXECUTABLE MATCHES "mpirun|mpiexec|orterun")
    execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _eeh_mpi_version ERROR_QUIET)
    if(_eeh_mpi_version MATCHES "Open MPI|OpenRTE|open-mpi")
      set(EEH_MPI_OVERSUBSCRIBE --oversubscribe) # 3 ranks on the 2-core CI machine
    endif()
  endif()
  add_test(NAME mpi_backend COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 ${EEH_MPI_OVERSUBSCRIBE}
    $<TARGET_FILE:mpi_backend> ${CMAKE_CURRENT_BINARY_DIR}/tmp_mpi_backend)
  # CI runs as root: Open MPI refuses that unless both variables are set
  set_tests_properties(mpi_backend PROPERTIES TIMEOUT 600
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
