// Basin grids of the paper's example (15 x 15 starts of (M3, P) in [-2, 2]^2 at L = 10, 20, 30,
// examples/paper_L{10,20,30}.json, 2 threads): how many starts converge by the local stages, by the
// default pipeline, by ceres alone and by multiple shooting alone, which equilibria the default
// finds with deflation and branches, and how the paper's root is among them; every equilibrium
// re-checked by the shooting baseline (rk8pd). Converged counts are rounding-dependent (another
// compiler converges from a few starts more or fewer): each is asserted as a floor below the
// count measured here, and printed.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "ensembles/basin.hpp"
#include "formats/problem_io.hpp"
#include "kirchhoff/solver.hpp"
#include "support/basin_grids.hpp"

namespace kirchhoff::ensembles {
namespace {

using test::paper_grid;

ProblemSpec example(const std::string& file) {
  return io::read_problem_file(std::string(KIRCHHOFF_EXAMPLES) + "/" + file);
}

// Converged starts (floors; measured with gcc 12 -O3: simplex, ceres 225, 23, 52; the default
// 225 at each length), equilibria (floors; measured 3, 2, 5), and the paper's root found by the
// routes that find it here: at L = 10 from starts (its basin) and by deflation, at L = 20 by
// deflation and on a branch, at L = 30 on a branch only.
TEST(Basin, FifteenByFifteenGridFindsThePapersRootAtTenTwentyThirty) {
  struct Row {
    const char* file;
    int local_floor, default_floor, equilibria_floor;
    double paper_M3, paper_P;  // the paper's root at this length
    bool from_starts, by_deflation, on_branch;  // routes asserted to find it (false: not asserted)
  };
  const Row rows[] = {{"paper_L10.json", 220, 220, 3, -0.25833, -0.37407, true, true, false},
                      {"paper_L20.json", 20, 220, 2, -0.26166, 0.37532, false, true, true},
                      {"paper_L30.json", 46, 220, 4, -0.26185, 0.37539, false, false, true}};
  for (const Row& row : rows) {
    const ProblemSpec spec = example(row.file);
    BasinOptions options = paper_grid(15, 2);
    options.solve = spec.solver.options;
    options.solve.stages = {Stage::Simplex, Stage::Ceres};
    const int local = map_basin(spec, options).converged;
    options.solve.stages = SolveOptions{}.stages;  // the default pipeline
    options.deflations = 4;
    options.branches = true;
    const BasinMap map = map_basin(spec, options);
    EXPECT_GE(local, row.local_floor) << row.file;
    EXPECT_GE(map.converged, row.default_floor) << row.file;
    EXPECT_GE(static_cast<int>(map.equilibria.size()), row.equilibria_floor) << row.file;
    double shares = 0;
    const Equilibrium* paper = nullptr;
    for (const Equilibrium& e : map.equilibria) {
      shares += e.share;
      EXPECT_TRUE(e.checked_by_shooting) << row.file << " #" << e.id;
      if (std::abs(e.unknowns_double[0] - row.paper_M3) < 1e-4 && std::abs(e.unknowns_double[1] - row.paper_P) < 1e-4)
        paper = &e;
    }
    EXPECT_NEAR(shares, 1.0, 1e-12) << row.file;
    std::printf("%s: simplex, ceres %d / 225 (floor %d), default %d / 225 (floor %d), %zu equilibria (floor %d)",
                row.file, local, row.local_floor, map.converged, row.default_floor, map.equilibria.size(),
                row.equilibria_floor);
    ASSERT_NE(paper, nullptr) << row.file << ": the paper's root is not among the equilibria";
    std::printf("; the paper's root from %d starts, %d deflation finds, %d branch finds\n", paper->starts,
                paper->deflation_finds, paper->branch_finds);
    if (row.from_starts) {
      EXPECT_GT(paper->starts, 0) << row.file;
    }
    if (row.by_deflation) {
      EXPECT_GT(paper->deflation_finds, 0) << row.file;
    }
    if (row.on_branch) {
      EXPECT_GT(paper->branch_finds, 0) << row.file;
    }
  }
}

TEST(Basin, BranchesFindTheThirtyPositiveRootNoStartReaches) {
  // At L = 30 no start of the 15 x 15 grid (nor deflation) reaches the paper's P > 0 root: its
  // basin is narrower than 0.003, the grid's spacing 0.29. The branch of the grid's
  // (-0.2522, -0.3717) passes a fold at L = 9.58 and crosses L = 30 again there. The reference:
  // the 256-bit continuation of the L = 20 root (test_continuation), whose L = 30 row is checked
  // by shooting.
  const ProblemSpec spec = example("paper_L30.json");
  BasinOptions options = paper_grid(15, 2);
  options.solve = spec.solver.options;
  options.branches = true;
  const BasinMap map = map_basin(spec, options);
  const Equilibrium* found = nullptr;
  for (const Equilibrium& e : map.equilibria)
    if (std::abs(e.unknowns_double[0] - -0.26184824176793819) < 1e-12 &&
        std::abs(e.unknowns_double[1] - 0.37538525769852756) < 1e-12)
      found = &e;
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->starts, 0);
  EXPECT_EQ(found->share, 0.0);
  EXPECT_GE(found->branch_finds, 1);
  EXPECT_TRUE(found->checked_by_shooting) << found->shooting_residual_norm;
  EXPECT_LT(found->residual_norm, 1e-12);
  // Without the option the map is the same but for that equilibrium.
  options.branches = false;
  const BasinMap without = map_basin(spec, options);
  EXPECT_EQ(without.equilibria.size() + 1, map.equilibria.size());
  EXPECT_EQ(without.converged, map.converged);
  for (const Equilibrium& e : without.equilibria)
    EXPECT_FALSE(std::abs(e.unknowns_double[1] - 0.37538525769852756) < 1e-6) << e.id;
}

// Each start of the grid solved by ceres alone and by multiple shooting alone (2 segments, its
// default). Floors below the counts measured here (ceres 225, 1, 6; multiple shooting 225, 1, 4:
// multiple shooting does not reach the roots single shooting misses), and every equilibrium
// multiple shooting reports confirmed by shooting.
TEST(MultipleShooting, BasinGridStartsConvergeAboveFloorsAndEveryRootPassesShooting) {
  struct Row {
    const char* file;
    int ceres_floor, multiple_shooting_floor;
  };
  const Row rows[] = {{"paper_L10.json", 220, 220}, {"paper_L20.json", 1, 1}, {"paper_L30.json", 5, 3}};
  for (const Row& row : rows) {
    const ProblemSpec spec = example(row.file);
    BasinOptions options = paper_grid(15, 2);
    options.solve = spec.solver.options;
    options.solve.stages = {Stage::Ceres};
    const BasinMap ceres = map_basin(spec, options);
    options.solve.stages = {Stage::MultipleShooting};
    const BasinMap shooting = map_basin(spec, options);
    std::printf("%s: ceres %d / 225 (floor %d, %.1f s), multiple-shooting %d / 225 (floor %d, %.1f s)\n", row.file,
                ceres.converged, row.ceres_floor, ceres.seconds, shooting.converged, row.multiple_shooting_floor,
                shooting.seconds);
    EXPECT_GE(ceres.converged, row.ceres_floor) << row.file;
    EXPECT_GE(shooting.converged, row.multiple_shooting_floor) << row.file;
    for (const Equilibrium& e : shooting.equilibria) EXPECT_TRUE(e.checked_by_shooting) << row.file;
  }
}

}  // namespace
}  // namespace kirchhoff::ensembles
