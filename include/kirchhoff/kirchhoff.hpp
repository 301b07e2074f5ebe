#pragma once
/// \file
/// The whole public API of kirchhoff for double, long double and MPFR in one include.
///
///   scalar.hpp         scalar types (Mpfr), ScalarTraits, MpfrPrecisionGuard
///   decimal.hpp        numbers as written (Decimal): decimal text <-> scalars
///   problem.hpp        problems posed in code (Problem<T>, its kinds LoadedEnd, PositionEnd,
///                      PinnedEnd, ClampedEnd) or as written (Problem<Decimal> -> Problem<T>)
///   problem_spec.hpp   what a problem file poses: a problem with its solver settings (ProblemSpec)
///   boundary.hpp       BoundaryProblem<T>: the validated problem, its residual, the solved rod's
///                      samples (RodSample)
///   solve_options.hpp  SolveOptions, Stage, Termination
///   solver.hpp         solve<T>, SolveSummary
///   closed_form.hpp    ClosedFormRod<T>: the rod of given integrals at any arc length
///   accuracy.hpp       estimated correct digits of evaluations and solves
///   arclength.hpp      pseudo-arclength continuation of a branch of roots, folds located
///
/// IEEE binary128 is separate (<kirchhoff/binary128.hpp>): it needs libquadmath and GNU literals;
/// so is <kirchhoff/scalar_dispatch.hpp> (a precision chosen at run time), which includes it.
/// Headers under kirchhoff/detail are not API.

#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/arclength.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/elliptic.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/frame.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/problem_spec.hpp"
#include "kirchhoff/scalar.hpp"
#include "kirchhoff/shooting.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"
