#pragma once
/// The subcommands of `kirchhoff`. Each lives in its own file (cmd_<name>.cpp) and has one
/// registration function that adds its CLI11 subcommand and returns how to run it; main.cpp
/// lists the registration functions in one table.

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace kirchhoff::cli {

/// A registered subcommand: its CLI11 app (parsed() tells whether it was chosen) and its body,
/// which returns the exit status.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

using CommandRegistration = Command (*)(CLI::App&);

Command add_eval_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_solve_command(CLI::App& app);
Command add_paper_command(CLI::App& app);
Command add_basin_command(CLI::App& app);
Command add_scene_command(CLI::App& app);
Command add_precision_command(CLI::App& app);
Command add_continue_command(CLI::App& app);

}  // namespace kirchhoff::cli
