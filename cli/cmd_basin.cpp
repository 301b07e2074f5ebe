// `kirchhoff basin FILE --vary U=a:b,V=c:d --grid NxM [--stages LIST] [--threads N]
//  [--precision BITS] [--deflate K] [--branches] [--resume] --out DIR`: basins of convergence (ensembles/basin.hpp).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "ensembles/basin.hpp"
#include "ensembles/output_file.hpp"
#include "formats/problem_io.hpp"
#include "kirchhoff/errors.hpp"

namespace kirchhoff::cli {

namespace {

struct BasinCommandOptions {
  std::string file;
  std::string vary;
  std::string grid = "32x32";
  std::string stages;
  int threads = 0;
  std::optional<int> precision_bits;
  std::string out;
  bool resume = false;
  int deflate = 0;
  bool branches = false;
};

double parse_number(const std::string& text, const std::string& option) { return parse_decimal(text, option).value; }

/// "M3=-2:2,P=-2:2" -> two axes (points from --grid).
std::array<ensembles::BasinAxis, 2> parse_vary(const std::string& vary) {
  const std::vector<std::string> items = split(vary, ',');
  if (items.size() != 2) throw InvalidInput("--vary", "give two unknowns, as M3=-2:2,P=-2:2; got '" + vary + "'");
  std::array<ensembles::BasinAxis, 2> axes;
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t equals = items[k].find('=');
    const std::size_t colon = items[k].find(':', equals == std::string::npos ? 0 : equals);
    if (equals == std::string::npos || colon == std::string::npos || equals == 0)
      throw InvalidInput("--vary", "each item is NAME=FROM:TO, got '" + items[k] + "'");
    axes[k].unknown = items[k].substr(0, equals);
    axes[k].from = parse_number(items[k].substr(equals + 1, colon - equals - 1), "--vary");
    axes[k].to = parse_number(items[k].substr(colon + 1), "--vary");
  }
  return axes;
}

/// "64x48" or "64" (square).
std::array<int, 2> parse_grid(const std::string& grid) {
  std::vector<std::string> sides = split(grid, 'x');
  if (sides.size() == 1) sides.push_back(sides[0]);
  if (sides.size() != 2) throw InvalidInput("--grid", "give NxM, as 64x64; got '" + grid + "'");
  std::array<int, 2> points{};
  for (std::size_t k = 0; k < 2; ++k) {
    const double n = parse_number(sides[k], "--grid");
    if (!(n >= 1 && n <= 4096 && n == static_cast<int>(n)))
      throw InvalidInput("--grid", "each side is a whole number from 1 to 4096, got '" + sides[k] + "'");
    points[k] = static_cast<int>(n);
  }
  return points;
}

int run_basin(const BasinCommandOptions& command) {
  const ProblemSpec spec = io::read_problem_file(command.file);
  ensembles::BasinOptions options;
  options.axes = parse_vary(command.vary);
  const std::array<int, 2> points = parse_grid(command.grid);
  options.axes[0].points = points[0], options.axes[1].points = points[1];
  options.precision_bits = working_precision(command.precision_bits, spec.solver.precision_bits);
  options.solve = spec.solver.options;
  if (!command.stages.empty()) {
    options.solve.stages = parse_stages(command.stages, "--stages");
  }
  if (command.deflate < 0 || command.deflate > 20) throw InvalidInput("--deflate", "must be from 0 to 20");
  options.deflations = command.deflate;
  options.branches = command.branches;
  if (command.threads < 0) throw InvalidInput("--threads", "must be >= 0 (0: all cores)");
  options.runner.threads = command.threads;
  options.runner.resume = command.resume;
  options.runner.label = "basin";
  ensembles::validate_basin(spec, options);
  if (ensembles::is_root_rank()) ensembles::prepare_output_folder(command.out);
  options.runner.journal = (std::filesystem::path(command.out) / "starts.journal").string();

  const ensembles::BasinMap map = ensembles::map_basin(spec, options);
  if (!ensembles::is_root_rank()) return kExitSuccess;
  ensembles::write_basin(map, command.out);
  const std::size_t n = map.starts.size();
  std::cout << "basin of " << command.file << ": " << map.axes[0].unknown << " in [" << map.axes[0].from << ", "
            << map.axes[0].to << "] x " << map.axes[1].unknown << " in [" << map.axes[1].from << ", "
            << map.axes[1].to << "], " << map.axes[0].points << "x" << map.axes[1].points << " starts at "
            << map.precision_bits << " bits\n"
            << "  converged " << map.converged << " of " << n << " (" << 100.0 * map.converged / double(n)
            << " %), " << map.equilibria.size() << " equilibria, " << map.seconds << " s\n";
  for (const ensembles::Equilibrium& e : map.equilibria) {
    std::cout << "  #" << e.id << "  ";
    for (std::size_t k = 0; k < map.unknown_names.size(); ++k)
      std::cout << map.unknown_names[k] << " = " << e.unknowns_double[k] << "  ";
    std::cout << "share " << 100 * e.share << " %";
    if (e.deflation_finds > 0) std::cout << " (+" << e.deflation_finds << " by deflation)";
    if (e.branch_finds > 0) std::cout << " (+" << e.branch_finds << " on branches)";
    std::cout << ", energy " << e.energy << ", shooting residual "
              << e.shooting_residual_norm << (e.checked_by_shooting ? "" : " (NOT confirmed by shooting)") << '\n';
  }
  if (map.failed_tasks > 0) std::cout << "  " << map.failed_tasks << " starts failed (see the error column)\n";
  if (map.not_run > 0) {
    std::cout << "  interrupted: " << map.not_run << " starts not run; run again with --resume to finish\n";
    return kExitNotConverged;
  }
  if (!map.branches_complete) {
    std::cout << "  interrupted while tracing branches: the equilibria lack what the rest would find; "
                 "run again with --resume to trace them all\n";
    return kExitNotConverged;
  }
  // Complete: the journal has done its job.
  ensembles::remove_journal(options.runner.journal);
  std::cout << "  wrote " << command.out << "/{starts.csv, equilibria.json, basin.png, gallery.png}\n";
  return map.converged > 0 ? kExitSuccess : kExitNotConverged;
}

}  // namespace

Command add_basin_command(CLI::App& app) {
  auto options = std::make_shared<BasinCommandOptions>();
  CLI::App* command = app.add_subcommand("basin", "basin-of-convergence map over starting guesses");
  command->add_option("FILE", options->file, "problem file (JSON)")->required();
  command->add_option("--vary", options->vary, "the two unknowns varied and their ranges, as M3=-2:2,P=-2:2")
      ->required();
  command->add_option("--grid", options->grid, "starts per unknown, NxM (default 32x32)");
  command->add_option("--stages", options->stages, "stages of each solve, as simplex,ceres (default: the file's)");
  command->add_option("--deflate", options->deflate,
                      "after each start's solve, look for up to K more roots from it by deflation (default 0)");
  command->add_flag("--branches", options->branches,
                    "after the grid, trace each equilibrium's branch in the length down to L/4 and back; "
                    "the length crossed again on it gives further equilibria");
  command->add_option("--threads", options->threads, "OpenMP threads per rank (default 0: all cores)");
  add_precision_option(*command, options->precision_bits);
  command->add_option("--out", options->out, "output folder")->required();
  command->add_flag("--resume", options->resume, "finish a run that was stopped, keeping the starts it finished");
  return {command, [options] { return run_reporting_errors(false, [&] { return run_basin(*options); }); }};
}

}  // namespace kirchhoff::cli
