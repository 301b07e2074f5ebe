// The ensemble runner (threads, journal, resume, failures) and basins of convergence, in the
// library and through `kirchhoff basin` (files, bad options, kill and resume, MPI ranks).
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ensembles/basin.hpp"
#include "ensembles/output_file.hpp"
#include "ensembles/runner.hpp"
#include "support/program.hpp"
#include "io/problem_io.hpp"
#include "kirchhoff/paper_example.hpp"

namespace kirchhoff::ensembles {
namespace {

using test_program::read;
using test_program::TemporaryFolder;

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

BasinOptions paper_grid(int points, int threads) {
  BasinOptions options;
  options.axes = {BasinAxis{"M3", -2, 2, points}, BasinAxis{"P", -2, 2, points}};
  options.solve = paper_example("10.0", "-2.0", "-2.0").solver.options;
  options.runner.threads = threads;
  options.runner.progress = false;
  return options;
}

TEST(Basin, PaperExampleAtLTenFindsThePapersRootAndTheSameMapOnAnyNumberOfThreads) {
  const ProblemSpec spec = paper_example("10.0", "-2.0", "-2.0");
  const BasinMap one = map_basin(spec, paper_grid(9, 1));
  const BasinMap two = map_basin(spec, paper_grid(9, 2));
  ASSERT_EQ(one.starts.size(), 81u);
  EXPECT_EQ(one.converged, 81);  // today's pipeline converges from every start at L = 10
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

#ifdef KIRCHHOFF_EXAMPLES
// The README's basin table ("Basins of convergence and robustness"): the paper's example over
// 15 x 15 starts in [-2, 2]^2 from examples/paper_L{10,20,30}.json, 2 threads. Converged starts by
// the local stages and by the default pipeline, equilibria with --deflate 4, and whether the
// paper's root is among them (each equilibrium re-checked by the shooting baseline).
TEST(Basin, ReadmeTableOfThePapersExampleAtTenTwentyThirty) {
  struct Row {
    const char* file;
    int local, by_default, equilibria;
    double paper_M3, paper_P;  // the paper's root (README), NaN: not asserted
    bool paper_root_found;
    // How the README says the paper's root is found: from starts (its basin), by deflation, on a branch.
    bool from_starts, by_deflation, on_branch;
  };
  const Row rows[] = {{"paper_L10.json", 225, 225, 3, -0.25833, -0.37407, true, true, true, false},
                      {"paper_L20.json", 23, 225, 2, -0.26166, 0.37532, true, false, true, true},
                      {"paper_L30.json", 52, 225, 5, -0.26185, 0.37539, true, false, false, true}};
  for (const Row& row : rows) {
    const ProblemSpec spec = io::read_problem_file(std::string(KIRCHHOFF_EXAMPLES) + "/" + row.file);
    BasinOptions options = paper_grid(15, 2);
    options.solve = spec.solver.options;
    options.solve.stages = {Stage::Simplex, Stage::Ceres};
    EXPECT_EQ(map_basin(spec, options).converged, row.local) << row.file;
    options.solve.stages = SolveOptions{}.stages;  // the default pipeline
    options.deflations = 4;
    options.branches = true;
    const BasinMap map = map_basin(spec, options);
    EXPECT_EQ(map.converged, row.by_default) << row.file;
    EXPECT_EQ(static_cast<int>(map.equilibria.size()), row.equilibria) << row.file;
    double shares = 0;
    bool found = false;
    for (const Equilibrium& e : map.equilibria) {
      shares += e.share;
      EXPECT_TRUE(e.checked_by_shooting) << row.file << " #" << e.id;
      if (std::abs(e.unknowns_double[0] - row.paper_M3) < 1e-4 && std::abs(e.unknowns_double[1] - row.paper_P) < 1e-4) {
        found = true;
        EXPECT_EQ(e.starts > 0, row.from_starts) << row.file;
        EXPECT_EQ(e.deflation_finds > 0, row.by_deflation) << row.file;
        EXPECT_EQ(e.branch_finds > 0, row.on_branch) << row.file;
      }
    }
    EXPECT_NEAR(shares, 1.0, 1e-12) << row.file;
    EXPECT_EQ(found, row.paper_root_found) << row.file;
  }
}
#endif

#ifdef KIRCHHOFF_EXAMPLES
TEST(Basin, BranchesFindTheThirtyPositiveRootNoStartReaches) {
  // At L = 30 no start of the 15 x 15 grid (nor deflation) reaches the paper's P > 0 root: its
  // basin is smaller than 0.003 (README). The branch of the grid's (-0.2522, -0.3717) passes a
  // fold at L = 9.58 and crosses L = 30 again there. The reference: the 256-bit continuation of
  // the L = 20 root (README, test_continuation), whose L = 30 row is checked by shooting.
  const ProblemSpec spec = io::read_problem_file(std::string(KIRCHHOFF_EXAMPLES) + "/paper_L30.json");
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
#endif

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

}  // namespace
}  // namespace kirchhoff::ensembles

#ifdef KIRCHHOFF_PROGRAM
namespace kirchhoff::ensembles {
namespace {

int run_program(const std::string& arguments, const std::filesystem::path& folder) {
  return test_program::run_in(KIRCHHOFF_PROGRAM, arguments, folder);
}

/// starts.csv without its seconds column (the only one that may differ between runs).
std::string starts_without_seconds(const std::filesystem::path& csv) {
  std::istringstream lines(read(csv));
  std::string out, line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() > 8) cells.erase(cells.begin() + 8);
    for (const std::string& cell : cells) out += cell + ",";
    out += "\n";
  }
  return out;
}

const std::string kPaper = std::string(KIRCHHOFF_EXAMPLES) + "/paper_L10.json";

TEST(BasinProgram, WritesTheFilesOfTheContract) {
  TemporaryFolder folder("kirchhoff-basin-files");
  const auto out = folder.path() / "out";
  ASSERT_EQ(run_program("basin " + kPaper + " --vary M3=-2:2,P=-2:2 --grid 6x5 --out " + out.string(), folder.path()),
            0)
      << read(folder.path() / "stderr");
  std::istringstream csv(read(out / "starts.csv"));
  std::string header;
  std::getline(csv, header);
  for (const char* column : {"M3", "P", "status", "equilibrium", "evaluations", "residual_norm", "seconds"})
    EXPECT_NE(("," + header + ",").find(std::string(",") + column + ","), std::string::npos) << column;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 30);
  const nlohmann::json equilibria = nlohmann::json::parse(read(out / "equilibria.json"));
  ASSERT_GE(equilibria["equilibria"].size(), 1u);
  for (const auto& e : equilibria["equilibria"]) {
    EXPECT_TRUE(e["unknowns"].contains("M3") && e["unknowns"].contains("P"));
    EXPECT_GT(e["share"].get<double>(), 0);
  }
  for (const char* png : {"basin.png", "gallery.png"}) EXPECT_GT(std::filesystem::file_size(out / png), 5000u) << png;
  // The journal is gone once the map is complete; no temporary file is left behind.
  for (const auto& entry : std::filesystem::directory_iterator(out))
    EXPECT_TRUE(entry.path().extension() == ".csv" || entry.path().extension() == ".json" ||
                entry.path().extension() == ".png")
        << entry.path();
}

TEST(BasinProgram, BranchesAddTheRootsTheirBranchesCrossWithShareZero) {
  TemporaryFolder folder("kirchhoff-basin-branches");
  const auto out = folder.path() / "out";
  const std::string file = std::string(KIRCHHOFF_EXAMPLES) + "/paper_L30.json";
  ASSERT_EQ(run_program("basin " + file + " --vary M3=-2:2,P=-2:2 --grid 15x15 --branches --out " + out.string(),
                        folder.path()),
            0)
      << read(folder.path() / "stderr");
  EXPECT_NE(read(folder.path() / "stdout").find("on branches"), std::string::npos);
  int found_on_branches_only = 0;
  const nlohmann::json equilibria = nlohmann::json::parse(read(out / "equilibria.json"));
  for (const auto& e : equilibria["equilibria"]) {
    ASSERT_TRUE(e.contains("branch_finds"));
    if (e["starts"].get<int>() == 0) {
      ++found_on_branches_only;
      EXPECT_EQ(e["share"].get<double>(), 0.0);
      EXPECT_GE(e["branch_finds"].get<int>(), 1);
      EXPECT_NEAR(e["unknowns"]["P"].get<double>(), 0.375385, 1e-6);
      EXPECT_TRUE(e["checked_by_shooting"].get<bool>());
    }
  }
  EXPECT_EQ(found_on_branches_only, 1);
}

TEST(BasinProgram, BadOptionsExitTwoNamingTheOption) {
  TemporaryFolder folder("kirchhoff-basin-bad");
  const std::string out = " --out " + (folder.path() / "out").string();
  const std::pair<std::string, std::string> cases[] = {
      {"--vary M3=-2:2,Q=-2:2", "--vary"},   {"--vary M3=-2:2", "--vary"},
      {"--vary M3=-2:x,P=0:1", "--vary"},    {"--vary M3=-2:2,P=-2:2 --grid 0x4", "--grid"},
      {"--vary M3=-2:2,P=-2:2 --grid 4y4", "--grid"}, {"--vary M3=-2:2,P=-2:2 --stages newton", "--stages"},
      {"--vary M3=-2:2,P=-2:2 --threads -1", "--threads"}};
  for (const auto& [arguments, option] : cases) {
    EXPECT_EQ(run_program("basin " + kPaper + " " + arguments + out, folder.path()), 2) << arguments;
    const std::string error = read(folder.path() / "stderr");
    EXPECT_NE(error.find(option), std::string::npos) << arguments << ": " << error;
  }
  EXPECT_EQ(run_program("basin " + kPaper + " --vary M3=-2:2,P=-2:2 --out /proc/no-such-folder", folder.path()), 2);
  EXPECT_NE(read(folder.path() / "stderr").find("--out"), std::string::npos);
}

/// The size in bytes and the complete records (lines) of a journal file; 0 where it is missing.
std::pair<std::uintmax_t, std::size_t> journal_extent(const std::filesystem::path& journal) {
  std::error_code error;
  if (!std::filesystem::exists(journal, error)) return {0, 0};
  const std::string text = read(journal);
  return {text.size(), static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'))};
}

/// Runs `kirchhoff arguments` (output into `log`) and sends it `signal_number` once its journal
/// `journal` holds more than `bytes` bytes and at least `records` records (at most 15 s of
/// waiting); returns its wait status.
int signal_once_journalled(const std::string& arguments, const std::filesystem::path& journal,
                           const std::string& log, int signal_number, std::uintmax_t bytes = 2000,
                           std::size_t records = 0) {
  const std::string command = std::string("exec '") + KIRCHHOFF_PROGRAM + "' " + arguments + " >" + log + " 2>&1";
  const pid_t child = fork();
  if (child < 0) return -1;
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int wait = 0; wait < 3000; ++wait) {
    const auto [size, lines] = journal_extent(journal);
    if (size > bytes && lines >= records) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(child, signal_number);
  int status = 0;
  waitpid(child, &status, 0);
  return status;
}

TEST(BasinProgram, AKilledRunResumedGivesTheUninterruptedMap) {
  TemporaryFolder folder("kirchhoff-basin-resume");
  const std::string map = "basin " + kPaper + " --vary M3=-2:2,P=-2:2 --grid 12x12 --precision 256 --threads 2";
  const auto whole = folder.path() / "whole", cut = folder.path() / "cut";
  ASSERT_EQ(run_program(map + " --out " + whole.string(), folder.path()), 0);
  // The same map killed (SIGKILL) once a few starts are journalled, then resumed.
  const int status =
      signal_once_journalled(map + " --out " + cut.string(), cut / "starts.journal.rank0", "/dev/null", SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  EXPECT_FALSE(std::filesystem::exists(cut / "starts.csv"));
  ASSERT_EQ(run_program(map + " --resume --out " + cut.string(), folder.path()), 0) << read(folder.path() / "stderr");
  EXPECT_EQ(starts_without_seconds(cut / "starts.csv"), starts_without_seconds(whole / "starts.csv"));
  nlohmann::json a = nlohmann::json::parse(read(whole / "equilibria.json"));
  nlohmann::json b = nlohmann::json::parse(read(cut / "equilibria.json"));
  a.erase("seconds"), b.erase("seconds");
  EXPECT_EQ(a, b);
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

// SIGINT part-way: the starts already begun finish, the map is written with the rest `not-run`
// (exit 1, the journal kept), and --resume completes it to the uninterrupted map.
TEST(BasinProgram, InterruptedBySigintWritesWhatIsDoneAndResumes) {
  TemporaryFolder folder("kirchhoff-basin-sigint");
  const std::string map = "basin " + kPaper + " --vary M3=-2:2,P=-2:2 --grid 12x12 --precision 256 --threads 2";
  const auto whole = folder.path() / "whole", cut = folder.path() / "cut";
  ASSERT_EQ(run_program(map + " --out " + whole.string(), folder.path()), 0);
  const auto journal = cut / "starts.journal.rank0";
  const int status = signal_once_journalled(map + " --out " + cut.string(), journal,
                                            "'" + (folder.path() / "interrupted.out").string() + "'", SIGINT);
  const std::string said = read(folder.path() / "interrupted.out");
  ASSERT_TRUE(WIFEXITED(status)) << "not a clean exit on SIGINT: " << said;
  if (said.find("interrupted:") == std::string::npos) GTEST_SKIP() << "the map finished before SIGINT: " << said;
  EXPECT_EQ(WEXITSTATUS(status), 1) << said;
  // Every row present, whole lines, the starts not run marked so; the journal kept for --resume.
  const std::string csv = read(cut / "starts.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 145) << csv.substr(0, 300);
  EXPECT_NE(csv.find(",not-run,"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(journal));
  ASSERT_EQ(run_program(map + " --resume --out " + cut.string(), folder.path()), 0) << read(folder.path() / "stderr");
  EXPECT_EQ(starts_without_seconds(cut / "starts.csv"), starts_without_seconds(whole / "starts.csv"));
}

// SIGINT after the grid, while the branches are traced (--branches): no branch is begun after
// it, the map is written with what the grid found (exit 1, the journal kept: the program says
// so), and --resume, which has no start left to run, traces them all: the uninterrupted map.
TEST(BasinProgram, InterruptedWhileTracingBranchesResumesToTheWholeMap) {
  TemporaryFolder folder("kirchhoff-basin-sigint-branches");
  const std::string map = "basin " + std::string(KIRCHHOFF_EXAMPLES) +
                          "/paper_L30.json --vary M3=-2:2,P=-2:2 --grid 12x12 --branches --threads 2";
  const auto whole = folder.path() / "whole", cut = folder.path() / "cut";
  ASSERT_EQ(run_program(map + " --out " + whole.string(), folder.path()), 0) << read(folder.path() / "stdout");
  const auto journal = cut / "starts.journal.rank0";
  const int status = signal_once_journalled(map + " --out " + cut.string(), journal,
                                            "'" + (folder.path() / "interrupted.out").string() + "'", SIGINT, 0, 144);
  const std::string said = read(folder.path() / "interrupted.out");
  ASSERT_TRUE(WIFEXITED(status)) << "not a clean exit on SIGINT: " << said;
  if (said.find("interrupted while tracing branches") == std::string::npos)
    GTEST_SKIP() << "the branches were traced before SIGINT: " << said;
  EXPECT_EQ(WEXITSTATUS(status), 1) << said;
  EXPECT_EQ(said.find("interrupted: "), std::string::npos) << "the grid was complete: " << said;
  // Every start written, none `not-run` (the ids of their equilibria may differ: fewer are known).
  const std::string csv = read(cut / "starts.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 145);
  EXPECT_EQ(csv.find(",not-run,"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(journal));
  nlohmann::json a = nlohmann::json::parse(read(whole / "equilibria.json"));
  nlohmann::json b = nlohmann::json::parse(read(cut / "equilibria.json"));
  EXPECT_LE(b["equilibria"].size(), a["equilibria"].size());
  ASSERT_EQ(run_program(map + " --resume --out " + cut.string(), folder.path()), 0) << read(folder.path() / "stdout");
  EXPECT_FALSE(std::filesystem::exists(journal));
  EXPECT_EQ(starts_without_seconds(cut / "starts.csv"), starts_without_seconds(whole / "starts.csv"));
  b = nlohmann::json::parse(read(cut / "equilibria.json"));
  a.erase("seconds"), b.erase("seconds");
  EXPECT_EQ(a, b);
}

#ifdef KIRCHHOFF_MPIEXEC
TEST(BasinProgram, TwoMpiRanksGiveTheMapOfOne) {
  TemporaryFolder folder("kirchhoff-basin-mpi");
  const std::string map = "basin " + kPaper + " --vary M3=-2:2,P=-2:2 --grid 8x8 --threads 1";
  const auto one = folder.path() / "one", two = folder.path() / "two";
  ASSERT_EQ(run_program(map + " --out " + one.string(), folder.path()), 0);
  // CI runs as root, where OpenMPI refuses to start without these.
  const std::string mpirun = std::string("env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '") +
                             KIRCHHOFF_MPIEXEC + "' --oversubscribe -np 2 '" + KIRCHHOFF_PROGRAM + "' " + map +
                             " --out " + two.string() + " >'" + (folder.path() / "mpi.out").string() + "' 2>&1";
  ASSERT_EQ(std::system(mpirun.c_str()), 0) << read(folder.path() / "mpi.out");
  EXPECT_EQ(starts_without_seconds(two / "starts.csv"), starts_without_seconds(one / "starts.csv"));
}
#endif

}  // namespace
}  // namespace kirchhoff::ensembles
#endif
