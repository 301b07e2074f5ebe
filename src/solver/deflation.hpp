#pragma once
// Deflation (Farrell, Birkisson & Funke 2015; SolveOptions::deflated_roots): the minimisers of the
// simplex and ceres stages see m(x) r(x) instead of r(x), with m(x) = prod_i (1 / |x - x_i|^2 +
// shift) over the known roots x_i, so that they are pushed away from those roots. m is 1 without
// roots and grows without bound at each of them; far from them it tends to shift^(roots).

#include <limits>
#include <vector>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::solver_detail {

/// The deflation factor m(x) of options.deflated_roots (1 without roots); S may be a ceres::Jet.
template <class S>
S deflation_factor(const S* x, const SolveOptions& options) {
  S m(1);
  for (const std::vector<double>& root : options.deflated_roots) {
    S distance2(0);
    for (std::size_t j = 0; j < root.size(); ++j) distance2 += (x[j] - root[j]) * (x[j] - root[j]);
    m *= S(1) / distance2 + S(options.deflation_shift);
  }
  return m;
}

/// The cost the minimisers see, m(x)^2 |r(x)|^2 / 2 (|r|^2 / 2 without deflated roots);
/// +infinity where the residual cannot be evaluated.
template <class T>
T cost_or_infinity(const BoundaryProblem<T>& problem, const std::vector<T>& x, const SolveOptions& options) {
  std::vector<T> r;
  if (!detail::try_residual(problem, x, r)) return T(std::numeric_limits<double>::infinity());
  if (options.deflated_roots.empty()) return detail::half_squared_norm(r);
  const T m = deflation_factor(x.data(), options);
  return m * m * detail::half_squared_norm(r);
}

}  // namespace kirchhoff::solver_detail
