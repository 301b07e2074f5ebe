find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

add_library(kirchhoff_test_support STATIC
  support/test_support.cpp
  support/arb_oracle.cpp
)
target_include_directories(kirchhoff_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The tests run every scalar (Binary128, ceres::Jet), compare with GSL, and take Arb (rigorous
# balls) as the oracle of elliptic integrals and functions.
target_link_libraries(kirchhoff_test_support PUBLIC kirchhoff::binary128 Ceres::ceres GSL::gsl GTest::gtest
                      kirchhoff::arb kirchhoff::flint)
target_compile_options(kirchhoff_test_support PRIVATE ${KIRCHHOFF_WARNINGS})

# kirchhoff_add_test(NAME LABEL label SOURCES a.cpp ...): one GoogleTest binary, its tests
# discovered and labelled (unit, slow, mpfr) so that `ctest -L unit` runs the quick ones.
# With PROGRAM, the test also runs the program: KIRCHHOFF_PROGRAM (its path) and
# KIRCHHOFF_EXAMPLES (examples/) are defined and the program is built first.
function(kirchhoff_add_test name)
  cmake_parse_arguments(ARG "PROGRAM" "LABEL" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE kirchhoff_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${KIRCHHOFF_WARNINGS})
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
  if(ARG_PROGRAM)
    target_compile_definitions(${name} PRIVATE KIRCHHOFF_PROGRAM="$<TARGET_FILE:kirchhoff_cli>"
                               KIRCHHOFF_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
    add_dependencies(${name} kirchhoff_cli)
  endif()
endfunction()

kirchhoff_add_test(test_scalar LABEL unit SOURCES test_scalar.cpp)
kirchhoff_add_test(test_elliptic LABEL unit SOURCES test_elliptic.cpp)
kirchhoff_add_test(test_elliptic_mpfr LABEL mpfr SOURCES test_elliptic_mpfr.cpp)
kirchhoff_add_test(test_ivp LABEL unit SOURCES test_ivp.cpp)
kirchhoff_add_test(test_closed_form LABEL unit SOURCES test_closed_form.cpp)
kirchhoff_add_test(test_solver LABEL unit SOURCES test_solver.cpp)
kirchhoff_add_test(test_typed_problems LABEL unit SOURCES test_typed_problems.cpp)
kirchhoff_add_test(test_accuracy LABEL mpfr SOURCES test_accuracy.cpp)
kirchhoff_add_test(test_turning_points LABEL mpfr SOURCES test_turning_points.cpp)
kirchhoff_add_test(test_separatrix LABEL mpfr SOURCES test_separatrix.cpp)
kirchhoff_add_test(test_precision_threads LABEL mpfr SOURCES test_precision_threads.cpp)
target_link_libraries(test_precision_threads PRIVATE Threads::Threads)
kirchhoff_add_test(test_weak_force LABEL unit SOURCES test_weak_force.cpp)
kirchhoff_add_test(test_reference_table LABEL unit SOURCES test_reference_table.cpp)
kirchhoff_add_test(test_robustness LABEL unit SOURCES test_robustness.cpp)
target_compile_definitions(test_reference_table PRIVATE KIRCHHOFF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(TARGET kirchhoff_precision)
  kirchhoff_add_test(test_precision_study LABEL mpfr SOURCES test_precision_study.cpp)
  target_link_libraries(test_precision_study PRIVATE kirchhoff_precision)
endif()
if(TARGET kirchhoff_formats)
  kirchhoff_add_test(test_io LABEL unit PROGRAM SOURCES test_io.cpp)
  target_link_libraries(test_io PRIVATE kirchhoff_formats)
endif()

if(TARGET kirchhoff_ensembles)
  kirchhoff_add_test(test_ensembles LABEL unit PROGRAM SOURCES test_ensembles.cpp)
  target_link_libraries(test_ensembles PRIVATE kirchhoff_ensembles)
  target_compile_definitions(test_ensembles PRIVATE
                             $<$<BOOL:${KIRCHHOFF_HAVE_MPI}>:KIRCHHOFF_MPIEXEC="${MPIEXEC_EXECUTABLE}">)
  kirchhoff_add_test(test_continuation LABEL mpfr PROGRAM SOURCES test_continuation.cpp)
  target_link_libraries(test_continuation PRIVATE kirchhoff_ensembles)
  kirchhoff_add_test(test_multiple_shooting LABEL unit PROGRAM SOURCES test_multiple_shooting.cpp)
  target_link_libraries(test_multiple_shooting PRIVATE kirchhoff_ensembles kirchhoff_formats)
endif()

# The package as users take it (tests/package/consumer.cmake, examples/consumer): a fresh install
# into a prefix inside the build tree, then the consumer against it by find_package and by
# pkg-config with plain -std=c++20, and against the source tree by add_subdirectory (which
# compiles the library again, with the build's compiler launcher).
set(package_prefix ${PROJECT_BINARY_DIR}/package-prefix)
foreach(mode install cmake pkgconfig subdirectory)
  add_test(NAME package_${mode}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
            -DPREFIX=${package_prefix} -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-${mode}
            -DCXX=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=$<CONFIG> "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
            "-DFLAGS=${KIRCHHOFF_SANITIZE_FLAGS}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer.cmake)
endforeach()
set_tests_properties(package_install PROPERTIES LABELS package FIXTURES_SETUP kirchhoff_package)
set_tests_properties(package_cmake package_pkgconfig PROPERTIES LABELS package FIXTURES_REQUIRED kirchhoff_package)
set_tests_properties(package_subdirectory PROPERTIES LABELS "package;slow" TIMEOUT 1200)
add_test(NAME readme_example COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                                     -P ${CMAKE_CURRENT_SOURCE_DIR}/package/readme_example.cmake)
set_tests_properties(readme_example PROPERTIES LABELS "package;unit")

# The generator of tests/data/reference_states.txt (run by hand; see its header).
add_executable(make_reference_states EXCLUDE_FROM_ALL data/make_reference_states.cpp)
target_link_libraries(make_reference_states PRIVATE kirchhoff::kirchhoff)

if(TARGET kirchhoff_ensembles)
  kirchhoff_add_test(test_scene LABEL unit SOURCES test_scene.cpp)
  target_link_libraries(test_scene PRIVATE kirchhoff_ensembles)
  # The fuzzers' findings (tests/fuzz/regressions) replayed through their targets' bodies.
  kirchhoff_add_test(test_fuzz_regressions LABEL unit SOURCES test_fuzz_regressions.cpp)
  target_link_libraries(test_fuzz_regressions PRIVATE kirchhoff_fuzz_targets)
  target_compile_definitions(test_fuzz_regressions PRIVATE KIRCHHOFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Scenes and pictures (tests/scene/check_scene.py): the CLI's files read by VTK's own reader
# (python3-vtk9), a strict OBJ parser and a PNG decoder. Needs a python3 that imports vtk.
if(TARGET kirchhoff_cli)
  set(KIRCHHOFF_VTK_PYTHON "")
  foreach(candidate /usr/bin/python3 python3)
    find_program(_python NAMES ${candidate} NO_CACHE)
    if(_python AND NOT KIRCHHOFF_VTK_PYTHON)
      execute_process(COMMAND ${_python} -c "import vtk" RESULT_VARIABLE _no_vtk OUTPUT_QUIET ERROR_QUIET)
      if(_no_vtk EQUAL 0)
        set(KIRCHHOFF_VTK_PYTHON ${_python})
      endif()
    endif()
    unset(_python)
  endforeach()
  if(KIRCHHOFF_VTK_PYTHON)
    foreach(mode patch frames input resume mpi pictures)
      add_test(NAME scene_${mode}
               COMMAND ${KIRCHHOFF_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scene/check_scene.py
                       --program $<TARGET_FILE:kirchhoff_cli> --source ${PROJECT_SOURCE_DIR} ${mode})
      set_tests_properties(scene_${mode} PROPERTIES LABELS scene TIMEOUT 300)
    endforeach()
  else()
    message(STATUS "kirchhoff: no python3 with vtk (python3-vtk9): the scene tests are not added")
  endif()
endif()

# Extremes of valid input and no false success (issue 10): the library and the program.
if(TARGET kirchhoff_formats)
  kirchhoff_add_test(test_extremes LABEL unit PROGRAM SOURCES test_extremes.cpp)
  target_link_libraries(test_extremes PRIVATE kirchhoff_formats)
endif()
