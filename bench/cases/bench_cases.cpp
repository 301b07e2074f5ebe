// The core benchmarks, registered programmatically (see bench_cases.hpp).
#include "bench_cases/bench_cases.hpp"
#include "kirchhoff/paper_example.hpp"

#include <benchmark/benchmark.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "kirchhoff/detail/carlson.hpp"
#include "kirchhoff/solver.hpp"

#if __has_include("kirchhoff/shooting.hpp")
#include "kirchhoff/shooting.hpp"
#define KIRCHHOFF_BENCH_HAS_SHOOTING 1
#endif

namespace kirchhoff::bench_cases {

namespace {

/// ClosedFormRod<T>::state(L) on the paper's rod; `bits` > 0 runs Mpfr at that precision, with
/// the given engine (MpfrEngine::carlson: the generic Carlson path with MPFR's atan and sin_cos).
template <class T>
void eval_at_length(benchmark::State& state, int bits, MpfrEngine engine = MpfrEngine::fast) {
  std::optional<MpfrPrecisionGuard> precision;
  if (bits > 0) precision.emplace(bits);
  const MpfrEngineGuard engine_guard(engine);
  const ClosedFormRod<T> rod(paper_rod_parameters<T>());
  const T length = to_scalar<T>(kPaperLength);
  for (auto _ : state) {
    RodState<T> at_end = rod.state(length);
    benchmark::DoNotOptimize(at_end);
  }
}

/// The ClosedFormRod<Mpfr> constructor on the paper's rod at `bits` (cubic roots, K, the complete
/// D and Pi, the theta series' coefficients) on the given engine.
void rod_construction(benchmark::State& state, int bits, MpfrEngine engine) {
  const MpfrPrecisionGuard precision(bits);
  const MpfrEngineGuard engine_guard(engine);
  const RodParameters<Mpfr> parameters = paper_rod_parameters<Mpfr>();
  for (auto _ : state) {
    ClosedFormRod<Mpfr> rod(parameters);
    benchmark::DoNotOptimize(rod);
  }
}

/// RF and RJ of one complete-Pi-like argument set, RF(0.2, 0.3, 1) and RJ(0.2, 0.3, 1, 0.7), at
/// `bits`: the fast engine (Arb from kArbCarlsonBits on) or the Carlson duplication loop.
void carlson_pair(benchmark::State& state, int bits, MpfrEngine engine) {
  const MpfrPrecisionGuard precision(bits);
  const MpfrEngineGuard engine_guard(engine);
  const Mpfr x("0.2"), y("0.3"), z(1), p("0.7");
  for (auto _ : state) {
    detail::CarlsonValues<Mpfr, 1> values = detail::carlson_rf_rj<Mpfr, 1>(x, y, z, {p});
    benchmark::DoNotOptimize(values);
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


/// The paper's problem (Sec. 4, Table 1) at L = 10 from the paper's start (M3, P) = (-2, -2).
ProblemSpec paper_problem_l10() { return paper_example("10", "-2", "-2"); }

SolveOptions solve_options(std::vector<Stage> stages, double tolerance) {
  SolveOptions options;
  options.stages = std::move(stages);
  options.tolerance = tolerance;
  return options;
}

/// solve<T> of the paper's problem from the paper's start; `bits` > 0 runs Mpfr at that precision.
template <class T>
void solve_paper(benchmark::State& state, int bits, const SolveOptions& options) {
  std::optional<MpfrPrecisionGuard> precision;
  if (bits > 0) precision.emplace(bits);
  const ProblemSpec spec = paper_problem_l10();
  const BoundaryProblem<T> problem(spec);
  const BoundaryProblem<double> problem_double(spec);
  for (auto _ : state) {
    SolveSummary<T> summary = solve<T>(problem, problem_double, problem.start(), options);
    if (summary.status != SolveStatus::Converged) {
      state.SkipWithError(("not converged: " + summary.BriefReport()).c_str());
      break;
    }
    benchmark::DoNotOptimize(summary);
  }
}

/// The shooting baseline (GSL rk8pd at 1e-12, central-difference Ceres) from the paper's start.
void solve_paper_shooting(benchmark::State& state, const SolveOptions& options) {
  const BoundaryProblem<double> problem(paper_problem_l10());
  Rk8pdOptions ivp;
  ivp.rel_tol = 1e-12;
  for (auto _ : state) {
    SolveSummary<double> summary = solve_by_shooting(problem, problem.start(), options, ivp);
    if (summary.status != SolveStatus::Converged) {
      state.SkipWithError(("not converged: " + summary.BriefReport()).c_str());
      break;
    }
    benchmark::DoNotOptimize(summary);
  }
}

/// The Ceres stage alone (double, exact Jet derivatives), started from the simplex stage's result
/// from the paper's start (computed once, outside the timing).
void ceres_stage_double(benchmark::State& state) {
  const BoundaryProblem<double> problem(paper_problem_l10());
  const SolveSummary<double> simplex = solve(problem, problem.start(), solve_options({Stage::Simplex}, 1e-12));
  const SolveOptions ceres = solve_options({Stage::Ceres}, 1e-12);
  for (auto _ : state) {
    SolveSummary<double> summary = solve(problem, simplex.unknowns, ceres);
    if (summary.status != SolveStatus::Converged) {
      state.SkipWithError(("not converged: " + summary.BriefReport()).c_str());
      break;
    }
    benchmark::DoNotOptimize(summary);
  }
}

/// Registers `case_of` at each of `bits` twice: "<prefix><bits>" on the fast engine and
/// "<prefix><bits><carlson_suffix>" on the Carlson engine.
template <class Case>
void register_engine_pairs(const std::string& prefix, const std::string& carlson_suffix,
                           std::initializer_list<int> bits_list, benchmark::TimeUnit unit, Case case_of) {
  for (const int bits : bits_list) {
    const std::string name = prefix + std::to_string(bits);
    benchmark::RegisterBenchmark(name.c_str(), [bits, case_of](benchmark::State& s) {
      case_of(s, bits, MpfrEngine::fast);
    })->Unit(unit);
    benchmark::RegisterBenchmark((name + carlson_suffix).c_str(), [bits, case_of](benchmark::State& s) {
      case_of(s, bits, MpfrEngine::carlson);
    })->Unit(unit);
  }
}

}  // namespace

void register_core_benchmarks() {
  benchmark::RegisterBenchmark("eval_at_L/double", [](benchmark::State& s) { eval_at_length<double>(s, 0); })
      ->Unit(benchmark::kNanosecond);
  // Each MPFR case twice, at each precision: the fast engine (theta series, Arb's atan2 / sin_cos,
  // the complete Pi by the AGM, Arb's RF and RJ from kArbCarlsonBits = 512 on) and the Carlson
  // path (the generic one, for any precision), so that their ratio is measured in one run.
  register_engine_pairs("eval_at_L/mpfr", "_carlson", {256, 1024}, benchmark::kNanosecond,
                        [](benchmark::State& s, int bits, MpfrEngine engine) { eval_at_length<Mpfr>(s, bits, engine); });
  register_engine_pairs("rod/mpfr", "_carlson", {256, 1024, 4096}, benchmark::kMicrosecond, rod_construction);
  register_engine_pairs("carlson_rf_rj/mpfr", "_loop", {256, 512, 1024, 4096}, benchmark::kMicrosecond, carlson_pair);
#ifdef KIRCHHOFF_BENCH_HAS_SHOOTING
  benchmark::RegisterBenchmark("shoot_at_L/rk8pd_1e-12", shoot_at_length)->Unit(benchmark::kNanosecond);
#endif
  // The full pipeline on the paper's problem at L = 10 from the paper's start (-2, -2).
  benchmark::RegisterBenchmark("solve/double", [](benchmark::State& s) {
    solve_paper<double>(s, 0, solve_options({Stage::Simplex, Stage::Ceres}, 1e-12));
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("solve/mpfr256", [](benchmark::State& s) {
    solve_paper<Mpfr>(s, 256, solve_options({Stage::Simplex, Stage::Ceres, Stage::Polish}, 1e-70));
  })->Unit(benchmark::kMicrosecond);
  // The shooting baseline: the same problem, start (-2, -2), stages simplex,ceres and tolerance.
  benchmark::RegisterBenchmark("solve/shooting", [](benchmark::State& s) {
    solve_paper_shooting(s, solve_options({Stage::Simplex, Stage::Ceres}, 1e-12));
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ceres_stage/double", ceres_stage_double)->Unit(benchmark::kMicrosecond);
}

}  // namespace kirchhoff::bench_cases
