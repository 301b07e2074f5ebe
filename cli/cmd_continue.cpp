// `kirchhoff continue FILE --param P --to V [--at A,B,...] [--precision BITS] [--stages LIST]
//  [--max-step S] --out DIR`: the branch through the solution of the file's start
// (ensembles/continuation.hpp).
#include <iostream>
#include <memory>

#include "cli_support.hpp"
#include "commands.hpp"
#include "ensembles/continuation.hpp"
#include "ensembles/output_file.hpp"
#include "formats/problem_io.hpp"
#include "kirchhoff/errors.hpp"

namespace kirchhoff::cli {

namespace {

struct ContinueCommandOptions {
  std::string file;
  std::string parameter = "length";
  std::string to;
  std::string at;
  std::string stages;
  std::optional<int> precision_bits;
  std::optional<double> max_step;
  int max_steps = 10000;
  std::string out;
};

int run_continue(const ContinueCommandOptions& command) {
  const ProblemSpec spec = io::read_problem_file(command.file);
  ensembles::BranchOptions options;
  options.parameter = ensembles::parse_branch_parameter(command.parameter);
  options.to = parse_decimal(command.to, "--to");
  if (!command.at.empty())
    for (const std::string& value : split(command.at, ',')) options.at.push_back(parse_decimal(value, "--at"));
  options.precision_bits = working_precision(command.precision_bits, spec.solver.precision_bits);
  options.solve = spec.solver.options;
  if (!command.stages.empty()) options.solve.stages = parse_stages(command.stages, "--stages");
  if (command.max_step) {
    if (!(*command.max_step > 0 && *command.max_step <= 1)) throw InvalidInput("--max-step", "must be in (0, 1]");
    options.max_step = *command.max_step;
    options.initial_step = std::min(options.initial_step, options.max_step);
  }
  if (command.max_steps < 1) throw InvalidInput("--max-steps", "must be >= 1");
  options.max_steps = command.max_steps;
  ensembles::prepare_output_folder(command.out);

  const ensembles::Branch branch = ensembles::trace_branch(spec, options);
  ensembles::write_branch(branch, command.out);
  std::cout << "branch of " << command.file << " in " << branch.parameter.name << " from " << branch.from << " to "
            << branch.to << " at " << branch.precision_bits << " bits: " << branch.points.size() << " rows, "
            << branch.steps << " steps (" << branch.rejected_steps << " halved), " << branch.folds << " folds, "
            << branch.seconds << " s\n  " << branch.message << '\n';
  for (double missed : branch.at_missed) std::cout << "  --at " << missed << ": not reached by the branch\n";
  std::cout << "  wrote " << command.out << "/{branch.csv, branch.png}\n";
  return branch.reached ? kExitSuccess : kExitNotConverged;
}

}  // namespace

Command add_continue_command(CLI::App& app) {
  auto options = std::make_shared<ContinueCommandOptions>();
  CLI::App* command = app.add_subcommand("continue", "trace the solution's branch in one parameter");
  command->add_option("FILE", options->file, "problem file (JSON)")->required();
  command->add_option("--param", options->parameter,
                      "length, or force_x|y|z, moment_x|y|z of the right end (clamped-loaded); default length");
  command->add_option("--to", options->to, "the parameter's last value")->required();
  command->add_option("--at", options->at, "values that get a row exactly there, as 40,50,60");
  command->add_option("--stages", options->stages, "stages of the first point's solve (default: the file's)");
  command->add_option("--max-step", options->max_step,
                      "largest arclength step, in units of the parameter's range (default 0.05)");
  command->add_option("--max-steps", options->max_steps, "continuation steps at most (default 10000)");
  add_precision_option(*command, options->precision_bits);
  command->add_option("--out", options->out, "output folder")->required();
  return {command, [options] { return run_reporting_errors(false, [&] { return run_continue(*options); }); }};
}

}  // namespace kirchhoff::cli
