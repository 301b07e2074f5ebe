// The multiple-shooting stage (solver.hpp, Stage::MultipleShooting): the paper's roots at
// L = 10, 20, 30 against single shooting and the rk8pd shooting baseline, its options' bad input,
// and the README's comparison with ceres alone on the basin grid of the paper's example.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ensembles/basin.hpp"
#include "io/problem_io.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"
#include "support/problems.hpp"

namespace kirchhoff {
namespace {

double norm_of(const std::vector<double>& r) {
  double sum = 0;
  for (double v : r) sum += v * v;
  return std::sqrt(sum);
}

SolveOptions with_stages(std::vector<Stage> stages, int segments = 2) {
  SolveOptions o;
  o.stages = std::move(stages);
  o.multiple_shooting.segments = segments;
  return o;
}

/// The paper's roots (README, issue 7): at L = 10 (Table 1), and the P > 0 branch at L = 20, 30.
struct PaperRoot {
  const char* length;
  double M3, P;
};
const PaperRoot kPaperRoots[] = {{"10", -0.25833, -0.37407},
                                 {"20", -0.2616596097803259, 0.37531578228722046},
                                 {"30", -0.26185, 0.37539}};

// From the roots rounded to 6 decimals (std::to_string; |r| above 1e-9, so the stage runs),
// multiple shooting with 2, 4 and 8 segments and a polish reaches the root single shooting
// (ceres, polish) reaches from the same start, and the rk8pd shooting baseline confirms it
// (measured |r| 2e-14, 3e-13, 7e-12).
TEST(MultipleShooting, ReachesThePapersRootsAtTenTwentyThirtyLikeSingleShooting) {
  for (const PaperRoot& root : kPaperRoots) {
    const ProblemSpec spec = paper_example(root.length, std::to_string(root.M3), std::to_string(root.P));
    const BoundaryProblem<double> problem(spec);
    const SolveSummary<double> single =
        solve<double>(problem, problem, problem.start(), with_stages({Stage::Ceres, Stage::Polish}));
    ASSERT_TRUE(single.IsSolutionUsable()) << root.length;
    for (int k : {2, 4, 8}) {
      const SolveSummary<double> s =
          solve<double>(problem, problem, problem.start(), with_stages({Stage::MultipleShooting, Stage::Polish}, k));
      ASSERT_TRUE(s.IsSolutionUsable()) << root.length << " k " << k << ": " << s.BriefReport();
      ASSERT_EQ(s.stages[0].stage, Stage::MultipleShooting);
      EXPECT_GT(s.stages[0].evaluations, 2) << "the stage ran";
      EXPECT_LT(s.stages[0].final_cost, 1e-20) << root.length << " k " << k;  // |r| < 1.4e-10 before the polish
      EXPECT_NEAR(s.unknowns[0], single.unknowns[0], 1e-9) << root.length << " k " << k;
      EXPECT_NEAR(s.unknowns[1], single.unknowns[1], 1e-9) << root.length << " k " << k;
      EXPECT_NEAR(s.unknowns[0], root.M3, 1e-5);
      EXPECT_NEAR(s.unknowns[1], root.P, 1e-5);
      EXPECT_LT(norm_of(shooting_residual(problem, s.unknowns)), 1e-10) << root.length << " k " << k;
    }
  }
}

// The stage returns the problem's own unknowns judged by the ordinary residual: where it cannot
// reach the root it says so (never Converged above the tolerance), and a converged start stays.
TEST(MultipleShooting, NeverReportsASuccessItDidNotReach) {
  const BoundaryProblem<double> far(paper_example("20", "-2", "-2"));
  SolveOptions o = with_stages({Stage::MultipleShooting});
  const SolveSummary<double> s = solve<double>(far, far, far.start(), o);
  EXPECT_EQ(s.status, SolveStatus::NotConverged) << s.BriefReport();  // a local minimum (measured |r| 0.09)
  EXPECT_NE(s.stages[0].termination, Termination::Converged);
  EXPECT_GT(s.residual_norm, 1e-3);
  o.max_evaluations = 3;
  const SolveSummary<double> budget = solve<double>(far, far, far.start(), o);
  EXPECT_EQ(budget.status, SolveStatus::NotConverged);
  EXPECT_EQ(budget.stages[0].termination, Termination::MaxEvaluations);

  const BoundaryProblem<double> near(paper_example("10", "-0.25833", "-0.37407"));
  const SolveSummary<double> root = solve<double>(near, near, near.start(), with_stages({Stage::Ceres}));
  ASSERT_TRUE(root.IsSolutionUsable());
  const SolveSummary<double> again = solve<double>(near, near, root.unknowns, with_stages({Stage::MultipleShooting}));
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
        solve<double>(problem, problem, start, with_stages({Stage::MultipleShooting, Stage::Polish}, k));
    ASSERT_TRUE(s.IsSolutionUsable()) << "k " << k << ": " << s.BriefReport();
    for (std::size_t i = 0; i < loads.size(); ++i) EXPECT_NEAR(s.unknowns[i], loads[i], 1e-9) << "k " << k << " #" << i;
    EXPECT_LT(norm_of(shooting_residual(problem, s.unknowns)), 1e-9);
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

#ifdef KIRCHHOFF_EXAMPLES
// The README's comparison ("Multiple shooting"): the basin grid of the README's table (15 x 15
// starts in [-2, 2]^2, examples/paper_L{10,20,30}.json, 2 threads), each start solved by ceres
// alone and by multiple shooting alone (2 segments, the default); converged starts.
TEST(MultipleShooting, ReadmeComparisonWithCeresAloneOnTheBasinGrid) {
  struct Row {
    const char* file;
    int ceres, multiple_shooting;
  };
  const Row rows[] = {{"paper_L10.json", 225, 225}, {"paper_L20.json", 1, 1}, {"paper_L30.json", 6, 4}};
  for (const Row& row : rows) {
    const ProblemSpec spec = io::read_problem_file(std::string(KIRCHHOFF_EXAMPLES) + "/" + row.file);
    ensembles::BasinOptions options;
    options.axes = {ensembles::BasinAxis{"M3", -2, 2, 15}, ensembles::BasinAxis{"P", -2, 2, 15}};
    options.runner.threads = 2;
    options.runner.progress = false;
    options.solve = spec.solver.options;
    options.solve.stages = {Stage::Ceres};
    const ensembles::BasinMap ceres = ensembles::map_basin(spec, options);
    options.solve.stages = {Stage::MultipleShooting};
    const ensembles::BasinMap shooting = ensembles::map_basin(spec, options);
    std::printf("%s: ceres %d / 225 (%.1f s), multiple-shooting %d / 225 (%.1f s)\n", row.file, ceres.converged,
                ceres.seconds, shooting.converged, shooting.seconds);
    EXPECT_EQ(ceres.converged, row.ceres) << row.file;
    EXPECT_EQ(shooting.converged, row.multiple_shooting) << row.file;
    for (const ensembles::Equilibrium& e : shooting.equilibria) EXPECT_TRUE(e.checked_by_shooting) << row.file;
  }
}
#endif

// Measurements behind the README's prose (printed, not asserted; run with
// --gtest_also_run_disabled_tests --gtest_filter=MultipleShootingProbe.*).

// Starts off the paper's roots by (+off, -off): where ceres and multiple shooting stop (L = 20,
// off 0.05: both near (0.02, 0.167), |r| = 0.09).
TEST(MultipleShootingProbe, DISABLED_OffTheRoots) {
  for (const PaperRoot& root : kPaperRoots)
    for (double off : {0.0, 0.05, 0.2, 1.0})
      for (int k : {1, 2, 4, 8, 16}) {
        const BoundaryProblem<double> problem(
            paper_example(root.length, std::to_string(root.M3 + off), std::to_string(root.P - off)));
        const SolveSummary<double> s =
            solve<double>(problem, problem, problem.start(), with_stages({Stage::MultipleShooting}, k));
        const SolveSummary<double> c = solve<double>(problem, problem, problem.start(), with_stages({Stage::Ceres}));
        std::printf("L %s off %.2f k %2d: multiple shooting %s (%.6f, %.6f) |r| %.2e, %d evaluations, rk8pd %.2e | "
                    "ceres %s (%.6f, %.6f) |r| %.2e\n",
                    root.length, off, k, to_string(s.status).c_str(), s.unknowns[0], s.unknowns[1], s.residual_norm,
                    s.stages[0].evaluations, norm_of(shooting_residual(problem, s.unknowns)),
                    to_string(c.status).c_str(), c.unknowns[0], c.unknowns[1], c.residual_norm);
      }
}

// L = 40 and 60, starts 1e-6 to 1e-2 off the paper's branch (its L = 60 root from
// tests/test_separatrix.cpp): the same roots as ceres + polish, 2 to 100 times the evaluations.
TEST(MultipleShootingProbe, DISABLED_LongRods) {
  const double M3 = -0.2618487495599207805, P = 0.3753854445790919465;
  for (const char* length : {"40", "60"})
    for (double off : {1e-6, 1e-4, 1e-3, 1e-2})
      for (int k : {1, 2, 4, 8, 16}) {
        char m3[64], p[64];
        std::snprintf(m3, sizeof m3, "%.17g", M3 + off);
        std::snprintf(p, sizeof p, "%.17g", P - off);
        const BoundaryProblem<double> problem(paper_example(length, m3, p));
        SolveOptions o = with_stages({Stage::MultipleShooting, Stage::Polish}, k);
        o.tolerance = 1e-10;
        const SolveSummary<double> s = solve<double>(problem, problem, problem.start(), o);
        o.stages = {Stage::Ceres, Stage::Polish};
        const SolveSummary<double> c = solve<double>(problem, problem, problem.start(), o);
        std::printf("L %s off %.0e k %2d: multiple shooting + polish %s (%.9f, %.9f) |r| %.2e, %d evaluations | "
                    "ceres + polish %s (%.9f, %.9f) |r| %.2e\n",
                    length, off, k, to_string(s.status).c_str(), s.unknowns[0], s.unknowns[1], s.residual_norm,
                    s.stages[0].evaluations, to_string(c.status).c_str(), c.unknowns[0], c.unknowns[1],
                    c.residual_norm);
      }
}

#ifdef KIRCHHOFF_EXAMPLES
// The basin grid with 2, 4, 8 segments (2026-12-18: L = 10: 225, 225, 194 converged; L = 20: 1, 1,
// 1; L = 30: 4, 4, 4. Before the P = 0 fix L = 10 gave 210, 210, 179).
TEST(MultipleShootingProbe, DISABLED_SegmentsOnTheBasinGrid) {
  for (const char* file : {"paper_L10.json", "paper_L20.json", "paper_L30.json"}) {
    const ProblemSpec spec = io::read_problem_file(std::string(KIRCHHOFF_EXAMPLES) + "/" + file);
    ensembles::BasinOptions options;
    options.axes = {ensembles::BasinAxis{"M3", -2, 2, 15}, ensembles::BasinAxis{"P", -2, 2, 15}};
    options.runner.threads = 2;
    options.runner.progress = false;
    options.solve = spec.solver.options;
    options.solve.stages = {Stage::MultipleShooting};
    for (int k : {2, 4, 8}) {
      options.solve.multiple_shooting.segments = k;
      const ensembles::BasinMap map = ensembles::map_basin(spec, options);
      std::printf("%s k %d: converged %3d / 225, %.1f s\n", file, k, map.converged, map.seconds);
      std::fflush(stdout);
    }
  }
}
#endif

}  // namespace
}  // namespace kirchhoff
