// Every input the fuzzers found a defect with (tests/fuzz/regressions/<target>/), and the
// examples as reader inputs, replayed through the fuzz targets' bodies (tests/fuzz/fuzz_targets.hpp):
// each must now be refused cleanly or pass the target's checks.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz/fuzz_targets.hpp"

namespace {

namespace fs = std::filesystem;
using Target = std::function<void(const std::uint8_t*, std::size_t)>;

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Replays every file under `dir` (recursively, README files aside); returns how many.
int replay(const Target& target, const fs::path& dir, const std::string& extension = "") {
  int count = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename().string().rfind("README", 0) == 0) continue;
    if (!extension.empty() && entry.path().extension() != extension) continue;
    const std::vector<std::uint8_t> bytes = read_bytes(entry.path());
    SCOPED_TRACE(entry.path().string());
    try {
      target(bytes.data(), bytes.size());
    } catch (const kirchhoff::fuzz::FuzzDefect& defect) {
      ADD_FAILURE() << entry.path() << ": " << defect.what();
    }
    ++count;
  }
  return count;
}

const fs::path kRegressions = fs::path(KIRCHHOFF_SOURCE_DIR) / "tests" / "fuzz" / "regressions";

TEST(FuzzRegressions, Reader) {
  replay(kirchhoff::fuzz::reader, kRegressions / "reader");
  // The seed corpus: every example file, each accepted by one reader and refused by the others.
  EXPECT_GE(replay(kirchhoff::fuzz::reader, fs::path(KIRCHHOFF_SOURCE_DIR) / "examples", ".json"), 5);
}

TEST(FuzzRegressions, ClosedForm) { EXPECT_GE(replay(kirchhoff::fuzz::closed_form, kRegressions / "closed_form"), 1); }

TEST(FuzzRegressions, Solve) { EXPECT_GE(replay(kirchhoff::fuzz::solve, kRegressions / "solve"), 1); }

}  // namespace
