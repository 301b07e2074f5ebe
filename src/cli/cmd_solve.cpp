// `kirchhoff solve FILE [--precision BITS] [--json] [--samples N]`: one boundary-value problem.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <memory>
#include <string>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "io/problem_io.hpp"
#include "io/solve_json.hpp"
#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::cli {

namespace {

struct SolveCommandOptions {
  std::string file;
  std::optional<int> precision_bits;
  bool json = false;
  int samples = 0;
  std::optional<double> digits;  ///< raise the precision until the results hold this many digits
};

/// --digits raises the precision at most to this (a 16384-bit state takes ~0.1 s).
constexpr int kMaxAutomaticBits = 16384;

/// One solve at one precision, its result document, text report and exit status.
struct SolveRun {
  nlohmann::ordered_json result;
  std::string text;
  int exit_status = kExitNotConverged;
  double fewest_digits = 0;  ///< over the unknowns and the ends
  std::map<std::string, Decimal> unknowns;  ///< every digit, to start a run at a higher precision
};

SolveRun solve_at(const ProblemSpec& spec, const SolveOptions& solve_options, int bits, int samples) {
  return with_scalar_for_bits(bits, [&]<class T>() {
    const BoundaryProblem<T> problem(spec);
    const BoundaryProblem<double> problem_double(spec);
    const SolveSummary<T> summary = solve<T>(problem, problem_double, problem.start(), solve_options);
    // The digits the results hold: against the same problem at reference_bits (accuracy.hpp).
    const SolveDigits digits = [&] {
      MpfrPrecisionGuard reference_precision(reference_bits(bits));
      const BoundaryProblem<Mpfr> reference(spec);
      return solve_digits(problem, summary.unknowns, reference, bits);
    }();
    SolveRun run;
    run.result = io::solve_result_json(problem, summary, digits, bits, samples);
    run.exit_status = summary.status == SolveStatus::Converged ? int{kExitSuccess} : int{kExitNotConverged};
    run.fewest_digits = digits.fewest();
    std::ostringstream text;
    text << to_string(summary.kind) << " at " << bits << " bits: " << summary.BriefReport() << '\n';
    for (std::size_t i = 0; i < summary.unknowns.size(); ++i) {
      text << "  " << summary.unknown_names[i] << " = " << to_decimal_string(summary.unknowns[i]) << "  ("
           << io::rounded_digits(digits.unknowns[i]) << " digits)\n";
      run.unknowns[summary.unknown_names[i]] = Decimal(to_decimal_string(summary.unknowns[i]), to_double(summary.unknowns[i]));
    }
    for (const StageSummary& s : summary.stages)
      text << "  stage " << to_string(s.stage) << ": " << s.evaluations << " evaluations, cost " << s.initial_cost
           << " -> " << s.final_cost << ", " << s.seconds << " s, " << to_string(s.termination) << " (" << s.message
           << ")\n";
    run.text = text.str();
    std::cerr << summary.BriefReport() << '\n';
    return run;
  });
}

int run_solve(const SolveCommandOptions& options) {
  if (options.samples < 0) throw InvalidInput("--samples", "must be >= 0");
  if (options.digits && !(*options.digits > 0 && *options.digits < 30000))
    throw InvalidInput("--digits", "must be in (0, 30000)");
  ProblemSpec spec = io::read_problem_file(options.file);
  int bits = working_precision(options.precision_bits, spec.solver.precision_bits);
  SolveOptions solve_options = spec.solver.options;
  solve_options.compute_rank = true;  // reported: jacobian_rank, family_dimension
  SolveRun run = solve_at(spec, solve_options, bits, options.samples);
  // --digits: from the solution, polish at a precision raised by the digits missing (+ 16 bits),
  // at least by half, until the unknowns and the ends hold the digits asked for.
  while (options.digits && run.fewest_digits < *options.digits && bits < kMaxAutomaticBits) {
    const double missing = *options.digits - run.fewest_digits;
    bits = std::min(kMaxAutomaticBits, std::max(bits + bits / 2, bits + static_cast<int>(missing / std::log10(2.0)) + 16));
    if (run.exit_status == kExitSuccess) spec.start = run.unknowns;
    if (std::find(solve_options.stages.begin(), solve_options.stages.end(), Stage::Polish) == solve_options.stages.end())
      solve_options.stages.push_back(Stage::Polish);
    run = solve_at(spec, solve_options, bits, options.samples);
  }
  if (options.digits && run.fewest_digits < *options.digits)
    run.result["warnings"].push_back("--digits " + Decimal(*options.digits).text + " not reached up to " +
                                     std::to_string(bits) + " bits");
  if (options.json) {
    io::print_json(std::cout, run.result);
  } else {
    std::cout << run.text;
    for (const auto& warning : run.result["warnings"]) std::cout << "  warning: " << warning.get<std::string>() << '\n';
  }
  return run.exit_status;
}

}  // namespace

Command add_solve_command(CLI::App& app) {
  auto options = std::make_shared<SolveCommandOptions>();
  CLI::App* command = app.add_subcommand("solve", "solve one boundary-value problem");
  command->add_option("FILE", options->file, "problem file (JSON)")->required();
  add_precision_option(*command, options->precision_bits);
  add_json_flag(*command, options->json);
  command->add_option("--samples", options->samples, "add N+1 equally spaced centreline points");
  command->add_option("--digits", options->digits,
                      "raise the precision (adding the polish stage) until the unknowns and the ends hold D "
                      "estimated digits, up to 16384 bits");
  return {command, [options] { return run_reporting_errors(options->json, [&] { return run_solve(*options); }); }};
}

}  // namespace kirchhoff::cli
