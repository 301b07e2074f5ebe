// Random boundary problems of every kind, each made from a known rod (fixed seed), solved from
// the kind's default start by the default pipeline; every converged answer re-checked by the
// shooting baseline (rk8pd). The figures are the README's "Robustness" table.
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

/// Problems per kind: 40 (the README's tables), or the first KIRCHHOFF_ROBUSTNESS_SAMPLE (1 to 40)
/// of them. scripts/check-reliability.sh runs a sample under the sanitizers, where the whole
/// study takes more than 12 min a test; a sample checks every answer by shooting (no false
/// success) but not the README's shares.
int rods_per_kind() {
  const char* sample = std::getenv("KIRCHHOFF_ROBUSTNESS_SAMPLE");
  const int n = sample == nullptr ? 40 : std::atoi(sample);
  return n >= 1 && n <= 40 ? n : 40;
}
bool whole_study() { return rods_per_kind() == 40; }

/// The seed of the README's table; kHoldoutSeed draws problems no stage was tried on before it was built.
constexpr std::uint64_t kTableSeed = 20261216, kHoldoutSeed = 20261217;
/// Solved of the holdout's 160 by the default pipeline (README, "Basins and robustness"; 156 without restarts).
constexpr double kHoldoutDefaultSolved = 160;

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
      const SolveSummary<double> s = solve<double>(problem, problem, problem.start(), options);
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

/// Prints the tally (the README's table) and returns the solved share over all kinds.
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

TEST(Robustness, RandomProblemsOfEveryKindFromTheDefaultStart) {
  const double local = report("simplex, ceres", run_random_problems({Stage::Simplex, Stage::Ceres}));
  const double homotopy = report("simplex, ceres, continuation",
                                 run_random_problems({Stage::Simplex, Stage::Ceres, Stage::Continuation}));
  const double best = report("default (+ restarts)", run_random_problems(SolveOptions{}.stages));
  // The README's figures: 140 of 160 (87.5 %) by the local stages, 155 of 160 (96.9 %) with the
  // continuation stage, 160 of 160 by the default pipeline (restarts last); a later stage never
  // solves fewer.
  if (whole_study()) {
    EXPECT_GE(local, 140.0 / 160 - 1e-12);
    EXPECT_GE(homotopy, 155.0 / 160 - 1e-12);
    EXPECT_GE(best, 160.0 / 160 - 1e-12);
  }
  EXPECT_GE(homotopy, local);
  EXPECT_GE(best, homotopy);
}

// The same generator with another seed: 160 problems drawn after the restarts stage was built
// (its starts and scales were chosen on the table's seed), so that its share is not fitted.
TEST(Robustness, RandomProblemsOfAnotherSeedFromTheDefaultStart) {
  const double homotopy = report("holdout: simplex, ceres, continuation",
                                 run_random_problems({Stage::Simplex, Stage::Ceres, Stage::Continuation}, kHoldoutSeed));
  const double best = report("holdout: default (+ restarts)", run_random_problems(SolveOptions{}.stages, kHoldoutSeed));
  if (whole_study()) {
    EXPECT_GE(best, kHoldoutDefaultSolved / 160 - 1e-12);
    EXPECT_GE(homotopy, 156.0 / 160 - 1e-12);  // the README's holdout row
  }
  EXPECT_GE(best, homotopy);
}

// The README's 4000 problems: seeds 1 to 25 of the same generator, by the default pipeline and by
// it without restarts. 3 min of CPU, so run by hand:
//   build/tests/test_robustness --gtest_also_run_disabled_tests --gtest_filter='*FourThousand*'
TEST(Robustness, DISABLED_FourThousandProblemsOfTwentyFiveSeeds) {
  const auto solved_over_seeds = [](const std::vector<Stage>& stages, const char* name) {
    int solved = 0;
    std::map<ProblemKind, int> unsolved;
    for (std::uint64_t seed = 1; seed <= 25; ++seed)
      for (const auto& [kind, t] : run_random_problems(stages, seed)) {
        solved += t.solved;
        unsolved[kind] += t.posed - t.solved;
        EXPECT_EQ(t.false_successes, 0) << "seed " << seed << " " << to_string(kind);
      }
    for (const auto& [kind, n] : unsolved) std::printf("%s: %s unsolved %d\n", name, to_string(kind).c_str(), n);
    return solved;
  };
  const int with_restarts = solved_over_seeds(SolveOptions{}.stages, "default");
  const int without = solved_over_seeds({Stage::Simplex, Stage::Ceres, Stage::Continuation}, "without restarts");
  std::printf("4000 problems: default %d, without restarts %d\n", with_restarts, without);
  // 3997 and 3851 before the ceres stage's one evaluation per point (2026-12-18); 3847 without
  // restarts before its stop at the rounding floor (2026-12-23); 3856 before the P = 0 Jacobian fix.
  EXPECT_EQ(with_restarts, 3999);
  EXPECT_EQ(without, 3848);
}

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
    if (solve<double>(problem, problem, problem.start(), options).status != SolveStatus::Converged) break;
  }
  const BoundaryProblem<double> problem(*spec);
  options.stages = SolveOptions{}.stages;
  const SolveSummary<double> a = solve<double>(problem, problem, problem.start(), options);
  const SolveSummary<double> b = solve<double>(problem, problem, problem.start(), options);
  ASSERT_EQ(a.status, SolveStatus::Converged) << a.BriefReport();
  EXPECT_EQ(a.unknowns, b.unknowns);
  ASSERT_EQ(a.stages.back().stage, Stage::Restarts);
  EXPECT_NE(a.stages.back().message.find("converged"), std::string::npos) << a.stages.back().message;
  const std::vector<double> r = shooting_residual(problem, a.unknowns);  // the independent re-check
  EXPECT_LT(std::sqrt(std::inner_product(r.begin(), r.end(), r.begin(), 0.0)), 1e-7);
  // At the root: the stage leaves the unknowns alone.
  options.stages = {Stage::Restarts};
  const SolveSummary<double> at_root = solve<double>(problem, problem, a.unknowns, options);
  EXPECT_EQ(at_root.unknowns, a.unknowns);
  EXPECT_EQ(at_root.stages[0].evaluations, 0);
  // A budget too small for one start: not converged, never a false success.
  options.restarts.max_evaluations = 1;
  const SolveSummary<double> starved = solve<double>(problem, problem, problem.start(), options);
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
// stages it solves 2 more than they do (142 of 160); before the continuation stage of the default
// pipeline it adds none (155 of 160, as simplex, ceres, continuation alone), so the default stays without it
// (README, "Multiple shooting"). Zero false successes either way.
TEST(Robustness, RandomProblemsWithMultipleShooting) {
  const double local = report("simplex, ceres, m-shooting",
                              run_random_problems({Stage::Simplex, Stage::Ceres, Stage::MultipleShooting}));
  const double full = report("default + m-shooting", run_random_problems({Stage::Simplex, Stage::Ceres,
                                                                          Stage::MultipleShooting, Stage::Continuation}));
  if (whole_study()) {
    EXPECT_GE(local, 142.0 / 160 - 1e-12);
    EXPECT_GE(full, 155.0 / 160 - 1e-12);
  }
}

}  // namespace
}  // namespace kirchhoff
