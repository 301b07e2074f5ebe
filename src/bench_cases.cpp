// The core benchmarks, registered programmatically (see bench_cases.hpp).
#include "bench_cases.hpp"

#include <benchmark/benchmark.h>

#include <optional>
#include <vector>

#if __has_include("kirchhoff/shooting.hpp")
#include "kirchhoff/shooting.hpp"
#define KIRCHHOFF_BENCH_HAS_SHOOTING 1
#endif

namespace kirchhoff::bench_cases {

namespace {

/// ClosedFormRod<T>::state(L) on the paper's rod; `bits` > 0 runs Mpfr at that precision.
template <class T>
void eval_at_length(benchmark::State& state, int bits) {
  std::optional<MpfrPrecisionGuard> precision;
  if (bits > 0) precision.emplace(bits);
  const ClosedFormRod<T> rod(paper_rod_parameters<T>());
  const T length = to_scalar<T>(kPaperLength);
  for (auto _ : state) {
    RodState<T> at_end = rod.state(length);
    benchmark::DoNotOptimize(at_end);
  }
}

#ifdef KIRCHHOFF_BENCH_HAS_SHOOTING
/// The state at L by GSL's rk8pd at relative tolerance 1e-12, started from the closed form's
/// state at s = 0 (R, d1, d2, d3, M in XYZ) under the internal force F e_Z.
void shoot_at_length(benchmark::State& state) {
  const RodParameters<double> parameters = paper_rod_parameters<double>();
  const RodState<double> start = ClosedFormRod<double>(parameters).state(0.0);
  const RodIvpState<double> y0{start.R, start.d1, start.d2, start.d3, start.M};
  const Vec3<double> force(0, 0, parameters.F);
  const std::vector<double> s_out{to_scalar<double>(kPaperLength)};
  Rk8pdOptions options;
  options.rel_tol = 1e-12;
  for (auto _ : state) {
    std::vector<RodIvpState<double>> at_end = integrate_rk8pd(y0, force, parameters.twist_ratio, s_out, options);
    benchmark::DoNotOptimize(at_end);
  }
}
#endif

}  // namespace

void register_core_benchmarks() {
  benchmark::RegisterBenchmark("eval_at_L/double", [](benchmark::State& s) { eval_at_length<double>(s, 0); })
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("eval_at_L/mpfr256", [](benchmark::State& s) { eval_at_length<Mpfr>(s, 256); })
      ->Unit(benchmark::kNanosecond);
#ifdef KIRCHHOFF_BENCH_HAS_SHOOTING
  benchmark::RegisterBenchmark("shoot_at_L/rk8pd_1e-12", shoot_at_length)->Unit(benchmark::kNanosecond);
#endif
  // HOOK solve/double, solve/mpfr256, solve/shooting: register here once the solvers exist.
}

}  // namespace kirchhoff::bench_cases
