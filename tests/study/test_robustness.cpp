// Random boundary problems of every kind, each made from a known rod (fixed seed), solved from
// the kind's default start by the default pipeline and by parts of it; every converged answer
// re-checked by the shooting baseline (rk8pd). No false success is allowed. The solved counts
// depend on rounding (clang solves 30 of the first 32 problems by simplex, ceres where gcc solves
// 27): each is asserted as a floor a few problems below the count measured with gcc 12 -O3, which
// the tally prints beside it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/solver.hpp"
#include "support/problems.hpp"

namespace kirchhoff {
namespace {

Decimal3 dec3(const Vec3<double>& v) { return {v[0], v[1], v[2]}; }

/// A random rod: length in [0.5, 5], twist ratio in [0.6, 1], a random clamp frame at a random
/// place, and left-end loads with |F| L^2 <= 30 and |M| L <= 6 (scaled units).
struct RandomRod {
  ProblemSpec base;           // clamped-clamped, right end not yet set
  std::vector<double> loads;  // force (3), moment (3) at s = 0, global
};

Vec3<double> random_direction(std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  Vec3<double> v(normal(random), normal(random), normal(random));
  return v.normalized();
}

RandomRod random_rod(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(0, 1);
  RandomRod rod;
  const double length = 0.5 + 4.5 * unit(random);
  rod.base.rod.length = Decimal(length);
  rod.base.rod.twist_ratio = Decimal(0.6 + 0.4 * unit(random));
  const Vec3<double> d1 = random_direction(random);
  const Vec3<double> d2 = (random_direction(random).cross(d1)).normalized();
  const Vec3<double> origin(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
  rod.base.left = {dec3(origin), dec3(d1), dec3(d2)};
  const Vec3<double> force = random_direction(random) * (30 * unit(random) / (length * length));
  const Vec3<double> moment = random_direction(random) * (6 * unit(random) / length);
  rod.loads = {force[0], force[1], force[2], moment[0], moment[1], moment[2]};
  // The frames as decimal text: re-orthonormalised by the problem to the working precision.
  rod.base.right = ClampedEnd<Decimal>{dec3(origin), dec3(d1), dec3(d2)};
  return rod;
}

/// The problem of `kind` whose solution is the rod generated from rod.loads; nullopt where
/// none can be made (clamped-pinned needs M(L) = 0, found by a fixed-point iteration on M(0)).
std::optional<ProblemSpec> pose(RandomRod rod, ProblemKind kind) {
  ProblemSpec spec = rod.base;
  if (kind == ProblemKind::ClampedPinned) {
    for (int it = 0; it < 300; ++it) {
      const RodSample<double> right = BoundaryProblem<double>(rod.base).ends(rod.loads).second;
      for (int i = 0; i < 3; ++i) rod.loads[3 + i] -= 0.5 * right.moment[i];
    }
  }
  const RodSample<double> right = BoundaryProblem<double>(rod.base).ends(rod.loads).second;
  switch (kind) {
    case ProblemKind::ClampedLoaded:
      spec.right = LoadedEnd<Decimal>{dec3(right.force), dec3(right.moment)};
      break;
    case ProblemKind::ClampedPosition:
      spec.right = PositionEnd<Decimal>{dec3(right.position), Decimal(right.force.norm())};
      break;
    case ProblemKind::ClampedPinned:
      if (!(right.moment.norm() < 1e-10)) return std::nullopt;
      spec.right = PinnedEnd<Decimal>{dec3(right.position)};
      break;
    case ProblemKind::ClampedClamped:
      spec.right = ClampedEnd<Decimal>{dec3(right.position), dec3(right.d1), dec3(right.d2)};
      break;
  }
  return spec;
}

struct Tally {
  int posed = 0, solved = 0, false_successes = 0;
};

/// Problems per kind: 40, or the first KIRCHHOFF_ROBUSTNESS_SAMPLE (1 to 40) of them.
/// scripts/check-reliability.sh runs a sample under the sanitizers, where the whole study takes
/// more than 12 min a test; a sample checks every answer by shooting (no false success) but not
/// the solved shares.
int rods_per_kind() {
  const char* sample = std::getenv("KIRCHHOFF_ROBUSTNESS_SAMPLE");
  const int n = sample == nullptr ? 40 : std::atoi(sample);
  return n >= 1 && n <= 40 ? n : 40;
}
bool whole_study() { return rods_per_kind() == 40; }

/// The study's seed, on which the restarts stage's starts and scales were chosen; kHoldoutSeed
/// draws problems no stage was tuned on.
constexpr std::uint64_t kTableSeed = 20261216, kHoldoutSeed = 20261217;

/// Solves rods_per_kind() random problems of each kind (the same ones for every call with the same
/// seed) with `stages`.
std::map<ProblemKind, Tally> run_random_problems(const std::vector<Stage>& stages, std::uint64_t seed = kTableSeed) {
  std::mt19937_64 random(seed);
  SolveOptions options;
  options.stages = stages;
  options.tolerance = 1e-10;
  std::map<ProblemKind, Tally> tally;
  const int rods = rods_per_kind();
  for (ProblemKind kind : {ProblemKind::ClampedLoaded, ProblemKind::ClampedPosition, ProblemKind::ClampedPinned,
                           ProblemKind::ClampedClamped}) {
    Tally& t = tally[kind];
    while (t.posed < rods) {
      const std::optional<ProblemSpec> spec = pose(random_rod(random), kind);
      if (!spec) continue;
      ++t.posed;
      const BoundaryProblem<double> problem(*spec);
      const SolveSummary<double> s = solve(problem, problem.start(), options);
      if (s.status != SolveStatus::Converged) {
        if (std::getenv("KIRCHHOFF_ROBUSTNESS_VERBOSE") != nullptr && kind == ProblemKind::ClampedPosition) {
          std::printf("  %s\n", s.BriefReport().c_str());
          for (const StageSummary& st : s.stages) std::printf("    %s %s\n", to_string(st.stage).c_str(), st.message.c_str());
        }
        continue;
      }
      // The independent re-check: the state at L by rk8pd from the left end.
      const std::vector<double> r = shooting_residual(problem, s.unknowns);
      double norm = 0;
      for (double v : r) norm += v * v;
      if (std::sqrt(norm) <= 1e-7) {
        ++t.solved;
      } else {
        ++t.false_successes;
        ADD_FAILURE() << to_string(kind) << ": converged with |r| = " << s.residual_norm
                      << " but shooting says " << std::sqrt(norm);
      }
    }
  }
  return tally;
}

/// Prints the tally per kind and over all kinds, asserts no false success, and returns the solved
/// share over all kinds.
double report(const std::string& name, const std::map<ProblemKind, Tally>& tally) {
  int posed = 0, solved = 0;
  for (const auto& [kind, t] : tally) {
    std::printf("%-28s %-18s solved %2d of %d, false successes %d\n", name.c_str(), to_string(kind).c_str(),
                t.solved, t.posed, t.false_successes);
    posed += t.posed, solved += t.solved;
    EXPECT_EQ(t.false_successes, 0) << name << " " << to_string(kind);
  }
  std::printf("%-28s all kinds: solved %d of %d (%.1f %%)\n", name.c_str(), solved, posed, 100.0 * solved / posed);
  return static_cast<double>(solved) / posed;
}

/// With the whole study (not a sample): at least `floor` of the 160 problems solved (the share
/// `solved`); the floor and the count measured with gcc 12 -O3 are printed beside it.
void expect_at_least(const std::string& name, double solved, int floor, int measured) {
  if (!whole_study()) {
    std::printf("%-28s a sample of %d problems per kind: the floor (%d of 160) is not asserted\n", name.c_str(),
                rods_per_kind(), floor);
    return;
  }
  std::printf("%-28s floor %d of 160 (measured with gcc 12 -O3: %d)\n", name.c_str(), floor, measured);
  EXPECT_GE(solved * 160, floor - 1e-9) << name;
}

// The local stages, then with the continuation stage, then the default pipeline (restarts last):
// each later pipeline solves at least as many.
TEST(Robustness, RandomProblemsOfEveryKindFromTheDefaultStart) {
  const double local = report("simplex, ceres", run_random_problems({Stage::Simplex, Stage::Ceres}));
  const double homotopy = report("simplex, ceres, continuation",
                                 run_random_problems({Stage::Simplex, Stage::Ceres, Stage::Continuation}));
  const double best = report("default (+ restarts)", run_random_problems(SolveOptions{}.stages));
  expect_at_least("simplex, ceres", local, 135, 140);
  expect_at_least("simplex, ceres, continuation", homotopy, 150, 155);
  expect_at_least("default (+ restarts)", best, 157, 160);
  EXPECT_GE(homotopy, local);
  EXPECT_GE(best, homotopy);
}

// The same generator with another seed: 160 problems drawn after the restarts stage was built
// (its starts and scales were chosen on the table's seed), so that its share is not fitted.
TEST(Robustness, RandomProblemsOfAnotherSeedFromTheDefaultStart) {
  const double homotopy = report("holdout: simplex, ceres, continuation",
                                 run_random_problems({Stage::Simplex, Stage::Ceres, Stage::Continuation}, kHoldoutSeed));
  const double best = report("holdout: default (+ restarts)", run_random_problems(SolveOptions{}.stages, kHoldoutSeed));
  expect_at_least("holdout: simplex, ceres, continuation", homotopy, 151, 156);
  expect_at_least("holdout: default (+ restarts)", best, 157, 160);
  EXPECT_GE(best, homotopy);
}

/// Problems solved over the seeds first to last by `stages`; a false success fails the test, and
/// the unsolved are printed by kind.
int solved_over_seeds(const std::vector<Stage>& stages, const char* name, std::uint64_t first, std::uint64_t last) {
  int solved = 0;
  std::map<ProblemKind, int> unsolved;
  for (std::uint64_t seed = first; seed <= last; ++seed)
    for (const auto& [kind, t] : run_random_problems(stages, seed)) {
      solved += t.solved;
      unsolved[kind] += t.posed - t.solved;
      EXPECT_EQ(t.false_successes, 0) << "seed " << seed << " " << to_string(kind);
    }
  for (const auto& [kind, n] : unsolved)
    std::printf("seeds %d to %d, %s: %s unsolved %d\n", static_cast<int>(first), static_cast<int>(last), name,
                to_string(kind).c_str(), n);
  return solved;
}

/// Seeds 1 to 25 of the same generator, 4000 problems, by the default pipeline and by it without
/// restarts, in five tests of five seeds (800 problems each; ctest runs them side by side). The
/// floors are per block, below its counts measured with gcc 12 -O3 (printed; over the 25 seeds
/// 3999 and 3848 of 4000, floors 3990 and 3800 in all). A sample (KIRCHHOFF_ROBUSTNESS_SAMPLE)
/// solves the block's first seed only and asserts no floor.
struct SeedBlock {
  std::uint64_t first;
  int default_floor, default_measured, without_restarts_floor, without_restarts_measured;
};
void expect_seed_block(const SeedBlock& block) {
  const std::uint64_t last = whole_study() ? block.first + 4 : block.first;
  const int with_restarts = solved_over_seeds(SolveOptions{}.stages, "default", block.first, last);
  const int without =
      solved_over_seeds({Stage::Simplex, Stage::Ceres, Stage::Continuation}, "without restarts", block.first, last);
  const int posed = 160 * static_cast<int>(last - block.first + 1) * rods_per_kind() / 40;
  std::printf("seeds %d to %d, %d problems: default %d (floor %d, measured %d), without restarts %d (floor %d, "
              "measured %d)\n",
              static_cast<int>(block.first), static_cast<int>(last), posed, with_restarts, block.default_floor,
              block.default_measured, without, block.without_restarts_floor, block.without_restarts_measured);
  if (!whole_study()) {
    std::printf("a sample of %d problems per kind: the floors are not asserted\n", rods_per_kind());
    return;
  }
  EXPECT_GE(with_restarts, block.default_floor);
  EXPECT_GE(without, block.without_restarts_floor);
  EXPECT_GE(with_restarts, without);
}

// The 4000-problem study, five blocks of 800: about 7 min a block at -O3 on one core, too long for
// CI, so disabled there. Run it by hand with
//   build/tests/study/test_robustness --gtest_also_run_disabled_tests --gtest_filter='*FourThousand*'
TEST(Robustness, DISABLED_FourThousandProblemsSeeds1To5) { expect_seed_block({1, 798, 800, 760, 0}); }
TEST(Robustness, DISABLED_FourThousandProblemsSeeds6To10) { expect_seed_block({6, 798, 800, 760, 0}); }
TEST(Robustness, DISABLED_FourThousandProblemsSeeds11To15) { expect_seed_block({11, 798, 800, 760, 0}); }
TEST(Robustness, DISABLED_FourThousandProblemsSeeds16To20) { expect_seed_block({16, 798, 800, 760, 0}); }
TEST(Robustness, DISABLED_FourThousandProblemsSeeds21To25) { expect_seed_block({21, 798, 800, 760, 0}); }

// The restarts stage: deterministic (the same starts, the same answer), a no-op at a root, and
// its options checked by name.
TEST(Robustness, RestartsAreDeterministicAndOnlyRunAwayFromARoot) {
  std::mt19937_64 random(kTableSeed);
  std::optional<ProblemSpec> spec;
  SolveOptions options;
  options.tolerance = 1e-10;
  // The first clamped-position problem of the table the local stages and continuation leave.
  while (true) {
    spec = pose(random_rod(random), ProblemKind::ClampedPosition);
    if (!spec) continue;
    const BoundaryProblem<double> problem(*spec);
    options.stages = {Stage::Simplex, Stage::Ceres, Stage::Continuation};
    if (solve(problem, problem.start(), options).status != SolveStatus::Converged) break;
  }
  const BoundaryProblem<double> problem(*spec);
  options.stages = SolveOptions{}.stages;
  const SolveSummary<double> a = solve(problem, problem.start(), options);
  const SolveSummary<double> b = solve(problem, problem.start(), options);
  ASSERT_EQ(a.status, SolveStatus::Converged) << a.BriefReport();
  EXPECT_EQ(a.unknowns, b.unknowns);
  ASSERT_EQ(a.stages.back().stage, Stage::Restarts);
  EXPECT_NE(a.stages.back().message.find("converged"), std::string::npos) << a.stages.back().message;
  const std::vector<double> r = shooting_residual(problem, a.unknowns);  // the independent re-check
  EXPECT_LT(std::sqrt(std::inner_product(r.begin(), r.end(), r.begin(), 0.0)), 1e-7);
  // At the root: the stage leaves the unknowns alone.
  options.stages = {Stage::Restarts};
  const SolveSummary<double> at_root = solve(problem, a.unknowns, options);
  EXPECT_EQ(at_root.unknowns, a.unknowns);
  EXPECT_EQ(at_root.stages[0].evaluations, 0);
  // A budget too small for one start: not converged, never a false success.
  options.restarts.max_evaluations = 1;
  const SolveSummary<double> starved = solve(problem, problem.start(), options);
  EXPECT_NE(starved.status, SolveStatus::Converged);
  // Options named.
  EXPECT_EQ(stage_from_string("restarts"), Stage::Restarts);
  EXPECT_EQ(to_string(Stage::Restarts), "restarts");
  for (int starts : {0, 1001}) {
    SolveOptions o;
    o.restarts.starts = starts;
    EXPECT_EQ(test::invalid_field(o), "solver.restarts.starts") << starts;
  }
  SolveOptions o;
  o.restarts.max_evaluations = 0;
  EXPECT_EQ(test::invalid_field(o), "solver.restarts.max_evaluations");
  o = SolveOptions{};
  o.restarts.at_root_tolerance = -1;
  EXPECT_EQ(test::invalid_field(o), "solver.restarts.at_root_tolerance");
}

// The multiple-shooting stage (2 segments, its default) on the same problems: after the local
// stages (measured 142 of 160, 2 more than they solve alone) and before the continuation stage
// (measured 155 of 160, as many as simplex, ceres, continuation: the default pipeline goes
// without it). Zero false successes either way.
TEST(Robustness, RandomProblemsWithMultipleShooting) {
  const double local = report("simplex, ceres, m-shooting",
                              run_random_problems({Stage::Simplex, Stage::Ceres, Stage::MultipleShooting}));
  const double full = report("default + m-shooting", run_random_problems({Stage::Simplex, Stage::Ceres,
                                                                          Stage::MultipleShooting, Stage::Continuation}));
  expect_at_least("simplex, ceres, m-shooting", local, 137, 142);
  expect_at_least("default + m-shooting", full, 150, 155);
}

}  // namespace
}  // namespace kirchhoff
