// `kirchhoff eval`, `solve` and `precision` run as users run them on problem files: exit status 2
// with one line naming the field or option on bad input, the JSON document printed, solve
// --digits, the frame adjustment, the precision study's files, and the extremes of valid input
// (unsolvable problems exit 1 not converged, extreme forces, too many periods refused).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/problem_files.hpp"

namespace kirchhoff {
namespace {

using nlohmann::json;
using test::hair_problem;
using test::kClosedForm;
using test::kHalfCircleFrameOff1e13;
using test::kPaperProblem;
using test::kTooFarPosition;
using test::paper_with;
using test::with;

/// The program run on files; exit status, standard output and the lines of standard error.
struct ProgramRun {
  int status = -1;
  std::string out;
  std::vector<std::string> error_lines;
};

/// The program run on one problem file with --json: exit status, the document, standard error.
struct JsonRun {
  int status = -1;
  json result;
  std::string error;
};

class Program : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::temp_directory_path() /
                 ("kirchhoff-test-program-" + std::to_string(::getpid()));
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  std::string write(const std::string& name, const std::string& text) const {
    const auto path = directory_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  ProgramRun run(const std::string& arguments) const {
    const auto out = directory_ / "stdout", err = directory_ / "stderr";
    const std::string command = std::string("'") + KIRCHHOFF_PROGRAM + "' " + arguments + " >'" + out.string() +
                                "' 2>'" + err.string() + "'";
    const int raw = std::system(command.c_str());
    ProgramRun result;
    result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream out_file(out);
    result.out.assign(std::istreambuf_iterator<char>(out_file), {});
    std::ifstream err_file(err);
    for (std::string line; std::getline(err_file, line);)
      if (!line.empty()) result.error_lines.push_back(line);
    return result;
  }

  /// `kirchhoff command FILE --json options` with `text` as FILE: the exit status, the JSON it
  /// printed (discarded when it is none) and its standard error.
  JsonRun run_file(const std::string& command, const std::string& text, const std::string& options = "") const {
    const ProgramRun r = run(command + " " + write("problem.json", text) + " --json " + options);
    JsonRun out;
    out.status = r.status;
    out.result = json::parse(r.out, nullptr, false);
    for (const std::string& line : r.error_lines) out.error += line + "\n";
    return out;
  }

  /// Exit status 2 and one line on standard error that contains `field`.
  void expect_bad_input(const std::string& arguments, const std::string& field) const {
    const ProgramRun result = run(arguments);
    EXPECT_EQ(result.status, 2) << arguments;
    ASSERT_EQ(result.error_lines.size(), 1u) << arguments;
    EXPECT_NE(result.error_lines[0].find(field), std::string::npos) << result.error_lines[0];
  }

  std::filesystem::path directory_;
};

TEST_F(Program, BadInputExitsTwoWithOneLineNamingTheField) {
  expect_bad_input("eval " + write("garbage.json", "{ not json"), "file");
  expect_bad_input("eval " + write("binary.json", std::string("\x00\xff\n{", 4)), "file");
  expect_bad_input("eval " + directory_.string() + "/missing.json", "file");
  expect_bad_input("eval " + directory_.string(), "file");
  expect_bad_input("eval " + write("length.json", with(kClosedForm, "/rod/length", -1).dump()), "rod.length");
  expect_bad_input("eval " + write("F.json", with(kClosedForm, "/integrals/F", "nan").dump()), "integrals.F");
  expect_bad_input("eval " + write("kind.json", with(kClosedForm, "/kind", "a\nb").dump()), "kind");
  expect_bad_input("eval " + write("ok.json", kClosedForm.dump()) + " --precision 10", "--precision");
  expect_bad_input("eval " + write("ok.json", kClosedForm.dump()) + " --precision abc", "--precision");
  expect_bad_input("eval " + write("ok.json", kClosedForm.dump()) + " --frobnicate", "--frobnicate");
  expect_bad_input("eval", "FILE");
  expect_bad_input("", "subcommand");
  expect_bad_input("solve " + write("d1.json", with(kPaperProblem, "/left/d1", {0, 0, 2}).dump()), "left.d1");
}

/// solve --digits raises the precision until the unknowns and the ends hold the digits asked for;
/// the result says at which precision and carries estimated_digits for every unknown.
TEST_F(Program, SolveDigitsRaisesThePrecision) {
  const ProgramRun r = run("solve " + write("paper.json", kPaperProblem.dump()) + " --digits 40 --json");
  EXPECT_EQ(r.status, 0);
  const json document = json::parse(r.out);
  EXPECT_GT(document["precision_bits"].get<int>(), 133);  // 40 digits need > 133 bits
  for (const char* name : {"M3", "P"}) EXPECT_GE(document["estimated_digits"][name].get<double>(), 40) << name;
  EXPECT_TRUE(document["warnings"].empty());
  expect_bad_input("solve " + write("paper.json", kPaperProblem.dump()) + " --digits 0", "--digits");
}

TEST_F(Program, SolveReportsTheFrameAdjustmentAndRefusesAFrameOff1e11) {
  const ProgramRun run_1e13 = run("solve " + write("frame13.json", kHalfCircleFrameOff1e13.dump()) + " --json");
  EXPECT_EQ(run_1e13.status, 0);
  const json document = json::parse(run_1e13.out);
  EXPECT_NEAR(document["frame_adjustment"].get<double>(), 5e-14, 1e-22);
  ASSERT_EQ(document["warnings"].size(), 1u);
  EXPECT_NE(document["warnings"][0].get<std::string>().find("frames adjusted to the nearest rotation by 5e-14"),
            std::string::npos);
  expect_bad_input("solve " + write("frame11.json", with(kHalfCircleFrameOff1e13, "/right/d2", {1e-11, 1, 0}).dump()),
                   "right.d2");
}

TEST_F(Program, EvalPrintsOneJsonDocument) {
  const std::string file = write("ok.json", kClosedForm.dump());
  for (const char* precision : {"53", "64", "113", "256"}) {
    const ProgramRun result = run("eval " + file + " --json --precision " + precision);
    ASSERT_EQ(result.status, 0) << precision;
    const json document = json::parse(result.out);
    EXPECT_EQ(document["status"], "ok");
    EXPECT_EQ(document["precision_bits"], std::stoi(precision));
    EXPECT_EQ(document["points"].size(), 4u);
    EXPECT_EQ(document.contains("decimal"), std::string(precision) != "53");
    EXPECT_EQ(result.out.find("NaN"), std::string::npos);
    EXPECT_EQ(result.out.find("null"), std::string::npos);
  }
  EXPECT_EQ(run("eval " + file).status, 0);  // the table
}

/// `kirchhoff precision` (docs/cli.md): precision.csv with the contract's columns first, a
/// work-precision PNG, exit status 2 with the option named for bad options.
TEST_F(Program, PrecisionCommandContract) {
  const std::string problem = std::string(KIRCHHOFF_EXAMPLES) + "/paper_L10.json";
  const std::string out = (directory_ / "study").string();
  const ProgramRun result =
      run("precision " + problem + " --bits 53,113,256 --repeats 1 --rk8pd-tolerances 1e-8 --taylor-bits 128 --out " + out);
  ASSERT_EQ(result.status, 0) << result.out;
  std::ifstream csv(out + "/precision.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("bits,digits_correct,predicted_digits,residual_norm,seconds,evaluations", 0), 0u) << header;
  std::vector<std::string> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].rfind("256,", 0), 0u);
  // A PNG of some substance (three curves with markers, axes and a legend: tens of kB).
  const auto png = std::filesystem::path(out) / "work_precision.png";
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
  std::ifstream png_file(png, std::ios::binary);
  char signature[8] = {};
  png_file.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
  for (const char* name : {"baselines.csv", "sensitivity.csv"}) EXPECT_TRUE(std::filesystem::exists(out + "/" + name));

  const ProgramRun as_json = run("precision " + problem + " --bits 53 --no-baselines --repeats 1 --json --out " + out);
  ASSERT_EQ(as_json.status, 0);
  const json document = json::parse(as_json.out);
  EXPECT_EQ(document["status"], "ok");
  EXPECT_EQ(document["study"]["closed_form"].size(), 1u);

  expect_bad_input("precision " + problem + " --bits 53,10 --out " + out, "--bits");
  expect_bad_input("precision " + problem + " --bits 53,x --out " + out, "--bits");
  expect_bad_input("precision " + problem + " --repeats 0 --out " + out, "--repeats");
  expect_bad_input("precision " + problem + " --taylor-bits 7 --out " + out, "--taylor-bits");
  expect_bad_input("precision " + problem + " --rk8pd-tolerances 2 --out " + out, "--rk8pd-tolerances");
  expect_bad_input("precision " + problem + " --bits 53", "--out");
  expect_bad_input("precision --out " + out, "FILE");
  expect_bad_input("precision " + problem + " --out " + problem + "/sub", "--out");
  expect_bad_input("precision " + directory_.string() + "/missing.json --out " + out, "file");
}

// The extremes of valid input (unit/test_extremes.cpp) through the program: exit status and
// the JSON status.
class ExtremesProgram : public Program {
 protected:
  void expect_not_converged(const std::string& text, const std::string& options = "") const {
    const JsonRun r = run_file("solve", text, options);
    EXPECT_EQ(r.status, 1) << text << r.error;
    ASSERT_TRUE(r.result.is_object()) << r.error;
    EXPECT_EQ(r.result["status"], "not-converged") << text;
    ASSERT_TRUE(r.result["residual_norm"].is_number()) << text;
    EXPECT_GT(r.result["residual_norm"].get<double>(), r.result.value("tolerance", 0.0)) << text;
  }
};

TEST_F(ExtremesProgram, UnsolvableProblemsExitOneNotConverged) {
  expect_not_converged(kTooFarPosition);
  expect_not_converged(paper_with(R"({"stages": ["simplex", "ceres"], "max_evaluations": 3})"));
  expect_not_converged(paper_with(R"({"stages": ["simplex", "ceres", "polish"], "tolerance": 1e-30})"));
  expect_not_converged(paper_with(R"({"stages": ["simplex", "ceres", "polish"], "tolerance": 1e-12})"), "--precision 24");
}

TEST_F(ExtremesProgram, ExtremeForcesSolveAndTooManyPeriodsIsRefused) {
  for (double f : {1e-300, 1e300}) {
    const JsonRun r = run_file("solve", hair_problem(f, 0));
    ASSERT_TRUE(r.result.is_object()) << f << r.error;
    if (f < 1) {
      EXPECT_EQ(r.status, 0) << f << r.error;
      EXPECT_EQ(r.result["status"], "converged") << f;
    } else {  // not solved: exit 1 and the reason, never converged
      EXPECT_EQ(r.status, 1) << f << r.error;
      EXPECT_NE(r.result["status"], "converged") << f;
    }
  }
  const JsonRun refused = run_file("eval", R"({"kind": "closed-form", "rod": {"length": 1, "twist_ratio": 0.8},
    "integrals": {"F": 1e300, "Mz": 0.3, "M3": 0.2, "P": 0.5}, "initial": {"z0": 0.1, "alpha0": 0, "gamma0": 0},
    "s": [0, 1]})");
  EXPECT_EQ(refused.status, 2) << refused.error;
  EXPECT_NE(refused.error.find("periods"), std::string::npos) << refused.error;
}

}  // namespace
}  // namespace kirchhoff
