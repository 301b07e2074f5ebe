// Subcommands whose implementation has not landed yet. Each prints "not implemented yet" and
// exits with status 2; a real implementation replaces its function here by cmd_<name>.cpp.
#include <memory>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "io/problem_io.hpp"

namespace kirchhoff::cli {

namespace {

/// A subcommand that accepts any arguments and reports that it is not implemented.
Command placeholder(CLI::App& app, const std::string& name, const std::string& description) {
  CLI::App* command = app.add_subcommand(name, description + " (not implemented yet)");
  command->allow_extras();
  return {command, [name] {
            report_error(name + ": not implemented yet");
            return int{kExitBadInput};
          }};
}

}  // namespace

/// Reads and validates the problem file (bad input exits 2 with its message), then reports that
/// the solver has not landed.
Command add_solve_command_placeholder(CLI::App& app) {
  struct SolveOptions {
    std::string file;
    std::optional<int> precision_bits;
    bool json = false;
    int samples = 0;
  };
  auto options = std::make_shared<SolveOptions>();
  CLI::App* command = app.add_subcommand("solve", "solve one boundary-value problem (not implemented yet)");
  command->add_option("FILE", options->file, "problem file (JSON)")->required();
  add_precision_option(*command, options->precision_bits);
  add_json_flag(*command, options->json);
  command->add_option("--samples", options->samples, "add N+1 equally spaced centreline points");
  return {command, [options] {
            return run_reporting_errors(options->json, [&] {
              const ProblemSpec problem = io::read_problem_file(options->file);
              working_precision(options->precision_bits, problem.solver.precision_bits);
              report_error("solve: not implemented yet");
              return int{kExitBadInput};
            });
          }};
}
Command add_paper_command_placeholder(CLI::App& app) {
  return placeholder(app, "paper", "the paper's example (Table 1) beside the paper's printed values");
}
Command add_basin_command_placeholder(CLI::App& app) {
  return placeholder(app, "basin", "basin-of-convergence map over starting guesses");
}
Command add_precision_command_placeholder(CLI::App& app) {
  return placeholder(app, "precision", "speed against error over working precisions");
}

}  // namespace kirchhoff::cli
