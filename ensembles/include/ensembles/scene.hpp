#pragma once
/// Scenes of many rods (hair: strands clamped on a scalp): a scene file lists rods as problems
/// with defaults merged into each (docs/problem-format.md, "Scenes"); every rod is solved by the
/// ensemble runner (threads, MPI ranks, journal) and sampled at the density the scene asks for;
/// the outputs are scene.vtp (VTK XML PolyData), scene.obj, rods.csv, report.json and scene.png.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ensembles/runner.hpp"
#include "kirchhoff/problem_spec.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::ensembles {

/// What a scene asks to be computed for each rod ("output" of the scene file).
struct SceneOutput {
  /// Centreline intervals per rod: samples + 1 equally spaced points from s = 0 to s = L.
  int samples = 32;
  /// Also the directors d1, d2, d3 at every point (written as VTK point data).
  bool frames = false;
};
inline constexpr int kMaxSceneSamples = 100000;
/// At most this many points in a scene (rods x (samples + 1)): ~1 GB of positions, 4 with frames.
inline constexpr double kMaxScenePoints = 5e7;

struct Scene {
  std::vector<ProblemSpec> rods;  ///< defaults merged in, each validated
  SceneOutput output;
};

/// `rod` with `defaults` merged in: keys `rod` gives win, objects merged key by key (arrays and
/// numbers are replaced whole).
nlohmann::json merge_defaults(const nlohmann::json& defaults, const nlohmann::json& rod);

/// Reads a scene document (literal number texts kept: io::parse_json_keeping_number_text).
/// Throws InvalidInput naming the field: "rods", "output.samples", "rods[3].rod.length" (the
/// message adds "(from defaults)" when the value came from the defaults), "rods[3].solver" (a
/// rod has no solver of its own: the scene's is in defaults).
Scene parse_scene(const nlohmann::json& document);
/// The same from a file (InvalidInput("file", ...) when it cannot be read or is not JSON).
Scene read_scene_file(const std::filesystem::path& path);

/// One rod of a solved scene.
struct SceneRod {
  TaskState state = TaskState::NotRun;
  SolveStatus status = SolveStatus::Failed;
  Termination termination = Termination::NotEvaluable;
  int evaluations = 0;
  double residual_norm = 0;  ///< scaled units; NaN when not evaluable
  double seconds = 0;        ///< wall time of its task
  double length = 0;         ///< L, problem units
  std::array<double, 3> clamp{};  ///< the left end's position (problem units)
  std::string error;         ///< why the task failed (state Failed) or the rod has no shape
  /// samples + 1 points, 3 coordinates each (problem units), when the rod has a shape (it was
  /// solved and its unknowns are evaluable, converged or not); empty otherwise.
  std::vector<double> positions;
  /// With SceneOutput::frames: d1, d2, d3 at each point (9 numbers per point).
  std::vector<double> frames;
  bool has_shape() const { return !positions.empty(); }
  /// "converged", "not-converged", "failed" (the solve or the task) or "not-run".
  std::string status_name() const;
};

struct SceneResult {
  SceneOutput output;
  std::vector<SceneRod> rods;  ///< in the order of the scene file
  int converged = 0;
  int failed_tasks = 0;  ///< tasks that threw (recorded, never stopping the others)
  int not_run = 0;       ///< rods not started (interrupted run)
  double seconds = 0;    ///< the whole run (solves; the outputs not included)
};

/// Solves every rod (on every rank; the result is complete on rank 0 only).
SceneResult solve_scene(const Scene& scene, const RunnerOptions& runner);

/// The outputs in `folder` (rank 0): scene.vtp, scene.obj, rods.csv, report.json, scene.png.
void write_scene(const SceneResult& result, const std::string& folder);

}  // namespace kirchhoff::ensembles
