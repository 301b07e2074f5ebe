#pragma once
// Newton at the working precision: minimum-norm Gauss-Newton steps with a central-difference
// Jacobian in that precision, halved until |r| falls, until |r| stops falling. The polish stage's
// (on the closed form's residual) and the Taylor shooting baseline's.

#include <algorithm>
#include <vector>

#include <Eigen/Dense>
#include <boost/multiprecision/eigen.hpp>

#include "kirchhoff/scalar.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"
#include "stage.hpp"

namespace kirchhoff::solver_detail {

/// Newton at the working precision on any residual `residual(x, r)` with m entries (false where
/// it cannot be evaluated): the closed form's (solve) and the Taylor shooting's. Holds to
/// options.max_evaluations: no step is begun that its Jacobian (2 n evaluations) and one trial
/// would take past it, and no halving past it.
template <class T, class Residual>
std::vector<T> newton_polish(const Residual& residual, int m, std::vector<T> x, const SolveOptions& options,
                             StageSummary& stage) {
  using std::abs;
  const PolishOptions& o = options.polish;
  std::vector<T> r;
  int evals = 1;
  if (!residual(x, r)) {
    stage.message = "residual not evaluable at the start";
    stage.evaluations = evals;
    return x;
  }
  T current = norm(r);
  stage.message = "residual stopped decreasing";
  // The Jacobian's step: eps^(1/3), accurate where r is smooth on that scale and robust to a noisy
  // r (a Taylor-integrated state in double); where a step along it does not lower |r|, eps^(2/3)
  // from then on: near the separatrix r turns on a scale 1/|J| below eps^(1/3) (1.4e-12 at the
  // paper's branch at L = 100, against eps^(1/3) = 5.8e-12 at 113 bits), where the difference
  // quotient over the longer step is no longer the derivative.
  detail::DifferenceStep difference_step = detail::DifferenceStep::CubeRootEpsilon;
  const int step_evaluations = 2 * static_cast<int>(x.size()) + 1;  // a Jacobian and one trial
  bool budget_spent = false;
  for (int iteration = 0; iteration < o.max_iterations; ++iteration) {
    if (evals + step_evaluations > options.max_evaluations) {
      budget_spent = true;
      break;
    }
    if (current == 0) {
      stage.message = "residual exactly zero";
      break;
    }
    MatrixT<T> J;
    if (!detail::jacobian_of(residual, m, x, J, evals, difference_step)) {
      stage.message = "Jacobian not evaluable";
      break;
    }
    stage.gradient_norm = gradient_norm(J, r);
    VectorT<T> rv(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) rv[i] = r[i];
    // Minimum-norm Gauss-Newton step: Newton for square systems, the nearest member of the
    // solution family for under-determined ones (clamped-position).
    const VectorT<T> dx = J.completeOrthogonalDecomposition().solve(rv);
    // A step below a few ulps of x cannot lower |r|: the residual is at its rounding floor, and the
    // halvings below would only spend evaluations.
    bool below_precision = true;
    for (std::size_t j = 0; j < x.size(); ++j)
      if (abs(dx[j]) > T(o.step_floor_ulps) * ScalarTraits<T>::epsilon() * std::max<T>(T(1), T(abs(x[j]))))
        below_precision = false;
    if (below_precision) {
      stage.message = "step below the working precision";
      break;
    }
    bool improved = false;
    T t(1);
    for (int halving = 0; halving <= o.max_halvings && evals < options.max_evaluations; ++halving, t /= 2) {
      std::vector<T> trial = x;
      for (std::size_t j = 0; j < x.size(); ++j) trial[j] -= t * dx[j];
      std::vector<T> rt;
      ++evals;
      if (!residual(trial, rt)) continue;
      const T trial_norm = norm(rt);
      if (trial_norm < current) {
        x = trial;
        r = rt;
        current = trial_norm;
        improved = true;
        break;
      }
    }
    if (!improved) {
      if (difference_step == detail::DifferenceStep::TwoThirdsPowerEpsilon) break;
      difference_step = detail::DifferenceStep::TwoThirdsPowerEpsilon;
    }
  }
  if (budget_spent || evals >= options.max_evaluations) {
    stage.message = "maximum evaluations";
    stage.termination = Termination::MaxEvaluations;
  }
  stage.evaluations = evals;
  return x;
}

}  // namespace kirchhoff::solver_detail
