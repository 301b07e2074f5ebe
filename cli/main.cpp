// kirchhoff: static Kirchhoff rods by Shu & Weber's symbolic-numeric method.
// The command line: docs/cli.md; files and results: docs/problem-format.md, docs/results.md.
#include <array>
#include <iostream>
#include <new>
#include <vector>

#include <glog/logging.h>

#include "cli_support.hpp"
#include "commands.hpp"
#include "ensembles/runner.hpp"

namespace {

/// Every subcommand, in the order of `kirchhoff --help`.
constexpr std::array<kirchhoff::cli::CommandRegistration, 8> kCommands{
    kirchhoff::cli::add_solve_command,
    kirchhoff::cli::add_eval_command,
    kirchhoff::cli::add_paper_command,
    kirchhoff::cli::add_basin_command,
    kirchhoff::cli::add_precision_command,
    kirchhoff::cli::add_continue_command,
    kirchhoff::cli::add_scene_command,
    kirchhoff::cli::add_bench_command,
};

int run(int argc, char** argv) {
  using namespace kirchhoff::cli;
  CLI::App app{"kirchhoff: static Kirchhoff rods in closed form (Shu & Weber) and their boundary-value problems",
               "kirchhoff"};
  app.require_subcommand(1);
  std::vector<Command> commands;
  for (CommandRegistration add : kCommands) commands.push_back(add(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --version and the like
    report_error(error.what());
    return kExitBadInput;
  }
  for (const Command& command : commands)
    if (command.app->parsed()) return command.run();
  report_error("no command given (see kirchhoff --help)");
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun the ensemble commands split their work across the ranks (ensembles/runner.hpp).
  const kirchhoff::ensembles::MpiSession mpi(argc, argv);
  // Ceres logs through glog; a residual it cannot evaluate (the solver's own business, reported
  // in the summary) must not spill warnings onto standard error.
  google::InitGoogleLogging(argv[0]);
  FLAGS_minloglevel = google::GLOG_FATAL;
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    kirchhoff::cli::report_error("out of memory");
  } catch (const std::exception& error) {
    kirchhoff::cli::report_error(std::string("failed: ") + error.what());
  } catch (...) {
    kirchhoff::cli::report_error("failed with an unknown error");
  }
  return kirchhoff::cli::kExitNotConverged;
}
