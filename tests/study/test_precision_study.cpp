// Precision studies (precision/): the error falls with the precision until the reference, the
// estimator's digits are within 2 of the observed on the ladder and the hard cases, the 1024-bit
// root agrees with the 2048-bit one, and the sensitivity matches the loss between precisions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/paper_example.hpp"
#include "precision/ladder.hpp"
#include "precision/precision_study.hpp"

namespace kirchhoff::precision {
namespace {

/// The digits 950 bits hold.
const double k950Bits = 950 * std::log10(2.0);

/// The paper's L = 10 problem as in examples/paper_L10.json (start (-2, -2), simplex + ceres).
ProblemSpec paper_L10() {
  ProblemSpec spec = paper_example("10", "-2", "-2");
  spec.solver.options.tolerance = 1e-14;
  return spec;
}

void expect_predicted_within_two(const std::string& name, const std::vector<PrecisionRow>& rows) {
  for (const PrecisionRow& r : rows)
    EXPECT_NEAR(r.predicted_digits, r.digits_correct, 2.0)
        << name << " at " << r.bits << " bits (" << r.status << ", solved " << r.solved << ")";
}

/// Over the rows that solve the problem (rows in increasing bits), digits_correct never falls as
/// the precision grows. (A row that does not solve it is held to its estimate only: at L = 80 on
/// the paper's branch double returns 9.4 digits, long double 7.1, neither converged, both
/// estimated to 0.1 digit.)
void expect_monotone(const std::string& name, const std::vector<PrecisionRow>& rows) {
  const PrecisionRow* previous = nullptr;
  for (const PrecisionRow& r : rows) {
    if (!r.solved) continue;
    if (previous) {
      EXPECT_GE(r.digits_correct, previous->digits_correct - 0.1)
          << name << ": " << previous->bits << " -> " << r.bits << " bits";
    }
    previous = &r;
  }
}

TEST(PrecisionStudy, PaperL10ErrorFallsWithPrecisionAndThePredictionHolds) {
  StudyOptions options;
  options.bits = {53, 64, 113, 128, 256, 512};
  options.repeats = 1;
  options.rk8pd_tolerances = {1e-8};
  options.taylor_bits = {128};
  const StudyResult result = run_study(paper_L10(), options);
  EXPECT_EQ(result.reference.bits, 1024);
  ASSERT_EQ(result.closed_form.size(), options.bits.size());
  for (const PrecisionRow& r : result.closed_form) {
    EXPECT_TRUE(r.solved) << r.bits;
    // Every reported quantity within 3 digits of all the precision holds.
    EXPECT_GE(r.digits_correct, r.bits * std::log10(2.0) - 3) << r.bits;
  }
  expect_monotone("paper_L10", result.closed_form);
  expect_predicted_within_two("paper_L10", result.closed_form);
  // The baselines reach the same root: rk8pd at 1e-8 to about 8 digits, Taylor at 128 bits to ~35.
  ASSERT_EQ(result.baselines.size(), 2u);
  EXPECT_GE(result.baselines[0].digits_correct, 6);
  EXPECT_GE(result.baselines[1].digits_correct, 128 * std::log10(2.0) - 4);
  // Sensitivity: the loss observed between precisions within 2 digits of the largest predicted.
  ASSERT_FALSE(result.sensitivity.empty());
  double lost = 0;
  for (const Sensitivity& s : result.sensitivity) lost = std::max(lost, s.digits_lost);
  EXPECT_NEAR(result.observed_digits_lost, lost, 2.0);
}

TEST(PrecisionStudy, Root1024AgreesWith2048AtL10) {
  const ProblemSpec spec = paper_L10();
  const Reference reference = solve_reference(spec, 2048);
  const PrecisionRow row = measure_closed_form(spec, 1024, reference, 20, 1);
  EXPECT_TRUE(row.solved);
  EXPECT_GE(row.digits_correct, k950Bits);
}

TEST(PrecisionLadder, Root1024AgreesWith2048AtL60) {
  const std::vector<HardCase> rung = paper_branch({60});
  const CaseReport report = run_case(rung[0], {1024}, 20, 1);
  EXPECT_EQ(report.reference.bits, 2048);
  ASSERT_EQ(report.rows.size(), 1u);
  EXPECT_TRUE(report.rows[0].solved);
  EXPECT_GE(report.rows[0].digits_correct, k950Bits);
  EXPECT_NEAR(report.one_minus_m, 2.69e-14, 0.01e-14);  // accuracy/test_separatrix.cpp's paper_L60
}

/// The short ladder of CI: L = 10, 40, 80 on the paper's branch.
TEST(PrecisionLadder, ShortLadderPredictionsWithinTwoDigits) {
  const std::vector<int> bits{53, 64, 113, 128, 256};
  const std::vector<HardCase> rungs = paper_branch({10, 40, 80});
  ASSERT_EQ(rungs.size(), 3u);
  double previous_m1 = 1;
  for (const HardCase& rung : rungs) {
    const CaseReport report = run_case(rung, bits, 20, 1);
    expect_predicted_within_two(report.name, report.rows);
    expect_monotone(report.name, report.rows);
    // Towards the separatrix: 1 - m falls with L.
    EXPECT_LT(report.one_minus_m, previous_m1) << report.name;
    previous_m1 = report.one_minus_m;
    EXPECT_TRUE(report.rows.back().solved) << report.name;
    EXPECT_GT(report.bits_for_15_digits, 0) << report.name;
  }
}

TEST(PrecisionLadder, HardCasesPredictionsWithinTwoDigits) {
  for (const HardCase& c : other_hard_cases()) {
    // Known defect (DISABLED_ClosedFormThroughTheSouthPoleMatchesTheTaylorRod): at Mz = -M3 the
    // closed form can turn the rod past z = -1 by pi about Z, so that a root and its Newton
    // correction at another precision sit on different sides of it (64 bits: 0 digits estimated).
    if (c.name == "bottom_Mz_eq_minus_M3") continue;
    const CaseReport report = run_case(c, {53, 64, 113}, 20, 1);
    expect_predicted_within_two(report.name, report.rows);
    expect_monotone(report.name, report.rows);
    EXPECT_TRUE(report.rows.back().solved) << report.name;
  }
}

/// The rod through z = -1 (Mz = -M3: z1 = -1), posed as other_hard_cases()'s clamped-loaded
/// problem and evaluated at its solution (M3, P) = (0.3, 0.8), against the Taylor integration from
/// the same left-end state: the closed form's right end is the Taylor rod's turned by pi about Z
/// (R = (-3.11, 0.54, .) against (3.11, -0.54, .)), while M3 = 0.3 +- 1e-30 agrees with it; the
/// body-frame curvatures, and so the clamped-loaded residual, do not see it. (RodParameters with
/// exactly -0.3, 0.3, z0 = -0.5, gamma0 = 0 evaluate correctly: the problem's z0 and gamma0 carry
/// the rounding of its decimal frame.) Found by the ladder's estimate at 96 bits; enable when
/// closed_form.hpp is fixed.
TEST(PrecisionLadder, ClosedFormThroughTheSouthPoleMatchesTheTaylorRod) {
  const HardCase bottom = other_hard_cases()[2];
  ASSERT_EQ(bottom.name, "bottom_Mz_eq_minus_M3");
  MpfrPrecisionGuard precision(128);
  const BoundaryProblem<Mpfr> problem(bottom.spec);
  const std::vector<Mpfr> x{Mpfr("0.3"), Mpfr("0.8")};
  const RodSample<Mpfr> right = problem.ends(x).second;
  TaylorIvp<Mpfr> ivp(problem.force(x), problem.twist_ratio());
  const RodIvpState<Mpfr> taylor = ivp.integrate(problem.initial_state(x), {problem.length()}).back();
  EXPECT_LT(to_double(Mpfr((right.position - taylor.R).norm())), 1e-30);
  EXPECT_LT(to_double(Mpfr((right.d1 - taylor.d1).norm())), 1e-30);
}

}  // namespace
}  // namespace kirchhoff::precision
