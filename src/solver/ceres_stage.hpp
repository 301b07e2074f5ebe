#pragma once
// Levenberg-Marquardt by Ceres in double: the ceres stage's minimiser, and that of the homotopy's
// correctors, the multiple-shooting stage and the shooting baseline.

#include <vector>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"

namespace ceres {
class CostFunction;
class Problem;
}  // namespace ceres

namespace kirchhoff::solver_detail {

/// Levenberg-Marquardt on a Ceres problem with the ceres stage's options (at most
/// max(1, max_evaluations / 2) iterations: each takes a residual and a Jacobian evaluation); sets
/// the stage's evaluations, gradient norm, termination (MaxEvaluations where the iterations ran
/// out) and message. With `stop_at_floor`, it stops once the cost (|r|^2 / 2) is at its rounding
/// floor below the stage's target (rounding_floor.hpp).
void levenberg_marquardt(ceres::Problem& problem, const SolveOptions& options, StageSummary& stage,
                         bool stop_at_floor = false);

/// Levenberg-Marquardt on one residual block (`cost` is taken over by Ceres), stopping at the
/// rounding floor; the unknowns where it stopped.
std::vector<double> ceres_minimise(ceres::CostFunction* cost, std::vector<double> x, const SolveOptions& options,
                                   StageSummary& stage);

/// Levenberg-Marquardt on the problem's residual (deflated where roots are given) with exact Jet
/// derivatives (ceres_jet_cost.hpp), from x.
std::vector<double> ceres_refine(const BoundaryProblem<double>& problem, std::vector<double> x,
                                 const SolveOptions& options, StageSummary& stage);

}  // namespace kirchhoff::solver_detail
