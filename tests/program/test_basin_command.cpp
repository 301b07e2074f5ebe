// `kirchhoff basin` run as users run it: the files of the contract (docs/cli.md), bad options
// named, a run killed or interrupted (SIGINT) part-way and resumed to the uninterrupted map, and
// two MPI ranks giving the map of one.
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/program.hpp"

namespace kirchhoff {
namespace {

using test_program::read;
using test_program::retry_until;
using test_program::run_and_signal;
using test_program::run_program;
using test_program::SignalledRun;
using test_program::TemporaryFolder;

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

/// Runs `kirchhoff arguments` in `folder` and sends it `signal_number` once its journal `journal`
/// holds more than `bytes` bytes and at least `records` records (at most 15 s of waiting).
SignalledRun signal_once_journalled(const std::string& arguments, const std::filesystem::path& folder,
                                    const std::filesystem::path& journal, int signal_number,
                                    std::uintmax_t bytes = 2000, std::size_t records = 0) {
  const auto ready = [&] {
    const auto [size, lines] = journal_extent(journal);
    return size > bytes && lines >= records;
  };
  return run_and_signal(KIRCHHOFF_PROGRAM, arguments, folder, signal_number, ready, std::chrono::seconds(15));
}

/// Signalled runs until one is cut in the state under test (retry_until): the output folder
/// `out` is emptied before each.
constexpr int kSignalAttempts = 5;
std::optional<SignalledRun> signal_until(const std::function<bool(const SignalledRun&)>& reached,
                                         const std::string& arguments, const std::filesystem::path& folder,
                                         const std::filesystem::path& out, int signal_number,
                                         std::uintmax_t bytes = 2000, std::size_t records = 0) {
  return retry_until(
      kSignalAttempts,
      [&](int) {
        std::filesystem::remove_all(out);
        return signal_once_journalled(arguments, folder, out / "starts.journal.rank0", signal_number, bytes, records);
      },
      reached);
}

TEST(BasinProgram, AKilledRunResumedGivesTheUninterruptedMap) {
  TemporaryFolder folder("kirchhoff-basin-resume");
  const std::string map = "basin " + kPaper + " --vary M3=-2:2,P=-2:2 --grid 12x12 --precision 256 --threads 2";
  const auto whole = folder.path() / "whole", cut = folder.path() / "cut";
  ASSERT_EQ(run_program(map + " --out " + whole.string(), folder.path()), 0);
  // The same map killed (SIGKILL) once a few starts are journalled, then resumed.
  const auto killed = signal_until([](const SignalledRun& run) { return WIFSIGNALED(run.status); },
                                   map + " --out " + cut.string(), folder.path(), cut, SIGKILL);
  ASSERT_TRUE(killed) << "in " << kSignalAttempts << " runs the map ended before it could be killed";
  EXPECT_FALSE(std::filesystem::exists(cut / "starts.csv"));
  ASSERT_EQ(run_program(map + " --resume --out " + cut.string(), folder.path()), 0) << read(folder.path() / "stderr");
  EXPECT_EQ(starts_without_seconds(cut / "starts.csv"), starts_without_seconds(whole / "starts.csv"));
  nlohmann::json a = nlohmann::json::parse(read(whole / "equilibria.json"));
  nlohmann::json b = nlohmann::json::parse(read(cut / "equilibria.json"));
  a.erase("seconds"), b.erase("seconds");
  EXPECT_EQ(a, b);
}

// SIGINT part-way: the starts already begun finish, the map is written with the rest `not-run`
// (exit 1, the journal kept), and --resume completes it to the uninterrupted map.
TEST(BasinProgram, InterruptedBySigintWritesWhatIsDoneAndResumes) {
  TemporaryFolder folder("kirchhoff-basin-sigint");
  const std::string map = "basin " + kPaper + " --vary M3=-2:2,P=-2:2 --grid 12x12 --precision 256 --threads 2";
  const auto whole = folder.path() / "whole", cut = folder.path() / "cut";
  ASSERT_EQ(run_program(map + " --out " + whole.string(), folder.path()), 0);
  const auto journal = cut / "starts.journal.rank0";
  const auto interrupted = signal_until(
      [](const SignalledRun& run) { return run.said.find("interrupted:") != std::string::npos; },
      map + " --out " + cut.string(), folder.path(), cut, SIGINT);
  ASSERT_TRUE(interrupted) << "in " << kSignalAttempts << " runs the map always finished before SIGINT";
  const std::string& said = interrupted->said;
  const int status = interrupted->status;
  ASSERT_TRUE(WIFEXITED(status)) << "not a clean exit on SIGINT: " << said;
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
  // Signalled once the journal holds every start: the grid is done, the branches are traced.
  const auto interrupted = signal_until(
      [](const SignalledRun& run) {
        return run.said.find("interrupted while tracing branches") != std::string::npos;
      },
      map + " --out " + cut.string(), folder.path(), cut, SIGINT, 0, 144);
  ASSERT_TRUE(interrupted) << "in " << kSignalAttempts << " runs the branches were always traced before SIGINT";
  const std::string& said = interrupted->said;
  const int status = interrupted->status;
  ASSERT_TRUE(WIFEXITED(status)) << "not a clean exit on SIGINT: " << said;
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
}  // namespace kirchhoff
