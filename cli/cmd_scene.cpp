// `kirchhoff scene FILE --out DIR [--threads N] [--resume]`: every rod of a scene solved
// (ensembles/scene.hpp); DIR/{scene.vtp, scene.obj, rods.csv, report.json, scene.png}.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_support.hpp"
#include "commands.hpp"
#include "ensembles/output_file.hpp"
#include "ensembles/scene.hpp"
#include "kirchhoff/errors.hpp"

namespace kirchhoff::cli {

namespace {

struct SceneCommandOptions {
  std::string file;
  std::string out;
  int threads = 0;
  bool resume = false;
};

int run_scene(const SceneCommandOptions& command) {
  if (command.threads < 0) throw InvalidInput("--threads", "must be >= 0 (0: all cores)");
  const ensembles::Scene scene = ensembles::read_scene_file(command.file);
  if (ensembles::is_root_rank()) ensembles::prepare_output_folder(command.out);
  ensembles::RunnerOptions runner;
  runner.threads = command.threads;
  runner.resume = command.resume;
  runner.label = "scene";
  runner.journal = (std::filesystem::path(command.out) / "rods.journal").string();

  const ensembles::SceneResult result = ensembles::solve_scene(scene, runner);
  if (!ensembles::is_root_rank()) return kExitSuccess;
  ensembles::write_scene(result, command.out);
  const std::size_t n = result.rods.size();
  std::cout << "scene " << command.file << ": " << n << " rods, " << scene.output.samples << " intervals each"
            << (scene.output.frames ? " with frames" : "") << "\n  converged " << result.converged << " of " << n
            << ", " << result.seconds << " s\n";
  std::size_t listed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ensembles::SceneRod& rod = result.rods[i];
    if (rod.status_name() == "converged" || rod.state == ensembles::TaskState::NotRun) continue;
    if (++listed > 10) continue;
    std::cout << "  rod " << i << ": " << rod.status_name()
              << (rod.state == ensembles::TaskState::Done ? " (" + to_string(rod.termination) + ")" : "")
              << (rod.error.empty() ? "" : ": " + rod.error) << '\n';
  }
  if (listed > 10) std::cout << "  ... and " << listed - 10 << " more (see rods.csv)\n";
  if (result.not_run > 0) {
    std::cout << "  interrupted: " << result.not_run << " rods not run; run again with --resume to finish\n";
    return kExitNotConverged;
  }
  // Complete: the journal has done its job.
  ensembles::remove_journal(runner.journal);
  std::cout << "  wrote " << command.out << "/{scene.vtp, scene.obj, rods.csv, report.json, scene.png}\n";
  return result.converged == static_cast<int>(n) ? kExitSuccess : kExitNotConverged;
}

}  // namespace

Command add_scene_command(CLI::App& app) {
  auto options = std::make_shared<SceneCommandOptions>();
  CLI::App* command = app.add_subcommand("scene", "solve every rod of a scene, write VTK, OBJ, CSV, JSON, PNG");
  command->add_option("FILE", options->file, "scene file (JSON, \"kind\": \"scene\")")->required();
  command->add_option("--out", options->out, "output folder")->required();
  command->add_option("--threads", options->threads, "OpenMP threads per rank (default 0: all cores)");
  command->add_flag("--resume", options->resume, "finish a run that was stopped, keeping the rods it finished");
  return {command, [options] { return run_reporting_errors(false, [&] { return run_scene(*options); }); }};
}

}  // namespace kirchhoff::cli
