#pragma once
/// \file
/// The clamped-loaded kind's model (paper Sec. 3.1): its start, placement and residual.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kirchhoff/ivp.hpp"
#include "kirchhoff/kinds/rod_at_clamp.hpp"
#include "kirchhoff/placed_rod.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// clamped-loaded (Sec. 3.1): Z along the right-end force (along the right-end moment when the
/// force is zero), Y = Z x d3L, X = Y x Z; alpha0 = 0, gamma0 the angle from Y x d3L to d1L.
/// Unknowns M3, P = beta'(0); residual kappa(L) - kappa_bar(L) (eqn 18). Degenerate variant, d3L
/// parallel to Z: M3 = +-Mz is known, and the unknowns are the initial bending curvatures.
template <class D>
class LoadedModel {
 public:
  using End = LoadedEnd<D>;
  static constexpr bool unknowns_are_left_loads = false;
  static constexpr bool residual_needs_position = false;  ///< end_residual reads M and the frame only

  LoadedModel(const RodAtClamp<D>& rod, const End& end, const D& EI, double& /*frame_adjustment*/) {
    using std::atan2;
    using std::sqrt;
    force_ = end.force / EI;
    moment_ = end.moment / EI;
    const D F = sqrt(force_.squaredNorm()), Mn = sqrt(moment_.squaredNorm());
    const Vec3<D> Z = F > 0 ? Vec3<D>(force_ / F) : (Mn > 0 ? Vec3<D>(moment_ / Mn) : rod.d3);
    const Vec3<D> y = Z.cross(rod.d3);
    const D ny = sqrt(y.squaredNorm());
    degenerate_ = !(ny > 64 * ScalarTraits<D>::epsilon());
    const Vec3<D> Y = degenerate_ ? Vec3<D>(Z.cross(rod.d1).normalized()) : Vec3<D>(y / ny);
    axes_.col(0) = Y.cross(Z);
    axes_.col(1) = Y;
    axes_.col(2) = Z;
    F_ = F;
    Mz_ = moment_.dot(Z);
    z0_ = Z.dot(rod.d3);
    sin_beta0_ = ny;
    if (!degenerate_) gamma0_ = atan2(rod.d1.dot(Y), rod.d1.dot(Y.cross(rod.d3)));
  }
  const std::vector<std::string>& unknown_names() const { return End::unknown_names(degenerate_); }

  /// The straight-rod estimate of the left-end moment, M(0) = M_R + l d3L x F with the lever
  /// l = L; under a tension so strong that the rod turns into the force within a boundary layer
  /// (sqrt(F) L cos(beta0 / 2) > 100, beta0 the angle from F to d3L), the layer's lever
  /// l = 1 / (sqrt(F) cos(beta0 / 2)), which makes |P| = 2 sqrt(F) sin(beta0 / 2), the separatrix's.
  std::vector<D> default_start(const RodAtClamp<D>& rod) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    const D F = sqrt(force_.squaredNorm());
    D lever = rod.length;
    if (F > 0) {
      const D cos_half = sqrt(std::max<D>(D(0), (1 + rod.d3.dot(force_) / F) / 2));
      if (sqrt(F) * rod.length * cos_half > 100) lever = 1 / (sqrt(F) * cos_half);
    }
    const Vec3<D> guess = moment_ + lever * rod.d3.cross(force_);
    const D k1 = guess.dot(rod.d1), k2 = guess.dot(rod.d2);
    if (degenerate_) return {k1, k2};
    // P = beta'(0) = kappa1 sin(gamma0) + kappa2 cos(gamma0) (eqn 2 at s = 0, alpha0 = 0).
    const Vec3<D> Y = axes_.col(1);
    const D g0 = atan2(rod.d1.dot(Y), rod.d1.dot(Y.cross(rod.d3)));
    return {guess.dot(rod.d3), k1 * sin(g0) + k2 * cos(g0)};
  }

  template <class S>
  PlacedRod<S> place(const RodAtClamp<D>& rod, const S* x) const {
    using std::atan2;
    using std::sqrt;
    PlacedRod<S> placed;
    RodParameters<S>& p = placed.parameters;
    placed.axes = axes_.template cast<S>();
    p.F = cast<S>(F_);
    p.Mz = cast<S>(Mz_);
    if (!degenerate_) {
      p.z0 = cast<S>(z0_);
      p.sin_beta0 = cast<S>(sin_beta0_);
      p.alpha0 = S(0);
      p.gamma0 = cast<S>(gamma0_);
      p.M3 = x[0];
      p.P = x[1];
      return placed;
    }
    const Vec3<S> d1 = cast<S>(rod.d1), d2 = cast<S>(rod.d2), d3 = cast<S>(rod.d3);
    const Vec3<S> Z = placed.axes.col(2);
    // d3L = +-Z: M3 = +-Mz; the bending kappa1 d1 + kappa2 d2 sets beta'(0) and alpha0 through
    // d3'(0) = kappa x d3 = kappa2 d1 - kappa1 d2 = +-P (cos alpha0, sin alpha0, 0) in XYZ.
    const bool top = Z.dot(d3) > 0;
    p.z0 = top ? S(1) : S(-1);
    p.sin_beta0 = S(0);
    p.M3 = top ? p.Mz : S(-p.Mz);
    const Vec3<S> bend = placed.axes.transpose() * Vec3<S>(x[1] * d1 - x[0] * d2);
    p.P = sqrt(bend[0] * bend[0] + bend[1] * bend[1]);
    p.alpha0 = top ? atan2(bend[1], bend[0]) : atan2(-bend[1], -bend[0]);
    const Vec3<S> d1_xyz = placed.axes.transpose() * d1;
    const S psi = atan2(d1_xyz[1], d1_xyz[0]);
    // z0 = 1: d1 = Rz(alpha0 + gamma0) e1; z0 = -1: d1 = -Rz(alpha0 - gamma0) e1.
    p.gamma0 = top ? S(psi - p.alpha0) : S(p.alpha0 - psi - ScalarTraits<S>::pi());
    return placed;
  }

  /// kappa(L) - kappa_bar(L): kappa_i = M . d_i, kappa_3 = M . d3 / b, kappa_bar from M_R.
  template <class S>
  void end_residual(const RodAtClamp<D>& rod, const RodIvpState<S>& end, S* r) const {
    const Vec3<S> dM = end.M - cast<S>(moment_);
    r[0] = dM.dot(end.d1);
    r[1] = dM.dot(end.d2);
    r[2] = dM.dot(end.d3) / cast<S>(rod.twist_ratio);
  }

 private:
  Vec3<D> force_, moment_;  // scaled
  Mat3<D> axes_;            // the fixed X, Y, Z
  // What place() reads that the unknowns do not change: |F|, Mz = M_R . Z, and the tilt of d3L,
  // z0 = Z . d3L, sin(beta0) = |Z x d3L|, gamma0 (not degenerate).
  D F_, Mz_, z0_, sin_beta0_, gamma0_ = D(0);
  bool degenerate_ = false;
};

}  // namespace kirchhoff::detail
