# The benchmark cases, shared by `kirchhoff bench` and bench/kirchhoff_bench so that both time the
# same code (internal). Header in include/bench_cases, included as "bench_cases/bench_cases.hpp".
find_package(benchmark REQUIRED)
add_library(kirchhoff_bench_cases STATIC bench_cases.cpp)
target_include_directories(kirchhoff_bench_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kirchhoff_bench_cases PUBLIC kirchhoff::kirchhoff benchmark::benchmark)
target_compile_options(kirchhoff_bench_cases PRIVATE ${KIRCHHOFF_WARNINGS})
