# The built program run on files as users run it (exit status, output files, signals): the tests
# link no part of the library, only the program's path (KIRCHHOFF_PROGRAM): `ctest -L program`.
if(TARGET kirchhoff_cli)
  find_package(nlohmann_json 3 REQUIRED)
  kirchhoff_add_test(test_eval_solve_precision LABELS program PROGRAM SOURCES test_eval_solve_precision.cpp)
  kirchhoff_add_test(test_basin_command LABELS program PROGRAM SOURCES test_basin_command.cpp)
  target_compile_definitions(test_basin_command PRIVATE
                             $<$<BOOL:${KIRCHHOFF_HAVE_MPI}>:KIRCHHOFF_MPIEXEC="${MPIEXEC_EXECUTABLE}">)
  kirchhoff_add_test(test_continue_command LABELS program PROGRAM SOURCES test_continue_command.cpp)
  foreach(test test_eval_solve_precision test_basin_command test_continue_command)
    target_link_libraries(${test} PRIVATE nlohmann_json::nlohmann_json)
  endforeach()
endif()
