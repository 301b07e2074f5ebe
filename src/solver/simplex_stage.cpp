// The simplex stage: Nelder-Mead on the cost |r|^2/2 (deflated where roots are given). Followed
// by another stage it only has to reach that stage's basin, which it finds as well in double (GSL)
// as at the working precision and far cheaper than at MPFR; a last simplex runs at the working
// precision (the generic detail::nelder_mead where T is not double) to the cost target or the
// budget, without a size tolerance.

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>

#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

#include "kirchhoff/binary128.hpp"
#include "deflation.hpp"
#include "simplex.hpp"
#include "stage.hpp"

namespace kirchhoff::solver_detail {

namespace {

/// Initial simplex steps: max(min_step, step_fraction |x_j|) (scaled units).
template <class T>
std::vector<T> simplex_steps(const std::vector<T>& x, const SimplexOptions& o) {
  using std::abs;
  std::vector<T> step(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) step[i] = std::max<T>(T(o.min_step), abs(x[i]) * T(o.step_fraction));
  return step;
}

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

}  // namespace

std::vector<double> simplex_gsl(const CostFunction& cost, const std::vector<double>& x0, double target_cost,
                                double size_tolerance, int max_evaluations, const SimplexOptions& options,
                                StageSummary& stage) {
  const std::size_t n = x0.size();
  gsl_set_error_handler_off();  // GSL reports through status codes; it must never abort the process
  GslCostContext ctx{&cost};
  gsl_multimin_function fn{&gsl_cost, n, &ctx};
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> x(gsl_vector_alloc(n), &gsl_vector_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> step(gsl_vector_alloc(n), &gsl_vector_free);
  const std::vector<double> steps = simplex_steps(x0, options);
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

template <class T>
std::vector<T> simplex_stage(const StageInput<T>& in, const std::vector<T>& x, StageSummary& stage) {
  const SolveOptions& options = in.options;
  // The cost target in T (tolerance^2 / 2 at the working precision), rounded to double for GSL.
  const T target_cost = T(options.tolerance) * T(options.tolerance) / 2;
  const double size_tolerance = in.last ? 0.0 : options.simplex.size_tolerance;
  const CostFunction cost_double = [&](const std::vector<double>& y) {
    return cost_or_infinity(in.problem_double, y, options);
  };
  if constexpr (std::is_same_v<T, double>) {
    return simplex_gsl(cost_double, x, target_cost, size_tolerance, options.max_evaluations, options.simplex, stage);
  } else if (!in.last) {
    return convert<T>(simplex_gsl(cost_double, to_doubles(x), to_double(target_cost), size_tolerance,
                                  options.max_evaluations, options.simplex, stage));
  } else {
    const auto cost = [&](const std::vector<T>& y) { return cost_or_infinity(in.problem, y, options); };
    return detail::nelder_mead<T>(cost, x, simplex_steps(x, options.simplex), target_cost, T(size_tolerance),
                                  options.max_evaluations, stage);
  }
}

#define KIRCHHOFF_INSTANTIATE(T) \
  template std::vector<T> simplex_stage<T>(const StageInput<T>&, const std::vector<T>&, StageSummary&);
KIRCHHOFF_FOR_EACH_SCALAR(KIRCHHOFF_INSTANTIATE)
#undef KIRCHHOFF_INSTANTIATE

}  // namespace kirchhoff::solver_detail
