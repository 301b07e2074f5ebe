// Precision studies (precision_study.hpp): the closed form at every precision against a reference,
// the shooting baselines, and the sensitivity of the unknowns to the boundary data.
#include "precision/precision_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <boost/multiprecision/eigen.hpp>

#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/scalar_dispatch.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::precision {

namespace {

using Clock = std::chrono::steady_clock;
using MatrixMpfr = Eigen::Matrix<Mpfr, Eigen::Dynamic, Eigen::Dynamic>;
using VectorMpfr = Eigen::Matrix<Mpfr, Eigen::Dynamic, 1>;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/// Decimal text read at the working precision.
std::vector<Mpfr> to_mpfr(const std::vector<std::string>& text) {
  std::vector<Mpfr> out;
  for (const std::string& t : text) out.push_back(Mpfr(t));
  return out;
}

template <class T>
std::vector<std::string> decimals(const std::vector<T>& x) {
  std::vector<std::string> out;
  for (const T& v : x) out.push_back(to_decimal_string(v));
  return out;
}

template <class T>
int total_evaluations(const SolveSummary<T>& summary) {
  int evaluations = 0;
  for (const StageSummary& s : summary.stages) evaluations += s.evaluations;
  return evaluations;
}

/// Converged, or a last polish that stopped because its step fell below the working precision
/// (the residual at its rounding floor, which may lie above a tolerance scaled with epsilon alone
/// where the Jacobian is large).
template <class T>
bool reached_rounding_floor(const SolveSummary<T>& summary) {
  if (summary.status == SolveStatus::Converged) return true;
  if (summary.status == SolveStatus::Failed || summary.stages.empty()) return false;
  const StageSummary& last = summary.stages.back();
  return last.stage == Stage::Polish &&
         (last.message == "step below the working precision" || last.message == "residual exactly zero");
}

template <class T>
void fill_solve_fields(PrecisionRow& row, const SolveSummary<T>& summary) {
  row.status = to_string(summary.status);
  row.residual_norm = to_double(summary.residual_norm);
  row.evaluations = total_evaluations(summary);
  row.unknowns = decimals(summary.unknowns);
}

/// Observed digits of the unknowns x of `problem` (p = bits) against the reference root.
template <class T>
double observed_unknown_digits(const ProblemSpec& spec, const BoundaryProblem<T>& problem, const std::vector<T>& x,
                               const Reference& reference, int bits) {
  MpfrPrecisionGuard precision(reference.bits);
  const BoundaryProblem<Mpfr> exact(spec);
  const SolveDigits d = solve_digits_against(problem, x, exact, to_mpfr(reference.unknowns), bits);
  return *std::min_element(d.unknowns.begin(), d.unknowns.end());
}

/// Fewest observed digits of p-bit samples (computed at p bits by the caller) against the
/// reference rod at the same arc lengths.
template <class T>
double observed_sample_digits(const ProblemSpec& spec, const std::vector<RodSample<T>>& values,
                              const Reference& reference, int bits) {
  MpfrPrecisionGuard precision(reference.bits);
  const BoundaryProblem<Mpfr> exact(spec);
  std::vector<Mpfr> s;
  for (const RodSample<T>& v : values) s.push_back(to_reference(v.s));
  const std::vector<RodSample<Mpfr>> expected = exact.samples(to_mpfr(reference.unknowns), s);
  const double L = to_double(exact.length()), EI = to_double(exact.bending_stiffness());
  double fewest = bits * std::log10(2.0);
  for (std::size_t i = 0; i < values.size(); ++i)
    fewest = std::min(fewest, sample_digits(values[i], expected[i], L, EI, bits).fewest());
  return fewest;
}

}  // namespace

int study_reference_bits(int max_bits) { return std::max(2 * max_bits, reference_bits(max_bits)); }

SolveOptions study_options(const SolveOptions& file_options, int bits) {
  SolveOptions options = file_options;
  if (std::find(options.stages.begin(), options.stages.end(), Stage::Polish) == options.stages.end())
    options.stages.push_back(Stage::Polish);
  options.tolerance = std::max(std::ldexp(file_options.tolerance, 53 - bits), std::numeric_limits<double>::min());
  return options;
}

Reference solve_reference(const ProblemSpec& spec, int bits) {
  return with_scalar_for_bits(bits, [&]<class T>() {
    const auto t0 = Clock::now();
    const BoundaryProblem<T> problem(spec);
    const BoundaryProblem<double> problem_double(spec);
    const SolveSummary<T> summary =
        solve<T>(problem, problem_double, problem.start(), study_options(spec.solver.options, bits));
    if (!reached_rounding_floor(summary))
      throw std::runtime_error("the reference solve at " + std::to_string(bits) + " bits did not converge: " +
                               summary.message);
    return Reference{bits, decimals(summary.unknowns), to_string(summary.status), to_double(summary.residual_norm),
                     seconds_since(t0)};
  });
}

PrecisionRow measure_closed_form(const ProblemSpec& spec, int bits, const Reference& reference, int samples,
                                 int repeats) {
  return with_scalar_for_bits(bits, [&]<class T>() {
    const SolveOptions options = study_options(spec.solver.options, bits);
    const BoundaryProblem<T> problem(spec);
    const BoundaryProblem<double> problem_double(spec);
    SolveSummary<T> summary;
    std::vector<RodSample<T>> shape;  // the ends and the samples, at the working precision
    std::vector<double> seconds;
    for (int k = 0; k < std::max(1, repeats); ++k) {
      const auto t0 = Clock::now();
      summary = solve<T>(problem, problem_double, problem.start(), options);
      shape.clear();
      if (summary.status != SolveStatus::Failed) {
        const auto ends = problem.ends(summary.unknowns);
        shape = problem.samples(summary.unknowns, samples);
        shape.push_back(ends.first);
        shape.push_back(ends.second);
      }
      seconds.push_back(seconds_since(t0));
    }
    PrecisionRow row;
    row.bits = bits;
    row.seconds = median(seconds);
    fill_solve_fields(row, summary);
    if (summary.status == SolveStatus::Failed) return row;
    row.digits_unknowns = observed_unknown_digits(spec, problem, summary.unknowns, reference, bits);
    const std::vector<RodSample<T>> ends(shape.end() - 2, shape.end());
    shape.resize(shape.size() - 2);
    row.digits_ends = observed_sample_digits(spec, ends, reference, bits);
    row.digits_samples = observed_sample_digits(spec, shape, reference, bits);
    row.digits_correct = std::min({row.digits_unknowns, row.digits_ends, row.digits_samples});
    row.solved = reached_rounding_floor(summary) && row.digits_correct >= 1;
    {
      MpfrPrecisionGuard precision(reference_bits(bits));
      const BoundaryProblem<Mpfr> estimate(spec);
      row.predicted_digits = solve_digits(problem, summary.unknowns, estimate, bits).fewest();
    }
    return row;
  });
}

namespace {

/// The rk8pd shooting baseline at one tolerance (double), and its result for the Taylor rows.
PrecisionRow measure_rk8pd(const ProblemSpec& spec, double tolerance, const Reference& reference, int repeats,
                           std::vector<double>& unknowns) {
  const BoundaryProblem<double> problem(spec);
  Rk8pdOptions ivp;
  ivp.rel_tol = ivp.abs_tol = tolerance;
  SolveSummary<double> summary;
  std::vector<double> seconds;
  for (int k = 0; k < std::max(1, repeats); ++k) {
    const auto t0 = Clock::now();
    summary = solve_by_shooting(problem, problem.start(), spec.solver.options, ivp);
    seconds.push_back(seconds_since(t0));
  }
  PrecisionRow row;
  row.method = "rk8pd";
  row.ivp_tolerance = tolerance;
  row.seconds = median(seconds);
  fill_solve_fields(row, summary);
  unknowns = summary.unknowns;
  if (summary.status == SolveStatus::Failed) return row;
  row.digits_unknowns = row.digits_correct = observed_unknown_digits(spec, problem, summary.unknowns, reference, 53);
  row.solved = row.digits_correct >= 1;
  return row;
}

/// The Taylor shooting baseline at `bits`: Newton at that precision from the rk8pd result (whose
/// time, `start_seconds`, is added).
PrecisionRow measure_taylor(const ProblemSpec& spec, int bits, const std::vector<double>& start,
                            double start_seconds, const Reference& reference, int repeats) {
  return with_scalar_for_bits(bits, [&]<class T>() {
    const BoundaryProblem<T> problem(spec);
    SolveOptions options = study_options(spec.solver.options, bits);
    options.stages = {Stage::Polish};
    std::vector<T> x0;
    for (double v : start) x0.push_back(T(v));
    SolveSummary<T> summary;
    std::vector<double> seconds;
    for (int k = 0; k < std::max(1, repeats); ++k) {
      const auto t0 = Clock::now();
      summary = solve_by_taylor_shooting(problem, x0, options);
      seconds.push_back(start_seconds + seconds_since(t0));
    }
    PrecisionRow row;
    row.method = "taylor";
    row.bits = bits;
    row.seconds = median(seconds);
    fill_solve_fields(row, summary);
    if (summary.status == SolveStatus::Failed) return row;
    row.digits_unknowns = row.digits_correct = observed_unknown_digits(spec, problem, summary.unknowns, reference, bits);
    row.solved = reached_rounding_floor(summary) && row.digits_correct >= 1;
    return row;
  });
}

/// v rotated by `angle` about the unit axis e_k (Rodrigues).
Vec3<Mpfr> rotated(const Vec3<Mpfr>& v, int k, const Mpfr& angle) {
  using std::cos;
  using std::sin;
  Vec3<Mpfr> e = Vec3<Mpfr>::Zero();
  e[k] = 1;
  return v * cos(angle) + e.cross(v) * sin(angle) + e * (e.dot(v) * (1 - cos(angle)));
}

void add_to_component(Vec3<Mpfr>& v, int c, const Mpfr& t) { v[c] += t; }
void add_to_component(Mpfr& v, int, const Mpfr& t) { v += t; }
double norm_of_datum(const Vec3<Mpfr>& v) { return norm_of(v); }
double norm_of_datum(const Mpfr& v) { return std::abs(to_double(v)); }
constexpr int components_of(const Vec3<Mpfr>&) { return 3; }
constexpr int components_of(const Mpfr&) { return 1; }

}  // namespace

std::vector<Sensitivity> sensitivity(const ProblemSpec& spec, const Reference& reference) {
  using std::sqrt;
  MpfrPrecisionGuard precision(kSensitivityBits);
  const Problem<Mpfr> base = to_problem<Mpfr>(spec);
  const BoundaryProblem<Mpfr> problem(base);
  const std::vector<Mpfr> x = to_mpfr(reference.unknowns);
  MatrixMpfr J;
  int evaluations = 0;
  if (!detail::jacobian(problem, x, J, evaluations)) return {};
  const auto solver = J.completeOrthogonalDecomposition();
  double x_norm = 0;
  for (const Mpfr& v : x) x_norm += to_double(v) * to_double(v);
  x_norm = std::sqrt(x_norm);
  const Mpfr h = Mpfr(std::ldexp(1.0, -kSensitivityBits / 3));

  // |dx/dt| for the perturbations perturb(problem, t) of one group (one per component), each a
  // change of the datum by t times the group's scale.
  const auto condition = [&](int components, const auto& perturb) {
    double sum = 0;
    for (int c = 0; c < components; ++c) {
      VectorMpfr column(problem.num_residuals());
      std::vector<Mpfr> rp, rm;
      Problem<Mpfr> p = base;
      perturb(p, c, h);
      const bool ok_p = detail::try_residual(BoundaryProblem<Mpfr>(p), x, rp);
      p = base;
      perturb(p, c, Mpfr(-h));
      const bool ok_m = detail::try_residual(BoundaryProblem<Mpfr>(p), x, rm);
      if (!ok_p || !ok_m) return std::numeric_limits<double>::infinity();
      for (int i = 0; i < column.size(); ++i) column[i] = (rp[i] - rm[i]) / (2 * h);
      const VectorMpfr dx = solver.solve(column);
      for (int j = 0; j < dx.size(); ++j) sum += to_double(dx[j]) * to_double(dx[j]);
    }
    return std::sqrt(sum) / x_norm;
  };
  std::vector<Sensitivity> out;
  const auto add = [&](const std::string& datum, double c) {
    out.push_back({datum, c, std::log10(std::max(1.0, c))});
  };
  // The right end's data, field by field (their order in the kind's tie()).
  std::visit(
      [&](const auto& end) {
        std::size_t field = 0;
        std::apply(
            [&](const auto&... data) {
              (
                  [&](const auto& datum) {
                    const std::size_t f = field++;
                    const double scale = norm_of_datum(datum);
                    if (!(scale > 0)) return;
                    add(end.fields[f], condition(components_of(datum), [&](Problem<Mpfr>& p, int c, const Mpfr& t) {
                          std::visit(
                              [&](auto& e) {
                                std::size_t g = 0;
                                std::apply(
                                    [&](auto&... d) { ((g++ == f ? add_to_component(d, c, t * Mpfr(scale)) : void()), ...); },
                                    e.tie());
                              },
                              p.right);
                        }));
                  }(data),
                  ...);
            },
            end.tie());
      },
      base.right);
  add("rod.length", condition(1, [&](Problem<Mpfr>& p, int, const Mpfr& t) { p.rod.length *= 1 + t; }));
  add("left.frame", condition(3, [&](Problem<Mpfr>& p, int k, const Mpfr& t) {
        p.left.d1 = rotated(p.left.d1, k, t);
        p.left.d2 = rotated(p.left.d2, k, t);
      }));
  return out;
}

StudyResult run_study(const ProblemSpec& spec, const StudyOptions& options) {
  if (options.bits.empty()) throw InvalidInput("--bits", "needs at least one precision");
  const auto t0 = Clock::now();
  StudyResult result;
  const int max_bits = std::max(*std::max_element(options.bits.begin(), options.bits.end()),
                                options.taylor_bits.empty() ? 0 : *std::max_element(options.taylor_bits.begin(),
                                                                                    options.taylor_bits.end()));
  result.reference = solve_reference(spec, study_reference_bits(max_bits));
  const auto t_rows = Clock::now();
  for (int bits : options.bits)
    result.closed_form.push_back(measure_closed_form(spec, bits, result.reference, options.samples, options.repeats));
  result.closed_form_seconds = seconds_since(t_rows);

  std::vector<double> losses;
  for (const PrecisionRow& row : result.closed_form)
    if (row.solved && row.bits < result.reference.bits) losses.push_back(row.bits * std::log10(2.0) - row.digits_unknowns);
  result.observed_digits_lost = median(losses);

  std::vector<double> best_rk8pd;  // the result at the smallest tolerance: the Taylor rows' start
  double best_rk8pd_seconds = 0, smallest = std::numeric_limits<double>::infinity();
  for (double tolerance : options.rk8pd_tolerances) {
    std::vector<double> unknowns;
    result.baselines.push_back(measure_rk8pd(spec, tolerance, result.reference, options.repeats, unknowns));
    if (tolerance < smallest) smallest = tolerance, best_rk8pd = unknowns, best_rk8pd_seconds = result.baselines.back().seconds;
  }
  if (!options.taylor_bits.empty()) {
    if (best_rk8pd.empty()) {  // no rk8pd rows asked for: the start at 1e-14 is still needed
      PrecisionRow start = measure_rk8pd(spec, 1e-14, result.reference, options.repeats, best_rk8pd);
      best_rk8pd_seconds = start.seconds;
    }
    for (int bits : options.taylor_bits)
      result.baselines.push_back(
          measure_taylor(spec, bits, best_rk8pd, best_rk8pd_seconds, result.reference, options.repeats));
  }
  if (options.sensitivity) result.sensitivity = sensitivity(spec, result.reference);
  result.total_seconds = seconds_since(t0);
  return result;
}

}  // namespace kirchhoff::precision
