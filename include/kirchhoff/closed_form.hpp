#pragma once
/// The closed-form static Kirchhoff rod (Shu & Weber, Sec. 2; ../shared/CLOSED_FORM_NOTES.md).
///
/// Scaled units: lengths as given, force and moments divided by EI, b = muJ/EI = 1/(1 + nu).
/// The reference frame XYZ has Z along the (constant) force and its origin at s = 0. Euler angles
/// are z-y-z: (d1 d2 d3) = Rz(alpha) Ry(beta) Rz(gamma), z = cos(beta).
/// Inputs are the integrals F >= 0, Mz, M3, the initial rate P = beta'(0) and the initial angles
/// z0 = cos(beta0), alpha0, gamma0. The energy H and the cubic's roots follow from them.
///
/// Every state is O(1) work at any s (no integration from 0): one sn/cn/dn and one Carlson loop.

#include <vector>

#include "kirchhoff/elliptic.hpp"
#include "kirchhoff/errors.hpp"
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
  T alpha0{0};
  T gamma0{0};
};

/// The state of the rod at arc length s, all vectors in XYZ.
template <class T>
struct RodState {
  T s, z, alpha, beta, gamma;
  Vec3<T> kappa;       ///< body components (kappa1, kappa2, kappa3) of eqn 2
  Vec3<T> d1, d2, d3;  ///< the frame
  Vec3<T> M;           ///< internal moment, M = kappa1 d1 + kappa2 d2 + b kappa3 d3
  Vec3<T> R;           ///< centreline position, R(0) = 0
};

/// The roots of 2F(h - z)(1 - z^2) - (Mz - M3 z)^2 and the quantities derived from them, kept as
/// differences so that nothing is formed by cancellation. z3 is infinite when F = 0; the finite
/// products F (z3 - .) are kept instead.
template <class T>
struct CubicRoots {
  T z1, z2;            ///< -1 <= z1 <= z0 <= z2 <= 1
  T z2_minus_z1;       ///< z2 - z1
  T one_minus_z2;      ///< 1 - z2
  T one_plus_z1;       ///< 1 + z1
  T one_minus_z1;      ///< 1 - z1
  T one_plus_z2;       ///< 1 + z2
  T F_z3_minus_z1;     ///< F (z3 - z1) = 2 lambda^2
  T F_z3_minus_z2;     ///< F (z3 - z2)
  T F_z3_minus_one;    ///< F (z3 - 1) >= 0
  T F_z3_plus_one;     ///< F (z3 + 1)
};

template <class T>
class ClosedFormRod {
 public:
  /// Throws InvalidInput naming the parameter ("F", "twist_ratio", "z0", ...) for non-finite
  /// numbers, b <= 0, F < 0, |z0| > 1.
  explicit ClosedFormRod(const RodParameters<T>& parameters);

  /// The state at s (any real s; s < 0 continues the rod backwards).
  RodState<T> state(const T& s) const;
  /// States at many s, each O(1).
  std::vector<RodState<T>> states(const std::vector<T>& s) const;

  /// alpha(s), gamma(s) by adaptive Gauss-Kronrod quadrature of eqns 13, 14 (a cross-check).
  T alpha_by_quadrature(const T& s) const;
  T gamma_by_quadrature(const T& s) const;
  /// R(s) by quadrature of d3 built from the closed-form angles (a cross-check of R).
  Vec3<T> position_by_quadrature(const T& s) const;

  const RodParameters<T>& parameters() const { return p_; }
  const CubicRoots<T>& roots() const { return roots_; }
  /// H = (P^2 + M3^2/b + (Mz - M3 z0)^2/(1 - z0^2))/2 + F z0 (eqn 20 at s = 0).
  const T& energy() const { return H_; }
  /// lambda = sqrt(F (z3 - z1)/2); the argument of sn is u = lambda s + u0.
  const T& lambda() const { return lambda_; }
  const T& u0() const { return u0_; }
  const EllipticModulus<T>& modulus() const { return modulus_; }

 private:
  RodParameters<T> p_;
  CubicRoots<T> roots_;
  T H_, lambda_, u0_;
  EllipticModulus<T> modulus_;
};

}  // namespace kirchhoff
