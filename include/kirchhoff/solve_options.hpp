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
};
/// "simplex", "ceres", "polish".
std::string to_string(Stage stage);
/// Throws InvalidInput(field, ...) for a name other than simplex, ceres, polish.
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

/// The polish stage (Newton at the working precision).
struct PolishOptions {
  int max_iterations = 40;      ///< Newton steps
  int max_halvings = 12;        ///< halvings of a step that does not lower |r| before the stage stops
  double step_floor_ulps = 4;   ///< stop when every |dx_j| <= this many ulps of max(1, |x_j|)
};

/// Options of a solve (a problem file's "solver" object): the stages and their constants, each
/// with its default. validate() checks them; solve() calls it.
struct SolveOptions {
  std::vector<Stage> stages{Stage::Simplex, Stage::Ceres};  ///< each at most once, in order
  double tolerance = 1e-12;     ///< target for the residual norm (scaled units)
  int max_evaluations = 5000;   ///< per stage, residual evaluations (a Jacobian counts as one)
  SimplexOptions simplex;       ///< the simplex stage
  CeresStageOptions ceres;      ///< the ceres stage
  PolishOptions polish;         ///< the polish stage
  double divergence_bound = 1e8;  ///< |x_j| beyond this (scaled units) ends the solve as Diverged
  /// Compute the numerical rank of dr/dx at the result (2 n evaluations at the working precision):
  /// singular values above rank_threshold times the largest count.
  bool compute_rank = false;
  double rank_threshold = 1e-8;  ///< relative singular-value threshold of the rank

  /// Throws InvalidInput naming "solver.<field>" ("solver.stages[1]", "solver.polish.max_halvings").
  void validate() const;
};

}  // namespace kirchhoff
