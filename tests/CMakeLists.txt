find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

# Test oracle: Arb (rigorous balls) for elliptic integrals and functions.
find_library(ARB_LIBRARY NAMES flint-arb arb REQUIRED)
find_library(FLINT_LIBRARY flint REQUIRED)

add_library(kirchhoff_test_support STATIC
  support/test_support.cpp
  support/arb_oracle.cpp
)
target_include_directories(kirchhoff_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} /usr/include/flint)
target_link_libraries(kirchhoff_test_support PUBLIC kirchhoff::kirchhoff GTest::gtest ${ARB_LIBRARY} ${FLINT_LIBRARY})
target_compile_options(kirchhoff_test_support PRIVATE ${KIRCHHOFF_WARNINGS})

# kirchhoff_add_test(NAME LABEL label SOURCES a.cpp ...): one GoogleTest binary, its tests
# discovered and labelled (unit, slow, mpfr) so that `ctest -L unit` runs the quick ones.
function(kirchhoff_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE kirchhoff_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${KIRCHHOFF_WARNINGS})
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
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
target_compile_definitions(test_reference_table PRIVATE KIRCHHOFF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
kirchhoff_add_test(test_precision_study LABEL mpfr SOURCES test_precision_study.cpp)
target_link_libraries(test_precision_study PRIVATE kirchhoff_precision)
if(TARGET kirchhoff_io)
  kirchhoff_add_test(test_io LABEL unit SOURCES test_io.cpp)
  target_link_libraries(test_io PRIVATE kirchhoff_io)
  target_compile_definitions(test_io PRIVATE KIRCHHOFF_PROGRAM="$<TARGET_FILE:kirchhoff_cli>"
                                            KIRCHHOFF_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
  add_dependencies(test_io kirchhoff_cli)
endif()

# The exported package: install to a private prefix, build examples/consumer against it, run it.
add_test(NAME package_consumer
  COMMAND sh -c "${CMAKE_COMMAND} --install '${PROJECT_BINARY_DIR}' --prefix '${PROJECT_BINARY_DIR}/consumer-prefix' > /dev/null && ${CMAKE_COMMAND} -S '${PROJECT_SOURCE_DIR}/examples/consumer' -B '${PROJECT_BINARY_DIR}/consumer-build' -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH='${PROJECT_BINARY_DIR}/consumer-prefix' > /dev/null && ${CMAKE_COMMAND} --build '${PROJECT_BINARY_DIR}/consumer-build' > /dev/null && '${PROJECT_BINARY_DIR}/consumer-build/consumer'")
set_tests_properties(package_consumer PROPERTIES LABELS slow TIMEOUT 600)

# The generator of tests/data/reference_states.txt (run by hand; see its header).
add_executable(make_reference_states EXCLUDE_FROM_ALL data/make_reference_states.cpp)
target_link_libraries(make_reference_states PRIVATE kirchhoff::kirchhoff)
