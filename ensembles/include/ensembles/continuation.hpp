#pragma once
/// Pseudo-arclength continuation of one equilibrium in one parameter of its problem (the rod's
/// length, or a component of the right end's force or moment): the branch through the solution
/// of the problem's start, traced at any working precision, with folds located and passed and a
/// point at exactly each requested parameter value.
///
/// The branch lives in y = (x, u): the unknowns x (scaled units, as the solver's) and
/// u = (lambda - lambda0) / |to - lambda0|, the parameter lambda rescaled so that u runs from 0 to
/// 1 over the requested range. Arclength is measured in y. Each step predicts along the tangent
/// (the null vector of dG/dy continued from the previous one, by a minimum-norm solve that also
/// serves kinds with a family of roots, clamped-position), and corrects by minimum-norm Newton on
/// G(y) = 0 with tau . (y - y_predicted) = 0 (Keller). A step is accepted when Newton contracts
/// (each step at most half the previous one), the correction is at most `max_correction` of the
/// step and the tangent turned by at most `max_turn`; otherwise it is halved.

#include <string>
#include <vector>

#include "kirchhoff/problem_spec.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::ensembles {

/// The parameter a branch is traced in.
struct BranchParameter {
  enum class Quantity { Length, Force, Moment };
  Quantity quantity = Quantity::Length;
  int component = 0;           ///< x, y, z: 0, 1, 2 (force and moment)
  std::string name = "length"; ///< as on the command line: length, force_x, ..., moment_z
};

/// `length`, `force_x|y|z` or `moment_x|y|z`; throws InvalidInput("--param", ...) otherwise.
BranchParameter parse_branch_parameter(const std::string& name);

struct BranchOptions {
  BranchParameter parameter;
  Decimal to;               ///< where the branch should end (in the problem's units)
  std::vector<Decimal> at;  ///< parameter values that get a point exactly there
  int precision_bits = 53;  ///< working precision of every point
  /// The first point's solve (from the problem's start) and the tolerance on |G| of every point.
  SolveOptions solve;
  /// Arclength steps in y (see the file comment): first, largest and smallest.
  double initial_step = 0.01, max_step = 0.05, min_step = 1e-9;
  int max_steps = 10000;                ///< accepted and rejected steps together
  int max_corrector_iterations = 16;    ///< Newton iterations per point
  double max_correction = 0.25;         ///< |y_corrected - y_predicted| / step at most
  double max_turn = 0.3;                ///< radians between consecutive tangents at most
};

/// What a row of the branch is.
enum class BranchPointKind { Start, Step, At, Fold, End };
/// "start", "step", "at", "fold", "end".
const char* to_string(BranchPointKind kind);

struct BranchPoint {
  int step = 0;  ///< the continuation step that produced it (0: the start)
  BranchPointKind kind = BranchPointKind::Step;
  double parameter = 0;         ///< lambda, in the problem's units (exact for At and End rows)
  SolveStatus status = SolveStatus::NotConverged;  ///< Converged when |G| <= the tolerance
  double residual_norm = 0;     ///< |G| at the point (scaled units)
  std::vector<std::string> unknowns;       ///< every digit of the working precision
  std::vector<double> unknowns_double;     ///< the same, rounded
  /// The shooting baseline's residual (rk8pd at relative tolerance 1e-12, in double) at the
  /// point: the independent re-check; NaN where the integration fails.
  double shooting_residual_norm = 0;
  /// d lambda / ds there (sign: the direction of travel in the parameter; 0 at a fold).
  double parameter_slope = 0;
  int evaluations = 0;   ///< residual evaluations since the previous row
  double seconds = 0;    ///< since the trace began
};

struct Branch {
  BranchParameter parameter;
  std::vector<std::string> unknown_names;
  int precision_bits = 53;
  double from = 0, to = 0;          ///< the parameter's first and requested last value
  std::vector<BranchPoint> points;  ///< in the order traced
  bool reached = false;             ///< true when a point at exactly `to` was reached
  int folds = 0;                    ///< turning points of the parameter passed
  int steps = 0;                    ///< accepted steps
  int rejected_steps = 0;           ///< halvings
  std::vector<double> at_missed;    ///< requested values the branch did not cross
  std::string message;              ///< why it stopped
  double seconds = 0;
};

/// Traces the branch through the solution of `spec`'s start (solved with options.solve at the
/// working precision). Throws InvalidInput naming the option for a parameter the problem's kind
/// does not have, a `to` equal to the start's value, or a length <= 0. A start that does not
/// converge gives a branch with no points and `reached` false.
Branch trace_branch(const ProblemSpec& spec, const BranchOptions& options);

/// DIR/branch.csv (step, point, param, status, residual_norm, one column per unknown,
/// shooting_residual_norm, parameter_slope, evaluations, seconds) and DIR/branch.png (each unknown
/// against the parameter), each written atomically.
void write_branch(const Branch& branch, const std::string& folder);

}  // namespace kirchhoff::ensembles
