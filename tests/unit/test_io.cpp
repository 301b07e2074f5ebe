// Problem files in, results out: parsing, validation naming the field, every digit reaching
// MPFR, round-trip printing. The program on the same files: program/test_eval_solve_precision.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "formats/problem_io.hpp"
#include "formats/result_json.hpp"
#include "formats/solve_json.hpp"
#include "kirchhoff/binary128.hpp"
#include "kirchhoff/decimal.hpp"
#include "support/problem_files.hpp"

namespace kirchhoff {
namespace {

using nlohmann::json;

using test::kClosedForm;
using test::kHalfCircleFrameOff1e13;
using test::kPaperProblem;
using test::kRemoved;
using test::with;

/// The field an InvalidInput names, or "(no error)".
template <class Parse>
std::string rejected_field(Parse&& parse) {
  try {
    parse();
  } catch (const InvalidInput& error) {
    return error.field();
  }
  return "(no error)";
}
std::string problem_field(const std::string& text) {
  return rejected_field([&] { io::parse_problem_text(text); });
}
std::string closed_form_field(const std::string& text) {
  return rejected_field([&] { io::parse_closed_form_text(text); });
}

TEST(ProblemIo, ParsesThePaperProblemKeepingNumberTexts) {
  const std::string text = R"({"kind": "clamped-loaded",
    "rod": {"length": 10.0, "young_modulus": 3.89e10, "poisson_ratio": "0.25", "radius": 5e-3},
    "left": {"position": [0, 0, 0], "d1": [0, 0, 1], "d2": [1, 0, 0]},
    "right": {"force": [0, 0, -2.0], "moment": [0, 0, 5.0]}, "start": {"M3": -2.0, "P": -2.0}})";
  const ProblemSpec problem = io::parse_problem_text(text);
  EXPECT_EQ(problem.kind(), ProblemKind::ClampedLoaded);
  ASSERT_TRUE(problem.rod.physical());
  EXPECT_EQ(problem.rod.length.text, "10.0");
  EXPECT_EQ(problem.rod.young_modulus->text, "3.89e10");
  EXPECT_EQ(problem.rod.young_modulus->value, 3.89e10);
  EXPECT_EQ(problem.rod.poisson_ratio->text, "0.25");
  EXPECT_EQ(problem.rod.radius->text, "5e-3");
  EXPECT_EQ(problem.left.d1[2].text, "1");
  ASSERT_EQ(problem.kind(), ProblemKind::ClampedLoaded);
  EXPECT_EQ(std::get<LoadedEnd<Decimal>>(problem.right).force[2].value, -2.0);
  EXPECT_EQ(problem.start.at("P").text, "-2.0");
  EXPECT_EQ(problem.solver.options.stages,
            (std::vector<Stage>{Stage::Simplex, Stage::Ceres, Stage::Continuation, Stage::Restarts}));  // default
  EXPECT_EQ(problem.solver.precision_bits, 53);

  const ProblemSpec full = io::parse_problem_text(kPaperProblem.dump());
  EXPECT_EQ(full.solver.options.tolerance, 1e-14);
  EXPECT_EQ(full.solver.options.max_evaluations, 5000);
}

TEST(ProblemIo, ParsesOtherKinds) {
  json position = with(kPaperProblem, "/kind", "clamped-position");
  position = with(position, "/right", {{"position", {1, 2, 3}}});
  position["tension"] = "0.5";
  position["start"] = {{"Mz", 1}, {"M3", 0}, {"beta0", 0.5}, {"P", 0}};
  const ProblemSpec problem = io::parse_problem_text(position.dump());
  ASSERT_EQ(problem.kind(), ProblemKind::ClampedPosition);
  EXPECT_EQ(std::get<PositionEnd<Decimal>>(problem.right).tension.text, "0.5");
  EXPECT_EQ(problem.start.size(), 4u);
  EXPECT_EQ(problem_field(with(position, "/tension", kRemoved).dump()), "tension");
  EXPECT_EQ(problem_field(with(position, "/start/Q", 1).dump()), "start.Q");

  json clamped = with(kPaperProblem, "/kind", "clamped-clamped");
  clamped = with(clamped, "/right", {{"position", {1, 2, 3}}, {"d1", {1, 0, 0}}, {"d2", {0, 0, 1}}});
  EXPECT_EQ(problem_field(clamped.dump()), "start.M3");  // the paper's unknowns are not this kind's
  clamped["start"] = {{"force_x", 0.1}, {"moment_y", 0.2}};
  EXPECT_EQ(io::parse_problem_text(clamped.dump()).start.size(), 2u);
  EXPECT_EQ(problem_field(with(clamped, "/start/Q", 1).dump()), "start.Q");

  // The degenerate clamped-loaded problem (d3 along the force) takes its start by the library's
  // names for it, kappa1 and kappa2.
  json straight = with(kPaperProblem, "/start", {{"kappa1", 0.01}, {"kappa2", -0.02}});
  straight = with(straight, "/left/d1", {1, 0, 0});
  straight = with(straight, "/left/d2", {0, 1, 0});  // d3 = e_z, along the force (0, 0, -2)
  const ProblemSpec degenerate = io::parse_problem_text(straight.dump());
  EXPECT_EQ(BoundaryProblem<double>(degenerate).unknown_names()[0], "kappa1");
  EXPECT_EQ(BoundaryProblem<double>(degenerate).start()[1], -0.02);
  EXPECT_EQ(std::get<ClampedEnd<Decimal>>(io::parse_problem_text(clamped.dump()).right).d2.at(2).value, 1.0);
  EXPECT_EQ(problem_field(with(clamped, "/right/d2", {1, 0, 0}).dump()), "right.d2");
}

TEST(ProblemIo, ParsesAClosedFormFileWithEveryDigit) {
  const ClosedFormSpec spec = io::parse_closed_form_text(kClosedForm.dump());
  EXPECT_EQ(spec.M3.text, "-0.25833185360379495392210685859");
  EXPECT_EQ(spec.F.text, "0.1047394998");
  ASSERT_EQ(spec.s.size(), 4u);
  EXPECT_EQ(spec.s[1].value, 2.5);
  EXPECT_EQ(spec.precision_bits, 53);
  EXPECT_EQ(io::parse_closed_form_text(with(kClosedForm, "/solver", {{"precision_bits", 256}}).dump()).precision_bits,
            256);
  const RodParameters<double> parameters = io::rod_parameters<double>(spec);
  EXPECT_EQ(parameters.twist_ratio, 0.8);
  EXPECT_EQ(parameters.M3, -0.25833185360379495392210685859);
}

TEST(ProblemIo, EveryDefectNamesItsField) {
  const std::string problem = kPaperProblem.dump();
  EXPECT_EQ(problem_field(problem), "(no error)");
  EXPECT_EQ(problem_field("{ not json"), "file");
  EXPECT_EQ(problem_field(""), "file");
  EXPECT_EQ(problem_field("[1, 2]"), "file");
  EXPECT_EQ(problem_field(problem + "x"), "file");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/kind", kRemoved).dump()), "kind");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/kind", "clamped-floating").dump()), "kind");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/kind", 3).dump()), "kind");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/kind", "closed-form").dump()), "kind");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/lenght", 1).dump()), "lenght");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod", 10).dump()), "rod");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", -1).dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", 0).dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", kRemoved).dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", "ten").dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", "inf").dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", "nan").dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", "1e400").dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", " 1").dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", "0x10").dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", true).dump()), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/length", nullptr).dump()), "rod.length");
  EXPECT_EQ(problem_field(R"({"kind": "clamped-loaded", "rod": {"length": 1e999}})"), "rod.length");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/lenght", 1).dump()), "rod.lenght");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/young_modulus", 0).dump()), "rod.young_modulus");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/radius", -0.005).dump()), "rod.radius");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/radius", kRemoved).dump()), "rod.radius");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/poisson_ratio", 0.6).dump()), "rod.poisson_ratio");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/poisson_ratio", -1).dump()), "rod.poisson_ratio");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/poisson_ratio", 0.5).dump()), "(no error)");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod/twist_ratio", 0.8).dump()), "rod");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod", {{"length", 1}}).dump()), "rod");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/rod", {{"length", 1}, {"twist_ratio", 0}}).dump()),
            "rod.twist_ratio");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/left/d1", {0, 0, 2}).dump()), "left.d1");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/left/d1", {0, 0, 1 + 1e-11}).dump()), "left.d1");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/left/d1", {0, 0, 1 + 1e-13}).dump()), "(no error)");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/left/d2", {0, 0, 1}).dump()), "left.d2");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/left/d2", {1, 0, 1e-11}).dump()), "left.d2");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/left/d2", {1, 0}).dump()), "left.d2");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/left/d1", {0, "x", 1}).dump()), "left.d1[1]");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/left/position", kRemoved).dump()), "left.position");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/right/force", kRemoved).dump()), "right.force");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/right/position", {0, 0, 1}).dump()), "right.position");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/start/M3", "x").dump()), "start.M3");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/start", kRemoved).dump()), "(no error)");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/precision_bits", 23).dump()), "solver.precision_bits");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/precision_bits", 100001).dump()), "solver.precision_bits");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/precision_bits", 53.5).dump()), "solver.precision_bits");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/precision_bits", 1e12).dump()), "solver.precision_bits");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/tolerance", 0).dump()), "solver.tolerance");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/max_evaluations", 0).dump()), "solver.max_evaluations");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/stages", {"simplex", "newton"}).dump()), "solver.stages[1]");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/stages", {"ceres", "ceres"}).dump()), "solver.stages[1]");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/stages", json::array()).dump()), "solver.stages");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/stages", "ceres").dump()), "solver.stages");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/threads", 4).dump()), "solver.threads");
  // The stages' constants: settable, validated by the library, named.
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/polish", {{"max_halvings", -1}}).dump()),
            "solver.polish.max_halvings");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/simplex", {{"min_step", 0}}).dump()), "solver.simplex.min_step");
  EXPECT_EQ(problem_field(with(kPaperProblem, "/solver/ceres", {{"tolerance", 1}}).dump()), "solver.ceres.tolerance");
  const ProblemSpec tuned = io::parse_problem_text(
      with(kPaperProblem, "/solver/polish", {{"max_iterations", 7}, {"step_floor_ulps", 2.5}}).dump());
  EXPECT_EQ(tuned.solver.options.polish.max_iterations, 7);
  EXPECT_EQ(tuned.solver.options.polish.step_floor_ulps, 2.5);
  EXPECT_EQ(tuned.solver.options.polish.max_halvings, PolishOptions{}.max_halvings);

  EXPECT_EQ(closed_form_field(kClosedForm.dump()), "(no error)");
  EXPECT_EQ(closed_form_field(problem), "kind");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/integrals/F", -0.1).dump()), "integrals.F");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/integrals/P", kRemoved).dump()), "integrals.P");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/integrals/Mz", "--1").dump()), "integrals.Mz");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/initial/z0", 1.5).dump()), "initial.z0");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/initial/alpha0", kRemoved).dump()), "(no error)");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/s", json::array()).dump()), "s");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/s", {0, "x"}).dump()), "s[1]");
  EXPECT_EQ(closed_form_field(R"({"kind": "closed-form", "s": [0, [1, 2], 1e999]})"), "s[2]");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/solver", {{"precision_bits", 10}}).dump()),
            "solver.precision_bits");
  EXPECT_EQ(closed_form_field(with(kClosedForm, "/solver", {{"tolerance", 1e-10}}).dump()), "solver.tolerance");
}

TEST(ProblemIo, PhysicalRodScaling) {
  const ProblemSpec problem = io::parse_problem_text(kPaperProblem.dump());
  const double pi = boost::math::constants::pi<double>();
  EXPECT_DOUBLE_EQ(to_rod<double>(problem.rod).bending_stiffness, 3.89e10 * pi * std::pow(0.005, 4) / 4);
  EXPECT_DOUBLE_EQ(to_rod<double>(problem.rod).twist_ratio, 0.8);
  const ClosedFormSpec scaled = io::parse_closed_form_text(kClosedForm.dump());
  EXPECT_EQ(to_rod<double>(scaled.rod).bending_stiffness, 1.0);
  EXPECT_EQ(to_rod<double>(scaled.rod).twist_ratio, 0.8);
}

TEST(Decimal, EveryDigitReachesMpfr) {
  const std::string digits = "-0.25833185360379495392210685859123456789012345678901234567890123456789";
  const Decimal d(digits, std::strtod(digits.c_str(), nullptr));
  MpfrPrecisionGuard precision(256);
  const Mpfr x = to_scalar<Mpfr>(d);
  EXPECT_EQ(x, Mpfr(digits));
  EXPECT_NE(x, Mpfr(d.value));
  using std::abs;
  EXPECT_LT(abs(x - Mpfr(digits)), Mpfr("1e-70"));
  // The decimal string holds every digit: it reads back exactly.
  EXPECT_EQ(Mpfr(to_decimal_string(x)), x);
  // Binary128 and long double get more than double from the same text.
  EXPECT_NE(to_scalar<Binary128>(d), Binary128(d.value));
  EXPECT_EQ(Binary128(to_decimal_string(to_scalar<Binary128>(d))), to_scalar<Binary128>(d));
  EXPECT_NE(to_scalar<long double>(d), static_cast<long double>(d.value));
  EXPECT_EQ(to_scalar<double>(d), d.value);
  EXPECT_EQ(to_scalar<double>(Decimal("+1.5", 1.5)), 1.5);
  EXPECT_EQ(to_scalar<Mpfr>(Decimal("+1.5", 1.5)), Mpfr(1.5));
  EXPECT_EQ(to_scalar<double>(Decimal(0.1)), 0.1);  // no text: the value
}

TEST(Decimal, NumbersPrintToRoundTrip) {
  std::mt19937_64 random(20240601);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double x = std::ldexp(mantissa(random), exponent(random));
    EXPECT_EQ(std::strtod(Decimal(x).text.c_str(), nullptr), x);
    EXPECT_EQ(std::strtod(to_decimal_string(x).c_str(), nullptr), x);
    EXPECT_EQ(to_scalar<double>(Decimal(to_decimal_string(x), x)), x);
    const long double y = static_cast<long double>(x) / 3;
    EXPECT_EQ(std::strtold(to_decimal_string(y).c_str(), nullptr), y);
    const Binary128 z = Binary128(x) / 3;
    EXPECT_EQ(Binary128(to_decimal_string(z)), z);
    // Result JSON: a number printed and parsed back is the same double.
    const auto printed = io::encode_number(x / 7, io::NumberForm::Json, "x").dump();
    EXPECT_EQ(json::parse(printed).get<double>(), x / 7);
  }
  EXPECT_EQ(Decimal(0.1).text, "0.1");
  EXPECT_EQ(Decimal(1e-300).text, "1e-300");
}

/// A state with every number zero (Eigen leaves vectors uninitialized).
RodState<double> zero_state() {
  RodState<double> state{};  // every scalar 0; Eigen leaves vectors uninitialised
  for (Vec3<double>* v : {&state.kappa, &state.d1, &state.d2, &state.d3, &state.M, &state.R}) v->setZero();
  return state;
}

TEST(ResultJson, NothingNonFiniteIsWritten) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(io::encode_number(nan, io::NumberForm::Json, "z"), io::NonFiniteResult);
  EXPECT_THROW(io::encode_number(inf, io::NumberForm::Decimal, "z"), io::NonFiniteResult);
  MpfrPrecisionGuard precision(128);
  // Finite in MPFR but not in double: it cannot be a JSON number.
  EXPECT_THROW(io::encode_number(Mpfr("1e400"), io::NumberForm::Json, "z"), io::NonFiniteResult);
  RodState<double> state = zero_state();
  state.kappa = Vec3<double>(0, nan, 0);
  try {
    io::eval_result_json(std::vector<RodState<double>>{state}, {StateDigits{}}, 53);
    FAIL() << "expected NonFiniteResult";
  } catch (const io::NonFiniteResult& error) {
    EXPECT_EQ(error.quantity(), "points[0].kappa");
  }
}

TEST(ResultJson, DecimalPartAbove53Bits) {
  RodState<double> state = zero_state();
  state.s = 2.5;
  state.d1 = Vec3<double>(1, 0, 0);
  const auto at53 = io::eval_result_json(std::vector<RodState<double>>{state}, {StateDigits{}}, 53);
  EXPECT_EQ(at53["status"], "ok");
  EXPECT_FALSE(at53.contains("decimal"));
  EXPECT_EQ(at53["points"][0]["s"], 2.5);
  for (const char* key : {"s", "z", "alpha", "beta", "gamma", "kappa", "d1", "d2", "d3", "M", "R"})
    EXPECT_TRUE(at53["points"][0].contains(key)) << key;
  const auto at64 = io::eval_result_json(std::vector<RodState<double>>{state}, {StateDigits{}}, 64);
  ASSERT_TRUE(at64.contains("decimal"));
  EXPECT_EQ(at64["decimal"]["points"][0]["s"], "2.5");
  EXPECT_EQ(at64["decimal"]["points"][0]["d1"][0], "1");
}

/// Estimated digits of 15 for every quantity (the writer's tests; the estimates are tested in
/// test_accuracy).
template <class T>
SolveDigits many_digits(const BoundaryProblem<T>& problem) {
  SolveDigits d;
  d.evaluable = true;
  d.unknowns.assign(problem.num_unknowns(), 15.0);
  d.F = d.Mz = d.M3 = d.H = 15;
  d.left = d.right = SolveDigits::End{15, 15, 15, 15, 15};
  return d;
}

/// A frame within 1e-12 is accepted and replaced by the nearest rotation; the result reports by
/// how much (5e-14 = half the 1e-13 non-orthogonality) and warns above 1e-15. One off by 1e-11
/// is refused by the reader, naming the field.
TEST(SolveJson, FrameOff1e13IsAdjustedAndReported) {
  EXPECT_EQ(problem_field(kHalfCircleFrameOff1e13.dump()), "(no error)");
  EXPECT_EQ(problem_field(with(kHalfCircleFrameOff1e13, "/right/d2", {1e-11, 1, 0}).dump()), "right.d2");
  for (const json& document : {kHalfCircleFrameOff1e13, with(kHalfCircleFrameOff1e13, "/right/d2", {0, 1, 0})}) {
    const ProblemSpec spec = io::parse_problem_text(document.dump());
    const BoundaryProblem<double> problem(spec);
    const SolveSummary<double> summary =
        solve(problem, problem.start(), spec.solver.options);
    const nlohmann::ordered_json result = io::solve_result_json(problem, summary, many_digits(problem), 53, 0);
    EXPECT_EQ(result["status"], "converged");
    ASSERT_TRUE(result["warnings"].is_array());
    if (document == kHalfCircleFrameOff1e13) {
      EXPECT_NEAR(result["frame_adjustment"].get<double>(), 5e-14, 1e-22);
      ASSERT_EQ(result["warnings"].size(), 1u);
      EXPECT_EQ(result["warnings"][0], "frames adjusted to the nearest rotation by 5e-14 (above 1e-15)");
      // the right end reached is the adjusted frame: d1 tilted by -(-1e-13)/2 towards e_y
      EXPECT_NEAR(result["ends"]["right"]["d1"][1].get<double>(), 5e-14, 1e-14);
    } else {
      EXPECT_EQ(result["frame_adjustment"].get<double>(), 0.0);
      EXPECT_TRUE(result["warnings"].empty());
    }
  }
}

/// Above 53 bits the "decimal" part repeats every reported quantity of a solve, the ends and the
/// samples included, with all the digits of the working precision (docs/results.md).
TEST(SolveJson, DecimalPartRepeatsEndsAndSamples) {
  MpfrPrecisionGuard guard(256);
  const ProblemSpec spec = io::parse_problem_text(kPaperProblem.dump());
  const BoundaryProblem<Mpfr> problem(spec);
  const BoundaryProblem<double> problem_double(spec);
  SolveOptions options = spec.solver.options;
  options.stages = {Stage::Simplex, Stage::Ceres, Stage::Polish};
  options.tolerance = 1e-60;
  const SolveSummary<Mpfr> summary = solve<Mpfr>(problem, problem_double, problem.start(), options);
  ASSERT_EQ(summary.status, SolveStatus::Converged) << summary.BriefReport();
  const nlohmann::ordered_json result = io::solve_result_json(problem, summary, many_digits(problem), 256, 4);
  ASSERT_TRUE(result.contains("decimal"));
  const nlohmann::ordered_json& decimal = result["decimal"];
  for (const char* end : {"left", "right"})
    for (const char* key : {"position", "d1", "d2", "force", "moment"}) {
      ASSERT_TRUE(decimal["ends"][end][key].is_array()) << end << "." << key;
      EXPECT_EQ(decimal["ends"][end][key].size(), 3u);
      EXPECT_DOUBLE_EQ(std::stod(decimal["ends"][end][key][0].get<std::string>()),
                       result["ends"][end][key][0].get<double>());
    }
  ASSERT_EQ(decimal["samples"]["position"].size(), 5u);
  const std::string x = decimal["samples"]["position"][4][0].get<std::string>();
  EXPECT_GE(x.size(), 70u);  // every digit of 256 bits
  EXPECT_DOUBLE_EQ(std::stod(x), result["samples"]["position"][4][0].get<double>());
}

/// A solved rod with force 0 and moment 0 (the straight clamped-pinned rod, whose closed-form axes
/// are undefined) is reported like any other: integrals, ends and samples from the route the
/// residual took (once "P: must be finite", exit 2).
TEST(SolveJson, StraightRodWithoutLoadIsReported) {
  json straight = with(kPaperProblem, "/kind", "clamped-pinned");
  straight["rod"] = {{"length", 3.0}, {"twist_ratio", 0.8}};
  straight["left"] = {{"position", {0, 0, 0}}, {"d1", {1, 0, 0}}, {"d2", {0, 1, 0}}};
  straight["right"] = {{"position", {0, 0, 3}}};
  straight["start"] = {{"force_x", 0}, {"force_y", 0}, {"force_z", 0}, {"moment_x", 0}, {"moment_y", 0}, {"moment_z", 0}};
  const ProblemSpec spec = io::parse_problem_text(straight.dump());
  const BoundaryProblem<double> problem(spec);
  SolveOptions options;
  options.stages = {Stage::Polish};
  const SolveSummary<double> summary = solve(problem, problem.start(), options);
  ASSERT_EQ(summary.status, SolveStatus::Converged) << summary.BriefReport();
  const nlohmann::ordered_json result = io::solve_result_json(problem, summary, many_digits(problem), 53, 3);
  EXPECT_EQ(result["integrals"]["F"].get<double>(), 0.0);
  EXPECT_EQ(result["integrals"]["H"].get<double>(), 0.0);
  EXPECT_EQ(result["samples"]["position"].size(), 4u);
  EXPECT_NEAR(result["samples"]["position"][2][2].get<double>(), 2.0, 1e-15);
  EXPECT_NEAR(result["ends"]["right"]["position"][2].get<double>(), 3.0, 1e-15);
}

}  // namespace
}  // namespace kirchhoff
