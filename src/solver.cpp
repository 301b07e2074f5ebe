// The solve pipeline: GSL and Ceres glue, the Newton polish, and the instantiations for the
// library's scalar types (double, long double, Binary128, Mpfr).

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/solver.hpp"
#include "kirchhoff/shooting.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>

#include <Eigen/Dense>
#include <boost/multiprecision/eigen.hpp>
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <array>
#include <tuple>
#include <cstdio>
#include <cstring>
#include <functional>
#include <new>
#include <memory>
#include <random>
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

namespace {
constexpr std::array<std::pair<Stage, const char*>, 6> kStageNames{{{Stage::Simplex, "simplex"},
                                                                    {Stage::Ceres, "ceres"},
                                                                    {Stage::Polish, "polish"},
                                                                    {Stage::Continuation, "continuation"},
                                                                    {Stage::MultipleShooting, "multiple-shooting"},
                                                                    {Stage::Restarts, "restarts"}}};
}  // namespace

std::string to_string(Stage stage) {
  for (const auto& [s, name] : kStageNames)
    if (s == stage) return name;
  return "unknown";
}

Stage stage_from_string(const std::string& name, const std::string& field) {
  for (const auto& [s, known] : kStageNames)
    if (name == known) return s;
  throw InvalidInput(field, "unknown stage '" + name +
                                "' (expected simplex, ceres, polish, continuation or multiple-shooting)");
}

std::string to_string(Termination termination) {
  switch (termination) {
    case Termination::Converged: return "converged";
    case Termination::MaxEvaluations: return "maximum-evaluations";
    case Termination::Stalled: return "stalled";
    case Termination::NotEvaluable: return "not-evaluable";
    case Termination::Diverged: return "diverged";
  }
  return "unknown";
}

int SolveOptions::budget(Stage stage) const {
  switch (stage) {
    case Stage::Restarts: return restarts.max_evaluations;
    case Stage::Continuation: return continuation.max_evaluations;
    default: return max_evaluations;
  }
}

void SolveOptions::validate() const {
  const auto require = [](bool ok, const std::string& field, const char* what) {
    if (!ok) throw InvalidInput("solver." + field, what);
  };
  const auto non_negative = [&](double x, const std::string& field) {
    require(std::isfinite(x) && x >= 0, field, "must be finite and >= 0");
  };
  const auto positive = [&](double x, const std::string& field) {
    require(std::isfinite(x) && x > 0, field, "must be finite and > 0");
  };
  require(!stages.empty(), "stages", "must name at least one stage");
  for (std::size_t i = 0; i < stages.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      require(stages[i] != stages[j], "stages[" + std::to_string(i) + "]", "stage given twice");
  positive(tolerance, "tolerance");
  require(max_evaluations >= 1, "max_evaluations", "must be >= 1");
  non_negative(simplex.step_fraction, "simplex.step_fraction");
  positive(simplex.min_step, "simplex.min_step");
  non_negative(simplex.size_tolerance, "simplex.size_tolerance");
  non_negative(ceres.function_tolerance, "ceres.function_tolerance");
  non_negative(ceres.gradient_tolerance, "ceres.gradient_tolerance");
  non_negative(ceres.parameter_tolerance, "ceres.parameter_tolerance");
  require(polish.max_iterations >= 1, "polish.max_iterations", "must be >= 1");
  require(polish.max_halvings >= 0, "polish.max_halvings", "must be >= 0");
  non_negative(polish.step_floor_ulps, "polish.step_floor_ulps");
  const ContinuationOptions& c = continuation;
  require(c.initial_fraction > 0 && c.initial_fraction < 1, "continuation.initial_fraction", "must be in (0, 1)");
  require(c.min_step > 0 && c.min_step <= c.initial_step && c.initial_step <= c.max_step && c.max_step <= 1,
          "continuation.initial_step", "needs 0 < min_step <= initial_step <= max_step <= 1");
  require(c.max_steps >= 1, "continuation.max_steps", "must be >= 1");
  require(c.max_evaluations >= 1, "continuation.max_evaluations", "must be >= 1");
  positive(deflation_shift, "deflation_shift");
  for (std::size_t i = 0; i < deflated_roots.size(); ++i)
    for (double v : deflated_roots[i])
      require(std::isfinite(v), "deflated_roots[" + std::to_string(i) + "]", "must be finite");
  positive(c.corrector_tolerance, "continuation.corrector_tolerance");
  positive(c.max_jump, "continuation.max_jump");
  const MultipleShootingOptions& ms = multiple_shooting;
  require(ms.segments >= 1 && ms.segments <= MultipleShootingOptions::kMaxSegments, "multiple_shooting.segments",
          "must be from 1 to 64");
  positive(ms.at_root_tolerance, "multiple_shooting.at_root_tolerance");
  require(restarts.starts >= 1 && restarts.starts <= 1000, "restarts.starts", "must be from 1 to 1000");
  require(restarts.max_evaluations >= 1, "restarts.max_evaluations", "must be >= 1");
  positive(restarts.at_root_tolerance, "restarts.at_root_tolerance");
  positive(divergence_bound, "divergence_bound");
  require(std::isfinite(rank_threshold) && rank_threshold > 0 && rank_threshold < 1, "rank_threshold",
          "must be in (0, 1)");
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

/// The deflation factor m(x) = prod_i (1 / |x - x_i|^2 + shift) of SolveOptions::deflated_roots
/// (1 without roots); S may be a ceres::Jet.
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

/// Cost for the minimisers: +infinity where the residual cannot be evaluated; deflated when
/// options name deflated roots.
template <class T>
T cost_or_infinity(const BoundaryProblem<T>& problem, const std::vector<T>& x, const SolveOptions& options) {
  std::vector<T> r;
  if (!detail::try_residual(problem, x, r)) return T(std::numeric_limits<double>::infinity());
  if (options.deflated_roots.empty()) return detail::half_squared_norm(r);
  const T m = deflation_factor(x.data(), options);
  return m * m * detail::half_squared_norm(r);
}

/// Initial simplex steps: max(min_step, step_fraction |x_j|) (scaled units).
template <class T>
std::vector<T> simplex_steps(const std::vector<T>& x, const SimplexOptions& o) {
  using std::abs;
  std::vector<T> step(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) step[i] = std::max<T>(T(o.min_step), abs(x[i]) * T(o.step_fraction));
  return step;
}

/// True when some unknown is not finite or beyond the divergence bound.
template <class T>
bool diverged(const std::vector<T>& x, double bound) {
  for (const T& v : x)
    if (!(std::abs(to_double(v)) <= bound)) return true;
  return false;
}

/// The termination of a stage or solve from where it stopped (the one classification).
Termination classify(bool evaluable, bool out_of_bounds, double cost, double target_cost, bool budget_spent) {
  if (out_of_bounds) return Termination::Diverged;
  if (!evaluable) return Termination::NotEvaluable;
  if (cost <= target_cost) return Termination::Converged;
  return budget_spent ? Termination::MaxEvaluations : Termination::Stalled;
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

// --- Ceres Levenberg-Marquardt on the residual vector, exact Jacobian through Jets ---

template <int kResiduals, int kUnknowns>
struct CeresResidual {
  const BoundaryProblem<double>* problem;
  const SolveOptions* options;  ///< its deflated roots, if any
  template <class J>
  bool operator()(const J* x, J* r) const {
    // residual() may write as many entries as any kind has (the kind is a run-time value there):
    // a buffer of that size keeps the compiler's bounds analysis of r exact.
    std::array<J, kMaxResiduals> buffer;
    if (!detail::evaluates([&](J* out) { problem->residual<J>(x, out); }, buffer.data(), kResiduals)) return false;
    const J m = options->deflated_roots.empty() ? J(1) : deflation_factor(x, *options);
    for (int i = 0; i < kResiduals; ++i) r[i] = m * buffer[static_cast<std::size_t>(i)];
    return true;
  }
};

/// CeresResidual with its Jacobian by Jets, each point evaluated once where it can be. Levenberg-
/// Marquardt asks for the residual alone at a candidate and, when it takes the step, for the
/// residual and the Jacobian at that same point. A candidate is evaluated in Jets (the value parts
/// are the residual: the same operations but Jet division's x * (1 / y), within an ulp of x / y)
/// and the second request answered from them; but a candidate that follows a rejected one, in
/// double: rejections come in runs (at the rounding floor every step is), and a rejected point
/// needs no derivatives. Taken after all, its Jacobian request evaluates it in Jets (their values
/// are then the residual). Ceres' counts of evaluations are unchanged.
template <int kResiduals, int kUnknowns>
class CeresJetCost final : public ceres::SizedCostFunction<kResiduals, kUnknowns> {
 public:
  CeresJetCost(const BoundaryProblem<double>& problem, const SolveOptions& options) : residual_{&problem, &options} {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const bool wants_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    if (!has_point_ || std::memcmp(x, x_.data(), sizeof x_) != 0) {
      // A new point; the previous one was rejected if its Jacobian was never asked for.
      const bool after_rejection = has_point_ && !jacobian_asked_;
      std::memcpy(x_.data(), x, sizeof x_);
      has_point_ = true;
      jacobian_asked_ = jets_ = in_double_ = false;
      if (!wants_jacobian && after_rejection) {
        evaluable_ = residual_(x, r_double_.data());
        in_double_ = true;
      }
    }
    jacobian_asked_ = jacobian_asked_ || wants_jacobian;
    if (!jets_ && (wants_jacobian || !in_double_)) {
      std::array<Jet, kUnknowns> xj;
      for (int i = 0; i < kUnknowns; ++i) xj[static_cast<std::size_t>(i)] = Jet(x[i], i);
      evaluable_ = residual_(xj.data(), r_.data());
      jets_ = true;
    }
    if (!evaluable_) return false;
    for (int i = 0; i < kResiduals; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      residuals[i] = jets_ ? r_[k].a : r_double_[k];
      if (wants_jacobian)
        for (int j = 0; j < kUnknowns; ++j) jacobians[0][i * kUnknowns + j] = r_[k].v[j];  // row-major
    }
    return true;
  }

 private:
  using Jet = ceres::Jet<double, kUnknowns>;
  CeresResidual<kResiduals, kUnknowns> residual_;
  // The last point asked for (one solve, one thread: num_threads = 1): evaluated in Jets (jets_;
  // their values answer) and/or in double (in_double_), whether it could be, whether its Jacobian
  // was asked for.
  mutable bool has_point_ = false, jets_ = false, in_double_ = false, evaluable_ = false, jacobian_asked_ = false;
  mutable std::array<double, kUnknowns> x_{};
  mutable std::array<Jet, kResiduals> r_;
  mutable std::array<double, kResiduals> r_double_{};
};

template <int kResiduals, int kUnknowns>
ceres::CostFunction* make_cost_function(const BoundaryProblem<double>& problem, const SolveOptions& options) {
  return new CeresJetCost<kResiduals, kUnknowns>(problem, options);
}

/// Rejected steps in a row, with the cost already below the stage's target (|r| <= tolerance),
/// after which the ceres stage takes the cost to be at its rounding floor and stops (they shrink
/// Ceres' trust region 1024-fold). Without it Levenberg-Marquardt shrinks the region until the step
/// rounds to nothing (parameter tolerance): on the 16 x 16 ceres map of the paper's L = 10
/// problem 18,569 evaluations against 16,781, the unknowns within 5.6e-16 of each other (a few
/// ulps: steps of rounding noise) and the largest |r| the same, 5.3e-16.
constexpr int kRejectionsAtTheFloor = 4;

/// Stops Levenberg-Marquardt after kRejectionsAtTheFloor rejected steps in a row at a cost <= target.
class StopAtTheRoundingFloor final : public ceres::IterationCallback {
 public:
  explicit StopAtTheRoundingFloor(double target_cost) : target_cost_(target_cost) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration == 0 || summary.step_is_successful) {
      rejections_ = 0;
      return ceres::SOLVER_CONTINUE;
    }
    return ++rejections_ >= kRejectionsAtTheFloor && summary.cost <= target_cost_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                                                : ceres::SOLVER_CONTINUE;
  }

 private:
  double target_cost_;
  int rejections_ = 0;
};

/// Levenberg-Marquardt on a Ceres problem with the ceres stage's options; the stage's
/// evaluations, gradient norm, termination (budget) and message. With `stop_at_floor`, it stops
/// once the cost (|r|^2 / 2) is at its rounding floor below the stage's target (StopAtTheRoundingFloor).
void levenberg_marquardt(ceres::Problem& cp, const SolveOptions& options, StageSummary& stage,
                         bool stop_at_floor = false) {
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
  ceres::Solve(o, &cp, &summary);
  stage.evaluations = summary.num_residual_evaluations + summary.num_jacobian_evaluations;
  if (!summary.iterations.empty()) stage.gradient_norm = summary.iterations.back().gradient_norm;
  if (summary.termination_type == ceres::NO_CONVERGENCE) stage.termination = Termination::MaxEvaluations;
  stage.message = summary.termination_type == ceres::USER_SUCCESS
                      ? "cost at its rounding floor below the tolerance (" + std::to_string(kRejectionsAtTheFloor) +
                            " steps rejected in a row)"
                      : summary.message;
}

/// Levenberg-Marquardt on one residual block (the cost function is taken over by Ceres).
std::vector<double> ceres_minimise(ceres::CostFunction* cost, std::vector<double> x, const SolveOptions& options,
                                   StageSummary& stage) {
  ceres::Problem cp;
  cp.AddResidualBlock(cost, nullptr, x.data());
  levenberg_marquardt(cp, options, stage, /*stop_at_floor=*/true);
  return x;
}

std::vector<double> ceres_refine(const BoundaryProblem<double>& problem, std::vector<double> x,
                                 const SolveOptions& options, StageSummary& stage) {
  // The kind's sizes, known at compile time from its type (Ceres' AutoDiff needs them there).
  ceres::CostFunction* cost = std::visit(
      [&](const auto& end) {
        using End = std::decay_t<decltype(end)>;
        return make_cost_function<End::num_residuals, End::num_unknowns>(problem, options);
      },
      problem.problem().right);
  return ceres_minimise(cost, std::move(x), options, stage);
}

// --- Continuation: homotopy from an easy problem to the given one ---

/// The homotopies from an easy problem (t = 0) to the given one (t = 1).
enum class Homotopy {
  Length,    ///< a rod of length t L: clamped-loaded under the same loads; clamped-position with
             ///< its chord t times the given one under the same tension
  RightEnd,  ///< the right end moved from where the straight rod ends (t = 0) to the given one:
             ///< position along the line, frame (clamped-clamped) by slerp; loads of the kind kept
};

/// The homotopies tried for a kind, in order: the first that reaches t = 1 wins.
std::vector<Homotopy> homotopies_for(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::ClampedLoaded: return {Homotopy::Length};
    case ProblemKind::ClampedPosition: return {Homotopy::Length, Homotopy::RightEnd};
    case ProblemKind::ClampedPinned:
    case ProblemKind::ClampedClamped: return {Homotopy::RightEnd};
  }
  return {};
}

/// The problem at homotopy parameter t in [0, 1] of `homotopy` (t = 1: `given`).
Problem<double> homotopy_problem(const Problem<double>& given, Homotopy homotopy, double t) {
  Problem<double> p = given;
  const Vec3<double> d1 = given.left.d1.normalized(), d2 = given.left.d2.normalized(), d3 = d1.cross(d2);
  const Vec3<double> straight_end = given.left.position + given.rod.length * d3;
  const auto move_position = [&](Vec3<double>& position) { position = straight_end + t * (position - straight_end); };
  if (homotopy == Homotopy::Length) p.rod.length = t * given.rod.length;
  return std::visit(
      [&](auto& end) -> Problem<double> {
        using End = std::decay_t<decltype(end)>;
        if constexpr (std::is_same_v<End, LoadedEnd<double>>) {
          return p;  // only the length moves
        } else if constexpr (std::is_same_v<End, PositionEnd<double>>) {
          // Length: the chord scaled with it, the tension kept (F (t L)^2 small at small t).
          if (homotopy == Homotopy::Length) {
            end.position = given.left.position + t * (end.position - given.left.position);
          } else {
            move_position(end.position);  // t = 0: the straight rod under its tension along d3
          }
          return p;
        } else if constexpr (std::is_same_v<End, PinnedEnd<double>>) {
          move_position(end.position);
          return p;
        } else {
          static_assert(std::is_same_v<End, ClampedEnd<double>>, "a kind without a homotopy");
          move_position(end.position);
          Eigen::Matrix3d left, right;
          left << d1, d2, d3;
          const Vec3<double> e1 = end.d1.normalized(), e2 = (end.d2 - end.d2.dot(e1) * e1).normalized();
          right << e1, e2, e1.cross(e2);
          const Eigen::Quaterniond q =
              Eigen::Quaterniond(left).slerp(t, Eigen::Quaterniond(right));
          const Eigen::Matrix3d frame = q.toRotationMatrix();
          end.d1 = frame.col(0), end.d2 = frame.col(1);
          return p;
        }
      },
      p.right);
}

/// Evaluations one corrector of the homotopy may take at most (of what is left of the stage's).
constexpr int kCorrectorEvaluations = 200;

/// Levenberg-Marquardt at one point of the homotopy: the result and whether |r| <= tolerance.
/// `evaluations` counts the stage's; the corrector takes at most what is left of
/// continuation.max_evaluations (the caller begins none when nothing is).
std::pair<std::vector<double>, bool> correct(const Problem<double>& at, const std::vector<double>& x,
                                             const SolveOptions& options, double tolerance, int& evaluations) {
  const BoundaryProblem<double> problem(at);
  SolveOptions corrector = options;
  corrector.deflated_roots.clear();  // the homotopy tracks its own branch
  corrector.max_evaluations =
      std::clamp(options.continuation.max_evaluations - evaluations, 1, kCorrectorEvaluations);
  StageSummary sub;
  std::vector<double> y = ceres_refine(problem, x, corrector, sub);
  evaluations += sub.evaluations;
  std::vector<double> r;
  const bool ok = detail::try_residual(problem, y, r) && !diverged(y, options.divergence_bound) &&
                  std::sqrt(2 * detail::half_squared_norm(r)) <= tolerance;
  return {std::move(y), ok};
}

/// HomotopyRun::failure where a budget stopped the homotopy.
constexpr const char* kMaximumSteps = "maximum steps";
constexpr const char* kMaximumEvaluations = "maximum evaluations";

/// Where one homotopy got to: t reached (1: the given problem, with `unknowns` its root), steps.
struct HomotopyRun {
  std::vector<double> unknowns;
  double t = 0;
  int steps = 0;
  std::string failure;  ///< why it stopped before t = 1
};

/// Follows `homotopy` from its easy end to the given problem: secant predictor, Levenberg-
/// Marquardt corrector, step control, a guard against jumping to another branch. Stops (failure
/// kMaximumEvaluations) once `evaluations` reaches continuation.max_evaluations, the stage's budget.
HomotopyRun follow_homotopy(const BoundaryProblem<double>& problem, const std::vector<double>& x, Homotopy homotopy,
                            const SolveOptions& options, int& evaluations) {
  const ContinuationOptions& o = options.continuation;
  const Problem<double>& given = problem.problem();
  const double corrector_tolerance = std::max(o.corrector_tolerance, options.tolerance);
  HomotopyRun run;
  double& t = run.t;
  // t = 0 of RightEnd for the left-load kinds: the unloaded straight rod, zero unknowns. Else
  // (and for clamped-position, whose straight rod sits at the pole z = 1 of its unknowns) the
  // first point is t = initial_fraction, corrected from x or solved from the kind's start.
  std::vector<double> at_t(x.size(), 0.0);
  if (homotopy == Homotopy::Length || problem.kind() == ProblemKind::ClampedPosition) {
    t = o.initial_fraction;
    bool ok = false;
    const Problem<double> first = homotopy_problem(given, homotopy, t);
    std::tie(at_t, ok) = correct(first, x, options, corrector_tolerance, evaluations);
    if (!ok) {  // from the first problem's own start (the kind's default), by the local stages
      const BoundaryProblem<double> short_rod(first);
      SolveOptions local = options;
      local.stages = {Stage::Simplex, Stage::Ceres};
      local.tolerance = corrector_tolerance;
      // Each of its two stages: max_evaluations, or half of what is left of the stage's budget.
      local.max_evaluations = std::min(options.max_evaluations, std::max(1, (o.max_evaluations - evaluations) / 2));
      local.deflated_roots.clear();
      const SolveSummary<double> s = solve<double>(short_rod, short_rod, short_rod.start(), local);
      for (const StageSummary& st : s.stages) evaluations += st.evaluations;
      ok = s.status == SolveStatus::Converged;
      at_t = s.unknowns;
    }
    if (!ok) {
      run.failure = "the first problem of the homotopy did not converge";
      return run;
    }
  }
  std::vector<double> previous;
  double t_previous = t, step = o.initial_step;
  while (t < 1 && run.steps < o.max_steps && step >= o.min_step && evaluations < o.max_evaluations) {
    ++run.steps;
    const double t_next = std::min(1.0, t + step);
    std::vector<double> predicted = at_t;  // secant predictor once two points are known
    if (!previous.empty())
      for (std::size_t j = 0; j < x.size(); ++j)
        predicted[j] += (at_t[j] - previous[j]) * (t_next - t) / (t - t_previous);
    auto [corrected, ok] = correct(homotopy_problem(given, homotopy, t_next), predicted, options,
                                   t_next == 1.0 ? options.tolerance : corrector_tolerance, evaluations);
    if (!ok && t_next == 1.0) {  // the given problem may not reach its tolerance in double
      std::vector<double> r1;
      ok = detail::try_residual(problem, corrected, r1) &&
           std::sqrt(2 * detail::half_squared_norm(r1)) <= corrector_tolerance;
    }
    for (std::size_t j = 0; ok && j < x.size(); ++j)
      ok = std::abs(corrected[j] - predicted[j]) <= o.max_jump * (1 + std::abs(predicted[j]));
    if (!ok) {
      step /= 2;
      continue;
    }
    previous = std::move(at_t), t_previous = t;
    at_t = std::move(corrected), t = t_next;
    step = std::min(o.max_step, 1.5 * step);
  }
  if (t < 1) {
    run.failure = evaluations >= o.max_evaluations ? kMaximumEvaluations
                  : run.steps >= o.max_steps            ? kMaximumSteps
                                                        : "step below min_step";
    return run;
  }
  run.unknowns = std::move(at_t);
  return run;
}

/// True (and the stage told so) where x is already at a root as far as double tells, |r| <=
/// max(threshold, tolerance): a fallback stage then stays (a polish at a higher precision finishes it).
bool already_at_root(const BoundaryProblem<double>& problem, const std::vector<double>& x, double threshold,
                     const SolveOptions& options, const char* message, StageSummary& stage) {
  std::vector<double> r;
  if (!(detail::try_residual(problem, x, r) &&
        std::sqrt(2 * detail::half_squared_norm(r)) <= std::max(threshold, options.tolerance)))
    return false;
  stage.termination = Termination::Converged;
  stage.message = message;
  return true;
}

std::vector<double> continuation_stage(const BoundaryProblem<double>& problem, std::vector<double> x,
                                       const SolveOptions& options, StageSummary& stage) {
  const ContinuationOptions& o = options.continuation;
  if (already_at_root(problem, x, o.corrector_tolerance, options,
                      "already at a root (|r| <= corrector_tolerance in double): nothing to continue", stage))
    return x;
  int evaluations = 0, steps = 0;
  std::ostringstream message;
  bool budget_spent = false;  // steps or evaluations
  for (Homotopy homotopy : homotopies_for(problem.kind())) {
    if (evaluations >= o.max_evaluations) break;  // the budget is the stage's, all homotopies'
    const HomotopyRun run = follow_homotopy(problem, x, homotopy, options, evaluations);
    steps += run.steps;
    message << (homotopy == Homotopy::Length ? "length" : "right end") << " homotopy: " << run.steps << " steps, ";
    if (run.failure.empty()) {
      message << "reached t = 1";
      stage.evaluations = evaluations;
      stage.message = message.str();
      return run.unknowns;
    }
    message << "stopped at t = " << run.t << " (" << run.failure << "); ";
    budget_spent = budget_spent || run.failure == kMaximumSteps || run.failure == kMaximumEvaluations;
  }
  stage.evaluations = evaluations;
  stage.message = message.str() + "unknowns unchanged";
  if (budget_spent) stage.termination = Termination::MaxEvaluations;
  return x;
}

// --- Restarts: the local stages from starts scattered about the solve's start ---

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

std::vector<double> restarts_stage(const BoundaryProblem<double>& problem, std::vector<double> x,
                                   const std::vector<double>& start, const SolveOptions& options, StageSummary& stage) {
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
  for (const std::vector<double>& from : restart_points(start, o.starts)) {
    const int left = o.max_evaluations - stage.evaluations;
    if (left <= 0) {
      stage.termination = Termination::MaxEvaluations;
      break;
    }
    local.max_evaluations = std::min(options.max_evaluations, std::max(1, left / 2));  // each of its two stages
    ++tried;
    const SolveSummary<double> s = solve<double>(problem, problem, from, local);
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

// --- Multiple shooting: [0, L] in k segments, the interior nodes' states as unknowns ---

/// Unknowns of one interior node: position (3), rotation vector of the frame relative to the
/// node's reference frame (3), moment (3); global frame, scaled units.
constexpr int kNodeUnknowns = 9;
/// Matching conditions at a node: position / h, d1, d2, moment * h (h the segment length), so
/// that each is O(1) for a rod bent on the scale of its segments.
constexpr int kMatchResiduals = 12;

/// The state at a node from its unknowns p: the frame is rotation(p[3..5]) applied to `reference`
/// (its columns d1, d2, d3), so that the frame stays orthonormal and p[3..5] = 0 is the reference.
template <class J>
RodIvpState<J> node_state(const J* p, const Mat3<double>& reference) {
  J rotation[9];  // column major
  ceres::AngleAxisToRotationMatrix(p + 3, rotation);
  Mat3<J> frame;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 3; ++i) {
      frame(i, c) = J(0);
      for (int k = 0; k < 3; ++k) frame(i, c) += rotation[3 * k + i] * J(reference(k, c));
    }
  return {Vec3<J>(p[0], p[1], p[2]), frame.col(0), frame.col(1), frame.col(2), Vec3<J>(p[6], p[7], p[8])};
}

/// The matching residual (kMatchResiduals) of a segment's end state against the next node's.
template <class J>
void match(const RodIvpState<J>& end, const RodIvpState<J>& node, double h, J* r) {
  const Vec3<J> dR = (end.R - node.R) / J(h), e1 = end.d1 - node.d1, e2 = end.d2 - node.d2;
  const Vec3<J> dM = (end.M - node.M) * J(h);
  for (int i = 0; i < 3; ++i) {
    r[i] = dR[i];
    r[3 + i] = e1[i];
    r[6 + i] = e2[i];
    r[9 + i] = dM[i];
  }
}

/// One segment [a h, (a + 1) h]: from the left clamp (the problem's own unknowns x: `from` is
/// null) or from a node's unknowns, to the next node (matching) or, for the last, to the
/// problem's end_residual at L. Parameters: x, then the start node (if any), then the end node
/// (if any). The force is the problem's, from x (constant along the rod).
struct Segment {
  const BoundaryProblem<double>* problem;
  double h;                     ///< segment length
  const Mat3<double>* from;     ///< reference frame of the start node, null: the left clamp
  const Mat3<double>* to;       ///< reference frame of the end node, null: the right end
  template <class J>
  bool evaluate(const J* x, const J* start, const J* end_node, J* r) const {
    const auto fill = [&](J* out) {
      const RodIvpState<J> end =
          from == nullptr ? problem->states<J>(x, {J(h)})[0]
                          : states_from_left_end<J>(node_state(start, *from), problem->force<J>(x),
                                                    J(problem->twist_ratio()), J(h), {J(h)})[0];
      if (to != nullptr) {
        match(end, node_state(end_node, *to), h, out);
      } else {
        problem->end_residual<J>(end, out);
      }
    };
    std::array<J, std::max(kMaxResiduals, kMatchResiduals)> buffer;
    const int m = to != nullptr ? kMatchResiduals : problem->num_residuals();
    if (!detail::evaluates(fill, buffer.data(), m)) return false;
    std::copy(buffer.begin(), buffer.begin() + m, r);
    return true;
  }
};

/// A Segment for Ceres' AutoDiffCostFunction, by its parameter blocks.
struct SegmentClampToNode : Segment {
  template <class J>
  bool operator()(const J* x, const J* to_node, J* r) const { return evaluate<J>(x, nullptr, to_node, r); }
};
struct SegmentNodeToNode : Segment {
  template <class J>
  bool operator()(const J* x, const J* from_node, const J* to_node, J* r) const {
    return evaluate<J>(x, from_node, to_node, r);
  }
};
struct SegmentNodeToEnd : Segment {
  template <class J>
  bool operator()(const J* x, const J* from_node, J* r) const { return evaluate<J>(x, from_node, nullptr, r); }
};

/// The interior nodes' initial state at s = j L / k, j = 1 .. k-1: the closed form from x (a
/// single shooting pass), and where it cannot be evaluated there, the straight rod on from the
/// last node it could (its frame and moment kept). Throws where x cannot be placed at all.
std::vector<RodIvpState<double>> initial_nodes(const BoundaryProblem<double>& problem, const std::vector<double>& x,
                                               int segments, double h) {
  RodIvpState<double> last = problem.initial_state(x);  // throws where x cannot be placed
  double s_last = 0;
  std::vector<RodIvpState<double>> nodes;
  for (int j = 1; j < segments; ++j) {
    const double s = j * h;
    RodIvpState<double> y;
    bool ok = false;
    try {
      y = problem.states<double>(x.data(), {s})[0];
      double packed[kRodIvpDimension];
      pack_state(y, packed);
      ok = std::all_of(packed, packed + kRodIvpDimension, [](double v) { return std::isfinite(v); });
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) {
      y = last;
      y.R = last.R + (s - s_last) * last.d3;
    }
    nodes.push_back(y);
    last = y, s_last = s;
  }
  return nodes;
}

std::vector<double> multiple_shooting_stage(const BoundaryProblem<double>& problem, std::vector<double> x,
                                            const SolveOptions& options, StageSummary& stage) {
  const MultipleShootingOptions& o = options.multiple_shooting;
  if (already_at_root(problem, x, o.at_root_tolerance, options,
                      "already at a root (|r| <= at_root_tolerance in double): nothing to shoot", stage))
    return x;
  SolveOptions local = options;
  local.deflated_roots.clear();  // the matching conditions are not deflated
  if (o.segments == 1) return ceres_refine(problem, std::move(x), local, stage);
  const int k = o.segments;
  const double h = to_double(problem.length()) / k;
  std::vector<RodIvpState<double>> nodes;
  try {
    nodes = initial_nodes(problem, x, k, h);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& error) {
    stage.message = std::string("not evaluable at the start: ") + error.what();
    return x;
  }
  std::vector<Mat3<double>> frames(nodes.size());
  std::vector<std::array<double, kNodeUnknowns>> p(nodes.size());
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    frames[j].col(0) = nodes[j].d1, frames[j].col(1) = nodes[j].d2, frames[j].col(2) = nodes[j].d3;
    p[j] = {nodes[j].R[0], nodes[j].R[1], nodes[j].R[2], 0, 0, 0, nodes[j].M[0], nodes[j].M[1], nodes[j].M[2]};
  }
  std::vector<double> y = x;
  ceres::Problem cp;
  std::visit(
      [&](const auto& end) {
        // The kind's sizes at compile time, as in ceres_refine.
        using End = std::decay_t<decltype(end)>;
        constexpr int n = End::num_unknowns, m = End::num_residuals;
        cp.AddResidualBlock(new ceres::AutoDiffCostFunction<SegmentClampToNode, kMatchResiduals, n, kNodeUnknowns>(
                                new SegmentClampToNode{{&problem, h, nullptr, &frames[0]}}),
                            nullptr, y.data(), p[0].data());
        for (int j = 1; j + 1 < k; ++j)
          cp.AddResidualBlock(
              new ceres::AutoDiffCostFunction<SegmentNodeToNode, kMatchResiduals, n, kNodeUnknowns, kNodeUnknowns>(
                  new SegmentNodeToNode{{&problem, h, &frames[j - 1], &frames[j]}}),
              nullptr, y.data(), p[j - 1].data(), p[j].data());
        cp.AddResidualBlock(new ceres::AutoDiffCostFunction<SegmentNodeToEnd, m, n, kNodeUnknowns>(
                                new SegmentNodeToEnd{{&problem, h, &frames[k - 2], nullptr}}),
                            nullptr, y.data(), p[k - 2].data());
      },
      problem.problem().right);
  levenberg_marquardt(cp, local, stage);
  // The problem's own unknowns, judged by the ordinary residual (run_stage): kept only where
  // they lower it, so that a failed stage leaves the start to the next.
  std::vector<double> r0, r1;
  const bool ok0 = detail::try_residual(problem, x, r0), ok1 = detail::try_residual(problem, y, r1);
  if (ok1 && (!ok0 || detail::half_squared_norm(r1) < detail::half_squared_norm(r0))) return y;
  stage.message += "; the ordinary residual did not fall: unknowns unchanged";
  return x;
}

// --- Newton polish at the working precision ---

template <class T>
using MatrixT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using VectorT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

template <class T>
T norm(const std::vector<T>& r) {
  using std::sqrt;
  return sqrt(2 * detail::half_squared_norm(r));
}

/// |J^T r|, the gradient of the cost |r|^2/2.
template <class T>
double gradient_norm(const MatrixT<T>& J, const std::vector<T>& r) {
  VectorT<T> rv(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) rv[i] = r[i];
  const VectorT<T> g = J.transpose() * rv;
  double sum = 0;
  for (int i = 0; i < g.size(); ++i) sum += to_double(g[i]) * to_double(g[i]);
  return std::sqrt(sum);
}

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
  // from then on (near the separatrix r turns on a scale 1/|J| below eps^(1/3): 1.4e-12 at the
  // paper's branch at L = 100, where 113 bits did not converge with eps^(1/3) alone).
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

template <class T>
std::vector<T> convert(const std::vector<double>& x) {
  std::vector<T> out;
  for (double v : x) out.push_back(T(v));
  return out;
}

/// Numerical rank of J: singular values above `threshold` of the largest (J itself is accurate to
/// about eps^(2/3) of T, far below the default 1e-8).
template <class T>
int numerical_rank(const MatrixT<T>& J, double threshold) {
  Eigen::MatrixXd Jd(J.rows(), J.cols());
  for (int i = 0; i < J.rows(); ++i)
    for (int j = 0; j < J.cols(); ++j) Jd(i, j) = to_double(J(i, j));
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Jd).singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv[i] > threshold * sv[0]) ++rank;
  return rank;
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

/// Runs `body(stage)` as stage `which` from x with cost function `cost`: timing, costs, termination.
template <class T, class Cost, class Body>
StageSummary run_stage(Stage which, std::vector<T>& x, const Cost& cost, const SolveOptions& options, Body&& body) {
  StageSummary stage;
  stage.stage = which;
  stage.initial_cost = to_double(cost(x));
  stage.termination = Termination::Stalled;  // a body sets MaxEvaluations when its own budget ran out
  const auto ts = Clock::now();
  x = body(stage);
  stage.seconds = seconds_since(ts);
  stage.final_cost = to_double(cost(x));
  const bool budget_spent =
      stage.evaluations >= options.budget(which) || stage.termination == Termination::MaxEvaluations;
  stage.termination = classify(std::isfinite(stage.final_cost), diverged(x, options.divergence_bound),
                               stage.final_cost, options.target_cost(), budget_spent);
  return stage;
}

// --- the shooting baseline: rk8pd from the left end, the same unknowns and residual ---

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
  SolveSummary<T> out = summary_before_stages(problem, start, options);
  const TaylorShootingResidual<T> shot{&problem};
  const auto cost = [&](const std::vector<T>& y) {
    std::vector<T> r;
    return shot(y, r) ? detail::half_squared_norm(r) : T(std::numeric_limits<double>::infinity());
  };
  std::vector<T> x = start;
  out.initial_cost = cost(x);
  if (!options.stages.empty())
    out.stages.push_back(run_stage(Stage::Polish, x, cost, options, [&](StageSummary& stage) {
      return newton_polish(shot, problem.num_residuals(), x, options, stage);
    }));
  out.unknowns = x;
  std::vector<T> r;
  const bool ok = shot(x, r);
  int evaluations = 0;
  finish_summary(out, ok, r, problem.num_unknowns(), options, [&](MatrixT<T>& J) {
    return detail::jacobian_of(shot, problem.num_residuals(), x, J, evaluations);
  });
  out.seconds = seconds_since(t0);
  return out;
}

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
    const bool last = k + 1 == options.stages.size();
    const Stage which = options.stages[k];
    out.stages.push_back(run_stage(which, x, cost, options, [&](StageSummary& stage) {
      if (which == Stage::Simplex)
        return simplex_gsl(cost, x, options.target_cost(),
                           last ? 0.0 : options.simplex.size_tolerance, options.max_evaluations, options.simplex,
                           stage);
      // ceres; polish is the same Levenberg-Marquardt here (double only)
      auto* f = new ceres::DynamicNumericDiffCostFunction<ShootingResidual, ceres::CENTRAL>(new ShootingResidual(shot));
      f->AddParameterBlock(problem.num_unknowns());
      f->SetNumResiduals(problem.num_residuals());
      return ceres_minimise(f, x, options, stage);
    }));
  }
  out.unknowns = x;
  std::vector<double> r;
  const bool ok = shot.evaluate(x, r);
  finish_summary(out, ok, r, problem.num_unknowns(), options, [](MatrixT<double>&) { return false; });
  out.seconds = seconds_since(t0);
  return out;
}

template <class T>
SolveSummary<T> solve(const BoundaryProblem<T>& problem, const BoundaryProblem<double>& problem_double,
                      const std::vector<T>& start, const SolveOptions& options) {
  options.validate();
  const auto t0 = Clock::now();
  SolveSummary<T> out = summary_before_stages(problem, start, options);
  if (static_cast<int>(start.size()) != problem.num_unknowns())
    throw InvalidInput("start", "needs one value per unknown");
  std::vector<T> x = start;
  const auto cost = [&](const std::vector<T>& y) { return cost_or_infinity(problem, y, options); };
  out.initial_cost = cost(x);
  const T target_cost = T(options.tolerance) * T(options.tolerance) / 2;

  for (std::size_t k = 0; k < options.stages.size(); ++k) {
    const bool last = k + 1 == options.stages.size();
    const Stage which = options.stages[k];
    out.stages.push_back(run_stage(which, x, cost, options, [&](StageSummary& stage) -> std::vector<T> {
      switch (which) {
        case Stage::Simplex: {
          // Followed by a derivative-based stage, the simplex only has to reach its basin, which it
          // finds as well in double (GSL) and far cheaper than at MPFR; only a final simplex needs
          // the working precision.
          const double size_tolerance = last ? 0.0 : options.simplex.size_tolerance;
          const CostFunction cost_double = [&](const std::vector<double>& y) {
            return cost_or_infinity(problem_double, y, options);
          };
          if constexpr (std::is_same_v<T, double>) {
            return simplex_gsl(cost_double, x, target_cost, size_tolerance, options.max_evaluations, options.simplex,
                               stage);
          } else if (!last) {
            return convert<T>(simplex_gsl(cost_double, to_doubles(x), to_double(target_cost), size_tolerance,
                                          options.max_evaluations, options.simplex, stage));
          } else {
            return detail::nelder_mead<T>(cost, x, simplex_steps(x, options.simplex), target_cost, T(size_tolerance),
                                          options.max_evaluations, stage);
          }
        }
        case Stage::Ceres:
          if constexpr (std::is_same_v<T, double>) {
            return ceres_refine(problem_double, x, options, stage);
          } else {
            return convert<T>(ceres_refine(problem_double, to_doubles(x), options, stage));
          }
        case Stage::Polish:
          return newton_polish(
              [&](const std::vector<T>& y, std::vector<T>& r) { return detail::try_residual(problem, y, r); },
              problem.num_residuals(), x, options, stage);
        case Stage::Continuation:
          if constexpr (std::is_same_v<T, double>) {
            return continuation_stage(problem_double, x, options, stage);
          } else {
            return convert<T>(continuation_stage(problem_double, to_doubles(x), options, stage));
          }
        case Stage::MultipleShooting:
          if constexpr (std::is_same_v<T, double>) {
            return multiple_shooting_stage(problem_double, x, options, stage);
          } else {
            return convert<T>(multiple_shooting_stage(problem_double, to_doubles(x), options, stage));
          }
        case Stage::Restarts:
          if constexpr (std::is_same_v<T, double>) {
            return restarts_stage(problem_double, x, start, options, stage);
          } else {
            return convert<T>(restarts_stage(problem_double, to_doubles(x), to_doubles(start), options, stage));
          }
      }
      return x;
    }));
  }

  out.unknowns = x;
  std::vector<T> r;
  const bool ok = detail::try_residual(problem, x, r);
  int evaluations = 0;
  finish_summary(out, ok, r, problem.num_unknowns(), options,
                 [&](MatrixT<T>& J) { return detail::jacobian(problem, x, J, evaluations); });
  if (!ok) {
    // Why the residual cannot be evaluated there (the closed form's own refusal), once more.
    try {
      std::vector<T> again(problem.num_residuals());
      problem.template residual<T>(x.data(), again.data());
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& error) {
      out.message += std::string(" (") + error.what() + ")";
    }
  }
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
                                    const std::vector<T>&, const SolveOptions&);                     \
  template SolveSummary<T> solve_by_taylor_shooting<T>(const BoundaryProblem<T>&, const std::vector<T>&,  \
                                                       const SolveOptions&);
KIRCHHOFF_INSTANTIATE_SOLVE(double)
KIRCHHOFF_INSTANTIATE_SOLVE(long double)
KIRCHHOFF_INSTANTIATE_SOLVE(Binary128)
KIRCHHOFF_INSTANTIATE_SOLVE(Mpfr)
#undef KIRCHHOFF_INSTANTIATE_SOLVE

}  // namespace kirchhoff
