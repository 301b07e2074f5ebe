// Google Benchmark binary: the same cases as `kirchhoff bench` (bench/cases), with the
// library's own command line (--benchmark_repetitions=10, --benchmark_format=json, ...).
#include <benchmark/benchmark.h>

#include "bench_cases/bench_cases.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  kirchhoff::bench_cases::register_core_benchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
