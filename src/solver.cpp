// The solve pipeline: GSL and Ceres glue, the Newton polish, and the instantiations for the
// library's scalar types (double, long double, Binary128, Mpfr).

#include "kirchhoff/solver.hpp"
#include "kirchhoff/shooting.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>

#include <Eigen/Dense>
#include <boost/multiprecision/eigen.hpp>
#include <ceres/ceres.h>

#include <cstdio>
#include <functional>
#include <new>
#include <memory>
#include <sstream>
#include <type_traits>

namespace kirchhoff {

std::string to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Converged: return "converged";
    case SolveStatus::NotConverged: return "not-converged";
    case SolveStatus::Failed: return "failed";
  }
  return "failed";
}

void SolveOptions::validate() const {
  if (stages.empty()) throw InvalidInput("solver.stages", "must name at least one stage");
  for (const std::string& s : stages)
    if (s != "simplex" && s != "ceres" && s != "polish")
      throw InvalidInput("solver.stages", "unknown stage '" + s + "' (simplex, ceres, polish)");
  if (!(tolerance > 0) || !std::isfinite(tolerance)) throw InvalidInput("solver.tolerance", "must be finite and > 0");
  if (max_evaluations < 1) throw InvalidInput("solver.max_evaluations", "must be >= 1");
}

SolveOptions SolveOptions::from_spec(const SolverSpec& spec) {
  SolveOptions o;
  o.stages = spec.stages;
  o.tolerance = spec.tolerance;
  o.max_evaluations = spec.max_evaluations;
  o.validate();
  return o;
}

template <class T>
std::string SolveSummary<T>::BriefReport() const {
  char line[256];
  int evaluations = 0;
  for (const StageSummary& s : stages) evaluations += s.evaluations;
  std::snprintf(line, sizeof line, "%s: cost %.3e -> %.3e, |r| = %.3e (tolerance %.1e), %d evaluations, %.3g s",
                to_string(status).c_str(), to_double(initial_cost), to_double(cost), to_double(residual_norm),
                tolerance, evaluations, seconds);
  return line;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Cost for the minimisers: +infinity where the residual cannot be evaluated.
template <class T>
T cost_or_infinity(const BoundaryProblem<T>& problem, const std::vector<T>& x) {
  std::vector<T> r;
  if (!detail::try_residual(problem, x, r)) return T(std::numeric_limits<double>::infinity());
  return detail::half_squared_norm(r);
}

/// Initial simplex steps: a tenth of each unknown, at least 0.05 (scaled units).
template <class T>
std::vector<T> simplex_steps(const std::vector<T>& x) {
  using std::abs;
  std::vector<T> step(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) step[i] = std::max<T>(T(0.05), abs(x[i]) / 10);
  return step;
}

// --- simplex in double: GSL nmsimplex2 ---

using CostFunction = std::function<double(const std::vector<double>&)>;

struct GslCostContext {
  const CostFunction* cost;
  int evaluations = 0;
};

double gsl_cost(const gsl_vector* v, void* params) {
  auto* ctx = static_cast<GslCostContext*>(params);
  ++ctx->evaluations;
  std::vector<double> x(v->size);
  for (std::size_t i = 0; i < v->size; ++i) x[i] = gsl_vector_get(v, i);
  const double c = (*ctx->cost)(x);
  return std::isfinite(c) ? c : std::numeric_limits<double>::max();  // GSL rejects non-finite values
}

std::vector<double> simplex_gsl(const CostFunction& cost, const std::vector<double>& x0, double target_cost,
                                double size_tolerance, int max_evaluations, StageSummary& stage) {
  const std::size_t n = x0.size();
  gsl_set_error_handler_off();  // GSL reports through status codes; it must never abort the process
  GslCostContext ctx{&cost};
  gsl_multimin_function fn{&gsl_cost, n, &ctx};
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> x(gsl_vector_alloc(n), &gsl_vector_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> step(gsl_vector_alloc(n), &gsl_vector_free);
  const std::vector<double> steps = simplex_steps(x0);
  for (std::size_t i = 0; i < n; ++i) {
    gsl_vector_set(x.get(), i, x0[i]);
    gsl_vector_set(step.get(), i, steps[i]);
  }
  std::unique_ptr<gsl_multimin_fminimizer, decltype(&gsl_multimin_fminimizer_free)> s(
      gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, n), &gsl_multimin_fminimizer_free);
  gsl_multimin_fminimizer_set(s.get(), &fn, x.get(), step.get());
  stage.message = "maximum evaluations";
  while (ctx.evaluations < max_evaluations) {
    if (gsl_multimin_fminimizer_iterate(s.get()) != GSL_SUCCESS) {
      stage.message = "GSL could not improve the simplex";
      break;
    }
    if (s->fval <= target_cost) {
      stage.message = "cost below target";
      break;
    }
    if (gsl_multimin_fminimizer_size(s.get()) <= size_tolerance) {
      stage.message = "simplex size below tolerance";
      break;
    }
  }
  stage.evaluations = ctx.evaluations;
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = gsl_vector_get(s->x, i);
  return out;
}

// --- Ceres Levenberg-Marquardt on the residual vector, exact Jacobian through Jets ---

template <int kResiduals, int kUnknowns>
struct CeresResidual {
  const BoundaryProblem<double>* problem;
  template <class J>
  bool operator()(const J* x, J* r) const {
    try {
      problem->residual<J>(x, r);
    } catch (const std::bad_alloc&) {
      throw;  // out of memory is not an infeasible iterate
    } catch (const std::exception&) {
      return false;
    }
    for (int i = 0; i < kResiduals; ++i)
      if (!is_finite(r[i])) return false;
    return true;
  }
};

template <int kResiduals, int kUnknowns>
ceres::CostFunction* make_cost_function(const BoundaryProblem<double>& problem) {
  return new ceres::AutoDiffCostFunction<CeresResidual<kResiduals, kUnknowns>, kResiduals, kUnknowns>(
      new CeresResidual<kResiduals, kUnknowns>{&problem});
}

/// Levenberg-Marquardt on one residual block (the cost function is taken over by Ceres).
std::vector<double> ceres_minimise(ceres::CostFunction* cost, std::vector<double> x, int max_evaluations,
                                   StageSummary& stage) {
  ceres::Problem cp;
  cp.AddResidualBlock(cost, nullptr, x.data());
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = std::max(1, max_evaluations / 2);
  o.function_tolerance = 1e-30;
  o.gradient_tolerance = 1e-30;
  o.parameter_tolerance = 1e-17;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &cp, &summary);
  stage.evaluations = summary.num_residual_evaluations + summary.num_jacobian_evaluations;
  stage.message = summary.message;
  return x;
}

std::vector<double> ceres_refine(const BoundaryProblem<double>& problem, std::vector<double> x,
                                 int max_evaluations, StageSummary& stage) {
  ceres::CostFunction* cost = nullptr;
  switch (problem.kind()) {
    case ProblemKind::ClampedLoaded: cost = make_cost_function<3, 2>(problem); break;
    case ProblemKind::ClampedPosition: cost = make_cost_function<3, 4>(problem); break;
    case ProblemKind::ClampedPinned: cost = make_cost_function<6, 6>(problem); break;
    case ProblemKind::ClampedClamped: cost = make_cost_function<9, 6>(problem); break;
  }
  return ceres_minimise(cost, std::move(x), max_evaluations, stage);
}

// --- Newton polish at the working precision ---

template <class T>
using MatrixT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using VectorT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// Central-difference Jacobian in T: step eps^(1/3) max(1, |x_j|), error O(eps^(2/3)).
template <class T>
bool jacobian(const BoundaryProblem<T>& problem, const std::vector<T>& x, MatrixT<T>& J, int& evaluations) {
  using std::abs;
  using std::cbrt;
  const int m = problem.num_residuals(), n = problem.num_unknowns();
  J.resize(m, n);
  const T h0 = cbrt(ScalarTraits<T>::epsilon());
  std::vector<T> xp = x, rp, rm;
  for (int j = 0; j < n; ++j) {
    const T h = h0 * std::max<T>(T(1), abs(x[j]));
    xp[j] = x[j] + h;
    const bool ok_p = detail::try_residual(problem, xp, rp);
    xp[j] = x[j] - h;
    const bool ok_m = detail::try_residual(problem, xp, rm);
    xp[j] = x[j];
    evaluations += 2;
    if (!ok_p || !ok_m) return false;
    for (int i = 0; i < m; ++i) J(i, j) = (rp[i] - rm[i]) / (2 * h);
  }
  return true;
}

template <class T>
T norm(const std::vector<T>& r) {
  using std::sqrt;
  return sqrt(2 * detail::half_squared_norm(r));
}

template <class T>
std::vector<T> newton_polish(const BoundaryProblem<T>& problem, std::vector<T> x, int max_evaluations,
                             StageSummary& stage) {
  using std::abs;
  std::vector<T> r;
  int evals = 1;
  if (!detail::try_residual(problem, x, r)) {
    stage.message = "residual not evaluable at the start";
    stage.evaluations = evals;
    return x;
  }
  T current = norm(r);
  stage.message = "residual stopped decreasing";
  for (int iteration = 0; iteration < 40 && evals < max_evaluations; ++iteration) {
    if (current == 0) {
      stage.message = "residual exactly zero";
      break;
    }
    MatrixT<T> J;
    if (!jacobian(problem, x, J, evals)) {
      stage.message = "Jacobian not evaluable";
      break;
    }
    VectorT<T> rv(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) rv[i] = r[i];
    // Minimum-norm Gauss-Newton step: Newton for square systems, the nearest member of the
    // solution family for under-determined ones (clamped-position).
    const VectorT<T> dx = J.completeOrthogonalDecomposition().solve(rv);
    // A step below a few ulps of x cannot lower |r|: the residual is at its rounding floor, and the
    // halvings below would only spend evaluations.
    bool below_precision = true;
    for (std::size_t j = 0; j < x.size(); ++j)
      if (abs(dx[j]) > 4 * ScalarTraits<T>::epsilon() * std::max<T>(T(1), T(abs(x[j])))) below_precision = false;
    if (below_precision) {
      stage.message = "step below the working precision";
      break;
    }
    bool improved = false;
    T t(1);
    for (int halving = 0; halving < 12; ++halving, t /= 2) {
      std::vector<T> trial = x;
      for (std::size_t j = 0; j < x.size(); ++j) trial[j] -= t * dx[j];
      std::vector<T> rt;
      ++evals;
      if (!detail::try_residual(problem, trial, rt)) continue;
      const T trial_norm = norm(rt);
      if (trial_norm < current) {
        x = trial;
        r = rt;
        current = trial_norm;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  if (evals >= max_evaluations) stage.message = "maximum evaluations";
  stage.evaluations = evals;
  return x;
}

template <class T>
std::vector<T> convert(const std::vector<double>& x) {
  std::vector<T> out;
  for (double v : x) out.push_back(T(v));
  return out;
}

template <class T>
std::vector<double> to_doubles(const std::vector<T>& x) {
  std::vector<double> out;
  for (const T& v : x) out.push_back(to_double(v));
  return out;
}

/// Numerical rank of the Jacobian (singular values above 1e-8 of the largest; the Jacobian
/// itself is accurate to about eps^(2/3) of T, far below that threshold).
template <class T>
int numerical_rank(const BoundaryProblem<T>& problem, const std::vector<T>& x) {
  MatrixT<T> J;
  int evals = 0;
  if (!jacobian(problem, x, J, evals)) return -1;
  Eigen::MatrixXd Jd(J.rows(), J.cols());
  for (int i = 0; i < J.rows(); ++i)
    for (int j = 0; j < J.cols(); ++j) Jd(i, j) = to_double(J(i, j));
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jd);
  const Eigen::VectorXd sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv[i] > 1e-8 * sv[0]) ++rank;
  return rank;
}

/// Status, cost and rank of a finished solve; `converged` only for |r| <= tolerance.
template <class T>
void finish_summary(SolveSummary<T>& out, bool evaluable, const std::vector<T>& r, int rank, int unknowns,
                    const SolveOptions& options) {
  if (!evaluable) {
    out.status = SolveStatus::Failed;
    out.message = "the residual cannot be evaluated at the result";
    out.cost = out.residual_norm = T(std::numeric_limits<double>::infinity());
    return;
  }
  out.residuals = r;
  out.cost = detail::half_squared_norm(r);
  out.residual_norm = norm(r);
  out.jacobian_rank = rank;
  out.family_dimension = rank < 0 ? 0 : unknowns - rank;
  if (out.residual_norm <= T(options.tolerance)) {
    out.status = SolveStatus::Converged;
    out.message = "residual norm within the tolerance";
  } else {
    out.status = SolveStatus::NotConverged;
    out.message = "residual norm above the tolerance";
  }
}

// --- the shooting baseline: rk8pd from the left end, the same unknowns and residual ---

struct ShootingResidual {
  const BoundaryProblem<double>* problem;
  Rk8pdOptions ivp;
  bool evaluate(const std::vector<double>& x, std::vector<double>& r) const {
    r.assign(problem->num_residuals(), 0.0);
    try {
      const auto end = integrate_rk8pd(problem->initial_state(x), problem->force(x), problem->twist_ratio(),
                                       {problem->length()}, ivp);
      problem->end_residual<double>(end.back(), r.data());
    } catch (const std::bad_alloc&) {
      throw;  // out of memory is not an infeasible iterate
    } catch (const std::exception&) {
      return false;
    }
    for (double ri : r)
      if (!std::isfinite(ri)) return false;
    return true;
  }
  bool operator()(double const* const* parameters, double* residuals) const {
    std::vector<double> r;
    if (!evaluate(std::vector<double>(parameters[0], parameters[0] + problem->num_unknowns()), r)) return false;
    std::copy(r.begin(), r.end(), residuals);
    return true;
  }
};

}  // namespace

SolveSummary<double> solve_by_shooting(const BoundaryProblem<double>& problem, const std::vector<double>& start,
                                       const SolveOptions& options, const Rk8pdOptions& ivp) {
  options.validate();
  const auto t0 = Clock::now();
  SolveSummary<double> out;
  out.kind = problem.kind();
  out.unknown_names = problem.unknown_names();
  out.start = start;
  out.tolerance = options.tolerance;
  const ShootingResidual shot{&problem, ivp};
  const CostFunction cost = [&](const std::vector<double>& y) {
    std::vector<double> r;
    return shot.evaluate(y, r) ? detail::half_squared_norm(r) : std::numeric_limits<double>::infinity();
  };
  std::vector<double> x = start;
  out.initial_cost = cost(x);
  for (std::size_t k = 0; k < options.stages.size(); ++k) {
    StageSummary stage;
    stage.name = options.stages[k];
    stage.initial_cost = cost(x);
    const auto ts = Clock::now();
    if (stage.name == "simplex") {
      const bool last = k + 1 == options.stages.size();
      x = simplex_gsl(cost, x, options.tolerance * options.tolerance / 2, last ? 0.0 : 1e-6,
                      options.max_evaluations, stage);
    } else {  // ceres (polish is the same Levenberg-Marquardt here: double only)
      auto* f = new ceres::DynamicNumericDiffCostFunction<ShootingResidual, ceres::CENTRAL>(
          new ShootingResidual(shot));
      f->AddParameterBlock(problem.num_unknowns());
      f->SetNumResiduals(problem.num_residuals());
      x = ceres_minimise(f, x, options.max_evaluations, stage);
    }
    stage.seconds = seconds_since(ts);
    stage.final_cost = cost(x);
    out.stages.push_back(stage);
  }
  out.unknowns = x;
  std::vector<double> r;
  const bool ok = shot.evaluate(x, r);
  finish_summary(out, ok, r, -1, problem.num_unknowns(), options);
  out.seconds = seconds_since(t0);
  return out;
}

template <class T>
SolveSummary<T> solve(const BoundaryProblem<T>& problem, const BoundaryProblem<double>& problem_double,
                      const std::vector<T>& start, const SolveOptions& options) {
  options.validate();
  const auto t0 = Clock::now();
  SolveSummary<T> out;
  out.kind = problem.kind();
  out.precision_bits = ScalarTraits<T>::bits();
  out.unknown_names = problem.unknown_names();
  out.start = start;
  out.tolerance = options.tolerance;
  if (static_cast<int>(start.size()) != problem.num_unknowns())
    throw InvalidInput("start", "needs one value per unknown");
  std::vector<T> x = start;
  out.initial_cost = cost_or_infinity(problem, x);
  const T target_cost = T(options.tolerance) * T(options.tolerance) / 2;

  for (std::size_t k = 0; k < options.stages.size(); ++k) {
    const std::string& name = options.stages[k];
    const bool last = k + 1 == options.stages.size();
    StageSummary stage;
    stage.name = name;
    stage.initial_cost = to_double(cost_or_infinity(problem, x));
    const auto ts = Clock::now();
    if (name == "simplex") {
      // Followed by a derivative-based stage, the simplex only has to reach its basin.
      // Only a final simplex needs the working precision; before ceres or polish it runs in
      // double (GSL), which is as good for finding the basin and far cheaper than MPFR.
      const double size_tolerance = last ? 0.0 : 1e-6;
      const CostFunction cost_double = [&](const std::vector<double>& y) {
        return cost_or_infinity(problem_double, y);
      };
      if constexpr (std::is_same_v<T, double>) {
        x = simplex_gsl(cost_double, x, target_cost, size_tolerance, options.max_evaluations, stage);
      } else if (!last) {
        x = convert<T>(simplex_gsl(cost_double, to_doubles(x), to_double(target_cost), size_tolerance,
                                   options.max_evaluations, stage));
      } else {
        const auto cost = [&](const std::vector<T>& y) { return cost_or_infinity(problem, y); };
        x = detail::nelder_mead<T>(cost, x, simplex_steps(x), target_cost,
                                   T(size_tolerance), options.max_evaluations, stage);
      }
    } else if (name == "ceres") {
      if constexpr (std::is_same_v<T, double>) {
        x = ceres_refine(problem_double, x, options.max_evaluations, stage);
      } else {
        x = convert<T>(ceres_refine(problem_double, to_doubles(x), options.max_evaluations, stage));
      }
    } else {
      x = newton_polish(problem, x, options.max_evaluations, stage);
    }
    stage.seconds = seconds_since(ts);
    stage.final_cost = to_double(cost_or_infinity(problem, x));
    out.stages.push_back(stage);
  }

  out.unknowns = x;
  std::vector<T> r;
  const bool ok = detail::try_residual(problem, x, r);
  finish_summary(out, ok, r, ok ? numerical_rank(problem, x) : -1, problem.num_unknowns(), options);
  out.seconds = seconds_since(t0);
  return out;
}

template <class T>
SolveSummary<T> solve(const ProblemSpec& spec, const SolveOptions& options) {
  const BoundaryProblem<T> problem(spec);
  const BoundaryProblem<double> problem_double(spec);
  return solve<T>(problem, problem_double, problem.start(), options);
}

#define KIRCHHOFF_INSTANTIATE_SOLVE(T)                                                              \
  template struct SolveSummary<T>;                                                                   \
  template SolveSummary<T> solve<T>(const ProblemSpec&, const SolveOptions&);                        \
  template SolveSummary<T> solve<T>(const BoundaryProblem<T>&, const BoundaryProblem<double>&,       \
                                    const std::vector<T>&, const SolveOptions&);
KIRCHHOFF_INSTANTIATE_SOLVE(double)
KIRCHHOFF_INSTANTIATE_SOLVE(long double)
KIRCHHOFF_INSTANTIATE_SOLVE(Binary128)
KIRCHHOFF_INSTANTIATE_SOLVE(Mpfr)
#undef KIRCHHOFF_INSTANTIATE_SOLVE

}  // namespace kirchhoff
