# The library: templated headers plus compiled parts (explicit instantiations, GSL/Ceres glue).
# Shared, so that Ceres, GSL, Arb and libquadmath stay private: a user links it, MPFR and GMP.
add_library(kirchhoff_lib SHARED
  instantiations.cpp
  solver/pipeline.cpp
  solver/stage_table.cpp
  solver/validate_options.cpp
  solver/summary.cpp
  solver/rank.cpp
  solver/simplex_stage.cpp
  solver/ceres_stage.cpp
  solver/polish_stage.cpp
  solver/homotopy_stage.cpp
  solver/multiple_shooting_stage.cpp
  solver/restarts_stage.cpp
  solver/shooting_baseline.cpp
  accuracy.cpp
  problem.cpp
  ivp_gsl.cpp
  mpfr_fast.cpp
)
add_library(kirchhoff::kirchhoff ALIAS kirchhoff_lib)
set_target_properties(kirchhoff_lib PROPERTIES OUTPUT_NAME kirchhoff EXPORT_NAME kirchhoff
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(kirchhoff_lib PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kirchhoff_lib PUBLIC cxx_std_20)
target_link_libraries(kirchhoff_lib
  PUBLIC Eigen3::Eigen Boost::headers kirchhoff::mpfr kirchhoff::gmp
  # Arb (Debian's libflint-arb): the elementary functions of the fast MPFR path, in mpfr_fast.cpp.
  PRIVATE Ceres::ceres GSL::gsl kirchhoff::quadmath kirchhoff::arb kirchhoff::flint)
# Calls inside the library bind locally, as they did in the static library.
target_compile_options(kirchhoff_lib PRIVATE ${KIRCHHOFF_WARNINGS} -fno-semantic-interposition)

# <kirchhoff/binary128.hpp>: the library with libquadmath (compile in GNU mode).
add_library(kirchhoff_binary128 INTERFACE)
add_library(kirchhoff::binary128 ALIAS kirchhoff_binary128)
set_target_properties(kirchhoff_binary128 PROPERTIES EXPORT_NAME binary128)
target_link_libraries(kirchhoff_binary128 INTERFACE kirchhoff_lib kirchhoff::quadmath)

install(TARGETS kirchhoff_lib kirchhoff_binary128 EXPORT kirchhoffTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Benchmark cases shared by `kirchhoff bench` and bench/kirchhoff_bench (internal).
if(KIRCHHOFF_BUILD_CLI OR KIRCHHOFF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_library(kirchhoff_bench_cases STATIC bench_cases.cpp)
  target_include_directories(kirchhoff_bench_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(kirchhoff_bench_cases PUBLIC kirchhoff::kirchhoff benchmark::benchmark)
  target_compile_options(kirchhoff_bench_cases PRIVATE ${KIRCHHOFF_WARNINGS})
endif()

if(KIRCHHOFF_BUILD_CLI)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  # Problem files in, results out (internal: the CLI and tests/test_io).
  add_library(kirchhoff_io STATIC io/problem_io.cpp io/result_json.cpp)
  target_include_directories(kirchhoff_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(kirchhoff_io PUBLIC kirchhoff::kirchhoff nlohmann_json::nlohmann_json)
  target_compile_options(kirchhoff_io PRIVATE ${KIRCHHOFF_WARNINGS})

  # PNG pictures (internal: the commands and the ensemble drivers).
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
  add_library(kirchhoff_plot STATIC plot/plot_rods.cpp plot/plot_map.cpp plot/plot_3d.cpp)
  target_include_directories(kirchhoff_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(kirchhoff_plot PUBLIC PkgConfig::PLPLOT)
  target_compile_options(kirchhoff_plot PRIVATE ${KIRCHHOFF_WARNINGS})

  add_executable(kirchhoff_cli
    cli/main.cpp
    cli/cli_support.cpp
    cli/cmd_eval.cpp
    cli/cmd_solve.cpp
    cli/cmd_bench.cpp
    cli/cmd_continue.cpp
    cli/cmd_precision.cpp
    cli/cmd_paper.cpp
    cli/cmd_basin.cpp
    cli/cmd_scene.cpp
  )
  set_target_properties(kirchhoff_cli PROPERTIES OUTPUT_NAME kirchhoff
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  # Ceres::ceres: main() quiets Ceres's glog logging.
  target_link_libraries(kirchhoff_cli PRIVATE kirchhoff_io kirchhoff_precision kirchhoff_bench_cases kirchhoff_ensembles
                        kirchhoff_plot kirchhoff::binary128 Ceres::ceres CLI11::CLI11)
  target_compile_options(kirchhoff_cli PRIVATE ${KIRCHHOFF_WARNINGS})
  # The installed program finds the installed library from its own directory, in any prefix.
  file(RELATIVE_PATH bin_to_lib /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
  set_target_properties(kirchhoff_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${bin_to_lib}")
  install(TARGETS kirchhoff_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
