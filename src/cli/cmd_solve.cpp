// `kirchhoff solve FILE [--precision BITS] [--json] [--samples N]`: one boundary-value problem.
#include <iostream>
#include <memory>
#include <string>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "io/problem_io.hpp"
#include "io/solve_json.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::cli {

namespace {

struct SolveCommandOptions {
  std::string file;
  std::optional<int> precision_bits;
  bool json = false;
  int samples = 0;
};

int run_solve(const SolveCommandOptions& options) {
  if (options.samples < 0) throw InvalidInput("--samples", "must be >= 0");
  const ProblemSpec spec = io::read_problem_file(options.file);
  const int bits = working_precision(options.precision_bits, spec.solver.precision_bits);
  SolveOptions solve_options = spec.solver.options;
  solve_options.compute_rank = true;  // reported: jacobian_rank, family_dimension
  return with_scalar_for_bits(bits, [&]<class T>() {
    const BoundaryProblem<T> problem(spec);
    const BoundaryProblem<double> problem_double(spec);
    const SolveSummary<T> summary = solve<T>(problem, problem_double, problem.start(), solve_options);
    const nlohmann::ordered_json result = io::solve_result_json(problem, summary, bits, options.samples);
    if (options.json) {
      io::print_json(std::cout, result);
    } else {
      std::cout << to_string(summary.kind) << " at " << bits << " bits: " << summary.BriefReport() << '\n';
      for (std::size_t i = 0; i < summary.unknowns.size(); ++i)
        std::cout << "  " << summary.unknown_names[i] << " = " << to_decimal_string(summary.unknowns[i]) << '\n';
      for (const StageSummary& s : summary.stages)
        std::cout << "  stage " << to_string(s.stage) << ": " << s.evaluations << " evaluations, cost "
                  << s.initial_cost << " -> " << s.final_cost << ", " << s.seconds << " s, " << to_string(s.termination)
                  << " (" << s.message << ")\n";
      for (const auto& warning : result["warnings"]) std::cout << "  warning: " << warning.get<std::string>() << '\n';
    }
    std::cerr << summary.BriefReport() << '\n';
    return summary.status == SolveStatus::Converged ? int{kExitSuccess} : int{kExitNotConverged};
  });
}

}  // namespace

Command add_solve_command(CLI::App& app) {
  auto options = std::make_shared<SolveCommandOptions>();
  CLI::App* command = app.add_subcommand("solve", "solve one boundary-value problem");
  command->add_option("FILE", options->file, "problem file (JSON)")->required();
  add_precision_option(*command, options->precision_bits);
  add_json_flag(*command, options->json);
  command->add_option("--samples", options->samples, "add N+1 equally spaced centreline points");
  return {command, [options] { return run_reporting_errors(options->json, [&] { return run_solve(*options); }); }};
}

}  // namespace kirchhoff::cli
