// `kirchhoff bench [--json]`: in-process timings (Google Benchmark), medians of repetitions.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench_cases/bench_cases.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "formats/result_json.hpp"

namespace kirchhoff::cli {

namespace {

constexpr int kRepetitions = 10;
constexpr const char* kMinSecondsPerRepetition = "0.05";

struct BenchOptions {
  bool json = false;
  std::string filter;  ///< Google Benchmark's --benchmark_filter (a regular expression); empty: all
};

/// Keeps the median aggregate of every benchmark and prints nothing.
class MedianCollector : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) throw std::runtime_error(run.benchmark_name() + ": " + run.error_message);
      if (run.run_type != Run::RT_Aggregate || run.aggregate_name != "median") continue;
      medians_.push_back({run.run_name.str(), run.GetAdjustedRealTime() * nanoseconds_per(run.time_unit),
                          static_cast<int>(run.repetitions)});
    }
  }
  const std::vector<io::BenchmarkMedian>& medians() const { return medians_; }

 private:
  static double nanoseconds_per(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kSecond: return 1e9;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kMicrosecond: return 1e3;
      default: return 1;
    }
  }
  std::vector<io::BenchmarkMedian> medians_;
};

int run_bench(const BenchOptions& options) {
  std::string program = "kirchhoff";
  std::string repetitions = "--benchmark_repetitions=" + std::to_string(kRepetitions);
  std::string min_time = std::string("--benchmark_min_time=") + kMinSecondsPerRepetition;
  std::string aggregates = "--benchmark_report_aggregates_only=true";
  std::string filter = "--benchmark_filter=" + (options.filter.empty() ? std::string(".") : options.filter);
  std::vector<char*> argv{program.data(), repetitions.data(), min_time.data(), aggregates.data(), filter.data(),
                          nullptr};
  int argc = static_cast<int>(argv.size()) - 1;
  benchmark::Initialize(&argc, argv.data());
  bench_cases::register_core_benchmarks();
  MedianCollector collector;
  benchmark::RunSpecifiedBenchmarks(&collector);
  benchmark::Shutdown();

  const nlohmann::ordered_json result = io::bench_result_json(collector.medians());
  if (options.json) {
    io::print_json(std::cout, result);
  } else {
    std::printf("%-28s %16s %12s\n", "benchmark", "median (ns)", "repetitions");
    for (const io::BenchmarkMedian& median : collector.medians())
      std::printf("%-28s %16.1f %12d\n", median.name.c_str(), median.median_ns, median.repetitions);
  }
  return kExitSuccess;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* command = app.add_subcommand("bench", "in-process timings of the core operations (medians)");
  add_json_flag(*command, options->json);
  command->add_option("--benchmark_filter", options->filter, "run only the benchmarks whose name matches this regex");
  return {command, [options] { return run_reporting_errors(options->json, [&] { return run_bench(*options); }); }};
}

}  // namespace kirchhoff::cli
