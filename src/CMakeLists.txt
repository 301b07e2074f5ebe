# The library: templated headers plus compiled parts (explicit instantiations, GSL/Ceres glue).
add_library(kirchhoff_lib
  instantiations.cpp
  solver.cpp
  accuracy.cpp
  problem.cpp
  ivp_gsl.cpp
  mpfr_fast.cpp
)
add_library(kirchhoff::kirchhoff ALIAS kirchhoff_lib)
set_target_properties(kirchhoff_lib PROPERTIES OUTPUT_NAME kirchhoff EXPORT_NAME kirchhoff
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(kirchhoff_lib PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kirchhoff_lib PUBLIC cxx_std_20)
target_link_libraries(kirchhoff_lib PUBLIC
  Eigen3::Eigen Boost::headers Ceres::ceres GSL::gsl PkgConfig::MPFR ${GMP_LIBRARY} ${QUADMATH_LIBRARY})
target_compile_options(kirchhoff_lib PRIVATE ${KIRCHHOFF_WARNINGS})
# Arb (Debian's libflint-arb): the elementary functions of the fast MPFR path, in mpfr_fast.cpp
# only (its headers are not needed by users of the library; the libraries are linked).
target_include_directories(kirchhoff_lib PRIVATE ${ARB_INCLUDE_DIR})
target_link_libraries(kirchhoff_lib PUBLIC ${ARB_LIBRARY} ${FLINT_LIBRARY})
install(TARGETS kirchhoff_lib EXPORT kirchhoffTargets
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

  add_executable(kirchhoff_cli
    cli/main.cpp
    cli/cli_support.cpp
    cli/cmd_eval.cpp
    cli/cmd_solve.cpp
    cli/cmd_bench.cpp
    cli/cmd_placeholders.cpp
    cli/cmd_precision.cpp
    cli/cmd_paper.cpp
    plot/plot_rods.cpp
  )
  set_target_properties(kirchhoff_cli PROPERTIES OUTPUT_NAME kirchhoff
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
  target_link_libraries(kirchhoff_cli PRIVATE kirchhoff_io kirchhoff_precision kirchhoff_bench_cases CLI11::CLI11 PkgConfig::PLPLOT)
  target_compile_options(kirchhoff_cli PRIVATE ${KIRCHHOFF_WARNINGS})
  install(TARGETS kirchhoff_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
