#pragma once
// Nelder-Mead in double by GSL (nmsimplex2): the simplex stage's minimiser in double, and the
// shooting baseline's.

#include <functional>
#include <vector>

#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::solver_detail {

/// A cost in double; +infinity (or any non-finite value) where it cannot be evaluated.
using CostFunction = std::function<double(const std::vector<double>&)>;

/// GSL's nmsimplex2 on `cost` from x0, initial steps max(min_step, step_fraction |x_j|) (options).
/// Stops at a cost <= target_cost, a simplex size <= size_tolerance, max_evaluations, or where GSL
/// cannot improve the simplex; `stage.evaluations` and `stage.message` say how many and which.
std::vector<double> simplex_gsl(const CostFunction& cost, const std::vector<double>& x0, double target_cost,
                                double size_tolerance, int max_evaluations, const SimplexOptions& options,
                                StageSummary& stage);

}  // namespace kirchhoff::solver_detail
