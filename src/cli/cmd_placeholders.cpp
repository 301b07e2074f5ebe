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

Command add_continue_command_placeholder(CLI::App& app) {
  return placeholder(app, "continue", "trace the solution's branch in one parameter");
}

}  // namespace kirchhoff::cli
