#pragma once
/// \file
/// What a problem file (docs/problem-format.md) poses, as read: a boundary-value problem with the
/// file's solver settings (ProblemSpec), or a closed-form evaluation (ClosedFormSpec). Every number
/// is a Decimal, so that a run at any precision receives every digit. The physics of a problem is
/// problem.hpp; the pipeline's options are solve_options.hpp; this header pairs the two.

#include <vector>

#include "kirchhoff/decimal.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/solve_options.hpp"

namespace kirchhoff {

/// The "solver" of a problem file: the pipeline's options and the working precision.
struct SolverSpec {
  SolveOptions options;     ///< the pipeline
  int precision_bits = 53;  ///< 53 double, 64 long double, 113 binary128, else MPFR
};

/// A problem as read from a file, with its solver settings.
struct ProblemSpec : Problem<Decimal> {
  SolverSpec solver;  ///< the file's "solver" object
};

/// A closed-form evaluation ("kind": "closed-form"): scaled integrals and initial angles.
struct ClosedFormSpec {
  RodSpec rod;                ///< the rod (its b)
  Decimal F;                  ///< |force|, scaled
  Decimal Mz;                 ///< moment along the force, scaled
  Decimal M3;                 ///< twisting moment, scaled
  Decimal P;                  ///< beta'(0)
  Decimal z0;                 ///< cos beta(0)
  Decimal alpha0;             ///< alpha(0), radians
  Decimal gamma0;             ///< gamma(0), radians
  std::vector<Decimal> s;     ///< arc lengths to evaluate at
  int precision_bits = 53;    ///< as in SolverSpec
};

}  // namespace kirchhoff
