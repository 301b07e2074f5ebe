// The solve pipeline: the stages of SolveOptions::stages run in order on the unknowns, each
// dispatched through the stage table (stage_table.cpp), then the verdict (summary.hpp).

#include <exception>
#include <new>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <variant>
#include <vector>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/solver.hpp"
#include "deflation.hpp"
#include "stage.hpp"
#include "summary.hpp"

namespace kirchhoff {

namespace {

template <class T>
double rounded(const T& v) {
  return to_double(v);
}
template <class T>
Vec3<double> rounded(const Vec3<T>& v) {
  return Vec3<double>(to_double(v[0]), to_double(v[1]), to_double(v[2]));
}

/// The right end with every field rounded to double.
template <class T, template <class> class End>
End<double> rounded_end(const End<T>& end) {
  End<double> out;
  std::apply([&](auto&... to) { std::apply([&](const auto&... from) { ((to = rounded(from)), ...); }, end.tie()); },
             out.tie());
  return out;
}

/// The problem with every number rounded to double: the double twin of a problem posed in T.
template <class T>
Problem<double> rounded_to_double(const Problem<T>& p) {
  Problem<double> out;
  out.rod = {rounded(p.rod.length), rounded(p.rod.twist_ratio), rounded(p.rod.bending_stiffness)};
  out.left = {rounded(p.left.position), rounded(p.left.d1), rounded(p.left.d2)};
  out.right = std::visit([](const auto& end) { return RightEnd<double>(rounded_end(end)); }, p.right);
  for (const auto& [name, value] : p.start) out.start[name] = rounded(value);
  return out;
}

/// Why the residual cannot be evaluated at x: the closed form's own refusal; none where it does
/// not refuse (a residual that is not finite).
template <class T>
std::optional<std::string> refusal_at(const BoundaryProblem<T>& problem, const std::vector<T>& x) {
  try {
    std::vector<T> r(problem.num_residuals());
    problem.template residual<T>(x.data(), r.data());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& error) {
    return std::string(error.what());
  }
  return std::nullopt;
}

}  // namespace

template <class T>
SolveSummary<T> solve(const BoundaryProblem<T>& problem, const BoundaryProblem<double>& problem_double,
                      const std::vector<T>& start, const SolveOptions& options) {
  options.validate();
  const auto t0 = solver_detail::Clock::now();
  SolveSummary<T> out = solver_detail::summary_before_stages(problem, start, options);
  if (static_cast<int>(start.size()) != problem.num_unknowns())
    throw InvalidInput("start", "needs one value per unknown");
  std::vector<T> x = start;
  const auto cost = [&](const std::vector<T>& y) { return solver_detail::cost_or_infinity(problem, y, options); };
  out.initial_cost = cost(x);
  for (std::size_t k = 0; k < options.stages.size(); ++k) {
    const Stage which = options.stages[k];
    const solver_detail::StageInput<T> in{problem, problem_double, start, options, k + 1 == options.stages.size()};
    const solver_detail::StageRunner<T> run = solver_detail::stage_runner<T>(which);  // validate(): in the table
    out.stages.push_back(
        solver_detail::run_stage(which, x, cost, options, [&](StageSummary& stage) { return run(in, x, stage); }));
  }
  out.unknowns = x;
  std::vector<T> r;
  const bool ok = detail::try_residual(problem, x, r);
  int evaluations = 0;
  solver_detail::finish_summary(out, ok, r, problem.num_unknowns(), options, [&](solver_detail::MatrixT<T>& J) {
    return detail::jacobian(problem, x, J, evaluations);
  });
  if (!ok) {
    if (const std::optional<std::string> why = refusal_at(problem, x)) out.message += " (" + *why + ")";
  }
  out.seconds = solver_detail::seconds_since(t0);
  return out;
}

template <class T>
SolveSummary<T> solve(const BoundaryProblem<T>& problem, const std::vector<T>& start, const SolveOptions& options) {
  if constexpr (std::is_same_v<T, double>) {
    return solve<double>(problem, problem, start, options);
  } else {
    options.validate();  // before the twin, whose construction may refuse a number beyond double's range
    const BoundaryProblem<double> problem_double(rounded_to_double(problem.problem()));
    return solve<T>(problem, problem_double, start, options);
  }
}

template <class T>
SolveSummary<T> solve(const ProblemSpec& spec, const SolveOptions& options) {
  const BoundaryProblem<T> problem(spec);
  const BoundaryProblem<double> problem_double(spec);
  return solve<T>(problem, problem_double, problem.start(), options);
}

#define KIRCHHOFF_INSTANTIATE(T)                                                                          \
  template SolveSummary<T> solve<T>(const ProblemSpec&, const SolveOptions&);                             \
  template SolveSummary<T> solve<T>(const BoundaryProblem<T>&, const std::vector<T>&, const SolveOptions&); \
  template SolveSummary<T> solve<T>(const BoundaryProblem<T>&, const BoundaryProblem<double>&,              \
                                    const std::vector<T>&, const SolveOptions&);
KIRCHHOFF_FOR_EACH_SCALAR(KIRCHHOFF_INSTANTIATE)
#undef KIRCHHOFF_INSTANTIATE

}  // namespace kirchhoff
