// The multiple-shooting stage (solver.hpp, Stage::MultipleShooting): the paper's roots at
// L = 10, 20, 30 against single shooting and the rk8pd shooting baseline, a generated clamped rod,
// and its options' bad input. On the basin grid: study/test_basin_grids.cpp.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/problem_io.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"
#include "support/problems.hpp"

namespace kirchhoff {
namespace {

using test::kPaperRoots;
using test::PaperRoot;
using test::with_stages;

// From the roots rounded to 6 decimals (std::to_string; |r| above 1e-9, so the stage runs),
// multiple shooting with 2, 4 and 8 segments and a polish reaches the root single shooting
// (ceres, polish) reaches from the same start, and the rk8pd shooting baseline confirms it
// (measured |r| 2e-14, 3e-13, 7e-12).
TEST(MultipleShooting, ReachesThePapersRootsAtTenTwentyThirtyLikeSingleShooting) {
  for (const PaperRoot& root : kPaperRoots) {
    const ProblemSpec spec = paper_example(root.length, std::to_string(root.M3), std::to_string(root.P));
    const BoundaryProblem<double> problem(spec);
    const SolveSummary<double> single =
        solve(problem, problem.start(), with_stages({Stage::Ceres, Stage::Polish}));
    ASSERT_TRUE(single.IsSolutionUsable()) << root.length;
    for (int k : {2, 4, 8}) {
      const SolveSummary<double> s =
          solve(problem, problem.start(), with_stages({Stage::MultipleShooting, Stage::Polish}, k));
      ASSERT_TRUE(s.IsSolutionUsable()) << root.length << " k " << k << ": " << s.BriefReport();
      ASSERT_EQ(s.stages[0].stage, Stage::MultipleShooting);
      EXPECT_GT(s.stages[0].evaluations, 2) << "the stage ran";
      EXPECT_LT(s.stages[0].final_cost, 1e-20) << root.length << " k " << k;  // |r| < 1.4e-10 before the polish
      EXPECT_NEAR(s.unknowns[0], single.unknowns[0], 1e-9) << root.length << " k " << k;
      EXPECT_NEAR(s.unknowns[1], single.unknowns[1], 1e-9) << root.length << " k " << k;
      EXPECT_NEAR(s.unknowns[0], root.M3, 1e-5);
      EXPECT_NEAR(s.unknowns[1], root.P, 1e-5);
      EXPECT_LT(test::norm(shooting_residual(problem, s.unknowns)), 1e-10) << root.length << " k " << k;
    }
  }
}

// The stage returns the problem's own unknowns judged by the ordinary residual: where it cannot
// reach the root it says so (never Converged above the tolerance), and a converged start stays.
TEST(MultipleShooting, NeverReportsASuccessItDidNotReach) {
  const BoundaryProblem<double> far(paper_example("20", "-2", "-2"));
  SolveOptions o = with_stages({Stage::MultipleShooting});
  const SolveSummary<double> s = solve(far, far.start(), o);
  EXPECT_EQ(s.status, SolveStatus::NotConverged) << s.BriefReport();  // a local minimum (measured |r| 0.09)
  EXPECT_NE(s.stages[0].termination, Termination::Converged);
  EXPECT_GT(s.residual_norm, 1e-3);
  o.max_evaluations = 3;
  const SolveSummary<double> budget = solve(far, far.start(), o);
  EXPECT_EQ(budget.status, SolveStatus::NotConverged);
  EXPECT_EQ(budget.stages[0].termination, Termination::MaxEvaluations);

  const BoundaryProblem<double> near(paper_example("10", "-0.25833", "-0.37407"));
  const SolveSummary<double> root = solve(near, near.start(), with_stages({Stage::Ceres}));
  ASSERT_TRUE(root.IsSolutionUsable());
  const SolveSummary<double> again = solve(near, root.unknowns, with_stages({Stage::MultipleShooting}));
  EXPECT_EQ(again.unknowns, root.unknowns);  // already at a root: not moved
  EXPECT_EQ(again.stages[0].message.rfind("already at a root", 0), 0u) << again.stages[0].message;
}

// The kinds whose unknowns are the left-end loads (the segments' own route): a clamped-clamped
// problem made from a known rod, solved by multiple shooting alone from a start 10 % off.
TEST(MultipleShooting, RecoversTheLeftLoadsOfAGeneratedClampedRod) {
  ProblemSpec spec;
  spec.rod.length = Decimal(3.0);
  spec.rod.twist_ratio = Decimal(0.8);
  spec.left = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  spec.right = ClampedEnd<Decimal>{spec.left.position, spec.left.d1, spec.left.d2};
  const std::vector<double> loads{0.4, -0.3, 1.1, 0.2, 0.5, -0.3};  // force, moment at s = 0, scaled
  const RodSample<double> end = BoundaryProblem<double>(spec).ends(loads).second;
  spec.right = ClampedEnd<Decimal>{{end.position[0], end.position[1], end.position[2]},
                                   {end.d1[0], end.d1[1], end.d1[2]},
                                   {end.d2[0], end.d2[1], end.d2[2]}};
  const BoundaryProblem<double> problem(spec);
  std::vector<double> start = loads;
  for (double& v : start) v *= 1.1;
  for (int k : {2, 4}) {
    const SolveSummary<double> s =
        solve(problem, start, with_stages({Stage::MultipleShooting, Stage::Polish}, k));
    ASSERT_TRUE(s.IsSolutionUsable()) << "k " << k << ": " << s.BriefReport();
    for (std::size_t i = 0; i < loads.size(); ++i) EXPECT_NEAR(s.unknowns[i], loads[i], 1e-9) << "k " << k << " #" << i;
    EXPECT_LT(test::norm(shooting_residual(problem, s.unknowns)), 1e-9);
  }
}

TEST(MultipleShooting, BadOptionsAreNamed) {
  EXPECT_EQ(stage_from_string("multiple-shooting"), Stage::MultipleShooting);
  EXPECT_EQ(to_string(Stage::MultipleShooting), "multiple-shooting");
  using test::invalid_field;
  for (int segments : {0, -1, 65}) {
    SolveOptions o = with_stages({Stage::MultipleShooting}, segments);
    EXPECT_EQ(invalid_field(o), "solver.multiple_shooting.segments") << segments;
  }
  EXPECT_EQ(invalid_field(with_stages({Stage::MultipleShooting}, 64)), "(no error)");
  SolveOptions o = with_stages({Stage::MultipleShooting});
  o.multiple_shooting.at_root_tolerance = 0;
  EXPECT_EQ(invalid_field(o), "solver.multiple_shooting.at_root_tolerance");
  // From a problem file: the same field; an unknown member of the object is named too.
  const std::string file = R"({"kind": "clamped-loaded", "rod": {"length": 10, "twist_ratio": 0.8},
    "left": {"position": [0, 0, 0], "d1": [0, 0, 1], "d2": [1, 0, 0]},
    "right": {"force": [0, 0, -0.1], "moment": [0, 0, 0.26]},
    "solver": {"stages": ["multiple-shooting", "polish"], "multiple_shooting": )";
  const ProblemSpec ok = io::parse_problem_text(file + R"({"segments": 3}}})");
  EXPECT_EQ(ok.solver.options.multiple_shooting.segments, 3);
  EXPECT_EQ(ok.solver.options.stages, (std::vector<Stage>{Stage::MultipleShooting, Stage::Polish}));
  using Case = std::pair<std::string, std::string>;  // the member, the field named
  for (const auto& [member, field] : {Case{R"({"segments": 0})", "solver.multiple_shooting.segments"},
                                      Case{R"({"segments": 100})", "solver.multiple_shooting.segments"},
                                      Case{R"({"segment": 2})", "solver.multiple_shooting.segment"}}) {
    try {
      io::parse_problem_text(file + member + "}}");
      ADD_FAILURE() << member << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), field) << member << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace kirchhoff
