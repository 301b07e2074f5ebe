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

# The test binaries by what they are, one folder and one ctest label each:
#   unit/      one component, fast (each binary well under 10 s): `ctest -L unit`
#   accuracy/  errors against independent references (Arb, 40-digit tables, MPFR at twice the bits)
#   program/   the built `kirchhoff` program run on files (exit status, output files, signals)
#   study/     random-problem and basin-grid studies, precision studies: minutes, `ctest -L study`
# plus `mpfr` on the binaries whose subject is arbitrary precision, and the package and scene
# tests below. probes/ holds measurements that print (built on request, never run by ctest).
#
# kirchhoff_add_test(NAME LABELS label... SOURCES a.cpp ... [PROGRAM] [EXAMPLES]): one GoogleTest
# binary in build/tests/ whatever its folder, its tests discovered and labelled. EXAMPLES defines
# KIRCHHOFF_EXAMPLES (examples/); PROGRAM also KIRCHHOFF_PROGRAM (the program's path), and the
# program is built first.
function(kirchhoff_add_test name)
  cmake_parse_arguments(ARG "PROGRAM;EXAMPLES" "" "LABELS;SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE kirchhoff_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${KIRCHHOFF_WARNINGS})
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
  if(ARG_PROGRAM OR ARG_EXAMPLES)
    target_compile_definitions(${name} PRIVATE KIRCHHOFF_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
  endif()
  if(ARG_PROGRAM)
    target_compile_definitions(${name} PRIVATE KIRCHHOFF_PROGRAM="$<TARGET_FILE:kirchhoff_cli>")
    add_dependencies(${name} kirchhoff_cli)
  endif()
endfunction()

add_subdirectory(unit)
add_subdirectory(accuracy)
add_subdirectory(program)
add_subdirectory(study)
add_subdirectory(probes)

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
set_tests_properties(package_subdirectory PROPERTIES LABELS package TIMEOUT 1200)
add_test(NAME readme_example COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                                     -P ${CMAKE_CURRENT_SOURCE_DIR}/package/readme_example.cmake)
set_tests_properties(readme_example PROPERTIES LABELS "package;unit")

# The generator of tests/data/reference_states.txt (run by hand; see its header).
add_executable(make_reference_states EXCLUDE_FROM_ALL data/make_reference_states.cpp)
target_link_libraries(make_reference_states PRIVATE kirchhoff::kirchhoff)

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
      set_tests_properties(scene_${mode} PROPERTIES LABELS scene TIMEOUT 300 SKIP_RETURN_CODE 77)
    endforeach()
  else()
    message(STATUS "kirchhoff: no python3 with vtk (python3-vtk9): the scene tests are not added")
  endif()
endif()
