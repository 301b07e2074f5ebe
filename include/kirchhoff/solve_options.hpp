#pragma once
/// \file
/// Options of the solve pipeline (solver.hpp): the stages as a typed list, every constant of each
/// stage with its default, and the termination reasons a stage or a solve reports. Plain data,
/// validated up front (SolveOptions::validate, Ceres style: a message naming "solver.<field>").

#include <string>
#include <vector>

namespace kirchhoff {

/// The stages, run in the given order on the unknowns.
enum class Stage {
  Simplex,  ///< Nelder-Mead on the cost |r|^2/2 (GSL nmsimplex2 in double before a derivative stage)
  Ceres,    ///< Levenberg-Marquardt on r with exact (Jet) derivatives, in double
  Polish,   ///< Newton (minimum-norm Gauss-Newton) at the working precision
  /// Homotopy from an easy problem to the given one, run only where the unknowns are not yet at a
  /// root (|r| in double above max(tolerance, continuation.corrector_tolerance): a fallback that
  /// never moves a converged result, nor one a later polish finishes at a higher precision): clamped-loaded and
  /// clamped-position from a short rod (length, and chord), clamped-pinned and clamped-clamped
  /// from the straight rod (right end); in
  /// double, secant predictor and Levenberg-Marquardt corrector with step control.
  Continuation,
  /// Multiple shooting: [0, L] cut into segments, the state at each interior node (position,
  /// rotation vector of the frame, moment) unknowns beside the problem's own, each segment by the
  /// closed form from its node, Levenberg-Marquardt with exact (Jet) derivatives on the matching
  /// conditions and the problem's end residual, in double; returns the problem's unknowns. Like
  /// continuation, run only where the unknowns are not yet at a root.
  MultipleShooting,
  /// Restarts: the local stages (simplex, ceres, in double) from further starts scattered about
  /// the solve's start (RestartOptions), until one converges. Like continuation, run only where
  /// the unknowns are not yet at a root: the last resort of the default pipeline, for the starts
  /// that end in a local minimum of |r| (clamped-position's straight-rod start sits at the pole
  /// z = 1 of its unknowns, where Mz = M3).
  Restarts,
};
/// Every stage, in the order of the stage table (src/solver/stage_table.cpp).
const std::vector<Stage>& all_stages();
/// The stage's name in a problem file and on the command line: "simplex", "ceres", "polish",
/// "continuation", "multiple-shooting", "restarts".
std::string to_string(Stage stage);
/// One line on what the stage does.
std::string stage_description(Stage stage);
/// The stage of that name (to_string); throws InvalidInput(field, ...) naming every stage for any
/// other name.
Stage stage_from_string(const std::string& name, const std::string& field = "solver.stages");

/// Why a stage or a solve stopped.
enum class Termination {
  Converged,       ///< |r| <= tolerance (a stage: its cost target reached)
  MaxEvaluations,  ///< the evaluation budget ran out above the tolerance
  Stalled,         ///< |r| stopped falling above the tolerance: a local minimum of |r| (see the
                   ///< gradient norm), or the rounding floor of the working precision
  NotEvaluable,    ///< the residual cannot be evaluated at the point reached (or at the start)
  Diverged,        ///< an unknown ran past divergence_bound, or the cost became infinite
};
/// "converged", "maximum-evaluations", "stalled", "not-evaluable", "diverged".
std::string to_string(Termination termination);

/// The simplex stage (Nelder-Mead).
struct SimplexOptions {
  double step_fraction = 0.1;   ///< initial step of unknown j: max(min_step, step_fraction |x_j|)
  double min_step = 0.05;       ///< scaled units
  double size_tolerance = 1e-6; ///< simplex diameter at which a simplex followed by another stage
                                ///< stops (a last simplex runs to the cost target or the budget)
};

/// The ceres stage (Levenberg-Marquardt in double, exact derivatives).
struct CeresStageOptions {
  double function_tolerance = 1e-30;   ///< ceres::Solver::Options, same meaning
  double gradient_tolerance = 1e-30;   ///< ceres::Solver::Options, same meaning
  double parameter_tolerance = 1e-17;  ///< relative step; below double's epsilon it never stops early
};

/// Stage::Continuation: the homotopy parameter t runs from its start to 1 (the given problem).
struct ContinuationOptions {
  /// clamped-loaded, clamped-position: the first rod is this fraction of the length long (t0); the others start
  /// at t = 0, the straight rod, whose unknowns are 0.
  double initial_fraction = 0.05;
  double initial_step = 0.05;  ///< first step in t
  double max_step = 0.25;      ///< largest step in t
  double min_step = 1e-6;      ///< a step halved below this ends the stage (stalled)
  int max_steps = 400;         ///< accepted and rejected steps
  /// Of all its correctors together (each at most 200) and the first problem's local solve (each
  /// stage at most SolveOptions::max_evaluations); 80000 = 400 steps of 200, what the steps allowed.
  int max_evaluations = 80000;
  /// |r| each intermediate corrector must reach (scaled units); the last one aims at the tolerance.
  double corrector_tolerance = 1e-9;
  /// A corrector that moves an unknown by more than max_jump (1 + |x_j|) from the predictor is
  /// rejected and the step halved: it would have jumped to another branch.
  double max_jump = 0.25;
};

/// Stage::MultipleShooting.
struct MultipleShootingOptions {
  /// Segments k of [0, L], each L / k long (1: single shooting, the ceres stage with its own
  /// gate); at most kMaxSegments. 2 converges as many basin-grid starts and random problems as 4
  /// or 8, at the least cost per evaluation.
  int segments = 2;
  static constexpr int kMaxSegments = 64;  ///< the largest `segments` accepted
  /// The stage runs only where |r| in double is above max(tolerance, at_root_tolerance): it never
  /// moves a converged result, nor one a later polish finishes at a higher precision.
  double at_root_tolerance = 1e-9;
};

/// Stage::Restarts. Start k of `starts` is x0_j + scale g_kj (1 + |x0_j|) about the solve's start
/// x0, g the standard normal deviates of one fixed-seed sequence (the same starts on every run,
/// thread and rank), scale 0.3 for the first third, 1 for the second, 3 for the rest: near first.
struct RestartOptions {
  int starts = 24;              ///< restart points, 1 to 1000
  int max_evaluations = 50000;  ///< of all its starts together (each start's stages: max_evaluations each)
  /// The stage runs only where |r| in double is above max(tolerance, at_root_tolerance), and a
  /// start's local stages aim at that.
  double at_root_tolerance = 1e-9;
};

/// The polish stage (Newton at the working precision).
struct PolishOptions {
  int max_iterations = 40;      ///< Newton steps
  int max_halvings = 12;        ///< halvings of a step that does not lower |r| before the stage stops
  double step_floor_ulps = 4;   ///< stop when every |dx_j| <= this many ulps of max(1, |x_j|)
};

/// Options of a solve (a problem file's "solver" object): the stages and their constants, each
/// with its default. validate() checks them; solve() calls it.
struct SolveOptions {
  /// Each at most once, in order. The default, the local stages, then the length/right-end
  /// homotopy where they fail, then restarts where that fails too, converges the most starts of
  /// the paper's example's basins and of random problems of the stage sets tried.
  std::vector<Stage> stages{Stage::Simplex, Stage::Ceres, Stage::Continuation, Stage::Restarts};
  double tolerance = 1e-12;     ///< target for the residual norm (scaled units)
  int max_evaluations = 5000;   ///< per stage, residual evaluations (a Jacobian counts as one)
  SimplexOptions simplex;       ///< the simplex stage
  CeresStageOptions ceres;      ///< the ceres stage
  PolishOptions polish;         ///< the polish stage
  ContinuationOptions continuation;  ///< the continuation stage
  MultipleShootingOptions multiple_shooting;  ///< the multiple-shooting stage
  RestartOptions restarts;      ///< the restarts stage
  /// Deflation (Farrell, Birkisson & Funke 2015): known roots (in the order of the unknowns,
  /// scaled units) that the simplex and ceres stages are pushed away from, by minimising
  /// m(x) r(x) with m(x) = prod_i (1 / |x - x_i|^2 + deflation_shift), so that a solve from
  /// the same start finds another root. The status is judged on r itself; polish and
  /// continuation ignore it.
  std::vector<std::vector<double>> deflated_roots;
  double deflation_shift = 1;  ///< sigma of the deflation factor (> 0)
  double divergence_bound = 1e8;  ///< |x_j| beyond this (scaled units) ends the solve as Diverged
  /// Compute the numerical rank of dr/dx at the result (2 n evaluations at the working precision):
  /// singular values above rank_threshold times the largest count.
  bool compute_rank = false;
  double rank_threshold = 1e-8;  ///< relative singular-value threshold of the rank

  /// Throws InvalidInput naming "solver.<field>" ("solver.stages[1]", "solver.polish.max_halvings").
  void validate() const;

  /// The evaluations stage `stage` may spend: restarts.max_evaluations, continuation.max_evaluations
  /// (their solves' stages each get at most max_evaluations), else max_evaluations.
  int budget(Stage stage) const;

  /// The cost |r|^2 / 2 (deflated where roots are) at or below which a stage has converged.
  double target_cost() const { return tolerance * tolerance / 2; }
};

}  // namespace kirchhoff
