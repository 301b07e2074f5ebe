#pragma once
/// Basins of convergence of the boundary matching: the solve pipeline run from every start of a
/// grid over two unknowns, the converged results grouped into equilibria (by unknowns and by
/// shape), each equilibrium polished once and re-checked by the shooting baseline.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ensembles/runner.hpp"
#include "kirchhoff/problem_spec.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::ensembles {

/// One varied unknown: `points` equally spaced values from `from` to `to`, both included.
struct BasinAxis {
  std::string unknown;  ///< as named in the problem's start
  double from = -2, to = 2;
  int points = 32;
  double value(int i) const { return points == 1 ? from : from + (to - from) * i / (points - 1); }
};

struct BasinOptions {
  std::array<BasinAxis, 2> axes;
  int precision_bits = 53;  ///< every start solved at this working precision
  SolveOptions solve;       ///< the stages and tolerances of each start
  RunnerOptions runner;
  /// Two converged results are one equilibrium when every unknown agrees to
  /// same_unknowns (1 + |x|), or the centrelines agree to same_shape L at 33 points.
  double same_unknowns = 1e-6;
  double same_shape = 1e-6;
  /// An equilibrium counts as re-checked when the shooting baseline's residual (rk8pd at
  /// relative tolerance 1e-12) at its unknowns is below this.
  double shooting_tolerance = 1e-6;
  /// After each start's solve, up to this many further solves from the same start with the
  /// roots found so far deflated (SolveOptions::deflated_roots; simplex and ceres stages): the
  /// catalogue of equilibria grows, the basins (first root per start) do not change.
  int deflations = 0;
  /// After the grid, each equilibrium's branch traced in the rod's length (trace_branch, at the
  /// working precision) from L down to L / 4; past a fold the branch comes back up, and every
  /// converged crossing of L on it is an equilibrium too, found where no start's basin lies.
  /// Serial on rank 0 (the same for any threads or ranks); the basins do not change.
  bool branches = false;
};

/// What one start became.
struct BasinStart {
  std::array<double, 2> start{};  ///< the varied unknowns' starting values
  TaskState state = TaskState::NotRun;
  SolveStatus status = SolveStatus::Failed;
  Termination termination = Termination::NotEvaluable;
  int evaluations = 0;       ///< all stages
  double residual_norm = 0;  ///< at the result (scaled units); NaN when not evaluable
  double seconds = 0;
  std::vector<std::string> unknowns;  ///< the result, every digit of the working precision
  int equilibrium = -1;               ///< its id; -1 when it did not converge
  /// Further roots found from this start by deflation (BasinOptions::deflations), in order.
  std::vector<std::vector<std::string>> deflated_roots;
  std::string error;                  ///< why the task failed (state Failed)
};

struct Equilibrium {
  int id = 0;  ///< rank in lexicographic order of the unknowns: the same for any grid or run
  std::vector<std::string> unknowns;  ///< polished, every digit of the working precision
  std::vector<double> unknowns_double;
  double residual_norm = 0;           ///< after the polish, scaled units
  double shooting_residual_norm = 0;  ///< the shooting baseline's residual at the unknowns
  bool checked_by_shooting = false;   ///< shooting_residual_norm < BasinOptions::shooting_tolerance
  double F = 0, Mz = 0, M3 = 0, H = 0;  ///< integrals, scaled units
  /// 1/2 ∫ (kappa1^2 + kappa2^2 + b kappa3^2) ds (energy / EI, 1/length), Simpson on 512 steps.
  double energy = 0;
  double max_curvature = 0;  ///< max sqrt(kappa1^2 + kappa2^2) over 513 samples, 1/length
  double share = 0;          ///< converged starts that reached it / all starts
  double mean_evaluations = 0;
  int starts = 0;            ///< starts that reached it
  int deflation_finds = 0;   ///< times deflation found it (from starts that reached another)
  int branch_finds = 0;      ///< crossings of L on the branches of the others (BasinOptions::branches)
  /// The centreline at 65 equally spaced points (problem units), for the gallery.
  std::vector<std::array<double, 3>> centreline;
};

struct BasinMap {
  std::array<BasinAxis, 2> axes;
  std::vector<std::string> unknown_names;
  int precision_bits = 53;
  std::vector<BasinStart> starts;  ///< row-major: index = i * axes[1].points + j
  std::vector<Equilibrium> equilibria;
  int converged = 0;
  int failed_tasks = 0;  ///< tasks that threw (recorded, never stopping the others)
  int not_run = 0;       ///< tasks not started (interrupted run)
  /// BasinOptions::branches: false when SIGINT stopped the tracing of branches part-way (the
  /// equilibria then lack what the rest would have found; --resume traces them all again).
  bool branches_complete = true;
  double seconds = 0;
};

/// Checks the axes against the problem (names among its unknowns, distinct, finite ranges,
/// points >= 1): throws InvalidInput naming the option ("--vary", "--grid").
void validate_basin(const ProblemSpec& spec, const BasinOptions& options);

/// Runs the map (on every rank; the result is complete on rank 0 only).
BasinMap map_basin(const ProblemSpec& spec, const BasinOptions& options);

/// One equilibrium at the unknowns (decimal text): polished at the working precision, then
/// described (integrals, energy, curvature, centreline) and re-checked by shooting in double.
Equilibrium describe_equilibrium(const ProblemSpec& spec, const BasinOptions& options,
                                 const std::vector<std::string>& unknowns);

/// The outputs: starts.csv, equilibria.json, basin.png, gallery.png in `folder` (rank 0).
void write_basin(const BasinMap& map, const std::string& folder);

}  // namespace kirchhoff::ensembles
