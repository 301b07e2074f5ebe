#pragma once
/// \file
/// The roots of the cubic in z = cos(beta) that sets the rod's motion (CubicRoots), kept as
/// differences.

namespace kirchhoff {

/// The roots z1 <= z2 <= z3 of 2F(h - z)(1 - z^2) - (Mz - M3 z)^2 and what is derived from them,
/// kept as differences so that nothing is formed by cancellation (docs/closed-form.md: energy
/// and cubic, parameters). z3 is infinite when F = 0, so only the finite products F (z3 - .) are
/// kept.
template <class T>
struct CubicRoots {
  T z1;             ///< -1 <= z1 <= z0
  T z2;              ///< z0 <= z2 <= 1
  T z2_minus_z1;     ///< z2 - z1 >= 0
  T one_minus_z1;    ///< 1 - z1 >= 0
  T one_plus_z1;     ///< 1 + z1 >= 0
  T one_minus_z2;    ///< 1 - z2 >= 0
  T one_plus_z2;     ///< 1 + z2 >= 0
  T F_z3_minus_z1;   ///< F (z3 - z1) = 2 lambda^2
  T F_z3_minus_z2;   ///< F (z3 - z2) >= 0
  T F_z3_minus_one;  ///< F (z3 - 1) >= 0
  T F_z3_plus_one;   ///< F (z3 + 1)
  T m;              ///< parameter m = k^2 = (z2 - z1)/(z3 - z1)
  T m1;             ///< 1 - m = (z3 - z2)/(z3 - z1), from root differences
};

}  // namespace kirchhoff
