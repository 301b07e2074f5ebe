#pragma once
/// \file
/// ClosedFormRod<T>'s state at a scaled arc length with its position, by one of three routes:
/// across Z from M + R x F = M(0) and R_Z from E and D (the force not weak), the weak-force
/// regime (more bits in Mpfr, else a Taylor integration), and the helix of F = 0
/// (docs/closed-form.md: position, weak force and F = 0).

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "kirchhoff/closed_form/phase_and_frame.hpp"
#include "kirchhoff/closed_form/rod.hpp"
#include "kirchhoff/closed_form/weak_force.hpp"
#include "kirchhoff/detail/extra_bits.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

template <class T>
RodState<T> ClosedFormRod<T>::scaled_state(const T& s_in) const {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T s = at_working_precision(s_in);
  const CubicRoots<T>& r = roots_;
  if (straight()) {
    const Height h{p_.z0, sqrt(r.one_minus_z1), sqrt(r.one_plus_z1)};
    RodState<T> st = frame_state(s, p_.alpha0, h, p_.gamma0, JacobiValues<T>{T(0), T(1), T(1)});
    st.R = s * d30_;
    return st;
  }
  RodState<T> st;
  T RZ;
  if (stationary_) {
    st = stationary_frame(s);
    RZ = r.z2 * s;
  } else {
    // R_Z = z1 s + (z2 - z1)/lambda [D(am u) - D(am u0)]; across Z from M + R x F = M(0) below.
    const T u = lambda_ * s + u0_;
    // u reduced by 2K keeps no digit once |u| eps > K (and its period count overflows beyond).
    using std::abs;
    if (modulus_.periodic() && !(abs(u) * ScalarTraits<T>::epsilon() <= modulus_.K()))
      throw InvalidInput("s", "lambda |s| is beyond K / epsilon (more than 2^" +
                                  std::to_string(ScalarTraits<T>::bits() - 1) +
                                  " periods): no digit of the phase is left at this precision");
    const Phase ph = phase(u);
    st = angles_and_frame(s, ph);
    RZ = with_position_ ? T(r.z1 * s + r.z2_minus_z1 * (ph.D - phase0_.D) / lambda_) : T(0);
  }
  if (p_.F > 0 && (position_from_moment_ || !weak_force_regime(p_.F, T(sqrt(M0_.squaredNorm())), s))) {
    st.R = with_position_ ? Vec3<T>((st.M[1] - M0_[1]) / p_.F, (M0_[0] - st.M[0]) / p_.F, RZ) : Vec3<T>::Zero();
  } else if (p_.F > 0) {
    // Weak force: (M(0) - M(s))/F would lose log10(|M|/(F max(1, |s|))) digits.
    st.R = weak_force_position(s);
  } else {
    // F = 0: M is constant and d3 turns about it at the rate |M| (a helix), in closed form.
    const T w = sqrt(M0_.squaredNorm());
    const Vec3<T> n = M0_ / w;
    const T along = n.dot(d30_);
    const Vec3<T> across = d30_ - along * n;
    st.R = along * s * n + (sin(w * s) * across + (1 - cos(w * s)) * n.cross(d30_)) / w;
  }
  return st;
}

template <class T>
Vec3<T> ClosedFormRod<T>::weak_force_position(const T& s) const {
  // The other types integrate (at the working precision, O(|s| (|M| + lambda)) work); in Mpfr a
  // Taylor step costs 400 to 10^5 double steps (weak_force_step_limit), so more bits are cheaper.
  if constexpr (!std::is_same_v<T, Mpfr>) {
    return position_by_integration(s);
  } else {
    using std::abs;
    using std::max;
    using std::sqrt;
    // The bits (M(0) - M(s)) / F loses, and 32 guard bits: its rounding error ~ eps |M| / F
    // against R ~ max(1, |s|). (The frame's own error, ~ eps lambda |s|, is the same at both.)
    const T loss_ratio = sqrt(M0_.squaredNorm()) / (p_.F * max<T>(T(1), T(abs(s))));
    const double lost_bits = std::max(0.0, to_double(T(log2(loss_ratio))));
    if (!(lost_bits <= kMostExtraBits))
      throw InvalidInput("F", "the force is below the moment by more than 2^" + std::to_string(kMostExtraBits) +
                                  ": the weak-force position would need more extra bits than that");
    // p_ holds exact values: the same rod, more bits. Its z0 is exact there, and so are 1 -+ z0
    // by subtraction; sin(beta0), consistent with z0 only to p bits, would tilt the raised rod
    // by 2^-p, which (M(0) - M(s)) / F amplifies by |M| / F (2^-165 at 256 bits, F = 1e-30).
    RodParameters<T> exact = p_;
    exact.sin_beta0 = T(-1);
    return detail::at_extra_bits(static_cast<int>(std::ceil(lost_bits)) + 32, [&] {
      ClosedFormRod raised(exact, true);
      raised.position_from_moment_ = true;
      return raised.scaled_state(s).R;
    });
  }
}

template <class T>
Vec3<T> ClosedFormRod<T>::position_by_integration(const T& s) const {
  // For s < 0 the rod run backwards: sigma = -s, d1, -d2, -d3, -M and the force -F satisfy the
  // same equations (kappa changes sign with the direction of travel).
  using std::abs;
  using std::sqrt;
  const bool backwards = s < 0;
  const T sign = backwards ? T(-1) : T(1);
  const TaylorOptions options = capped_weak_force_options<T>(
      expected_taylor_steps(Vec3<T>(T(0), T(0), p_.F), M0_, p_.twist_ratio, s),
      [](const std::string& why) { throw InvalidInput("s", "the weak-force position to this s takes " + why); });
  const RodIvpState<T> start{Vec3<T>::Zero(), d10_, sign * d20_, sign * d30_, sign * M0_};
  TaylorIvp<T> ivp(Vec3<T>(T(0), T(0), sign * p_.F), p_.twist_ratio, options);
  try {
    return ivp.integrate(start, {backwards ? T(-s) : s})[0].R;
  } catch (const std::runtime_error& error) {  // the step cap reached, or the series overflowed
    throw InvalidInput("s", std::string("the weak-force position is not integrable to this s (at most ") +
                                std::to_string(options.max_steps) + " Taylor steps): " + error.what());
  }
}

}  // namespace kirchhoff
