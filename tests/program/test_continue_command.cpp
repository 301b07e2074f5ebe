// `kirchhoff continue` run as users run it: the branch file with rows at exactly the requested
// values and the exit status by whether the end was reached, the branch so far on SIGINT, and bad
// options named.
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "support/program.hpp"

namespace kirchhoff {
namespace {

using test_program::read;
using test_program::run_program;

/// The tests' folder, as `folder.path`.
struct Folder {
  test_program::TemporaryFolder temporary{"kirchhoff-continue"};
  const std::filesystem::path& path = temporary.path();
};

const std::string kPaper20 = std::string(KIRCHHOFF_EXAMPLES) + "/paper_L20.json";

TEST(ContinueProgram, WritesTheBranchWithExactRowsAndExitsByWhetherItReachedTheEnd) {
  Folder folder;
  ASSERT_EQ(run_program("continue " + kPaper20 + " --param force_z --to -1 --at -1.5 --out out", folder.path), 0)
      << read(folder.path / "stderr");
  const std::string csv = read(folder.path / "out/branch.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "step,point,param,status,residual_norm,M3,P,shooting_residual_norm,parameter_slope,evaluations,seconds");
  EXPECT_NE(csv.find(",at,-1.5,converged,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",end,-1,converged,"), std::string::npos) << csv;
  EXPECT_GT(std::filesystem::file_size(folder.path / "out/branch.png"), 1000u);
  // Down in L the start's branch folds back at L = 9.58 before reaching 1: exit 1, the rows kept.
  EXPECT_EQ(run_program("continue " + kPaper20 + " --param length --to 1 --out short", folder.path), 1);
  EXPECT_NE(read(folder.path / "short/branch.csv").find(",fold,"), std::string::npos);
}

// SIGINT part-way: the branch traced so far is written (atomically, whole rows), exit 1. The
// signal must come after the first point is solved (before, SIGINT ends the program as usual,
// there is no branch yet); nothing shows that moment from outside, so the signal comes after a
// delay, doubled from 2 s on each run that it beat (at most 4 runs: 2 to 16 s; the branch, 2000
// steps or more at 256 bits, is far from its end then).
TEST(ContinueProgram, InterruptedBySigintWritesTheBranchSoFar) {
  Folder folder;
  const std::string arguments = "continue " + std::string(KIRCHHOFF_EXAMPLES) +
                                "/paper_L20_positive.json --param length --to 100 --precision 256 --max-step 0.0005 --out out";
  const auto interrupted = test_program::retry_until(
      4,
      [&](int attempt) {
        std::filesystem::remove_all(folder.path / "out");
        return test_program::run_and_signal(KIRCHHOFF_PROGRAM, arguments, folder.path, SIGINT, [] { return false; },
                                            std::chrono::seconds(1 << attempt));
      },
      [](const test_program::SignalledRun& run) {
        return run.said.find("interrupted (SIGINT)") != std::string::npos;
      });
  ASSERT_TRUE(interrupted) << "in 4 runs SIGINT never came while the branch was traced";
  ASSERT_TRUE(WIFEXITED(interrupted->status)) << interrupted->said;
  EXPECT_EQ(WEXITSTATUS(interrupted->status), 1) << interrupted->said;
  const std::string csv = read(folder.path / "out/branch.csv");
  EXPECT_NE(csv.find("\n0,start,20,converged,"), std::string::npos) << csv.substr(0, 400);
  EXPECT_EQ(csv.find(",end,"), std::string::npos);
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
}

TEST(ContinueProgram, BadOptionsAreNamed) {
  Folder folder;
  const std::pair<const char*, const char*> cases[] = {
      {"--param tension --to 3", "--param"},       {"--param length --to x", "--to"},
      {"--param length --to 0", "--to"},           {"--param length --to 30 --at 25,y", "--at"},
      {"--param length --to 20", "--to"},          {"--param length --to 30 --precision 7", "--precision"},
      {"--param length --to 30 --max-step 2", "--max-step"}, {"--param length --to 30 --stages newton", "--stages"},
  };
  for (const auto& [arguments, option] : cases) {
    EXPECT_EQ(run_program("continue " + kPaper20 + " " + arguments + " --out bad", folder.path), 2) << arguments;
    const std::string error = read(folder.path / "stderr");
    EXPECT_NE(error.find(option), std::string::npos) << arguments << ": " << error;
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
  }
}

}  // namespace
}  // namespace kirchhoff
