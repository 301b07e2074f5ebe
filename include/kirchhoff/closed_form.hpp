#pragma once
/// \file
/// The closed-form static Kirchhoff rod (Shu & Weber, Sec. 2; the formulas the paper leaves out,
/// with their derivations: docs/closed-form.md). The header to include; its parts are in
/// closed_form/ (the state types, the weak-force policy, the cubic's roots, the class and its
/// set-up, the phase and the frame, the position, the quadrature cross-checks).
///
/// Scaled units: lengths as given, force and moments divided by EI, b = muJ/EI = 1/(1 + nu).
/// The reference frame XYZ has Z along the (constant) force and its origin at s = 0. Euler angles
/// are z-y-z: (d1 d2 d3) = Rz(alpha) Ry(beta) Rz(gamma), z = cos(beta).
/// Inputs are the integrals F >= 0, Mz, M3, the initial rate P = beta'(0) and the initial angles
/// z0 = cos(beta0), alpha0, gamma0 (and sin(beta0) beside z0 where the caller knows it better:
/// near z0 = +-1). The energy H and the cubic's roots follow from them.
///
/// Every state is O(1) work at any s (no integration from 0): one sn/cn/dn and one Carlson loop.

#include "kirchhoff/closed_form/cubic_roots.hpp"
#include "kirchhoff/closed_form/initialise.hpp"
#include "kirchhoff/closed_form/phase_and_frame.hpp"
#include "kirchhoff/closed_form/position.hpp"
#include "kirchhoff/closed_form/quadrature_checks.hpp"
#include "kirchhoff/closed_form/rod.hpp"
#include "kirchhoff/closed_form/rod_state.hpp"
#include "kirchhoff/closed_form/weak_force.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {
// Compiled once in src/instantiations.cpp (Binary128: binary128.hpp); ceres::Jet instantiates
// where it is used.
extern template class ClosedFormRod<double>;
extern template class ClosedFormRod<long double>;
extern template class ClosedFormRod<Mpfr>;
}  // namespace kirchhoff
