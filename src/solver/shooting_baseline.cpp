// The shooting baselines: the same unknowns, start and residual (BoundaryProblem::end_residual)
// with the state at L from an integration from the left end instead of the closed form. In double
// by GSL's rk8pd (simplex by GSL, every other stage Levenberg-Marquardt with central-difference
// derivatives); at any precision by the Taylor integration of ivp.hpp (Newton only).

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/shooting.hpp"
#include "kirchhoff/solver.hpp"
#include "ceres_stage.hpp"
#include "polish.hpp"
#include "simplex.hpp"
#include "stage.hpp"
#include "summary.hpp"

namespace kirchhoff {

using solver_detail::Clock;
using solver_detail::CostFunction;
using solver_detail::MatrixT;

namespace {

/// The rk8pd shooting residual (shooting_residual) as a total function, false where it cannot be
/// evaluated (evaluate), and as the functor of Ceres' numeric differentiation.
struct ShootingResidual {
  const BoundaryProblem<double>* problem;
  Rk8pdOptions ivp;
  bool evaluate(const std::vector<double>& x, std::vector<double>& r) const {
    r.assign(problem->num_residuals(), 0.0);
    return detail::evaluates(
        [&](double* out) {
          const std::vector<double> residual = shooting_residual(*problem, x, ivp);
          std::copy(residual.begin(), residual.end(), out);
        },
        r.data(), problem->num_residuals());
  }
  bool operator()(double const* const* parameters, double* residuals) const {
    std::vector<double> r;
    if (!evaluate(std::vector<double>(parameters[0], parameters[0] + problem->num_unknowns()), r)) return false;
    std::copy(r.begin(), r.end(), residuals);
    return true;
  }
};

/// The residual by the Taylor integration from the left end at the working precision of T.
template <class T>
struct TaylorShootingResidual {
  const BoundaryProblem<T>* problem;
  bool operator()(const std::vector<T>& x, std::vector<T>& r) const {
    r.assign(problem->num_residuals(), T(0));
    return detail::evaluates(
        [&](T* out) {
          TaylorIvp<T> ivp(problem->force(x), problem->twist_ratio());
          const auto end = ivp.integrate(problem->initial_state(x), {problem->length()});
          problem->template end_residual<T>(end.back(), out);
        },
        r.data(), problem->num_residuals());
  }
};

}  // namespace

std::vector<double> shooting_residual(const BoundaryProblem<double>& problem, const std::vector<double>& x,
                                      const Rk8pdOptions& ivp) {
  const auto end = integrate_rk8pd(problem.initial_state(x), problem.force(x), problem.twist_ratio(),
                                   {problem.length()}, ivp);
  std::vector<double> r(static_cast<std::size_t>(problem.num_residuals()));
  problem.end_residual<double>(end.back(), r.data());
  return r;
}

template <class T>
SolveSummary<T> solve_by_taylor_shooting(const BoundaryProblem<T>& problem, const std::vector<T>& start,
                                         const SolveOptions& options) {
  options.validate();
  for (std::size_t k = 0; k < options.stages.size(); ++k)
    if (options.stages[k] != Stage::Polish)
      throw InvalidInput("solver.stages[" + std::to_string(k) + "]", "Taylor shooting runs the polish stage only");
  const auto t0 = Clock::now();
  SolveSummary<T> out = solver_detail::summary_before_stages(problem, start, options);
  const TaylorShootingResidual<T> shot{&problem};
  const auto cost = [&](const std::vector<T>& y) {
    std::vector<T> r;
    return shot(y, r) ? detail::half_squared_norm(r) : T(std::numeric_limits<double>::infinity());
  };
  std::vector<T> x = start;
  out.initial_cost = cost(x);
  if (!options.stages.empty())
    out.stages.push_back(solver_detail::run_stage(Stage::Polish, x, cost, options, [&](StageSummary& stage) {
      return solver_detail::newton_polish(shot, problem.num_residuals(), x, options, stage);
    }));
  out.unknowns = x;
  std::vector<T> r;
  const bool ok = shot(x, r);
  int evaluations = 0;
  solver_detail::finish_summary(out, ok, r, problem.num_unknowns(), options, [&](MatrixT<T>& J) {
    return detail::jacobian_of(shot, problem.num_residuals(), x, J, evaluations);
  });
  out.seconds = solver_detail::seconds_since(t0);
  return out;
}

SolveSummary<double> solve_by_shooting(const BoundaryProblem<double>& problem, const std::vector<double>& start,
                                       const SolveOptions& options, const Rk8pdOptions& ivp) {
  options.validate();
  const auto t0 = Clock::now();
  SolveSummary<double> out = solver_detail::summary_before_stages(problem, start, options);
  const ShootingResidual shot{&problem, ivp};
  const CostFunction cost = [&](const std::vector<double>& y) {
    std::vector<double> r;
    return shot.evaluate(y, r) ? detail::half_squared_norm(r) : std::numeric_limits<double>::infinity();
  };
  std::vector<double> x = start;
  out.initial_cost = cost(x);
  for (std::size_t k = 0; k < options.stages.size(); ++k) {
    const bool last = k + 1 == options.stages.size();
    const Stage which = options.stages[k];
    out.stages.push_back(solver_detail::run_stage(which, x, cost, options, [&](StageSummary& stage) {
      if (which == Stage::Simplex)
        return solver_detail::simplex_gsl(cost, x, options.target_cost(),
                           last ? 0.0 : options.simplex.size_tolerance, options.max_evaluations, options.simplex,
                           stage);
      // Every other stage: Levenberg-Marquardt on the shooting residual (double only, no homotopy,
      // restarts or segments here).
      auto* f = new ceres::DynamicNumericDiffCostFunction<ShootingResidual, ceres::CENTRAL>(new ShootingResidual(shot));
      f->AddParameterBlock(problem.num_unknowns());
      f->SetNumResiduals(problem.num_residuals());
      return solver_detail::ceres_minimise(f, x, options, stage);
    }));
  }
  out.unknowns = x;
  std::vector<double> r;
  const bool ok = shot.evaluate(x, r);
  solver_detail::finish_summary(out, ok, r, problem.num_unknowns(), options, [](MatrixT<double>&) { return false; });
  out.seconds = solver_detail::seconds_since(t0);
  return out;
}

#define KIRCHHOFF_INSTANTIATE(T)                                                                          \
  template SolveSummary<T> solve_by_taylor_shooting<T>(const BoundaryProblem<T>&, const std::vector<T>&, \
                                                       const SolveOptions&);
KIRCHHOFF_FOR_EACH_SCALAR(KIRCHHOFF_INSTANTIATE)
#undef KIRCHHOFF_INSTANTIATE

}  // namespace kirchhoff
