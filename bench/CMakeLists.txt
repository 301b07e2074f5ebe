find_package(benchmark REQUIRED)

# The benchmark cases are the target kirchhoff_bench_cases (bench/cases), shared with
# `kirchhoff bench`.
add_executable(kirchhoff_bench kirchhoff_bench.cpp)
target_link_libraries(kirchhoff_bench PRIVATE kirchhoff_bench_cases)
target_compile_options(kirchhoff_bench PRIVATE ${KIRCHHOFF_WARNINGS})

# The ensemble drivers (basin maps per strategy and thread count).
if(TARGET kirchhoff_ensembles)
  add_executable(ensembles_bench ensembles_bench.cpp)
  target_link_libraries(ensembles_bench PRIVATE kirchhoff_ensembles benchmark::benchmark)
  target_compile_options(ensembles_bench PRIVATE ${KIRCHHOFF_WARNINGS})
endif()
