// Measurements of the multiple-shooting stage that print and assert nothing (the asserted ones are
// in unit/test_multiple_shooting.cpp and study/test_basin_grids.cpp):
//   off-the-roots  starts off the paper's roots at L = 10, 20, 30 by (+off, -off), k = 1 to 16
//                  segments: where multiple shooting and ceres alone stop (L = 20, off 0.05: both
//                  near (0.02, 0.167), |r| = 0.09);
//   long-rods      L = 40 and 60, starts 1e-6 to 1e-2 off the P > 0 branch (its L = 60 root from
//                  accuracy/test_separatrix.cpp): multiple shooting + polish against ceres + polish;
//   segments       the 15 x 15 basin grid of examples/paper_L{10,20,30}.json with 2, 4 and 8
//                  segments, 2 threads (minutes: k = 8 takes about 2 min at L = 20 and at 30).
// Usage: build/tests/multiple_shooting_probe [off-the-roots|long-rods|segments]... (none: all).
// Build: cmake --build build --target multiple_shooting_probe (not built by default).
#include <cstdio>
#include <string>
#include <vector>

#include "ensembles/basin.hpp"
#include "formats/problem_io.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"
#include "support/basin_grids.hpp"
#include "support/problems.hpp"

namespace kirchhoff {
namespace {

using test::kPaperRoots;
using test::PaperRoot;
using test::with_stages;

void off_the_roots() {
  for (const PaperRoot& root : kPaperRoots)
    for (double off : {0.0, 0.05, 0.2, 1.0})
      for (int k : {1, 2, 4, 8, 16}) {
        const BoundaryProblem<double> problem(
            paper_example(root.length, std::to_string(root.M3 + off), std::to_string(root.P - off)));
        const SolveSummary<double> s =
            solve(problem, problem.start(), with_stages({Stage::MultipleShooting}, k));
        const SolveSummary<double> c = solve(problem, problem.start(), with_stages({Stage::Ceres}));
        std::printf("L %s off %.2f k %2d: multiple shooting %s (%.6f, %.6f) |r| %.2e, %d evaluations, rk8pd %.2e | "
                    "ceres %s (%.6f, %.6f) |r| %.2e\n",
                    root.length, off, k, to_string(s.status).c_str(), s.unknowns[0], s.unknowns[1], s.residual_norm,
                    s.stages[0].evaluations, test::norm(shooting_residual(problem, s.unknowns)),
                    to_string(c.status).c_str(), c.unknowns[0], c.unknowns[1], c.residual_norm);
      }
}

void long_rods() {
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
        const SolveSummary<double> s = solve(problem, problem.start(), o);
        o.stages = {Stage::Ceres, Stage::Polish};
        const SolveSummary<double> c = solve(problem, problem.start(), o);
        std::printf("L %s off %.0e k %2d: multiple shooting + polish %s (%.9f, %.9f) |r| %.2e, %d evaluations | "
                    "ceres + polish %s (%.9f, %.9f) |r| %.2e\n",
                    length, off, k, to_string(s.status).c_str(), s.unknowns[0], s.unknowns[1], s.residual_norm,
                    s.stages[0].evaluations, to_string(c.status).c_str(), c.unknowns[0], c.unknowns[1],
                    c.residual_norm);
      }
}

void segments_on_the_basin_grid() {
  for (const char* file : {"paper_L10.json", "paper_L20.json", "paper_L30.json"}) {
    const ProblemSpec spec = io::read_problem_file(std::string(KIRCHHOFF_EXAMPLES) + "/" + file);
    ensembles::BasinOptions options = test::paper_grid(15, 2);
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

}  // namespace
}  // namespace kirchhoff

int main(int argc, char** argv) {
  std::vector<std::string> probes(argv + 1, argv + argc);
  if (probes.empty()) probes = {"off-the-roots", "long-rods", "segments"};
  for (const std::string& probe : probes) {
    if (probe == "off-the-roots") {
      kirchhoff::off_the_roots();
    } else if (probe == "long-rods") {
      kirchhoff::long_rods();
    } else if (probe == "segments") {
      kirchhoff::segments_on_the_basin_grid();
    } else {
      std::fprintf(stderr, "unknown probe '%s': off-the-roots, long-rods or segments\n", probe.c_str());
      return 2;
    }
    std::fflush(stdout);
  }
  return 0;
}
