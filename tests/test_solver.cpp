// Boundary-value solvers: the paper's example (Table 1), several roots, 256-bit solves, the
// shooting baseline as an independent check, the well-posed extensions on rods whose exact
// shape is known (straight, circle, helix), and unreachable data.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff {
namespace {

ProblemSpec paper_problem(double length, double M3, double P) {
  ProblemSpec spec = paper_example(std::to_string(length), "0", "0");
  spec.start = {{"M3", Decimal(M3)}, {"P", Decimal(P)}};
  return spec;
}

SolveOptions options(std::vector<std::string> stages, double tolerance) {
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
  const SolveSummary<double> d = solve<double>(spec, options({"simplex", "ceres"}, 1e-12));
  ASSERT_EQ(d.status, SolveStatus::Converged) << d.BriefReport();
  EXPECT_LE(d.residual_norm, 1e-12);

  MpfrPrecisionGuard guard(256);
  const SolveSummary<Mpfr> m = solve<Mpfr>(spec, options({"simplex", "ceres", "polish"}, 1e-70));
  ASSERT_EQ(m.status, SolveStatus::Converged) << m.BriefReport();
  EXPECT_LE(m.residual_norm, Mpfr("1e-70"));
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(d.unknowns[i], to_double(m.unknowns[i]), 1e-11);

  const BoundaryProblem<double> problem(spec);
  Rk8pdOptions ivp;
  ivp.rel_tol = 1e-12;
  const SolveSummary<double> shot = solve_by_shooting(problem, d.unknowns, options({"ceres"}, 1e-8), ivp);
  ASSERT_EQ(shot.status, SolveStatus::Converged) << shot.BriefReport();
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(d.unknowns[i], shot.unknowns[i], 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Table1, PaperColumn,
                         ::testing::Values(TableColumn{10, -2.0, -2.0}, TableColumn{20, -0.260, 0.375},
                                           TableColumn{30, -0.262, 0.375}));

/// L = 10 has several roots: the pipeline from (-2, -2) and the root near the paper's printed
/// (-0.2583, -0.3740) are distinct, and both are roots in double and at 256 bits.
TEST(PaperExample, TwoDistinctRootsAtL10) {
  const SolveSummary<double> a = solve<double>(paper_problem(10, -2, -2), options({"simplex", "ceres"}, 1e-12));
  const SolveSummary<double> b = solve<double>(paper_problem(10, -0.2583, -0.3740), options({"ceres"}, 1e-12));
  ASSERT_TRUE(a.IsSolutionUsable()) << a.BriefReport();
  ASSERT_TRUE(b.IsSolutionUsable()) << b.BriefReport();
  EXPECT_GT(std::hypot(a.unknowns[0] - b.unknowns[0], a.unknowns[1] - b.unknowns[1]), 0.1);
  EXPECT_NEAR(b.unknowns[0], -0.2583, 1e-4);
  EXPECT_NEAR(b.unknowns[1], -0.3740, 1e-4);
  MpfrPrecisionGuard guard(256);
  for (const auto* root : {&a, &b}) {
    const SolveSummary<Mpfr> m = solve<Mpfr>(paper_problem(10, root->unknowns[0], root->unknowns[1]),
                                             options({"polish"}, 1e-70));
    EXPECT_TRUE(m.IsSolutionUsable()) << m.BriefReport();
    EXPECT_NEAR(to_double(m.unknowns[0]), root->unknowns[0], 1e-12);
  }
}

/// The generic Nelder-Mead (the final simplex at another precision) reaches the tolerance.
TEST(Pipeline, SimplexAloneAtLongDouble) {
  const SolveSummary<long double> s = solve<long double>(paper_problem(20, -0.26, 0.375), options({"simplex"}, 1e-10));
  EXPECT_EQ(s.status, SolveStatus::Converged) << s.BriefReport();
}

/// Never `converged` above the tolerance: a budget of a few evaluations stops early and says so.
TEST(Pipeline, NoFalseSuccess) {
  SolveOptions o = options({"simplex"}, 1e-12);
  o.max_evaluations = 5;
  const SolveSummary<double> s = solve<double>(paper_problem(10, -2, -2), o);
  EXPECT_EQ(s.status, SolveStatus::NotConverged);
  EXPECT_GT(s.residual_norm, 1e-12);
  EXPECT_FALSE(s.IsSolutionUsable());
  EXPECT_NE(s.BriefReport().find("not-converged"), std::string::npos);
}

// --- the well-posed extensions, on rods of known shape (scaled rod, b = 0.8) ---

ProblemSpec scaled_problem(ProblemKind kind, double length) {
  ProblemSpec spec;
  spec.kind = kind;
  spec.rod.length = length;
  spec.rod.twist_ratio = Decimal(0.8);
  spec.left_position = {0.0, 0.0, 0.0};
  spec.left_d1 = {1.0, 0.0, 0.0};
  spec.left_d2 = {0.0, 1.0, 0.0};  // d3 = e_z
  return spec;
}

Decimal3 dec3(const Vec3<double>& v) { return {v[0], v[1], v[2]}; }

/// A rod generated forward by the closed form from known left-end data: the clamped-clamped and
/// clamped-pinned problems built from its right end must give back that left-end force and moment.
struct ForwardRod {
  std::vector<double> unknowns;  // force (3), moment (3) at the left end, global
  EndState<double> right;
};

ForwardRod forward(const ProblemSpec& base, const std::vector<double>& x) {
  ProblemSpec spec = base;
  spec.kind = ProblemKind::ClampedClamped;
  spec.right_position = Decimal3{0.0, 0.0, 0.0};
  spec.right_d1 = Decimal3{1.0, 0.0, 0.0};
  spec.right_d2 = Decimal3{0.0, 1.0, 0.0};
  const BoundaryProblem<double> p(spec);
  return {x, p.ends(x).second};
}

const char* const kForceMomentNames[] = {"force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z"};

/// The clamped-clamped problem whose right end is that of the rod generated from `truth`.
ProblemSpec clamped_clamped_problem(const ProblemSpec& base, const std::vector<double>& truth,
                                    const std::vector<double>& start) {
  const ForwardRod rod = forward(base, truth);
  ProblemSpec spec = base;
  spec.right_position = dec3(rod.right.position);
  spec.right_d1 = dec3(rod.right.d1);
  spec.right_d2 = dec3(rod.right.d2);
  for (int i = 0; i < 6; ++i) spec.start[kForceMomentNames[i]] = Decimal(start[i]);
  return spec;
}

TEST(ClampedClamped, RecoversTheLeftEndOfAGeneratedRod) {
  const std::vector<double> truth{0.3, -0.2, 0.5, 0.4, 0.1, -0.3};
  // start near the truth (the problem has other, distant solutions)
  std::vector<double> start;
  for (double t : truth) start.push_back(t * 1.2 + 0.01);
  const ProblemSpec spec = clamped_clamped_problem(scaled_problem(ProblemKind::ClampedClamped, 3.0), truth, start);
  const SolveSummary<double> s = solve<double>(spec, options({"ceres", "polish"}, 1e-12));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s.unknowns[i], truth[i], 1e-9) << kForceMomentNames[i];
  EXPECT_EQ(s.jacobian_rank, 6);
}

TEST(ClampedPinned, RecoversTheLeftEndOfAGeneratedRod) {
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedPinned, 2.0);
  const std::vector<double> force{0.2, 0.1, -0.6};
  // Forward: a rod with left moment m0 has M(L) = m0 - (R(L) - R(0)) x F; iterate the fixed point
  // to get a rod whose right-end moment vanishes, then ask the solver for it from the right end.
  std::vector<double> x{force[0], force[1], force[2], 0.0, 0.0, 0.0};
  ProblemSpec probe = spec;
  probe.right_position = Decimal3{0.0, 0.0, 0.0};
  for (int it = 0; it < 200; ++it) {
    const EndState<double> right = BoundaryProblem<double>(probe).ends(x).second;
    for (int i = 0; i < 3; ++i) x[3 + i] -= 0.5 * right.moment[i];
  }
  const EndState<double> right = BoundaryProblem<double>(probe).ends(x).second;
  ASSERT_LT(right.moment.norm(), 1e-10) << "forward rod with a free right end not found";
  spec.right_position = dec3(right.position);
  // start near the truth (the default start lies in another basin for this rod)
  for (int i = 0; i < 6; ++i) spec.start[kForceMomentNames[i]] = Decimal(x[i] * 1.05 + 0.01);
  const SolveSummary<double> s = solve<double>(spec, options({"ceres", "polish"}, 1e-12));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  const EndState<double> got = BoundaryProblem<double>(spec).ends(s.unknowns).second;
  EXPECT_LT((got.position - right.position).norm(), 1e-11);
  EXPECT_LT(got.moment.norm(), 1e-11);
}

/// Exact shapes: a straight rod (no load), a circle of radius 1/kappa under an end moment
/// kappa about the normal, a helix under a pure moment about its axis.
TEST(ClampedLoaded, StraightRodUnderAxialTensionIsExact) {
  // d3L parallel to the force: the degenerate frame, unknowns kappa1, kappa2 = 0 exactly.
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedLoaded, 2.0);
  spec.right_force = Decimal3{0.0, 0.0, 0.7};
  spec.right_moment = Decimal3{0.0, 0.0, 0.0};
  spec.start = {{"kappa1", Decimal(0.05)}, {"kappa2", Decimal(-0.03)}};
  const SolveSummary<double> s = solve<double>(spec, options({"ceres", "polish"}, 1e-12));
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
  spec.right_position = Decimal3{2.0 / k, 0.0, 0.0};
  spec.right_d1 = Decimal3{-1.0, 0.0, 0.0};
  spec.right_d2 = Decimal3{0.0, 1.0, 0.0};
  spec.start = {{"force_x", Decimal(0.01)}, {"force_y", Decimal(0.0)}, {"force_z", Decimal(0.01)},
                {"moment_x", Decimal(0.0)}, {"moment_y", Decimal(0.9)}, {"moment_z", Decimal(0.0)}};
  const SolveSummary<double> s = solve<double>(spec, options({"ceres", "polish"}, 1e-12));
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
  const SolveSummary<double> s = solve<double>(spec, options({"ceres", "polish"}, 1e-10));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s.unknowns[i], truth[i], 1e-8) << kForceMomentNames[i];
}

TEST(ClampedPosition, ReportsTheOneDimensionalFamily) {
  // A rod generated from known unknowns (Mz, M3, beta0, P); solved back from its right end.
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedPosition, 2.0);
  spec.tension = Decimal(0.5);
  spec.right_position = Decimal3{0.0, 0.3, 1.8};  // only fixes the plane of Y
  const std::vector<double> truth{0.1, 0.2, 0.4, 0.3};
  const Vec3<double> target = BoundaryProblem<double>(spec).ends(truth).second.position;
  spec.right_position = dec3(target);
  const char* names[] = {"Mz", "M3", "beta0", "P"};
  for (int i = 0; i < 4; ++i) spec.start[names[i]] = Decimal(truth[i] * 1.1 + 0.02);
  const SolveSummary<double> s = solve<double>(spec, options({"ceres", "polish"}, 1e-12));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  EXPECT_EQ(s.jacobian_rank, 3);
  EXPECT_EQ(s.family_dimension, 1);
  const EndState<double> right = BoundaryProblem<double>(spec).ends(s.unknowns).second;
  EXPECT_LT((right.position - target).norm(), 1e-12);
}

/// Unreachable data: an end position farther than L from the clamp cannot be matched; the
/// solver says not-converged and never converged.
TEST(Unreachable, EndFartherThanLength) {
  for (ProblemKind kind : {ProblemKind::ClampedPinned, ProblemKind::ClampedPosition}) {
    ProblemSpec spec = scaled_problem(kind, 1.0);
    spec.right_position = Decimal3{0.0, 0.3, 1.5};
    spec.tension = Decimal(0.5);
    const SolveSummary<double> s = solve<double>(spec, options({"simplex", "ceres"}, 1e-10));
    EXPECT_NE(s.status, SolveStatus::Converged) << s.BriefReport();
    EXPECT_GT(s.residual_norm, 0.4);
  }
}

TEST(Unreachable, InconsistentFramesAreRejected) {
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedClamped, 1.0);
  spec.right_position = Decimal3{0.0, 0.0, 1.0};
  spec.right_d1 = Decimal3{1.0, 0.0, 0.0};
  spec.right_d2 = Decimal3{1.0, 0.0, 0.0};  // not orthogonal: no rod end can match it
  const SolveSummary<double> s = solve<double>(spec, options({"simplex", "ceres"}, 1e-10));
  EXPECT_NE(s.status, SolveStatus::Converged);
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
  SolveOptions o = options({"simplex", "newton"}, 1e-12);
  try {
    o.validate();
    FAIL() << "accepted an unknown stage";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "solver.stages");
  }
}

}  // namespace
}  // namespace kirchhoff
