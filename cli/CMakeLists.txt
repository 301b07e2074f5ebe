# The program `kirchhoff` (build/kirchhoff, installed in bin/): one file per command, each a thin
# layer over the drivers, the formats and the library. Its headers are private to it.
find_package(CLI11 REQUIRED)
add_executable(kirchhoff_cli
  main.cpp
  cli_support.cpp
  cmd_eval.cpp
  cmd_solve.cpp
  cmd_bench.cpp
  cmd_continue.cpp
  cmd_precision.cpp
  cmd_paper.cpp
  cmd_basin.cpp
  cmd_scene.cpp
)
set_target_properties(kirchhoff_cli PROPERTIES OUTPUT_NAME kirchhoff
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Ceres::ceres: main() quiets Ceres's glog logging.
target_link_libraries(kirchhoff_cli PRIVATE kirchhoff_formats kirchhoff_precision kirchhoff_bench_cases
                      kirchhoff_ensembles kirchhoff::binary128 Ceres::ceres CLI11::CLI11)
target_compile_options(kirchhoff_cli PRIVATE ${KIRCHHOFF_WARNINGS})
# The installed program finds the installed library from its own directory, in any prefix.
file(RELATIVE_PATH bin_to_lib /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(kirchhoff_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${bin_to_lib}")
install(TARGETS kirchhoff_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
