// The ceres stage: Levenberg-Marquardt on the residual vector in double, exact derivatives by
// ceres::Jet through the templated closed form (ceres_jet_cost.hpp).

#include "ceres_stage.hpp"

#include <algorithm>
#include <string>
#include <type_traits>
#include <variant>

#include <ceres/ceres.h>

#include "ceres_jet_cost.hpp"
#include "rounding_floor.hpp"
#include "stage.hpp"

namespace kirchhoff::solver_detail {

void levenberg_marquardt(ceres::Problem& problem, const SolveOptions& options, StageSummary& stage,
                         bool stop_at_floor) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = std::max(1, options.max_evaluations / 2);
  o.function_tolerance = options.ceres.function_tolerance;
  o.gradient_tolerance = options.ceres.gradient_tolerance;
  o.parameter_tolerance = options.ceres.parameter_tolerance;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.num_threads = 1;
  StopAtTheRoundingFloor at_the_floor(options.target_cost());
  if (stop_at_floor) o.callbacks.push_back(&at_the_floor);
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  stage.evaluations = summary.num_residual_evaluations + summary.num_jacobian_evaluations;
  if (!summary.iterations.empty()) stage.gradient_norm = summary.iterations.back().gradient_norm;
  if (summary.termination_type == ceres::NO_CONVERGENCE) stage.termination = Termination::MaxEvaluations;
  stage.message = summary.termination_type == ceres::USER_SUCCESS
                      ? "cost at its rounding floor below the tolerance (" + std::to_string(kRejectionsAtTheFloor) +
                            " steps rejected in a row)"
                      : summary.message;
}

std::vector<double> ceres_minimise(ceres::CostFunction* cost, std::vector<double> x, const SolveOptions& options,
                                   StageSummary& stage) {
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  levenberg_marquardt(problem, options, stage, /*stop_at_floor=*/true);
  return x;
}

std::vector<double> ceres_refine(const BoundaryProblem<double>& problem, std::vector<double> x,
                                 const SolveOptions& options, StageSummary& stage) {
  // The kind's sizes, known at compile time from its type (Ceres' sized cost functions need them).
  ceres::CostFunction* cost = std::visit(
      [&](const auto& end) -> ceres::CostFunction* {
        using End = std::decay_t<decltype(end)>;
        return new CeresJetCost<End::num_residuals, End::num_unknowns>(problem, options);
      },
      problem.problem().right);
  return ceres_minimise(cost, std::move(x), options, stage);
}

std::vector<double> ceres_stage(const StageInput<double>& in, const std::vector<double>& x, StageSummary& stage) {
  return ceres_refine(in.problem, x, in.options, stage);
}

}  // namespace kirchhoff::solver_detail
