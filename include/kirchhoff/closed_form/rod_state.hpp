#pragma once
/// \file
/// The closed-form rod's data: the integrals and initial angles it is given (RodParameters) and
/// its state at an arc length (RodState). Scaled units, XYZ with Z along the force
/// (closed_form.hpp).

#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// The constants of the motion and the initial data, in scaled units.
template <class T>
struct RodParameters {
  T twist_ratio;  ///< b > 0
  T F;            ///< |force| >= 0
  T Mz;           ///< M . e_Z
  T M3;           ///< M . d3
  T P;            ///< beta'(0)
  T z0;           ///< cos(beta0), in [-1, 1]
  T alpha0{0};     ///< alpha(0), radians
  T gamma0{0};     ///< gamma(0), radians
  /// sin(beta0) >= 0 where the caller knows it better than sqrt(1 - z0^2) does: z0 rounded by
  /// eps moves 1 - z0 by eps, so near z0 = +-1 the tilt from z0 alone is off by eps / sin(beta0)
  /// and alpha'(0) by eps / sin^2(beta0). < 0: not given (taken from z0). When given,
  /// |z0^2 + sin_beta0^2 - 1| <= 2^-16, else InvalidInput("sin_beta0").
  T sin_beta0{-1};
};

/// The state of the rod at arc length s, all vectors in XYZ.
template <class T>
struct RodState {
  T s;      ///< arc length
  T z;      ///< cos beta = d3 . e_Z
  T alpha;  ///< Euler angle alpha (z-y-z), radians, continuous in s
  T beta;   ///< Euler angle beta, in [0, pi]
  T gamma;  ///< Euler angle gamma, radians, continuous in s
  /// 1 - z, to a few ulps relative (a sum of non-negative root differences, never 1 - z by
  /// subtraction): what sets the shape where z is near 1 (the separatrix, z -> 1).
  T one_minus_z;
  T one_plus_z;        ///< 1 + z, the same way (what sets the shape near z = -1)
  Vec3<T> kappa;       ///< body components (kappa1, kappa2, kappa3) of eqn 2
  Vec3<T> d1;          ///< the frame: first director
  Vec3<T> d2;          ///< second director
  Vec3<T> d3;          ///< tangent, d3 = d1 x d2
  Vec3<T> M;           ///< internal moment, M = kappa1 d1 + kappa2 d2 + b kappa3 d3
  Vec3<T> R;           ///< centreline position, R(0) = 0
};

}  // namespace kirchhoff
