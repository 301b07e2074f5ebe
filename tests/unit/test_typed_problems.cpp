// Problems posed in code: every kind from typed values only, no decimal text;
// the library's validation names the field; the file path (ProblemSpec) gives the same problem.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/shooting.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff {
namespace {

using V = Vec3<double>;

SolveOptions ceres_polish(double tolerance) {
  SolveOptions o;
  o.stages = {Stage::Ceres, Stage::Polish};
  o.tolerance = tolerance;
  return o;
}

/// A scaled rod (b = 0.8) of length L clamped at the origin with d3 = e_z.
template <class End>
Problem<double> scaled(double length, End right) {
  Problem<double> p;
  p.rod = {length, 0.8, 1.0};
  p.left = {V(0, 0, 0), V(1, 0, 0), V(0, 1, 0)};
  p.right = std::move(right);
  return p;
}

template <class T>
SolveSummary<T> solve_typed(const Problem<T>& problem, const SolveOptions& options) {
  const BoundaryProblem<T> p(problem);
  return solve(p, p.start(), options);
}

/// The paper's example posed in code (physical units, EI = E pi r^4 / 4) solves to the same root,
/// bit for bit, as the same problem read from decimal text.
TEST(TypedProblems, ClampedLoadedEqualsTheFilePath) {
  Problem<double> p;
  const double pi = ScalarTraits<double>::pi();
  p.rod = {10.0, 1 / 1.25, 3.89e10 * pi * std::pow(0.005, 4) / 4};
  p.left = {V(0, 0, 0), V(0, 0, 1), V(1, 0, 0)};
  p.right = LoadedEnd<double>{V(0, 0, -2), V(0, 0, 5)};
  p.start = {{"M3", -0.25}, {"P", -0.37}};
  const SolveSummary<double> typed = solve_typed(p, ceres_polish(1e-12));
  ASSERT_TRUE(typed.IsSolutionUsable()) << typed.BriefReport();
  const SolveSummary<double> text = solve<double>(paper_example("10", "-0.25", "-0.37"), ceres_polish(1e-12));
  ASSERT_TRUE(text.IsSolutionUsable()) << text.BriefReport();
  EXPECT_EQ(typed.unknowns, text.unknowns);
  EXPECT_NEAR(typed.unknowns[0], -0.258332, 1e-6);
  EXPECT_NEAR(typed.unknowns[1], -0.374072, 1e-6);
}

/// Left-end force and moment of a rod of length 3, and the right end it generates.
const std::vector<double> kTruth{0.3, -0.2, 0.5, 0.4, 0.1, -0.3};

TEST(TypedProblems, ClampedClampedAndPinnedAndPositionFromAGeneratedRod) {
  // Generate the rod forward (any right end will do for ends()).
  const BoundaryProblem<double> generator(scaled(3.0, ClampedEnd<double>{V(0, 0, 0), V(1, 0, 0), V(0, 1, 0)}));
  const RodSample<double> right = generator.ends(kTruth).second;

  Problem<double> clamped = scaled(3.0, ClampedEnd<double>{right.position, right.d1, right.d2});
  for (int i = 0; i < 6; ++i) clamped.start[left_load_names()[i]] = kTruth[i] * 1.1 + 0.01;
  const SolveSummary<double> c = solve_typed(clamped, ceres_polish(1e-12));
  ASSERT_TRUE(c.IsSolutionUsable()) << c.BriefReport();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(c.unknowns[i], kTruth[i], 1e-9) << left_load_names()[i];

  // clamped-pinned to a reachable point: the moment vanishes at the solved pin.
  const Problem<double> pinned = scaled(2.0, PinnedEnd<double>{V(0.4, 0.1, 1.8)});
  const SolveSummary<double> pin = solve_typed(pinned, ceres_polish(1e-12));
  ASSERT_TRUE(pin.IsSolutionUsable()) << pin.BriefReport();
  const RodSample<double> pin_end = BoundaryProblem<double>(pinned).ends(pin.unknowns).second;
  EXPECT_LT((pin_end.position - V(0.4, 0.1, 1.8)).norm(), 1e-12);
  EXPECT_LT(pin_end.moment.norm(), 1e-12);

  // clamped-position with the generated rod's tension and right end.
  const double tension = V(kTruth[0], kTruth[1], kTruth[2]).norm();
  const Problem<double> position = scaled(3.0, PositionEnd<double>{right.position, tension});
  SolveOptions o = ceres_polish(1e-12);
  o.stages = {Stage::Simplex, Stage::Ceres, Stage::Polish};
  const SolveSummary<double> pos = solve_typed(position, o);
  ASSERT_TRUE(pos.IsSolutionUsable()) << pos.BriefReport();
  EXPECT_LT((BoundaryProblem<double>(position).ends(pos.unknowns).second.position - right.position).norm(), 1e-11);
}

/// The same clamped-clamped problem at 256 bits, posed in Mpfr values.
TEST(TypedProblems, ClampedClampedInMpfr) {
  const BoundaryProblem<double> generator(scaled(3.0, ClampedEnd<double>{V(0, 0, 0), V(1, 0, 0), V(0, 1, 0)}));
  MpfrPrecisionGuard guard(256);
  using M = Vec3<Mpfr>;
  // The rod at 256 bits: its right end is exact to 256 bits for the truth.
  Problem<Mpfr> p;
  p.rod = {Mpfr(3), Mpfr("0.8"), Mpfr(1)};
  p.left = {M(0, 0, 0), M(1, 0, 0), M(0, 1, 0)};
  p.right = ClampedEnd<Mpfr>{M(0, 0, 0), M(1, 0, 0), M(0, 1, 0)};
  std::vector<Mpfr> truth;
  for (double t : kTruth) truth.emplace_back(t);
  const RodSample<Mpfr> right = BoundaryProblem<Mpfr>(p).ends(truth).second;
  p.right = ClampedEnd<Mpfr>{right.position, right.d1, right.d2};
  for (int i = 0; i < 6; ++i) p.start[left_load_names()[i]] = Mpfr(kTruth[i] * (1 + 1e-3));
  const BoundaryProblem<Mpfr> problem(p);
  const Problem<double> p_double{{3.0, 0.8, 1.0},
                                 {V(0, 0, 0), V(1, 0, 0), V(0, 1, 0)},
                                 ClampedEnd<double>{V(to_double(right.position[0]), to_double(right.position[1]),
                                                      to_double(right.position[2])),
                                                    V(to_double(right.d1[0]), to_double(right.d1[1]), to_double(right.d1[2])),
                                                    V(to_double(right.d2[0]), to_double(right.d2[1]), to_double(right.d2[2]))},
                                 {}};
  const SolveSummary<Mpfr> s =
      solve(problem, problem.start(), ceres_polish(1e-70));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  for (int i = 0; i < 6; ++i) EXPECT_LT(to_double(abs(s.unknowns[i] - truth[i])), 1e-70) << left_load_names()[i];
}

/// The placed rod: samples in the global frame and the problem's units agree
/// with an independent rk8pd integration from the left end, end with ends().second, and carry
/// kappa = (M.d1, M.d2, M.d3 / b) / EI.
TEST(TypedProblems, SamplesAgreeWithAnIndependentIntegration) {
  Problem<double> p = scaled(3.0, ClampedEnd<double>{V(0, 0, 0), V(1, 0, 0), V(0, 1, 0)});
  p.rod.bending_stiffness = 2.5;  // the samples' force and moment in the problem's units
  const BoundaryProblem<double> problem(p);
  const std::vector<RodSample<double>> samples = problem.samples(kTruth, 30);
  ASSERT_EQ(samples.size(), 31u);
  std::vector<double> s;
  for (const RodSample<double>& sample : samples) s.push_back(sample.s);
  Rk8pdOptions ivp;
  ivp.rel_tol = 1e-13;
  ivp.abs_tol = 1e-15;
  const std::vector<RodIvpState<double>> reference =
      integrate_rk8pd(problem.initial_state(kTruth), problem.force(kTruth), 0.8, s, ivp);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_LT((samples[i].position - reference[i].R).norm(), 1e-11) << "s = " << s[i];
    EXPECT_LT((samples[i].d3 - reference[i].d3).norm(), 1e-11) << "s = " << s[i];
    EXPECT_LT((samples[i].moment - 2.5 * reference[i].M).norm(), 1e-10) << "s = " << s[i];
    const Vec3<double> M = samples[i].moment / 2.5;
    EXPECT_NEAR(samples[i].kappa[0], M.dot(samples[i].d1), 1e-15);
    EXPECT_NEAR(samples[i].kappa[2], M.dot(samples[i].d3) / 0.8, 1e-15);
    EXPECT_LT((samples[i].force - 2.5 * V(kTruth[0], kTruth[1], kTruth[2])).norm(), 1e-15);
  }
  const RodSample<double> right = problem.ends(kTruth).second;
  EXPECT_EQ(samples.back().position, right.position);
  EXPECT_EQ(samples.back().s, 3.0);
}

/// The field an InvalidInput from building the problem names, or "(no error)".
template <class T>
std::string rejected_field(const Problem<T>& p) {
  try {
    BoundaryProblem<T> problem(p);
  } catch (const InvalidInput& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(TypedProblems, TheLibraryNamesTheBadField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Problem<double> good = scaled(2.0, ClampedEnd<double>{V(0, 0, 1.5), V(1, 0, 0), V(0, 1, 0)});
  EXPECT_EQ(rejected_field(good), "(no error)");

  Problem<double> p = good;
  p.left.d2 = V(1e-11, 1, 0);  // not orthogonal to d1 within 1e-12
  EXPECT_EQ(rejected_field(p), "left.d2");
  p = good;
  p.left.d1 = V(1 + 1e-11, 0, 0);
  EXPECT_EQ(rejected_field(p), "left.d1");
  p = good;
  std::get<ClampedEnd<double>>(p.right).d1 = V(0.5, 0, 0);
  EXPECT_EQ(rejected_field(p), "right.d1");
  p = good;
  std::get<ClampedEnd<double>>(p.right).position[2] = nan;
  EXPECT_EQ(rejected_field(p), "right.position[2]");
  p = good;
  p.rod.length = 0;
  EXPECT_EQ(rejected_field(p), "rod.length");
  p = good;
  p.rod.twist_ratio = -1;
  EXPECT_EQ(rejected_field(p), "rod.twist_ratio");
  p = good;
  p.start["M3"] = 0.1;  // an unknown of clamped-loaded, not of clamped-clamped
  EXPECT_EQ(rejected_field(p), "start.M3");
  p = good;
  p.start["moment_x"] = nan;
  EXPECT_EQ(rejected_field(p), "start.moment_x");

  const Problem<double> loaded = scaled(2.0, LoadedEnd<double>{V(0, nan, 1), V(0, 0, 0)});
  EXPECT_EQ(rejected_field(loaded), "right.force[1]");
  const Problem<double> position = scaled(2.0, PositionEnd<double>{V(0, 0.3, 1.5), -0.5});
  EXPECT_EQ(rejected_field(position), "tension");

  // The same checks at 256 bits.
  MpfrPrecisionGuard guard(256);
  Problem<Mpfr> m;
  m.rod = {Mpfr(2), Mpfr("0.8"), Mpfr(1)};
  m.left = {Vec3<Mpfr>(0, 0, 0), Vec3<Mpfr>(1, 0, 0), Vec3<Mpfr>(Mpfr("1e-11"), 1, 0)};
  m.right = PinnedEnd<Mpfr>{Vec3<Mpfr>(0, 0, 1)};
  EXPECT_EQ(rejected_field(m), "left.d2");
}

}  // namespace
}  // namespace kirchhoff
