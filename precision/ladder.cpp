// The hard-case ladder (ladder.hpp): the paper's branch by natural continuation in L, the other
// hard cases from closed-form rods, and each case measured at every precision.
#include "precision/ladder.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <boost/multiprecision/eigen.hpp>

#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::precision {

namespace {

/// The shortest decimal text of a length (the continuation's lengths are multiples of 2^-k).
std::string length_text(double L) { return to_decimal_string(L); }

/// The paper's problem at L started from x (every digit), solved with `stages` at the working
/// precision of Mpfr; returns the root, or nothing where Newton does not reach its rounding floor.
std::optional<std::vector<Mpfr>> paper_root(double L, const std::vector<Mpfr>& x, const std::vector<Stage>& stages) {
  ProblemSpec spec = paper_example(length_text(L), to_decimal_string(x[0]), to_decimal_string(x[1]));
  spec.solver.options.stages = stages;
  const SolveOptions options = study_options(spec.solver.options, ScalarTraits<Mpfr>::bits());
  const BoundaryProblem<Mpfr> problem(spec);
  const BoundaryProblem<double> problem_double(spec);
  const SolveSummary<Mpfr> summary = solve<Mpfr>(problem, problem_double, problem.start(), options);
  const bool floor = summary.status == SolveStatus::Converged ||
                     (!summary.stages.empty() && summary.stages.back().message == "step below the working precision");
  if (!floor) return std::nullopt;
  return summary.unknowns;
}

std::vector<std::string> texts(const std::vector<Mpfr>& x) {
  return {to_decimal_string(x[0]), to_decimal_string(x[1])};
}

}  // namespace

std::vector<HardCase> paper_branch(const std::vector<double>& lengths) {
  MpfrPrecisionGuard precision(kContinuationBits);
  constexpr double kFirst = 20;  // Table 1's rung whose printed start double solves
  const std::optional<std::vector<Mpfr>> first =
      paper_root(kFirst, {Mpfr("-0.260"), Mpfr("0.375")}, {Stage::Ceres, Stage::Polish});
  if (!first) throw std::runtime_error("ladder: the paper's L = 20 root from (-0.260, 0.375) did not converge");
  // One walk up and one down from L = 20; each point: L -> (root, the previous point's root).
  std::map<double, std::pair<std::vector<Mpfr>, std::vector<Mpfr>>> at;
  at[kFirst] = {*first, {Mpfr("-0.260"), Mpfr("0.375")}};
  for (const double direction : {1.0, -1.0}) {
    double target = kFirst;
    for (double L : lengths) target = direction > 0 ? std::max(target, L) : std::min(target, L);
    double L = kFirst, step = kContinuationStep, previous_step = 0;
    std::vector<Mpfr> x = *first, x_previous = *first;
    while (direction * (target - L) > 0) {
      // The next length: a step, but never past a length asked for.
      double next = L + direction * step;
      for (double wanted : lengths)
        if (direction * (wanted - L) > 0 && direction * (next - wanted) > 0) next = wanted;
      const double h = next - L;
      std::vector<Mpfr> predicted = x;
      if (previous_step != 0)
        for (std::size_t j = 0; j < x.size(); ++j) predicted[j] += (x[j] - x_previous[j]) * Mpfr(h / previous_step);
      const std::optional<std::vector<Mpfr>> root = paper_root(next, predicted, {Stage::Polish});
      if (!root) {
        step /= 2;
        if (step < 1.0 / 64) throw std::runtime_error("ladder: continuation stalled at L = " + length_text(L));
        continue;
      }
      x_previous = x;
      x = *root;
      at[next] = {x, x_previous};
      previous_step = h;
      L = next;
      step = std::min(kContinuationStep, step * 2);
    }
  }
  std::vector<HardCase> out;
  for (double L : lengths) {
    const auto& [root, start] = at.at(L);
    std::ostringstream description;
    description << "paper's P > 0 branch at L = " << L << " (start: the continuation's previous root)";
    HardCase c{"paper_L" + length_text(L), description.str(),
               paper_example(length_text(L), to_decimal_string(start[0]), to_decimal_string(start[1])), texts(root)};
    c.spec.solver.options.stages = {Stage::Ceres};  // + polish (study_options)
    out.push_back(c);
  }
  return out;
}

namespace {

/// A clamped-loaded problem whose solution is the rod (b, F, Mz, M3, P, z0) of length L with
/// alpha0 = gamma0 = 0, in the global frame XYZ (Z along the force): the left clamp is the
/// closed form's frame at s = 0, the right end's load its force F e_Z and the moment M(L) of the
/// Taylor integration (ivp.hpp, independent of the closed form) from that state. Data at 256 bits.
HardCase rod_case(const std::string& name, const std::string& description, const std::array<const char*, 6>& rod,
                  const char* length) {
  MpfrPrecisionGuard precision(256);
  const auto number = [](const Mpfr& v) { return Decimal(to_decimal_string(v), to_double(v)); };
  const auto vector = [&](const Vec3<Mpfr>& v) { return Decimal3{number(v[0]), number(v[1]), number(v[2])}; };
  RodParameters<Mpfr> p{Mpfr(rod[0]), Mpfr(rod[1]), Mpfr(rod[2]), Mpfr(rod[3]), Mpfr(rod[4]), Mpfr(rod[5])};
  const RodState<Mpfr> left = ClosedFormRod<Mpfr>(p).state(Mpfr(0));
  const Vec3<Mpfr> force(Mpfr(0), Mpfr(0), p.F);
  TaylorIvp<Mpfr> ivp(force, p.twist_ratio);
  const RodIvpState<Mpfr> right =
      ivp.integrate({Vec3<Mpfr>::Zero(), left.d1, left.d2, left.d3, left.M}, {Mpfr(length)}).back();
  HardCase c;
  c.name = name;
  c.description = description;
  c.spec.rod.length = number(Mpfr(length));
  c.spec.rod.twist_ratio = number(p.twist_ratio);
  c.spec.left = {vector(Vec3<Mpfr>::Zero()), vector(left.d1), vector(left.d2)};
  c.spec.right = LoadedEnd<Decimal>{vector(force), vector(right.M)};
  // 0.1 % away from the solution (P = 0: by 1e-3).
  const Mpfr M3_start = p.M3 * Mpfr("1.001"), P_start = p.P == 0 ? Mpfr("0.001") : Mpfr(p.P * Mpfr("1.001"));
  c.spec.start = {{"M3", number(M3_start)}, {"P", number(P_start)}};
  c.spec.solver.options.stages = {Stage::Ceres};
  c.solution = {to_decimal_string(p.M3), to_decimal_string(p.P)};
  return c;
}

}  // namespace

std::vector<HardCase> other_hard_cases() {
  // b, F, Mz, M3, P, z0
  return {
      rod_case("turning_point", "z0 at a turning point (P = 0)", {"0.8", "0.5", "0.3", "0.2", "0", "0.3"}, "10"),
      rod_case("top_Mz_eq_M3", "z through +1 (Mz = M3: z2 = 1)", {"0.8", "0.4", "0.3", "0.3", "0.8", "0.5"}, "10"),
      rod_case("bottom_Mz_eq_minus_M3", "z through -1 (Mz = -M3: z1 = -1)", {"0.8", "0.4", "-0.3", "0.3", "0.8", "-0.5"},
               "10"),
      rod_case("weak_force", "F = 1e-6", {"0.8", "0.000001", "0.3", "0.2", "0.4", "0.1"}, "10"),
      rod_case("many_periods", "many periods of z (F = 2, L = 100)", {"0.8", "2", "0.5", "0.3", "0.5", "0"}, "100"),
  };
}

CaseReport run_case(const HardCase& hard_case, const std::vector<int>& bits, int samples, int repeats) {
  if (bits.empty()) throw InvalidInput("--bits", "needs at least one precision");
  CaseReport report;
  report.name = hard_case.name;
  report.description = hard_case.description;
  report.length = hard_case.spec.rod.length.value;
  // The reference: polish from the best known root.
  ProblemSpec reference_spec = hard_case.spec;
  const std::vector<std::string> names = BoundaryProblem<double>(hard_case.spec).unknown_names();
  for (std::size_t j = 0; j < hard_case.solution.size(); ++j)
    reference_spec.start[names[j]] = Decimal(hard_case.solution[j], std::stod(hard_case.solution[j]));
  reference_spec.solver.options.stages = {Stage::Polish};
  report.reference = solve_reference(reference_spec, study_reference_bits(*std::max_element(bits.begin(), bits.end())));
  for (int b : bits) report.rows.push_back(measure_closed_form(hard_case.spec, b, report.reference, samples, repeats));

  {
    MpfrPrecisionGuard precision(report.reference.bits);
    const BoundaryProblem<Mpfr> problem(hard_case.spec);
    std::vector<Mpfr> root;
    for (const std::string& t : report.reference.unknowns) root.push_back(Mpfr(t));
    const PlacedRod<Mpfr> placed = problem.place<Mpfr>(root.data());
    report.one_minus_m = to_double(ClosedFormRod<Mpfr>(placed.parameters).roots().m1);
    Eigen::Matrix<Mpfr, Eigen::Dynamic, Eigen::Dynamic> J;
    int evaluations = 0;
    if (detail::jacobian(problem, root, J, evaluations)) {
      Eigen::MatrixXd Jd(J.rows(), J.cols());
      for (int i = 0; i < J.rows(); ++i)
        for (int j = 0; j < J.cols(); ++j) Jd(i, j) = to_double(J(i, j));
      const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Jd).singularValues();
      report.singular_values.assign(sv.data(), sv.data() + sv.size());
    }
  }

  std::vector<double> losses;
  for (const PrecisionRow& row : report.rows) {
    if (!row.solved) continue;
    if (row.bits < report.reference.bits) losses.push_back(row.bits * std::log10(2.0) - row.digits_correct);
    if (row.digits_correct >= 15 && (report.bits_for_15_digits < 0 || row.bits < report.bits_for_15_digits))
      report.bits_for_15_digits = row.bits;
  }
  std::sort(losses.begin(), losses.end());
  const double loss = losses.empty() ? std::numeric_limits<double>::quiet_NaN() : losses[losses.size() / 2];
  report.extrapolated_bits_for_15 = (15 + loss) / std::log10(2.0);

  std::ostringstream verdict;
  const auto in_double = std::find_if(report.rows.begin(), report.rows.end(), [](const PrecisionRow& r) { return r.bits == 53; });
  if (in_double == report.rows.end()) {
    verdict << "double not run";
  } else if (in_double->status == "failed" || !(in_double->predicted_digits >= 1)) {
    verdict << "double cannot solve it (" << in_double->status << ", |r| = " << in_double->residual_norm
            << ", estimated " << in_double->predicted_digits << " digits)";
  } else {
    verdict.precision(3);
    verdict << "double";
    if (!in_double->solved) verdict << " (" << in_double->status << ", |r| = " << in_double->residual_norm << ")";
    verdict << ':';
    for (std::size_t j = 0; j < names.size(); ++j) verdict << ' ' << names[j] << " = " << in_double->unknowns[j];
    verdict << " with " << in_double->predicted_digits << " estimated digits (observed " << in_double->digits_correct
            << ")";
  }
  report.double_verdict = verdict.str();
  return report;
}

}  // namespace kirchhoff::precision
