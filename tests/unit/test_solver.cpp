// Boundary-value solvers: the paper's example (Table 1), several roots, 256-bit solves, the
// shooting baseline as an independent check, the well-posed extensions on rods whose exact
// shape is known (straight, circle, helix), and unreachable data.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "kirchhoff/frame.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"
#include "support/problems.hpp"

namespace kirchhoff {
namespace {

ProblemSpec paper_problem(double length, double M3, double P) {
  ProblemSpec spec = paper_example(std::to_string(length), "0", "0");
  spec.start = {{"M3", Decimal(M3)}, {"P", Decimal(P)}};
  return spec;
}

SolveOptions options(std::vector<Stage> stages, double tolerance) {
  SolveOptions o;
  o.stages = std::move(stages);
  o.tolerance = tolerance;
  return o;
}

/// Table 1: f1 at (M3, P) = (-2, -2), L = 10, is 5.091 with I = pi r^4 / 4 (5.115 with the
/// paper's printed pi r^4 / 2).
TEST(PaperExample, CostAtTheStartMatchesTable1) {
  const BoundaryProblem<double> problem(paper_problem(10, -2, -2));
  EXPECT_NEAR(problem.cost({-2.0, -2.0}), 5.091, 5e-4);
  EXPECT_NEAR(problem.bending_stiffness(), 3.89e10 * M_PI * std::pow(0.005, 4) / 4, 1e-12);
}

struct TableColumn {
  double length, M3, P;
};

class PaperColumn : public ::testing::TestWithParam<TableColumn> {};

/// From the paper's start the pipeline reaches a root in double (|r| <= 1e-12) and at 256 bits
/// (|r| <= 1e-70), the two agree, and the shooting baseline (rk8pd, rel. 1e-12) confirms it.
TEST_P(PaperColumn, SolvesInDoubleAnd256BitsAndShootingAgrees) {
  const TableColumn c = GetParam();
  const ProblemSpec spec = paper_problem(c.length, c.M3, c.P);
  const SolveSummary<double> d = solve<double>(spec, options({Stage::Simplex, Stage::Ceres}, 1e-12));
  ASSERT_EQ(d.status, SolveStatus::Converged) << d.BriefReport();
  EXPECT_LE(d.residual_norm, 1e-12);

  MpfrPrecisionGuard guard(256);
  const SolveSummary<Mpfr> m = solve<Mpfr>(spec, options({Stage::Simplex, Stage::Ceres, Stage::Polish}, 1e-70));
  ASSERT_EQ(m.status, SolveStatus::Converged) << m.BriefReport();
  EXPECT_LE(m.residual_norm, Mpfr("1e-70"));
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(d.unknowns[i], to_double(m.unknowns[i]), 1e-11);

  const BoundaryProblem<double> problem(spec);
  Rk8pdOptions ivp;
  ivp.rel_tol = 1e-12;
  const SolveSummary<double> shot = solve_by_shooting(problem, d.unknowns, options({Stage::Ceres}, 1e-12), ivp);
  ASSERT_EQ(shot.status, SolveStatus::Converged) << shot.BriefReport();
  // The shooting baseline agrees to 1e-12 (kirchhoff paper prints ~3e-14).
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(d.unknowns[i], shot.unknowns[i], 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Table1, PaperColumn,
                         ::testing::Values(TableColumn{10, -2.0, -2.0}, TableColumn{20, -0.260, 0.375},
                                           TableColumn{30, -0.262, 0.375}));

/// L = 10 has several roots: the pipeline from (-2, -2) and the root near the paper's printed
/// (-0.2583, -0.3740) are distinct, and both are roots in double and at 256 bits.
TEST(PaperExample, TwoDistinctRootsAtL10) {
  const SolveSummary<double> a = solve<double>(paper_problem(10, -2, -2), options({Stage::Simplex, Stage::Ceres}, 1e-12));
  const SolveSummary<double> b = solve<double>(paper_problem(10, -0.2583, -0.3740), options({Stage::Ceres}, 1e-12));
  ASSERT_TRUE(a.IsSolutionUsable()) << a.BriefReport();
  ASSERT_TRUE(b.IsSolutionUsable()) << b.BriefReport();
  EXPECT_GT(std::hypot(a.unknowns[0] - b.unknowns[0], a.unknowns[1] - b.unknowns[1]), 0.1);
  // Both roots pinned to the digits `kirchhoff paper` prints.
  EXPECT_NEAR(a.unknowns[0], -0.021127, 1e-6);
  EXPECT_NEAR(a.unknowns[1], 0.128277, 1e-6);
  EXPECT_NEAR(b.unknowns[0], -0.258332, 1e-6);
  EXPECT_NEAR(b.unknowns[1], -0.374072, 1e-6);
  MpfrPrecisionGuard guard(256);
  for (const auto* root : {&a, &b}) {
    const SolveSummary<Mpfr> m = solve<Mpfr>(paper_problem(10, root->unknowns[0], root->unknowns[1]),
                                             options({Stage::Polish}, 1e-70));
    EXPECT_TRUE(m.IsSolutionUsable()) << m.BriefReport();
    EXPECT_NEAR(to_double(m.unknowns[0]), root->unknowns[0], 1e-12);
  }
}

/// A start with P = beta'(0) = 0 starts the rod at a turning point, where the closed form's Jet
/// derivative in P must stay finite and nonzero for ceres to move P off 0 (else the P = 0 row of
/// the 15 x 15 basin grid at L = 10 stalls after 1 to 90 evaluations with P still 0). Every start
/// of that row converges, each to one of the three roots of the L = 10 map, re-checked by shooting.
TEST(PaperExample, CeresMovesOffAStartAtATurningPoint) {
  for (int i = 0; i < 15; ++i) {
    const double M3 = -2 + 4.0 * i / 14;
    const SolveSummary<double> s = solve<double>(paper_problem(10, M3, 0), options({Stage::Ceres}, 1e-12));
    EXPECT_EQ(s.status, SolveStatus::Converged) << "start M3 = " << M3 << ": " << s.BriefReport();
    EXPECT_NE(s.unknowns[1], 0.0) << "start M3 = " << M3;
    const BoundaryProblem<double> problem(paper_problem(10, s.unknowns[0], s.unknowns[1]));
    double squares = 0;
    for (double r : shooting_residual(problem, s.unknowns)) squares += r * r;
    EXPECT_LT(std::sqrt(squares), 1e-9) << "start M3 = " << M3;
  }
}

/// The generic Nelder-Mead (the final simplex at another precision) reaches the tolerance.
TEST(Pipeline, SimplexAloneAtLongDouble) {
  const SolveSummary<long double> s = solve<long double>(paper_problem(20, -0.26, 0.375), options({Stage::Simplex}, 1e-10));
  EXPECT_EQ(s.status, SolveStatus::Converged) << s.BriefReport();
}

/// Never `converged` above the tolerance: a budget of a few evaluations stops early and says so.
TEST(Pipeline, NoFalseSuccess) {
  SolveOptions o = options({Stage::Simplex}, 1e-12);
  o.max_evaluations = 5;
  const SolveSummary<double> s = solve<double>(paper_problem(10, -2, -2), o);
  EXPECT_EQ(s.status, SolveStatus::NotConverged);
  EXPECT_GT(s.residual_norm, 1e-12);
  EXPECT_FALSE(s.IsSolutionUsable());
  EXPECT_NE(s.BriefReport().find("not-converged"), std::string::npos);
}

/// The continuation stage holds to continuation.max_evaluations, all its correctors together (each
/// Levenberg-Marquardt may end 2 past what it was given: its first iteration evaluates r and J),
/// and says the budget stopped it (it had no budget but its steps: max_steps x 200; found with
/// fuzz_solve, whose short solve held every other stage to 16 evaluations).
TEST(Pipeline, ContinuationHoldsToTheEvaluationBudget) {
  const ProblemSpec spec = paper_problem(20, -2, -2);
  const SolveSummary<double> whole = solve<double>(spec, options({Stage::Continuation}, 1e-12));
  ASSERT_GT(whole.stages[0].evaluations, 100) << whole.BriefReport();  // the budget below must bind
  SolveOptions few = options({Stage::Continuation}, 1e-12);
  few.continuation.max_evaluations = 40;
  const SolveSummary<double> s = solve<double>(spec, few);
  EXPECT_LE(s.stages[0].evaluations, few.continuation.max_evaluations + 2) << s.stages[0].message;
  EXPECT_EQ(s.status, SolveStatus::NotConverged);
  EXPECT_EQ(s.termination, Termination::MaxEvaluations) << s.stages[0].message;
  EXPECT_NE(s.stages[0].message.find("maximum evaluations"), std::string::npos) << s.stages[0].message;
}

/// The ceres stage stops once its cost is at the rounding floor below the tolerance (4 steps
/// rejected in a row; a step that rounds to nothing, Ceres' parameter test, may end it first, as
/// from near (-0.2583, -0.3740)). The L = 10 roots it reaches from the paper's start and from near
/// the paper's printed root are within 2 eps max(1, |x|) of the 256-bit polish of them (an
/// independent Newton at 256 bits; measured 0.11 and 0.38 eps from the paper's start, 0 from the
/// other). Where |r| cannot reach the tolerance (1e-20 in double) the stop never takes effect:
/// the stage ends on Ceres' own test, not converged.
TEST(Pipeline, CeresStopsAtItsRoundingFloor) {
  for (const auto& [M3, P] : {std::pair{-2.0, -2.0}, std::pair{-0.2583, -0.3740}}) {
    const SolveSummary<double> d = solve<double>(paper_problem(10, M3, P), options({Stage::Simplex, Stage::Ceres}, 1e-12));
    ASSERT_EQ(d.status, SolveStatus::Converged) << d.BriefReport();
    if (M3 == -2.0) {
      EXPECT_NE(d.stages.back().message.find("rounding floor"), std::string::npos) << d.stages.back().message;
    }
    MpfrPrecisionGuard guard(256);
    const SolveSummary<Mpfr> m =
        solve<Mpfr>(paper_problem(10, d.unknowns[0], d.unknowns[1]), options({Stage::Polish}, 1e-70));
    ASSERT_EQ(m.status, SolveStatus::Converged) << m.BriefReport();
    for (int i = 0; i < 2; ++i) {
      const double root = to_double(m.unknowns[i]);
      const double eps = std::abs(d.unknowns[i] - root) / (std::max(1.0, std::abs(root)) * 0x1p-52);
      std::printf("start (%g, %g), unknown %d: %.2f eps from the 256-bit root\n", M3, P, i, eps);
      EXPECT_LE(eps, 2);
    }
  }
  const SolveSummary<double> unreachable =
      solve<double>(paper_problem(10, -2, -2), options({Stage::Simplex, Stage::Ceres}, 1e-20));
  EXPECT_EQ(unreachable.status, SolveStatus::NotConverged) << unreachable.BriefReport();
  EXPECT_EQ(unreachable.stages.back().message.find("rounding floor"), std::string::npos)
      << unreachable.stages.back().message;
}

// --- the well-posed extensions, on rods of known shape (scaled rod, b = 0.8) ---

using test::scaled_problem;

Decimal3 dec3(const Vec3<double>& v) { return {v[0], v[1], v[2]}; }

/// A rod generated forward by the closed form from known left-end data: the clamped-clamped and
/// clamped-pinned problems built from its right end must give back that left-end force and moment.
struct ForwardRod {
  std::vector<double> unknowns;  // force (3), moment (3) at the left end, global
  RodSample<double> right;
};

ForwardRod forward(const ProblemSpec& base, const std::vector<double>& x) {
  ProblemSpec spec = base;
  spec.right = ClampedEnd<Decimal>{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  const BoundaryProblem<double> p(spec);
  return {x, p.ends(x).second};
}

using test::kForceMomentNames;

/// The clamped-clamped problem whose right end is that of the rod generated from `truth`.
ProblemSpec clamped_clamped_problem(const ProblemSpec& base, const std::vector<double>& truth,
                                    const std::vector<double>& start) {
  const ForwardRod rod = forward(base, truth);
  ProblemSpec spec = base;
  spec.right = ClampedEnd<Decimal>{dec3(rod.right.position), dec3(rod.right.d1), dec3(rod.right.d2)};
  for (int i = 0; i < 6; ++i) spec.start[kForceMomentNames[i]] = Decimal(start[i]);
  return spec;
}

/// Left-end force and moment of a generated rod of length 3.
const std::vector<double> kGeneratedTruth{0.3, -0.2, 0.5, 0.4, 0.1, -0.3};

/// The clamped-clamped problem of the rod generated from kGeneratedTruth on `base`, started near
/// the truth (the problem has other, distant solutions).
ProblemSpec generated_clamped_clamped(const ProblemSpec& base) {
  std::vector<double> start;
  for (double t : kGeneratedTruth) start.push_back(t * 1.2 + 0.01);
  return clamped_clamped_problem(base, kGeneratedTruth, start);
}

TEST(ClampedClamped, RecoversTheLeftEndOfAGeneratedRod) {
  const ProblemSpec spec = generated_clamped_clamped(scaled_problem(ProblemKind::ClampedClamped, 3.0));
  SolveOptions o = options({Stage::Ceres, Stage::Polish}, 1e-12);
  o.compute_rank = true;
  const SolveSummary<double> s = solve<double>(spec, o);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s.unknowns[i], kGeneratedTruth[i], 1e-9) << kForceMomentNames[i];
  EXPECT_EQ(s.jacobian_rank, 6);
}

TEST(ClampedPinned, RecoversTheLeftEndOfAGeneratedRod) {
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedPinned, 2.0);
  const std::vector<double> force{0.2, 0.1, -0.6};
  // Forward: a rod with left moment m0 has M(L) = m0 - (R(L) - R(0)) x F; iterate the fixed point
  // to get a rod whose right-end moment vanishes, then ask the solver for it from the right end.
  std::vector<double> x{force[0], force[1], force[2], 0.0, 0.0, 0.0};
  ProblemSpec probe = spec;
  test::right<PinnedEnd>(probe).position = Decimal3{0.0, 0.0, 0.0};
  for (int it = 0; it < 200; ++it) {
    const RodSample<double> right = BoundaryProblem<double>(probe).ends(x).second;
    for (int i = 0; i < 3; ++i) x[3 + i] -= 0.5 * right.moment[i];
  }
  const RodSample<double> right = BoundaryProblem<double>(probe).ends(x).second;
  ASSERT_LT(right.moment.norm(), 1e-10) << "forward rod with a free right end not found";
  test::right<PinnedEnd>(spec).position = dec3(right.position);
  // start near the truth (the default start lies in another basin for this rod)
  for (int i = 0; i < 6; ++i) spec.start[kForceMomentNames[i]] = Decimal(x[i] * 1.05 + 0.01);
  const SolveSummary<double> s = solve<double>(spec, options({Stage::Ceres, Stage::Polish}, 1e-12));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  const RodSample<double> got = BoundaryProblem<double>(spec).ends(s.unknowns).second;
  EXPECT_LT((got.position - right.position).norm(), 1e-11);
  EXPECT_LT(got.moment.norm(), 1e-11);
}

/// Exact shapes: a straight rod (no load), a circle of radius 1/kappa under an end moment
/// kappa about the normal, a helix under a pure moment about its axis.
TEST(ClampedLoaded, StraightRodUnderAxialTensionIsExact) {
  // d3L parallel to the force: the degenerate frame, unknowns kappa1, kappa2 = 0 exactly.
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedLoaded, 2.0);
  spec.right = LoadedEnd<Decimal>{{0.0, 0.0, 0.7}, {0.0, 0.0, 0.0}};
  spec.start = {{"kappa1", Decimal(0.05)}, {"kappa2", Decimal(-0.03)}};
  const SolveSummary<double> s = solve<double>(spec, options({Stage::Ceres, Stage::Polish}, 1e-12));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  EXPECT_EQ(s.unknown_names[0], "kappa1");
  const auto [left, right] = BoundaryProblem<double>(spec).ends(s.unknowns);
  EXPECT_LT((right.position - Vec3<double>(0, 0, 2)).norm(), 1e-10);
  EXPECT_LT((right.d1 - Vec3<double>(1, 0, 0)).norm(), 1e-10);
}

TEST(ClampedClamped, HalfCircleUnderEndMoment) {
  // Bending about d2 = e_y with curvature k: d3 turns in the x-z plane, R(s) = (1 - cos ks, 0, sin ks)/k.
  const double k = 1.0, L = M_PI;  // half circle
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedClamped, L);
  spec.right = ClampedEnd<Decimal>{{2.0 / k, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  spec.start = {{"force_x", Decimal(0.01)}, {"force_y", Decimal(0.0)}, {"force_z", Decimal(0.01)},
                {"moment_x", Decimal(0.0)}, {"moment_y", Decimal(0.9)}, {"moment_z", Decimal(0.0)}};
  const SolveSummary<double> s = solve<double>(spec, options({Stage::Ceres, Stage::Polish}, 1e-12));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  const std::vector<double> expect{0, 0, 0, 0, k, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s.unknowns[i], expect[i], 1e-9) << i;
}

TEST(ClampedClamped, HelixUnderPureMoment) {
  // F = 0: M is constant and the rod is a helix about it (the exact F = 0 closed form); generated
  // from its left-end moment, then solved back from the right end's position and frame.
  const std::vector<double> truth{0, 0, 0, 0.0, 0.6, 0.8};
  const ProblemSpec spec = clamped_clamped_problem(scaled_problem(ProblemKind::ClampedClamped, 6.0), truth,
                                                   {0.01, -0.01, 0.01, 0.02, 0.65, 0.75});
  const SolveSummary<double> s = solve<double>(spec, options({Stage::Ceres, Stage::Polish}, 1e-10));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s.unknowns[i], truth[i], 1e-8) << kForceMomentNames[i];
}

TEST(ClampedPosition, ReportsTheOneDimensionalFamily) {
  // A rod generated from known unknowns (Mz, M3, beta0, P); solved back from its right end.
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedPosition, 2.0);
  spec.right = PositionEnd<Decimal>{{0.0, 0.3, 1.8}, 0.5};  // the position only fixes the plane of Y
  const std::vector<double> truth{0.1, 0.2, 0.4, 0.3};
  const Vec3<double> target = BoundaryProblem<double>(spec).ends(truth).second.position;
  test::right<PositionEnd>(spec).position = dec3(target);
  const char* names[] = {"Mz", "M3", "beta0", "P"};
  for (int i = 0; i < 4; ++i) spec.start[names[i]] = Decimal(truth[i] * 1.1 + 0.02);
  SolveOptions o = options({Stage::Ceres, Stage::Polish}, 1e-12);
  o.compute_rank = true;
  const SolveSummary<double> s = solve<double>(spec, o);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  EXPECT_EQ(s.jacobian_rank, 3);
  EXPECT_EQ(s.family_dimension, 1);
  const RodSample<double> right = BoundaryProblem<double>(spec).ends(s.unknowns).second;
  EXPECT_LT((right.position - target).norm(), 1e-12);
}

/// Unreachable data: an end position farther than L from the clamp cannot be matched; the
/// solver says not-converged and never converged.
TEST(Unreachable, EndFartherThanLength) {
  for (ProblemKind kind : {ProblemKind::ClampedPinned, ProblemKind::ClampedPosition}) {
    ProblemSpec spec = scaled_problem(kind, 1.0);
    std::visit(
        [](auto& end) {
          if constexpr (requires { end.tension; }) end.tension = 0.5;
          if constexpr (requires { end.position; }) end.position = Decimal3{0.0, 0.3, 1.5};
        },
        spec.right);
    const SolveSummary<double> s = solve<double>(spec, options({Stage::Simplex, Stage::Ceres}, 1e-10));
    EXPECT_NE(s.status, SolveStatus::Converged) << s.BriefReport();
    EXPECT_GT(s.residual_norm, 0.4);
  }
}

/// The field and message of the InvalidInput that `f` throws; {"(no error)", ""} when none.
template <class F>
std::pair<std::string, std::string> rejection(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return {e.field(), e.what()};
  }
  return {"(no error)", ""};
}

TEST(Unreachable, InconsistentFramesAreRejected) {
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedClamped, 1.0);
  // right.d2 not orthogonal to right.d1: no rod end can match it
  spec.right = ClampedEnd<Decimal>{{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  EXPECT_EQ(rejection([&] { solve<double>(spec, options({Stage::Simplex, Stage::Ceres}, 1e-10)); }).first, "right.d2");
}

// --- frames (frame.hpp): the 1e-12 check in the library, the nearest rotation at any precision ---

/// The frame (1/3, 2/3, 2/3), (2/3, 1/3, -2/3) rounded to double: orthonormal only to ~1e-17.
ProblemSpec rounded_left_frame(ProblemSpec spec) {
  spec.left.d1 = {1.0 / 3, 2.0 / 3, 2.0 / 3};
  spec.left.d2 = {2.0 / 3, 1.0 / 3, -2.0 / 3};
  return spec;
}

/// A clamped-clamped problem whose frames come from a double computation (written as
/// round-trip decimals, up to 17 digits) is solved to a residual near eps of the working
/// precision, not stopped at ~1e-16 by frames that no rotation matches.
TEST(Frames, FramesFromDoublesSolveToTheWorkingPrecision) {
  const ProblemSpec spec =
      generated_clamped_clamped(rounded_left_frame(scaled_problem(ProblemKind::ClampedClamped, 3.0)));
  double adjustment_at_113 = 0;
  for (int bits : {113, 256, 1024}) {
    MpfrPrecisionGuard guard(bits);
    // L eps^0.9: 1.5e-30, 3.3e-69, 7.5e-278 (reached: about 2 eps)
    const double tolerance = 3 * to_double(Mpfr(pow(ScalarTraits<Mpfr>::epsilon(), Mpfr(0.9))));
    const BoundaryProblem<Mpfr> problem(spec);
    const BoundaryProblem<double> problem_double(spec);
    // the frames move by about their double rounding (8.1e-17), below the 1e-15 of a warning, and
    // by the same amount at every precision (the distance to the exact nearest rotation)
    EXPECT_GT(problem.frame_adjustment(), 1e-17) << bits;
    EXPECT_LT(problem.frame_adjustment(), 1e-15) << bits;
    if (bits == 113) adjustment_at_113 = problem.frame_adjustment();
    EXPECT_NEAR(problem.frame_adjustment(), adjustment_at_113, 1e-30) << bits;
    const SolveSummary<Mpfr> s =
        solve<Mpfr>(problem, problem_double, problem.start(), options({Stage::Ceres, Stage::Polish}, tolerance));
    EXPECT_EQ(s.status, SolveStatus::Converged) << bits << ": " << s.BriefReport();
    EXPECT_LE(s.residual_norm, Mpfr(tolerance)) << bits << ": " << s.BriefReport();
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(to_double(s.unknowns[i]), kGeneratedTruth[i], 1e-12) << kForceMomentNames[i];
  }
}

/// Newton-Schulz gives the orthogonal polar factor Q of A = [d1 d2] at every precision:
/// Q^T Q = I and Q^T A symmetric to a few eps, and a frame off by 1e-13 moves by 5e-14; at 24
/// bits (eps 6e-8) that frame is orthonormal to eps and returned as is.
TEST(Frames, NearestOrthonormalPairAtEveryPrecision) {
  for (int bits : {24, 53, 113, 256, 4096, 100000}) {
    MpfrPrecisionGuard guard(bits);
    const Mpfr eps = ScalarTraits<Mpfr>::epsilon();
    const Vec3<Mpfr> a1(Mpfr(-1), Mpfr(0), Mpfr(0)), a2(Mpfr("1e-13"), Mpfr(1), Mpfr("3e-14"));
    const OrthonormalPair<Mpfr> q = nearest_orthonormal(a1, a2);
    EXPECT_LE(abs(q.d1.squaredNorm() - 1), 4 * eps) << bits;
    EXPECT_LE(abs(q.d2.squaredNorm() - 1), 4 * eps) << bits;
    EXPECT_LE(abs(q.d1.dot(q.d2)), 4 * eps) << bits;
    EXPECT_LE(abs(q.d1.dot(a2) - q.d2.dot(a1)), 4 * eps) << bits;  // Q^T A symmetric
    if (bits == 24) {
      EXPECT_EQ(q.adjustment, 0.0);
      EXPECT_EQ(q.d2[0], a2[0]);
    } else {
      // first order: d1 gains e/2 towards e_y, d2 loses e/2 of its e_x part (e = 1e-13)
      EXPECT_NEAR(q.adjustment, 5e-14, 1e-22) << bits;
    }
  }
}

/// The library refuses a frame off by 1e-11, naming the field, with the reader's message.
TEST(Frames, TheLibraryRefusesAFrameOffBy1e11) {
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedClamped, 3.0);
  spec.right = ClampedEnd<Decimal>{{0.0, 0.0, 2.0}, {1.0, 0.0, 0.0}, {1e-11, 1.0, 0.0}};
  const auto field_and_message = [](const ProblemSpec& p) { return rejection([&] { BoundaryProblem<double>{p}; }); };
  EXPECT_EQ(field_and_message(spec),
            (std::pair<std::string, std::string>{"right.d2", "right.d2: not orthogonal to right.d1 to within 1e-12 "
                                                             "(dot product 1e-11)"}));
  test::right<ClampedEnd>(spec).d2 = Decimal3{1e-13, 1.0, 0.0};  // within 1e-12: accepted, adjusted by 5e-14
  EXPECT_EQ(field_and_message(spec).first, "(no error)");
  EXPECT_NEAR(BoundaryProblem<long double>(spec).frame_adjustment(), 5e-14, 1e-22);
  ProblemSpec left = spec;
  left.left.d1 = {1.0 + 1e-11, 0.0, 0.0};
  EXPECT_EQ(field_and_message(left).first, "left.d1");
  MpfrPrecisionGuard guard(256);
  EXPECT_EQ(rejection([&] { BoundaryProblem<Mpfr>{left}; }).first, "left.d1");
}

TEST(BadInput, UnknownStartNameAndStageAreNamed) {
  ProblemSpec spec = paper_problem(10, -2, -2);
  spec.start["Q"] = Decimal(1.0);
  try {
    BoundaryProblem<double> p(spec);
    FAIL() << "accepted an unknown start name";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "start.Q");
  }
  try {
    stage_from_string("newton");
    FAIL() << "accepted an unknown stage";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "solver.stages");
  }
  // Every constant of the stages is validated up front, named.
  using test::invalid_field;
  SolveOptions o = options({Stage::Simplex, Stage::Ceres, Stage::Simplex}, 1e-12);
  EXPECT_EQ(invalid_field(o), "solver.stages[2]");
  o = options({Stage::Polish}, 1e-12);
  o.polish.max_halvings = -1;
  EXPECT_EQ(invalid_field(o), "solver.polish.max_halvings");
  o = options({Stage::Simplex}, 1e-12);
  o.simplex.min_step = 0;
  EXPECT_EQ(invalid_field(o), "solver.simplex.min_step");
  o = options({Stage::Ceres}, 1e-12);
  o.ceres.parameter_tolerance = std::nan("");
  EXPECT_EQ(invalid_field(o), "solver.ceres.parameter_tolerance");
  o = options({Stage::Ceres}, 1e-12);
  o.rank_threshold = 1;
  EXPECT_EQ(invalid_field(o), "solver.rank_threshold");
}

/// Terminations a basin map can classify: converged; the budget spent; stalled above the
/// tolerance with the gradient norm; not evaluable; diverged. Never Converged above the tolerance.
TEST(Terminations, EachReasonIsReported) {
  const ProblemSpec spec = paper_problem(10, -2, -2);
  SolveSummary<double> s = solve<double>(spec, options({Stage::Simplex, Stage::Ceres}, 1e-12));
  EXPECT_EQ(s.termination, Termination::Converged);
  EXPECT_EQ(s.stages.back().termination, Termination::Converged);
  EXPECT_TRUE(std::isnan(s.gradient_norm));  // not computed for a converged solve without the rank

  SolveOptions few = options({Stage::Simplex}, 1e-12);
  few.max_evaluations = 10;
  s = solve<double>(spec, few);
  EXPECT_EQ(s.status, SolveStatus::NotConverged);
  EXPECT_EQ(s.termination, Termination::MaxEvaluations);
  EXPECT_EQ(s.stages[0].termination, Termination::MaxEvaluations);
  EXPECT_GT(s.gradient_norm, 0);

  // An unreachable end (farther than L from the clamp) at a fixed tension: Levenberg-Marquardt
  // stops where |r| no longer falls (there at beta0 ~ 0, where the placement's alpha0 jumps, so
  // the central-difference gradient there is not small).
  ProblemSpec far = test::scaled_problem(ProblemKind::ClampedPosition, 1.0);
  far.right = PositionEnd<Decimal>{{0.0, 0.3, 1.5}, 0.5};
  s = solve<double>(far, options({Stage::Ceres}, 1e-10));
  EXPECT_EQ(s.status, SolveStatus::NotConverged);
  EXPECT_EQ(s.termination, Termination::Stalled) << s.message;
  EXPECT_GT(s.residual_norm, 0.4);
  // The same end for clamped-pinned, whose tension is free: |r| keeps falling towards its
  // infimum as the tension grows, so the budget runs out first.
  ProblemSpec pinned = test::scaled_problem(ProblemKind::ClampedPinned, 1.0);
  test::right<PinnedEnd>(pinned).position = Decimal3{0.0, 0.3, 1.5};
  s = solve<double>(pinned, options({Stage::Ceres}, 1e-10));
  EXPECT_EQ(s.status, SolveStatus::NotConverged);
  EXPECT_EQ(s.termination, Termination::MaxEvaluations) << s.message;

  // A tolerance below what double can reach: stalled at the rounding floor, not converged.
  s = solve<double>(spec, options({Stage::Simplex, Stage::Ceres, Stage::Polish}, 1e-300));
  EXPECT_EQ(s.status, SolveStatus::NotConverged);
  EXPECT_EQ(s.termination, Termination::Stalled);
  EXPECT_LT(s.residual_norm, 1e-13);
  EXPECT_LT(s.gradient_norm, 1e-12) << s.message;  // the rounding floor: |J^T r| ~ |J| eps

  // A divergence bound below the root's size: diverged.
  SolveOptions bounded = options({Stage::Simplex, Stage::Ceres}, 1e-12);
  bounded.divergence_bound = 0.1;
  s = solve<double>(spec, bounded);
  EXPECT_EQ(s.termination, Termination::Diverged);
  EXPECT_EQ(s.status, SolveStatus::NotConverged);

  // The rank only where it is asked for.
  SolveOptions ranked = options({Stage::Simplex, Stage::Ceres}, 1e-12);
  ranked.compute_rank = true;
  s = solve<double>(spec, ranked);
  EXPECT_EQ(s.jacobian_rank, 2);
  EXPECT_EQ(solve<double>(spec, options({Stage::Simplex, Stage::Ceres}, 1e-12)).jacobian_rank, -1);
}

}  // namespace
}  // namespace kirchhoff
