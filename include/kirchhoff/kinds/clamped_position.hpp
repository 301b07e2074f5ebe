#pragma once
/// \file
/// The clamped-position kind's model (paper Sec. 3.2): its start, placement and residual.

#include <cmath>
#include <string>
#include <vector>

#include "kirchhoff/errors.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/kinds/rod_at_clamp.hpp"
#include "kirchhoff/placed_rod.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// clamped-position (Sec. 3.2): tension F given; unknowns Mz, M3, beta0, P. Y is fixed as the
/// normal of the plane of d3L and the chord R_R - R_L (d2L when they are parallel); Z is d3L
/// turned by -beta0 about Y. Residual R(L) - R_R (eqn 21): three equations in four unknowns.
template <class D>
class PositionModel {
 public:
  using End = PositionEnd<D>;
  static constexpr bool unknowns_are_left_loads = false;
  static constexpr bool residual_needs_position = true;

  PositionModel(const RodAtClamp<D>& rod, const End& end, const D& EI, double& /*frame_adjustment*/)
      : position_(end.position), tension_(end.tension / EI) {
    using std::sqrt;
    if (!(end.tension >= 0)) throw InvalidInput("tension", "must be >= 0");
    const Vec3<D> chord = position_ - rod.position;
    const Vec3<D> n = rod.d3.cross(chord);
    const D nn = sqrt(n.squaredNorm());
    axis_y_ = (nn > 1e-8 * sqrt(chord.squaredNorm())) ? Vec3<D>(n / nn) : rod.d2;
  }
  const std::vector<std::string>& unknown_names() const { return End::unknown_names(); }

  /// beta0 the angle from the chord to d3L, no moment, a small bending rate 1/(10 L).
  std::vector<D> default_start(const RodAtClamp<D>& rod) const {
    using std::atan2;
    using std::sqrt;
    const Vec3<D> chord = position_ - rod.position;
    const D beta0 = chord.squaredNorm() > 0 ? D(atan2(D(sqrt(rod.d3.cross(chord).squaredNorm())), rod.d3.dot(chord))) : D(0);
    return {D(0), D(0), beta0, D(D(1) / (10 * rod.length))};
  }

  template <class S>
  PlacedRod<S> place(const RodAtClamp<D>& rod, const S* x) const {
    using std::abs;
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    PlacedRod<S> placed;
    RodParameters<S>& p = placed.parameters;
    const Vec3<S> d1 = cast<S>(rod.d1), d3 = cast<S>(rod.d3);
    // beta0 wrapped to (-pi, pi]; beta0 < 0 is beta = -beta0 seen from alpha0 = pi.
    const S pi = ScalarTraits<S>::pi();
    S beta0 = x[2];
    const double turns = std::floor(to_double(beta0 / (2 * pi)) + 0.5);
    beta0 -= 2 * pi * S(turns);
    const Vec3<S> Y = cast<S>(axis_y_);
    const Vec3<S> across = Y.cross(d3);
    const Vec3<S> Z = cos(beta0) * d3 - sin(beta0) * across;
    placed.axes.col(0) = Y.cross(Z);
    placed.axes.col(1) = Y;
    placed.axes.col(2) = Z;
    p.F = cast<S>(tension_);
    p.Mz = x[0];
    p.M3 = x[1];
    p.P = x[3];
    p.z0 = cos(beta0);
    p.sin_beta0 = abs(sin(beta0));
    p.alpha0 = beta0 >= 0 ? S(0) : pi;
    // gamma0: from the frame (alpha0, |beta0|, 0) to d1L about d3L.
    const S ca = cos(p.alpha0), sa = sin(p.alpha0), cb = p.z0, sb = p.sin_beta0;
    const Vec3<S> e1 = placed.axes * Vec3<S>(ca * cb, sa * cb, -sb);
    const Vec3<S> e2 = placed.axes * Vec3<S>(-sa, ca, S(0));
    p.gamma0 = atan2(d1.dot(e2), d1.dot(e1));
    return placed;
  }

  template <class S>
  void end_residual(const RodAtClamp<D>& /*rod*/, const RodIvpState<S>& end, S* r) const {
    const Vec3<S> dR = end.R - cast<S>(position_);
    for (int i = 0; i < 3; ++i) r[i] = dR[i];
  }

 private:
  Vec3<D> position_;
  D tension_;  // scaled
  Vec3<D> axis_y_;
};

}  // namespace kirchhoff::detail
