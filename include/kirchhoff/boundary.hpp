#pragma once
/// \file
/// Boundary conditions as residual vectors over named unknowns (paper Sec. 3), one interface for
/// every kind of problem.hpp. A BoundaryProblem<D> is built from a typed Problem<D> (or a
/// Problem<Decimal>, converted by to_problem), validates it naming the field, and holds the data in the
/// working scalar D (scaled units: forces and moments divided by EI); residual<S>() evaluates in
/// S = D or in ceres::Jet<D, N> for exact derivatives. Each kind's start, placement and residual
/// is one model class (kinds/), selected from the problem's right end by the model table
/// (kinds/kind_models.hpp).
///
/// The frames (left, and right for clamped-clamped) are checked (1e-12) and replaced by the
/// nearest orthonormal pairs at the precision of D (frame.hpp), so that a rotation can match them.
///
/// This header includes the parts:
///   placed_rod.hpp        PlacedRod, the placement of the closed form in the global frame
///   rod_sample.hpp        RodSample, the solved rod in the units of the problem
///   validation.hpp        validate_rod and the finiteness checks naming the field
///   left_end_states.hpp   states_from_left_end: the rod from its left-end state and force
///   kinds/                one model per kind, and the model table kinds/kind_models.hpp
///   boundary_problem.hpp  BoundaryProblem<D>

#include "kirchhoff/boundary_problem.hpp"
#include "kirchhoff/kinds/kind_models.hpp"
#include "kirchhoff/left_end_states.hpp"
#include "kirchhoff/placed_rod.hpp"
#include "kirchhoff/rod_sample.hpp"
#include "kirchhoff/validation.hpp"
