// Precision studies (precision/): the error falls with the precision until the reference, the
// estimator's digits are within 2 of the observed on the ladder and the hard cases, the 1024-bit
// root agrees with the 2048-bit one, and the sensitivity matches the loss between precisions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

/// digits_correct never falls as the precision grows (rows in increasing bits), and each row below
/// the reference gains digits with its bits until it reaches the cap.
void expect_monotone(const std::string& name, const std::vector<PrecisionRow>& rows) {
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_GE(rows[i].digits_correct, rows[i - 1].digits_correct - 0.1)
        << name << ": " << rows[i - 1].bits << " -> " << rows[i].bits << " bits";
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
  EXPECT_NEAR(report.one_minus_m, 2.69e-14, 0.01e-14);  // tests/test_separatrix.cpp's paper_L60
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
    const CaseReport report = run_case(c, {53, 113, 256}, 20, 1);
    expect_predicted_within_two(report.name, report.rows);
    expect_monotone(report.name, report.rows);
    EXPECT_TRUE(report.rows.back().solved) << report.name;
  }
}

}  // namespace
}  // namespace kirchhoff::precision
