// The continuation stage, a homotopy: from an easy problem (t = 0: a short rod, or the straight
// rod) to the given one (t = 1) in double, a secant predictor and a Levenberg-Marquardt corrector
// per step, with step control and a guard against jumping to another branch. A fallback: it runs
// only where the unknowns are not yet at a root. (Not the branch tracer of `kirchhoff continue`,
// which follows solutions as a parameter of the problem moves.)

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "kirchhoff/solver.hpp"
#include "ceres_stage.hpp"
#include "stage.hpp"

namespace kirchhoff::solver_detail {

namespace {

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
      const SolveSummary<double> s = solve(short_rod, short_rod.start(), local);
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

}  // namespace

std::vector<double> homotopy_stage(const StageInput<double>& in, const std::vector<double>& x, StageSummary& stage) {
  const BoundaryProblem<double>& problem = in.problem;
  const SolveOptions& options = in.options;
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

}  // namespace kirchhoff::solver_detail
