#pragma once
// What the stages of the pipeline share: a stage's input and its runner's signature, the lookup of
// a stage's runner in the stage table (stage_table.cpp), the adapter of a double-precision stage
// to the working precision, the timing wrapper run_stage, and the judgements every stage makes
// alike (classify, diverged, already_at_root).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Dense>
#include <boost/multiprecision/eigen.hpp>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/scalar.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::solver_detail {

/// What a stage runs on. `problem` is at the working precision T; `problem_double` is its double
/// twin, the problem of every stage that works in double (ceres, continuation, multiple-shooting,
/// restarts, and a simplex followed by another stage).
template <class T>
struct StageInput {
  const BoundaryProblem<T>& problem;              ///< at the working precision
  const BoundaryProblem<double>& problem_double;  ///< the double twin
  const std::vector<T>& start;                    ///< the solve's start (restarts scatter about it)
  const SolveOptions& options;                    ///< the solve's options
  bool last;                                      ///< the pipeline's last stage
};

/// A stage: from the unknowns x (scaled units), the unknowns where it stopped. It sets
/// stage.evaluations and stage.message, and stage.termination = MaxEvaluations where its own
/// budget ran out; run_stage classifies the rest.
template <class T>
using StageRunner = std::vector<T> (*)(const StageInput<T>& in, const std::vector<T>& x, StageSummary& stage);

/// A stage that works in double on the double twin (StageInput<double>: `problem` is the twin).
using DoubleStageRunner = StageRunner<double>;

/// The runner of `stage` from the stage table; nullptr for a value that is not in it.
template <class T>
StageRunner<T> stage_runner(Stage stage);

/// x at the working precision T from double (exact).
template <class T>
std::vector<T> convert(const std::vector<double>& x) {
  std::vector<T> out;
  for (double v : x) out.push_back(T(v));
  return out;
}

/// A double-precision stage at the working precision T: x and the start rounded to double, the
/// result converted back (for T = double, x itself and no copy of the start).
template <class T, DoubleStageRunner run>
std::vector<T> in_double(const StageInput<T>& in, const std::vector<T>& x, StageSummary& stage) {
  if constexpr (std::is_same_v<T, double>) {
    const StageInput<double> twin{in.problem_double, in.problem_double, in.start, in.options, in.last};
    return run(twin, x, stage);
  } else {
    const std::vector<double> start = to_doubles(in.start);
    const StageInput<double> twin{in.problem_double, in.problem_double, start, in.options, in.last};
    return convert<T>(run(twin, to_doubles(x), stage));
  }
}

template <class T>
using MatrixT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using VectorT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// |r|.
template <class T>
T norm(const std::vector<T>& r) {
  using std::sqrt;
  return sqrt(2 * detail::half_squared_norm(r));
}

/// |J^T r|, the gradient of the cost |r|^2/2, in double.
template <class T>
double gradient_norm(const MatrixT<T>& J, const std::vector<T>& r) {
  VectorT<T> rv(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) rv[i] = r[i];
  const VectorT<T> g = J.transpose() * rv;
  double sum = 0;
  for (int i = 0; i < g.size(); ++i) sum += to_double(g[i]) * to_double(g[i]);
  return std::sqrt(sum);
}

/// True when some unknown is not finite or beyond the divergence bound.
template <class T>
bool diverged(const std::vector<T>& x, double bound) {
  for (const T& v : x)
    if (!(std::abs(to_double(v)) <= bound)) return true;
  return false;
}

/// The termination of a stage or solve from where it stopped (the one classification).
inline Termination classify(bool evaluable, bool out_of_bounds, double cost, double target_cost, bool budget_spent) {
  if (out_of_bounds) return Termination::Diverged;
  if (!evaluable) return Termination::NotEvaluable;
  if (cost <= target_cost) return Termination::Converged;
  return budget_spent ? Termination::MaxEvaluations : Termination::Stalled;
}

/// True (and the stage told so: Converged, `message`) where x is already at a root as far as
/// double tells, |r| <= max(threshold, tolerance): a fallback stage then leaves x as it is, so that
/// it never moves a converged result, nor one a later polish finishes at a higher precision.
inline bool already_at_root(const BoundaryProblem<double>& problem, const std::vector<double>& x, double threshold,
                            const SolveOptions& options, const char* message, StageSummary& stage) {
  std::vector<double> r;
  if (!(detail::try_residual(problem, x, r) &&
        std::sqrt(2 * detail::half_squared_norm(r)) <= std::max(threshold, options.tolerance)))
    return false;
  stage.termination = Termination::Converged;
  stage.message = message;
  return true;
}

/// Runs `body(stage)` as stage `which` from x with cost function `cost`: timing, costs, and the
/// termination (classify: converged at options.target_cost(), budget spent at options.budget).
template <class T, class Cost, class Body>
StageSummary run_stage(Stage which, std::vector<T>& x, const Cost& cost, const SolveOptions& options, Body&& body) {
  StageSummary stage;
  stage.stage = which;
  stage.initial_cost = to_double(cost(x));
  stage.termination = Termination::Stalled;  // a body sets MaxEvaluations when its own budget ran out
  const auto ts = Clock::now();
  x = body(stage);
  stage.seconds = seconds_since(ts);
  stage.final_cost = to_double(cost(x));
  const bool budget_spent =
      stage.evaluations >= options.budget(which) || stage.termination == Termination::MaxEvaluations;
  stage.termination = classify(std::isfinite(stage.final_cost), diverged(x, options.divergence_bound),
                               stage.final_cost, options.target_cost(), budget_spent);
  return stage;
}

}  // namespace kirchhoff::solver_detail

/// Applies X to each scalar type the library is compiled for (explicit instantiations).
#define KIRCHHOFF_FOR_EACH_SCALAR(X) X(double) X(long double) X(Binary128) X(Mpfr)
