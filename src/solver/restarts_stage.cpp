// The restarts stage: the local stages (simplex, ceres, in double) from further starts scattered
// about the solve's start, until one converges; the last resort of the default pipeline, for starts
// that end in a local minimum of |r|. Runs only where the unknowns are not yet at a root.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "kirchhoff/solver.hpp"
#include "deflation.hpp"
#include "stage.hpp"

namespace kirchhoff::solver_detail {

namespace {

/// The restart points of RestartOptions about `start`, in order.
std::vector<std::vector<double>> restart_points(const std::vector<double>& start, int count) {
  std::mt19937_64 random(20261217);  // fixed: the same starts on every run
  std::normal_distribution<double> normal;
  std::vector<std::vector<double>> points(static_cast<std::size_t>(count), start);
  for (int k = 0; k < count; ++k) {
    const double scale = 3 * k < count ? 0.3 : (3 * k < 2 * count ? 1.0 : 3.0);
    for (double& v : points[static_cast<std::size_t>(k)]) v += scale * normal(random) * (1 + std::abs(v));
  }
  return points;
}

}  // namespace

std::vector<double> restarts_stage(const StageInput<double>& in, const std::vector<double>& x, StageSummary& stage) {
  const BoundaryProblem<double>& problem = in.problem;
  const SolveOptions& options = in.options;
  const RestartOptions& o = options.restarts;
  if (already_at_root(problem, x, o.at_root_tolerance, options,
                      "already at a root (|r| <= at_root_tolerance in double): no restart", stage))
    return x;
  SolveOptions local = options;
  local.stages = {Stage::Simplex, Stage::Ceres};
  local.tolerance = std::max(options.tolerance, o.at_root_tolerance);
  local.compute_rank = false;
  std::vector<double> best = x;
  double best_cost = cost_or_infinity(problem, x, options);
  int tried = 0;
  for (const std::vector<double>& from : restart_points(in.start, o.starts)) {
    const int left = o.max_evaluations - stage.evaluations;
    if (left <= 0) {
      stage.termination = Termination::MaxEvaluations;
      break;
    }
    local.max_evaluations = std::min(options.max_evaluations, std::max(1, left / 2));  // each of its two stages
    ++tried;
    const SolveSummary<double> s = solve(problem, from, local);
    for (const StageSummary& st : s.stages) stage.evaluations += st.evaluations;
    if (s.status == SolveStatus::Converged) {
      stage.message = "start " + std::to_string(tried) + " of " + std::to_string(o.starts) + " converged";
      return s.unknowns;
    }
    const double c = cost_or_infinity(problem, s.unknowns, options);
    if (c < best_cost) best_cost = c, best = s.unknowns;
  }
  stage.message = std::to_string(tried) + " of " + std::to_string(o.starts) + " starts tried, none converged";
  return best;
}

}  // namespace kirchhoff::solver_detail
