#pragma once
/// \file
/// The tilt of d3(0) from Z, formed so that nothing cancels as d3(0) -> +-Z (ClosedFormRod's
/// energy and its phase start from it).

#include <cmath>

#include "kirchhoff/closed_form/rod_state.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// The tilt of d3(0) from Z and what it sets: z0, 1 - z0, 1 + z0, sin^2(beta0), sin(beta0) and
/// q0 = Mz - M3 z0 = alpha'(0) sin^2(beta0). For |z0| > 1/2 with sin(beta0) given, the small
/// complement is sin^2 / (1 +- |z0|) (a few ulps relative), z0 is taken back from it (so that
/// z0 and 1 -+ z0 agree to one rounding at any precision: the weak-force position divides their
/// disagreement by F), and q0 = (Mz -+ M3) +- M3 (1 -+ z0), so that none loses digits as
/// d3 -> +-Z; elsewhere by subtraction, as from z0 alone.
template <class T>
struct InitialTilt {
  T z0, one_minus_z0, one_plus_z0, sin2_beta0, sin_beta0, q0;
};

template <class T>
InitialTilt<T> initial_tilt(const RodParameters<T>& p) {
  using std::sqrt;
  InitialTilt<T> t{p.z0, 1 - p.z0, 1 + p.z0, T(0), T(0), T(0)};
  const bool sin_given = p.sin_beta0 >= 0;
  if (sin_given && p.z0 > T(0.5)) {
    t.sin2_beta0 = p.sin_beta0 * p.sin_beta0;
    t.one_minus_z0 = t.sin2_beta0 / t.one_plus_z0;
    t.z0 = 1 - t.one_minus_z0;
    t.one_plus_z0 = 1 + t.z0;
  } else if (sin_given && p.z0 < T(-0.5)) {
    t.sin2_beta0 = p.sin_beta0 * p.sin_beta0;
    t.one_plus_z0 = t.sin2_beta0 / t.one_minus_z0;
    t.z0 = t.one_plus_z0 - 1;
    t.one_minus_z0 = 1 - t.z0;
  } else {
    t.sin2_beta0 = t.one_minus_z0 * t.one_plus_z0;
  }
  t.sin_beta0 = sin_given ? p.sin_beta0 : T(sqrt(t.sin2_beta0));
  if (t.z0 > T(0.5))
    t.q0 = (p.Mz - p.M3) + p.M3 * t.one_minus_z0;
  else if (t.z0 < T(-0.5))
    t.q0 = (p.Mz + p.M3) - p.M3 * t.one_plus_z0;
  else
    t.q0 = p.Mz - p.M3 * t.z0;
  return t;
}

}  // namespace kirchhoff::detail
