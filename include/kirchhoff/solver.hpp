#pragma once
/// \file
/// The solve pipeline (paper Sec. 3, 4): stages chosen per problem (SolveOptions::stages), run in
/// order on the unknowns. The local stages
///   simplex  Nelder-Mead on the paper's cost |r|^2/2 (GSL nmsimplex2 in double, the generic
///            nelder_mead below at any other precision);
///   ceres    Levenberg-Marquardt on the residual vector with exact derivatives (ceres::Jet
///            through the templated closed form), always in double;
///   polish   Newton (minimum-norm Gauss-Newton steps) at the working precision, with a
///            central-difference Jacobian in that precision (step eps^(1/3); eps^(2/3) once a step
///            along it fails, for r that turns on a scale below eps^(1/3), as near the separatrix),
///            until the residual stops falling;
/// and the fallbacks, each run only where the unknowns are not yet at a root: continuation (a
/// homotopy from a short or straight rod), multiple-shooting and restarts (Stage).
/// Options and termination reasons: solve_options.hpp. A SolveSummary (Ceres style) reports every
/// stage with its termination; `Converged` is never set for a residual norm above the tolerance.

#include <chrono>
#include <new>
#include <limits>
#include <string>
#include <vector>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/problem_spec.hpp"
#include "kirchhoff/scalar.hpp"
#include "kirchhoff/shooting.hpp"
#include "kirchhoff/solve_options.hpp"

namespace kirchhoff {

/// The verdict of a solve.
enum class SolveStatus {
  Converged,     ///< residual_norm <= tolerance
  NotConverged,  ///< the stages ran, the residual stayed above the tolerance
  Failed,        ///< the residual cannot be evaluated at the result (bad start, divergence, degenerate geometry)
};
/// "converged", "not-converged", "failed".
std::string to_string(SolveStatus status);

/// One stage of a solve.
struct StageSummary {
  Stage stage = Stage::Simplex;  ///< which stage
  int evaluations = 0;       ///< residual (or cost) evaluations; a Ceres Jacobian counts as one
  double initial_cost = 0;   ///< |r|^2/2 when the stage started
  double final_cost = 0;     ///< |r|^2/2 when it stopped
  double seconds = 0;        ///< wall time
  Termination termination = Termination::NotEvaluable;  ///< why it stopped
  /// |J^T r| where the stage stopped, where it knows it (ceres, polish); NaN otherwise.
  double gradient_norm = std::numeric_limits<double>::quiet_NaN();
  std::string message;       ///< the minimiser's own words
};

/// The report of a solve (Ceres style): the verdict, the result and its residual, every stage.
/// Numbers in T are at the working precision of the solve; costs are |r|^2/2 in scaled units.
template <class T>
struct SolveSummary {
  SolveStatus status = SolveStatus::Failed;        ///< Converged exactly when residual_norm <= tolerance
  ProblemKind kind = ProblemKind::ClampedLoaded;   ///< of the problem solved
  int precision_bits = 53;                 ///< significand bits of T
  std::vector<std::string> unknown_names;  ///< in the order of `unknowns`
  std::vector<T> start;                    ///< where the first stage started
  std::vector<T> unknowns;                 ///< the result
  std::vector<T> residuals;                ///< at the result, in T
  T initial_cost{0};                       ///< |r|^2/2 at the start
  T cost{0};                               ///< |r|^2/2 at the result
  T residual_norm{0};                      ///< |r| at the result
  double tolerance = 0;                    ///< the target for residual_norm
  std::vector<StageSummary> stages;        ///< in the order they ran
  double seconds = 0;                      ///< all stages
  Termination termination = Termination::NotEvaluable;  ///< Converged exactly when status is
  /// |J^T r| at the result, computed when it did not converge (or with compute_rank); NaN otherwise.
  double gradient_norm = std::numeric_limits<double>::quiet_NaN();
  int jacobian_rank = -1;                  ///< numerical rank of dr/dx at the result (-1: not computed)
  int family_dimension = 0;                ///< unknowns - rank: dimension of the solutions through it
  std::string message;                     ///< why the status is what it is

  /// True when the result meets the tolerance (status Converged).
  bool IsSolutionUsable() const { return status == SolveStatus::Converged; }
  /// One line: status, cost from start to end, residual norm, evaluations, time.
  std::string BriefReport() const;
};

/// Solves the problem of `spec` with its solver options in the scalar T (set the Mpfr precision
/// before calling).
/// Throws InvalidInput for bad input; a solver that does not reach the tolerance returns
/// NotConverged, one that cannot evaluate the problem at all returns Failed.
template <class T>
SolveSummary<T> solve(const ProblemSpec& spec, const SolveOptions& options);
/// The same with the file's own solver options (spec.solver.options).
template <class T>
SolveSummary<T> solve(const ProblemSpec& spec) {
  return solve<T>(spec, spec.solver.options);
}

/// Solves `problem` from `start` (in the order of problem.unknown_names()) at the working
/// precision T. The stages that work in double solve the problem with every number rounded to
/// double (its double twin, built here; for T = double the problem itself). Throws InvalidInput as
/// solve(spec) does, and naming the field of a number beyond double's range.
template <class T>
SolveSummary<T> solve(const BoundaryProblem<T>& problem, const std::vector<T>& start, const SolveOptions& options);

/// The same with the double twin given: the problem of the stages that work in double (ceres,
/// continuation, multiple-shooting, restarts, a simplex followed by another stage). A problem read
/// from a file passes BoundaryProblem<double>(spec), read from the same decimal text, as
/// solve(spec) does: that twin is not always `problem` rounded to double (decimal -> T -> double
/// rounds twice, and a physical rod's EI = E pi r^4 / 4 and b = 1 / (1 + nu) are computed in
/// double), and a problem file's results are those of the twin read from its text.
template <class T>
SolveSummary<T> solve(const BoundaryProblem<T>& problem, const BoundaryProblem<double>& problem_double,
                      const std::vector<T>& start, const SolveOptions& options);

/// The shooting baseline: the same unknowns, start, residual (BoundaryProblem::end_residual) and
/// stages, with the state at L from a GSL rk8pd integration from the left end instead of the
/// closed form; Ceres gets central-difference derivatives. Double only ("polish" runs as ceres).
SolveSummary<double> solve_by_shooting(const BoundaryProblem<double>& problem, const std::vector<double>& start,
                                       const SolveOptions& options, const Rk8pdOptions& ivp = {});

/// The shooting baseline's residual at the unknowns x: the state at L from a GSL rk8pd
/// integration from the left end (initial_state, force), through end_residual. The independent
/// re-check of a closed-form solution. Throws where the integration fails.
std::vector<double> shooting_residual(const BoundaryProblem<double>& problem, const std::vector<double>& x,
                                      const Rk8pdOptions& ivp = {});

/// The high-precision shooting baseline: the same unknowns, start and residual, with the state at
/// L from the Taylor integration (ivp.hpp, TaylorIvp<T> with its default order and guard bits) at
/// the working precision of T. Only the `polish` stage (Newton at the working precision, as in
/// solve()) is run; `simplex` and `ceres` are the double-precision shooting baseline's business
/// (start from its result). Throws InvalidInput("solver.stages", ...) for other stages.
template <class T>
SolveSummary<T> solve_by_taylor_shooting(const BoundaryProblem<T>& problem, const std::vector<T>& start,
                                         const SolveOptions& options);

// ---------------------------------------------------------------------------------------------
// Generic stages (any T). The residual callback returns false where it cannot evaluate.

namespace detail {

/// Runs `fill(r)`, which writes n residuals to r; false where it throws (the closed form or the
/// integration rejects the iterate) or a residual is not finite. std::bad_alloc propagates: out of
/// memory is not an infeasible iterate.
template <class T, class Fill>
bool evaluates(Fill&& fill, T* r, int n) {
  try {
    fill(r);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception&) {
    return false;
  }
  for (int i = 0; i < n; ++i)
    if (!is_finite(r[i])) return false;
  return true;
}

/// Residual of a problem as a total function: false where it cannot be evaluated (evaluates).
template <class T>
bool try_residual(const BoundaryProblem<T>& problem, const std::vector<T>& x, std::vector<T>& r) {
  r.assign(problem.num_residuals(), T(0));
  return evaluates([&](T* out) { problem.template residual<T>(x.data(), out); }, r.data(), problem.num_residuals());
}

/// The relative step of a central-difference Jacobian.
enum class DifferenceStep {
  CubeRootEpsilon,        ///< eps^(1/3): error O(eps^(2/3)) where r is smooth on the scale of |x|
  TwoThirdsPowerEpsilon,  ///< eps^(2/3): error O(eps^(1/3)) (rounding), and r need only be smooth on
                          ///< that scale: near the separatrix r turns on a scale of 1/|J| (1.4e-12
                          ///< at the paper's branch at L = 100), below eps^(1/3) up to ~120 bits
};

/// Central-difference Jacobian in T of any residual `residual(x, r)` (false where it cannot be
/// evaluated) with m entries: step h max(1, |x_j|), h as `step` says.
template <class T, class Residual>
bool jacobian_of(const Residual& residual, int m, const std::vector<T>& x,
                 Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& J, int& evaluations,
                 DifferenceStep step = DifferenceStep::CubeRootEpsilon) {
  using std::abs;
  using std::cbrt;
  const int n = static_cast<int>(x.size());
  J.resize(m, n);
  const T h0 = step == DifferenceStep::CubeRootEpsilon ? T(cbrt(ScalarTraits<T>::epsilon()))
                                                      : T(cbrt(ScalarTraits<T>::epsilon() * ScalarTraits<T>::epsilon()));
  std::vector<T> xp = x, rp, rm;
  for (int j = 0; j < n; ++j) {
    const T h = h0 * std::max<T>(T(1), abs(x[j]));
    xp[j] = x[j] + h;
    const bool ok_p = residual(xp, rp);
    xp[j] = x[j] - h;
    const bool ok_m = residual(xp, rm);
    xp[j] = x[j];
    evaluations += 2;
    if (!ok_p || !ok_m) return false;
    for (int i = 0; i < m; ++i) J(i, j) = (rp[i] - rm[i]) / (2 * h);
  }
  return true;
}

/// Central-difference Jacobian of a problem's residual (jacobian_of).
template <class T>
bool jacobian(const BoundaryProblem<T>& problem, const std::vector<T>& x, Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& J, int& evaluations,
              DifferenceStep step = DifferenceStep::CubeRootEpsilon) {
  return jacobian_of(
      [&](const std::vector<T>& y, std::vector<T>& r) { return try_residual(problem, y, r); },
      problem.num_residuals(), x, J, evaluations, step);
}

template <class T>
T half_squared_norm(const std::vector<T>& r) {
  T sum(0);
  for (const T& ri : r) sum += ri * ri;
  return sum / 2;
}

/// Nelder-Mead (standard coefficients 1, 2, 1/2, 1/2) on cost(x) = |r(x)|^2/2, for T without
/// GSL. Stops at cost <= target_cost, a simplex diameter <= size_tolerance, or max_evaluations.
/// `stage.message` says which.
template <class T, class Cost>
std::vector<T> nelder_mead(const Cost& cost, std::vector<T> x0, const std::vector<T>& step,
                           const T& target_cost, const T& size_tolerance, int max_evaluations,
                           StageSummary& stage) {
  using std::abs;
  const std::size_t n = x0.size();
  std::vector<std::vector<T>> pts(n + 1, x0);
  std::vector<T> f(n + 1);
  int evals = 0;
  const auto eval = [&](const std::vector<T>& x) {
    ++evals;
    return cost(x);
  };
  for (std::size_t i = 0; i < n; ++i) pts[i + 1][i] += step[i];
  for (std::size_t i = 0; i <= n; ++i) f[i] = eval(pts[i]);
  stage.message = "maximum evaluations";
  while (evals < max_evaluations) {
    // order: best first
    std::vector<std::size_t> idx(n + 1);
    for (std::size_t i = 0; i <= n; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    std::vector<std::vector<T>> p2(n + 1);
    std::vector<T> f2(n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      p2[i] = pts[idx[i]];
      f2[i] = f[idx[i]];
    }
    pts.swap(p2);
    f.swap(f2);
    T diameter(0);
    for (std::size_t i = 1; i <= n; ++i)
      for (std::size_t j = 0; j < n; ++j) diameter = std::max<T>(diameter, abs(pts[i][j] - pts[0][j]));
    if (f[0] <= target_cost) {
      stage.message = "cost below target";
      break;
    }
    if (diameter <= size_tolerance) {
      stage.message = "simplex size below tolerance";
      break;
    }
    std::vector<T> centroid(n, T(0));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) centroid[j] += pts[i][j] / T(static_cast<double>(n));
    const auto along = [&](const T& t) {
      std::vector<T> x(n);
      for (std::size_t j = 0; j < n; ++j) x[j] = centroid[j] + t * (pts[n][j] - centroid[j]);
      return x;
    };
    const std::vector<T> xr = along(T(-1));
    const T fr = eval(xr);
    if (fr < f[0]) {
      const std::vector<T> xe = along(T(-2));
      const T fe = eval(xe);
      if (fe < fr) { pts[n] = xe; f[n] = fe; } else { pts[n] = xr; f[n] = fr; }
    } else if (fr < f[n - 1]) {
      pts[n] = xr;
      f[n] = fr;
    } else {
      const bool outside = fr < f[n];
      const std::vector<T> xc = along(outside ? T(-0.5) : T(0.5));
      const T fc = eval(xc);
      if (fc < (outside ? fr : f[n])) {
        pts[n] = xc;
        f[n] = fc;
      } else {  // shrink towards the best
        for (std::size_t i = 1; i <= n; ++i) {
          for (std::size_t j = 0; j < n; ++j) pts[i][j] = pts[0][j] + (pts[i][j] - pts[0][j]) / 2;
          f[i] = eval(pts[i]);
        }
      }
    }
  }
  stage.evaluations = evals;
  std::size_t best = 0;
  for (std::size_t i = 1; i <= n; ++i)
    if (f[i] < f[best]) best = i;
  return pts[best];
}

}  // namespace detail

}  // namespace kirchhoff
