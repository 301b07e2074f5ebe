#pragma once
// A solve's summary: what is known before its stages run, and the verdict once they have (the one
// place that decides the status, termination and message of a solve).

#include <cstdio>
#include <limits>
#include <vector>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/scalar.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"
#include "rank.hpp"
#include "stage.hpp"

namespace kirchhoff::solver_detail {

/// A summary before its stages run: the problem's kind and unknowns, the start, the tolerance.
template <class T>
SolveSummary<T> summary_before_stages(const BoundaryProblem<T>& problem, const std::vector<T>& start,
                                      const SolveOptions& options) {
  SolveSummary<T> out;
  out.kind = problem.kind();
  out.precision_bits = ScalarTraits<T>::bits();
  out.unknown_names = problem.unknown_names();
  out.start = start;
  out.tolerance = options.tolerance;
  return out;
}

/// Status, termination, cost, gradient and rank of a finished solve (the one place that decides
/// them); Converged only for |r| <= tolerance. `jacobian_at`: J at the result into its arguments,
/// false where it cannot be evaluated (nullptr: not available, e.g. shooting).
template <class T, class JacobianAt>
void finish_summary(SolveSummary<T>& out, bool evaluable, const std::vector<T>& r, int unknowns,
                    const SolveOptions& options, JacobianAt&& jacobian_at) {
  const bool out_of_bounds = diverged(out.unknowns, options.divergence_bound);
  if (evaluable) {
    out.residuals = r;
    out.cost = detail::half_squared_norm(r);
    out.residual_norm = norm(r);
  } else {
    out.cost = out.residual_norm = T(std::numeric_limits<double>::infinity());
  }
  const bool converged = evaluable && !out_of_bounds && out.residual_norm <= T(options.tolerance);
  const bool budget_spent = !out.stages.empty() && out.stages.back().termination == Termination::MaxEvaluations;
  out.termination = converged ? Termination::Converged
                              : classify(evaluable, out_of_bounds, to_double(out.cost), -1.0, budget_spent);
  if (evaluable && (options.compute_rank || !converged)) {
    MatrixT<T> J;
    if (jacobian_at(J)) {
      out.gradient_norm = gradient_norm(J, r);
      if (options.compute_rank) {
        out.jacobian_rank = numerical_rank(J, options.rank_threshold);
        out.family_dimension = unknowns - out.jacobian_rank;
      }
    }
  }
  char detail[160];
  switch (out.termination) {
    case Termination::Converged:
      out.status = SolveStatus::Converged;
      out.message = "residual norm within the tolerance";
      return;
    case Termination::NotEvaluable:
      out.status = SolveStatus::Failed;
      out.message = "the residual cannot be evaluated at the result";
      return;
    case Termination::Diverged:
      // Failed where the point reached cannot even be evaluated (nothing about it can be reported).
      out.status = evaluable ? SolveStatus::NotConverged : SolveStatus::Failed;
      std::snprintf(detail, sizeof detail, "diverged: an unknown left |x| <= %.3g%s", options.divergence_bound,
                    evaluable ? "" : "; the residual cannot be evaluated there");
      break;
    case Termination::MaxEvaluations:
      out.status = SolveStatus::NotConverged;
      std::snprintf(detail, sizeof detail, "maximum evaluations reached with |r| = %.3e above the tolerance",
                    to_double(out.residual_norm));
      break;
    case Termination::Stalled:
      out.status = SolveStatus::NotConverged;
      std::snprintf(detail, sizeof detail,
                    "stalled: |r| = %.3e above the tolerance stopped falling (gradient norm %.3e: a local minimum "
                    "of |r| if small, else the rounding floor)",
                    to_double(out.residual_norm), out.gradient_norm);
      break;
  }
  out.message = detail;
}

}  // namespace kirchhoff::solver_detail
