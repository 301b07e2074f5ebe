// Google Benchmark of the ensemble drivers: basin maps of the paper's example at L = 10 (a 32 x 32
// grid over (M3, P) in [-2, 2]^2, double) for each strategy, on 1 and 2 threads. The counter
// `starts_per_second` is the rate that sizes a map: 13,000 starts/s (ceres alone on 2 cores) maps
// 256 x 256 starts in 5 s; the thread speed-up is the ratio of the two medians of the same run. Usage: build/bench/ensembles_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "ensembles/basin.hpp"
#include "kirchhoff/paper_example.hpp"

namespace {

using kirchhoff::Stage;

void basin_map(benchmark::State& state, std::vector<Stage> stages, int threads) {
  const kirchhoff::ProblemSpec spec = kirchhoff::paper_example("10", "-2", "-2");
  kirchhoff::ensembles::BasinOptions options;
  constexpr int kSide = 32;
  options.axes = {kirchhoff::ensembles::BasinAxis{"M3", -2, 2, kSide}, kirchhoff::ensembles::BasinAxis{"P", -2, 2, kSide}};
  options.solve = spec.solver.options;
  options.solve.stages = std::move(stages);
  options.runner.threads = threads;
  options.runner.progress = false;
  int converged = 0;
  for (auto _ : state) {
    const kirchhoff::ensembles::BasinMap map = kirchhoff::ensembles::map_basin(spec, options);
    converged = map.converged;
    benchmark::DoNotOptimize(converged);
  }
  state.counters["starts_per_second"] =
      benchmark::Counter(static_cast<double>(kSide * kSide) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["converged_share"] = static_cast<double>(converged) / (kSide * kSide);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  const std::pair<const char*, std::vector<Stage>> strategies[] = {
      {"ceres", {Stage::Ceres}},
      {"simplex,ceres", {Stage::Simplex, Stage::Ceres}},
      {"default", {Stage::Simplex, Stage::Ceres, Stage::Continuation}},
  };
  for (const auto& [name, stages] : strategies)
    for (int threads : {1, 2})
      benchmark::RegisterBenchmark(("basin_L10_32x32/" + std::string(name) + "/threads:" + std::to_string(threads)).c_str(),
                                   basin_map, stages, threads)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MeasureProcessCPUTime();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
