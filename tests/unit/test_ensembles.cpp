// The ensemble runner (threads, journal, resume, failures), basins of convergence on small grids,
// and output files written atomically (a full disk, an unusable folder).
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ensembles/basin.hpp"
#include "ensembles/output_file.hpp"
#include "ensembles/runner.hpp"
#include "support/basin_grids.hpp"
#include "support/program.hpp"
#include "formats/problem_io.hpp"
#include "kirchhoff/paper_example.hpp"

namespace kirchhoff::ensembles {
namespace {

using test_program::read;
using test_program::TemporaryFolder;
using test::paper_grid;

TEST(Runner, RecordsEveryTaskInIndexOrderAndFailuresWithoutStoppingTheOthers) {
  RunnerOptions options;
  options.threads = 2;
  options.progress = false;
  const auto records = run(
      50,
      [](std::size_t i) -> std::string {
        if (i % 7 == 3) throw std::runtime_error("task " + std::to_string(i) + " refused\nwith a newline");
        return "value " + std::to_string(i * i) + "\twith a tab";
      },
      options);
  ASSERT_EQ(records.size(), 50u);
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i].index, i);
    if (i % 7 == 3) {
      EXPECT_EQ(records[i].state, TaskState::Failed);
      EXPECT_EQ(records[i].text, "task " + std::to_string(i) + " refused\nwith a newline");
    } else {
      EXPECT_EQ(records[i].state, TaskState::Done);
      EXPECT_EQ(records[i].text, "value " + std::to_string(i * i) + "\twith a tab");
    }
  }
}

TEST(Runner, ResumeRunsOnlyWhatTheJournalDoesNotHoldAndSkipsACutLine) {
  TemporaryFolder folder("kirchhoff-runner");
  RunnerOptions options;
  options.threads = 2;
  options.progress = false;
  options.journal = (folder.path() / "tasks.journal").string();
  const auto text = [](std::size_t i) { return "record of " + std::to_string(i) + " \\ backslash"; };
  const auto first = run(20, text, options);
  // A run killed in the middle: the journal holds tasks 0..9, the last line cut short.
  const std::string journal = read(options.journal + ".rank0");
  std::istringstream lines(journal);
  std::string kept, line;
  std::set<std::size_t> journalled;
  while (std::getline(lines, line) && journalled.size() < 10) {
    kept += line + "\n";
    journalled.insert(std::stoul(line.substr(0, line.find('\t'))));
  }
  kept += "17\tdone\t0.1\trecord of 17 cut sh";  // no newline: a write the kill interrupted
  std::ofstream(options.journal + ".rank0", std::ios::trunc) << kept;

  options.resume = true;
  std::atomic<int> calls{0};
  const auto resumed = run(
      20,
      [&](std::size_t i) {
        ++calls;
        return text(i);
      },
      options);
  EXPECT_EQ(calls.load(), 10);
  ASSERT_EQ(resumed.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(resumed[i].state, TaskState::Done) << i;
    EXPECT_EQ(resumed[i].text, first[i].text) << i;
    EXPECT_EQ(resumed[i].resumed, journalled.count(i) == 1) << i;
  }
  // The cut line was dropped before appending: the journal now reads back whole.
  options.resume = true;
  calls = 0;
  run(
      20,
      [&](std::size_t i) {
        ++calls;
        return text(i);
      },
      options);
  EXPECT_EQ(calls.load(), 0);
}

TEST(Basin, PaperExampleAtLTenFindsThePapersRootAndTheSameMapOnAnyNumberOfThreads) {
  const ProblemSpec spec = paper_example("10.0", "-2.0", "-2.0");
  const BasinMap one = map_basin(spec, paper_grid(9, 1));
  const BasinMap two = map_basin(spec, paper_grid(9, 2));
  ASSERT_EQ(one.starts.size(), 81u);
  EXPECT_EQ(one.converged, 81);  // the default pipeline converges from every start at L = 10
  ASSERT_EQ(one.equilibria.size(), two.equilibria.size());
  for (std::size_t i = 0; i < one.starts.size(); ++i) {
    EXPECT_EQ(one.starts[i].unknowns, two.starts[i].unknowns) << i;
    EXPECT_EQ(one.starts[i].evaluations, two.starts[i].evaluations) << i;
    EXPECT_EQ(one.starts[i].equilibrium, two.starts[i].equilibrium) << i;
  }
  // The paper's root (Table 1): (M3, P) = (-0.25833, -0.37407), confirmed by shooting.
  bool found = false;
  double shares = 0;
  for (const Equilibrium& e : one.equilibria) {
    shares += e.share;
    EXPECT_TRUE(e.checked_by_shooting) << e.id << " " << e.shooting_residual_norm;
    EXPECT_GT(e.energy, 0);
    if (std::abs(e.unknowns_double[0] + 0.25833) < 5e-6 && std::abs(e.unknowns_double[1] + 0.37407) < 5e-6)
      found = true;
  }
  EXPECT_TRUE(found);
  EXPECT_NEAR(shares, 1.0, 1e-12);
  // Ids in lexicographic order of the unknowns.
  for (std::size_t k = 1; k < one.equilibria.size(); ++k)
    EXPECT_LT(one.equilibria[k - 1].unknowns_double, one.equilibria[k].unknowns_double);
}

TEST(Basin, EnergyAndCurvatureOfAPureMomentArc) {
  // An independent check of the quadrature: with no force and a moment 0.3 e_y, a rod clamped
  // with d3 = e_z bends into a circular arc of curvature 0.3 with no twist: energy 0.3^2 L / 2.
  ProblemSpec spec;
  spec.rod.length = Decimal(10.0);
  spec.rod.twist_ratio = Decimal(0.8);
  spec.left = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  spec.right = ClampedEnd<Decimal>{spec.left.position, spec.left.d1, spec.left.d2};
  const std::vector<std::string> arc{"0", "0", "0", "0", "0.3", "0"};  // force, moment at s = 0
  const std::vector<double> arc_double{0, 0, 0, 0, 0.3, 0};
  const RodSample<double> end = BoundaryProblem<double>(spec).ends(arc_double).second;
  spec.right = ClampedEnd<Decimal>{{end.position[0], end.position[1], end.position[2]},
                                   {end.d1[0], end.d1[1], end.d1[2]},
                                   {end.d2[0], end.d2[1], end.d2[2]}};
  BasinOptions options = paper_grid(1, 1);
  options.axes = {BasinAxis{"force_x", 0, 0, 1}, BasinAxis{"moment_y", 0.3, 0.3, 1}};
  const Equilibrium e = describe_equilibrium(spec, options, arc);
  EXPECT_LT(e.residual_norm, 1e-12);
  EXPECT_TRUE(e.checked_by_shooting) << e.shooting_residual_norm;
  EXPECT_NEAR(e.energy, 0.5 * 0.09 * 10, 1e-10);
  EXPECT_NEAR(e.max_curvature, 0.3, 1e-12);
  EXPECT_NEAR(e.F, 0, 1e-12);
}

TEST(Basin, RefusesUnknownAxesAndEmptyGrids) {
  const ProblemSpec spec = paper_example("10.0", "-2.0", "-2.0");
  BasinOptions options = paper_grid(3, 1);
  options.axes[1].unknown = "Q";
  EXPECT_THROW(validate_basin(spec, options), InvalidInput);
  options.axes[1].unknown = "M3";
  EXPECT_THROW(validate_basin(spec, options), InvalidInput);
  options = paper_grid(3, 1);
  options.axes[0].points = 0;
  EXPECT_THROW(validate_basin(spec, options), InvalidInput);
  options = paper_grid(3, 1);
  options.axes[0].to = std::nan("");
  EXPECT_THROW(validate_basin(spec, options), InvalidInput);
}

// A full disk while a result is written, simulated by RLIMIT_FSIZE (writes past 4 kB fail with
// EFBIG, SIGXFSZ ignored): the write is reported naming the file, the complete file it would
// have replaced is left as it was, and no temporary file is left behind.
TEST(OutputFile, AFullDiskLeavesNoTruncatedFile) {
  TemporaryFolder folder("kirchhoff-full-disk");
  const std::string path = (folder.path() / "starts.csv").string();
  ensembles::write_file_atomically(path, "index,M3\n0,1\n");
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit small = saved;
  small.rlim_cur = 4096;
  const auto previous = signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  try {
    ensembles::write_file_atomically(path, std::string(100000, '1'));
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  signal(SIGXFSZ, previous);
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("disk full"), std::string::npos) << error;
  EXPECT_EQ(read(path), "index,M3\n0,1\n");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder.path())) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "starts.csv");
  }
  EXPECT_EQ(files, 1);
}

// An output folder that cannot be made (under a regular file; /proc even for root) or written is
// refused before any work, naming the option.
TEST(OutputFile, AnUnusableFolderIsRefusedNamingTheOption) {
  TemporaryFolder folder("kirchhoff-bad-folder");
  ensembles::write_file_atomically((folder.path() / "file").string(), "x");
  for (const std::string& bad : {(folder.path() / "file" / "out").string(), std::string("/proc/kirchhoff-out")}) {
    try {
      ensembles::prepare_output_folder(bad, "--out");
      ADD_FAILURE() << bad << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), "--out") << e.what();
    }
  }
}

}  // namespace
}  // namespace kirchhoff::ensembles
