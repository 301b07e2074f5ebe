// Estimated digits (accuracy.hpp) against the digits observed with an
// independent reference: the predicted digits of every output lie within 2 of the observed ones.
//  - eval: closed-form states at 53 and 113 bits from 40-digit decimal inputs (near the separatrix,
//    where double loses most digits of the frame, and a generic rod); observed against the
//    Taylor IVP at 2p + 64 bits from the exact inputs, started from the state at s = 0.
//  - solve: the paper's L = 10 root in double and binary128; observed against the 256-bit root.

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/binary128.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff {
namespace {

struct EvalCase {
  const char* name;
  std::array<const char*, 8> inputs;  // b, F, Mz, M3, P, z0, alpha0, gamma0
  std::vector<double> s;
};

const EvalCase kEvalCases[] = {
    // The paper's P > 0 branch continued to L = 60: m1 = 2.7e-14; double keeps ~3 digits of the
    // frame at s = 60 (accuracy/test_separatrix.cpp).
    {"paper_L60",
     {"0.8", "0.1047394998239722518170546103428372151178", "-0.2618487495599306295426365258570930377945",
      "-0.2618487495599207805134568083979070811695", "0.3753854445790919465284357134588109081732", "0", "0", "0"},
     {20, 60}},
    {"generic", {"0.7", "0.9", "0.31", "-0.22", "0.45", "0.2", "0.3", "-0.1"}, {1.5, 7.0}},
};

template <class T>
RodParameters<T> parameters(const EvalCase& c) {
  std::array<T, 8> v;
  for (int i = 0; i < 8; ++i) v[i] = to_scalar<T>(Decimal(c.inputs[i], std::stod(c.inputs[i])));
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
}

template <class T>
void expect_eval_estimates_within_two_digits(int bits, double& worst) {
  for (const EvalCase& c : kEvalCases) {
    if (bits > 113 && std::string(c.name) == "paper_L60") continue;  // the 576-bit Taylor reference to s = 60 takes 30 s
    std::vector<RodState<T>> states;
    {
      MpfrPrecisionGuard working(bits);  // for T = Mpfr; harmless otherwise
      const ClosedFormRod<T> rod(parameters<T>(c));
      for (double s : c.s) states.push_back(rod.state(T(s)));
    }
    // Predicted: against the closed form at reference_bits.
    std::vector<StateDigits> predicted;
    {
      MpfrPrecisionGuard reference(reference_bits(bits));
      const ClosedFormRod<Mpfr> rod(parameters<Mpfr>(c));
      for (std::size_t i = 0; i < c.s.size(); ++i) predicted.push_back(state_digits(states[i], rod.state(Mpfr(c.s[i])), bits));
    }
    // Observed: against the Taylor IVP at 2p + 64 bits.
    MpfrPrecisionGuard high(2 * bits + 64);
    const RodParameters<Mpfr> p = parameters<Mpfr>(c);
    const RodState<Mpfr> s0 = ClosedFormRod<Mpfr>(p).state(Mpfr(0));
    TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), p.F), p.twist_ratio);
    std::vector<Mpfr> s;
    for (double si : c.s) s.push_back(Mpfr(si));
    const std::vector<RodIvpState<Mpfr>> truth =
        ivp.integrate(RodIvpState<Mpfr>{Vec3<Mpfr>::Zero(), s0.d1, s0.d2, s0.d3, s0.M}, s);
    for (std::size_t i = 0; i < c.s.size(); ++i) {
      const std::vector<std::pair<const char*, std::pair<double, double>>> compared{
          {"z", {predicted[i].z, digits_against(states[i].z, truth[i].d3[2], 1.0, bits)}},
          {"d1", {predicted[i].d1, digits_against(states[i].d1, truth[i].d1, bits)}},
          {"d2", {predicted[i].d2, digits_against(states[i].d2, truth[i].d2, bits)}},
          {"d3", {predicted[i].d3, digits_against(states[i].d3, truth[i].d3, bits)}},
          {"M", {predicted[i].M, digits_against(states[i].M, truth[i].M, bits)}},
          {"R", {predicted[i].R, digits_against(states[i].R, truth[i].R, bits)}},
      };
      for (const auto& [name, pair] : compared) {
        EXPECT_NEAR(pair.first, pair.second, 2.0)
            << c.name << " at " << bits << " bits, s = " << c.s[i] << ", " << name << ": predicted " << pair.first
            << ", observed " << pair.second;
        worst = std::max(worst, std::abs(pair.first - pair.second));
      }
    }
  }
}

TEST(EstimatedDigits, EvalWithinTwoDigitsOfTheObserved) {
  double worst = 0;
  expect_eval_estimates_within_two_digits<double>(53, worst);
  expect_eval_estimates_within_two_digits<Binary128>(113, worst);
  expect_eval_estimates_within_two_digits<Mpfr>(256, worst);
  std::cout << "worst |predicted - observed| digits: " << worst << '\n';
}

/// Near the separatrix double cannot give 6 digits of alpha and gamma at s = 60 (beta = 2.7e-7:
/// only alpha + gamma is well defined, C(alpha) = 3e13): the estimate says so, and keeps the
/// frame (~9.6 digits) and z (full) apart.
TEST(EstimatedDigits, DoubleNearTheSeparatrixIsFlagged) {
  const EvalCase& c = kEvalCases[0];
  const RodState<double> state = ClosedFormRod<double>(parameters<double>(c)).state(60.0);
  MpfrPrecisionGuard reference(reference_bits(53));
  const StateDigits d = state_digits(state, ClosedFormRod<Mpfr>(parameters<Mpfr>(c)).state(Mpfr(60)), 53);
  EXPECT_LT(d.alpha, kFewDigits);
  EXPECT_LT(d.gamma, kFewDigits);
  EXPECT_GT(d.alpha, 2);
  EXPECT_GT(d.d1, 8);
  EXPECT_GT(d.z, 12);  // z itself is well conditioned (C = 3)
}

/// The paper's L = 10 root A in double and binary128: the predicted digits of M3, P and of the
/// right end's moment lie within 2 of those observed against the 256-bit root.
TEST(EstimatedDigits, SolveWithinTwoDigitsOfTheObserved) {
  const ProblemSpec spec = paper_example("10", "-0.25", "-0.37");
  SolveOptions options;
  options.stages = {Stage::Ceres, Stage::Polish};
  options.tolerance = 1e-60;
  std::vector<Mpfr> root;
  {
    MpfrPrecisionGuard guard(256);
    const BoundaryProblem<Mpfr> problem(spec);
    const SolveSummary<Mpfr> s = solve<Mpfr>(problem, BoundaryProblem<double>(spec), problem.start(), options);
    ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
    root = s.unknowns;
  }
  const auto check = [&]<class T>(int bits) {
    const BoundaryProblem<T> problem(spec);
    SolveOptions o = options;
    o.tolerance = bits == 53 ? 1e-13 : 1e-30;
    const SolveSummary<T> s = solve<T>(problem, BoundaryProblem<double>(spec), problem.start(), o);
    ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
    MpfrPrecisionGuard reference_precision(reference_bits(bits));
    const BoundaryProblem<Mpfr> reference(spec);
    const SolveDigits d = solve_digits(problem, s.unknowns, reference, bits);
    ASSERT_TRUE(d.evaluable);
    const double scale = to_double(Mpfr(sqrt(root[0] * root[0] + root[1] * root[1])));
    for (int j = 0; j < 2; ++j) {
      const double observed = digits_against(s.unknowns[j], root[j], scale, bits);
      EXPECT_NEAR(d.unknowns[j], observed, 2.0) << bits << " bits, unknown " << j;
      EXPECT_GT(d.unknowns[j], bits * 0.30103 - 4) << bits << " bits, unknown " << j;
    }
  };
  check.template operator()<double>(53);
  check.template operator()<Binary128>(113);
}

}  // namespace
}  // namespace kirchhoff
