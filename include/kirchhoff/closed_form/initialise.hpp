#pragma once
/// \file
/// ClosedFormRod<T>'s constants, set once by the constructor: the checked and scaled parameters,
/// the energy and the cubic, its roots, the modulus, the phase u0, the constants of alpha and
/// gamma through Pi, the theta series of the fast MPFR path and the frame at s = 0
/// (docs/closed-form.md: energy and cubic, parameters, phase, turning points, alpha and gamma
/// through Pi, the separatrix).

#include <algorithm>
#include <array>
#include <cmath>

#include "kirchhoff/closed_form/phase_and_frame.hpp"
#include "kirchhoff/closed_form/rod.hpp"
#include "kirchhoff/detail/cubic_roots.hpp"
#include "kirchhoff/detail/initial_tilt.hpp"
#include "kirchhoff/elliptic.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

template <class T>
void ClosedFormRod<T>::initialise() {
  check_parameters();
  scale_integrals();
  const Cubic cubic = energy_and_cubic();
  if (cubic.c[2] == 0 && cubic.c[3] == 0) {  // F = 0 and M = 0: the straight, unstressed rod
    set_straight(cubic.tilt);
    return;
  }
  RootOffsets w = roots_about_z0(cubic);
  set_roots(cubic.tilt, w);
  set_top_pair(cubic, w);
  set_top_pair_near_separatrix(cubic, w);
  set_bottom(cubic.tilt, w);
  set_modulus();
  set_phase(cubic, w);
  const T nu = set_characteristics();
  set_complete_integrals();
  set_theta_series(nu);
  set_initial_frame();
}

template <class T>
void ClosedFormRod<T>::require(bool ok, const char* field, const char* what) {
  if (!ok) throw InvalidInput(field, what);
}

template <class T>
void ClosedFormRod<T>::check_parameters() {
  for (T* x : {&p_.twist_ratio, &p_.F, &p_.Mz, &p_.M3, &p_.P, &p_.z0, &p_.alpha0, &p_.gamma0, &p_.sin_beta0})
    *x = at_working_precision(*x);
  require(is_finite(p_.twist_ratio) && p_.twist_ratio > 0, "twist_ratio", "must be finite and > 0");
  require(is_finite(p_.F) && p_.F >= 0, "F", "must be finite and >= 0");
  require(is_finite(p_.Mz), "Mz", "must be finite");
  require(is_finite(p_.M3), "M3", "must be finite");
  require(is_finite(p_.P), "P", "must be finite");
  require(is_finite(p_.z0) && p_.z0 >= -1 && p_.z0 <= 1, "z0", "must be in [-1, 1]");
  require(is_finite(p_.alpha0), "alpha0", "must be finite");
  require(is_finite(p_.gamma0), "gamma0", "must be finite");
  // A check of a redundant input, not a tolerance of the result: loose (2^-16 in z0^2 + sin^2)
  // so that parameters made at p bits pass when raised to more (weak_force_position).
  using std::abs;
  const T& sb = p_.sin_beta0;
  require(is_finite(sb) && (sb < 0 || abs(p_.z0 * p_.z0 + sb * sb - 1) <= T(1.0 / 65536)), "sin_beta0",
          "must be < 0 (not given) or sin(beta0) = sqrt(1 - z0^2)");
  given_ = p_;
}

template <class T>
void ClosedFormRod<T>::scale_integrals() {
  // Scale invariance: the rod of (F c^2, M c, P c) at s / c is the rod of (F, M, P) at s, with
  // kappa and M times c and R over c. Integrals far from 1 are brought near it by a power of two
  // (exact), so that the cubic's terms, of degree up to 4 in that size, neither overflow nor
  // underflow in double (F = 1e300 or all integrals 1e-300 would otherwise give no modulus).
  const double size = std::max({std::sqrt(to_double(p_.F)), std::abs(to_double(p_.Mz)),
                                std::abs(to_double(p_.M3)), std::abs(to_double(p_.P))});
  const int exponent = size > 0 ? std::ilogb(size) : 0;
  if (std::abs(exponent) > 64) {
    scale_ = T(std::ldexp(1.0, exponent));
    p_.F = p_.F / scale_ / scale_;
    p_.Mz /= scale_;
    p_.M3 /= scale_;
    p_.P /= scale_;
  }
}

template <class T>
typename ClosedFormRod<T>::Cubic ClosedFormRod<T>::energy_and_cubic() {
  const T &F = p_.F, &Mz = p_.Mz, &M3 = p_.M3, &P = p_.P, &z0 = p_.z0, &b = p_.twist_ratio;
  A_ = (Mz - M3) / 2;
  B_ = (Mz + M3) / 2;
  const detail::InitialTilt<T> tilt = detail::initial_tilt(p_);
  p_.z0 = tilt.z0;  // z0 consistent with sin(beta0) when that is given (z0 is a reference to it)
  const T &sin2_beta0 = tilt.sin2_beta0, &q0 = tilt.q0;
  // alpha'(0) = q0 / sin^2(beta0); at z0 = +-1 only the removable part is left.
  T alpha_rate0;
  if (sin2_beta0 > 0) {
    alpha_rate0 = q0 / sin2_beta0;
  } else {
    const bool top = z0 > 0;
    require((top ? A_ : B_) == 0, "Mz",
            "must equal M3 (z0 = 1) or -M3 (z0 = -1): d3 is along Z, so M . e_Z = M . d3");
    alpha_rate0 = top ? T(B_ / 2) : T(A_ / 2);
  }
  const T E0 = (P * P + q0 * alpha_rate0) / 2;  // F (h - z0), the "kinetic" part of H
  H_ = E0 + M3 * M3 / (2 * b) + F * z0;
  // Q(w) = P(z0 + w) = 2F w^3 + c2 w^2 + c1 w + c0, with Q(0) = P^2 sin^2(beta0) exactly.
  return Cubic{tilt, E0,
               std::array<T, 4>{P * P * sin2_beta0, -4 * E0 * z0 - 2 * F * sin2_beta0 + 2 * q0 * M3,
                                -2 * E0 + 4 * F * z0 - M3 * M3, 2 * F}};
}

template <class T>
void ClosedFormRod<T>::set_straight(const detail::InitialTilt<T>& tilt) {
  using std::cos;
  using std::sin;
  CubicRoots<T>& r = roots_;
  const T& z0 = p_.z0;
  lambda_ = T(0);
  u0_ = T(0);
  r.z1 = r.z2 = z0;
  r.z2_minus_z1 = T(0);
  r.one_minus_z1 = r.one_minus_z2 = tilt.one_minus_z0;
  r.one_plus_z1 = r.one_plus_z2 = tilt.one_plus_z0;
  r.F_z3_minus_z1 = r.F_z3_minus_z2 = r.F_z3_minus_one = r.F_z3_plus_one = T(0);
  r.m = T(0);
  r.m1 = T(1);
  // d3 = (cos alpha0 sin beta0, sin alpha0 sin beta0, z0)
  d30_ = Vec3<T>(cos(p_.alpha0) * tilt.sin_beta0, sin(p_.alpha0) * tilt.sin_beta0, z0);
  M0_ = Vec3<T>::Zero();
}

template <class T>
typename ClosedFormRod<T>::RootOffsets ClosedFormRod<T>::roots_about_z0(const Cubic& cubic) const {
  using std::sqrt;
  const std::array<T, 4>& c = cubic.c;
  const T &F = p_.F, &one_minus_z0 = cubic.tilt.one_minus_z0, &one_plus_z0 = cubic.tilt.one_plus_z0;
  RootOffsets w;
  // The root next to z0 first (bracketed, Q(-1 - z0) = -4B^2 <= 0, Q(1 - z0) = -4A^2 <= 0),
  // then the deflated quadratic 2F w^2 + e1 w + e0 by the cancellation-free formula.
  w.near_is_lower = c[1] > 0;
  // The direction of the sign change is known exactly; from the rounded Q at a bracket end it
  // is not (a root at z = -1 with B = 0, as on every clamped-pinned solution, has Q(lo) = +-eps).
  w.w_near = w.near_is_lower ? detail::bracketed_cubic_root<T>(c, -one_plus_z0, T(0), true)
                             : detail::bracketed_cubic_root<T>(c, T(0), one_minus_z0, false);
  const T e1 = c[2] + c[3] * w.w_near, e0 = c[1] + e1 * w.w_near;
  T disc = e1 * e1 - 4 * c[3] * e0;
  if (disc < 0) disc = T(0);
  const T sq = sqrt(disc);
  const T qq = (e1 > 0) ? T(-(e1 + sq) / 2) : T((sq - e1) / 2);
  T w_other;
  if (e1 > 0) {
    w_other = qq / c[3];
    w.F_w3 = F * e0 / qq;
  } else {
    w_other = (qq != 0) ? T(e0 / qq) : T(0);
    w.F_w3 = qq / 2;
  }
  w.F_w3_minus_other = sq / 2;
  if (w.near_is_lower) {
    w.w1 = w.w_near;
    w.w2 = w_other < 0 ? T(0) : (w_other > one_minus_z0 ? one_minus_z0 : w_other);
  } else {
    w.w2 = w.w_near;
    w.w1 = w_other > 0 ? T(0) : (w_other < -one_plus_z0 ? T(-one_plus_z0) : w_other);
  }
  return w;
}

template <class T>
void ClosedFormRod<T>::set_roots(const detail::InitialTilt<T>& tilt, const RootOffsets& w) {
  using std::abs;
  CubicRoots<T>& r = roots_;
  const T& F = p_.F;
  r.z1 = p_.z0 + w.w1;
  r.z2 = p_.z0 + w.w2;
  r.z2_minus_z1 = w.w2 - w.w1;
  r.one_minus_z1 = tilt.one_minus_z0 - w.w1;
  r.one_plus_z2 = tilt.one_plus_z0 + w.w2;
  if (w.near_is_lower) {
    r.F_z3_minus_z2 = w.F_w3_minus_other;
    r.F_z3_minus_z1 = w.F_w3_minus_other + F * r.z2_minus_z1;
  } else {
    r.F_z3_minus_z1 = w.F_w3_minus_other;
    // F (z3 - z2) = F (z3 - z1) - F (z2 - z1), or F w3 - F w2 when that cancels less (z3, z2
    // both near z0, as for a nearly straight rod along the force: m1 ~ P^2).
    r.F_z3_minus_z2 = (abs(F * w.w2) * 2 < abs(w.F_w3)) ? T(w.F_w3 - F * w.w2)
                                                        : T(w.F_w3_minus_other - F * r.z2_minus_z1);
    if (r.F_z3_minus_z2 < 0) r.F_z3_minus_z2 = T(0);
  }
  r.F_z3_plus_one = w.F_w3 + F * tilt.one_plus_z0;
}

template <class T>
void ClosedFormRod<T>::set_top_pair(const Cubic& cubic, const RootOffsets& w) {
  CubicRoots<T>& r = roots_;
  const T& F = p_.F;
  const T& one_minus_z0 = cubic.tilt.one_minus_z0;
  const T direct_top = one_minus_z0 - w.w2, direct_F_z3 = w.F_w3 - F * one_minus_z0;
  const T product = 2 * A_ * A_ / r.one_minus_z1;
  if (F * direct_top <= direct_F_z3 && direct_F_z3 > 0) {
    r.F_z3_minus_one = direct_F_z3;
    r.one_minus_z2 = product / direct_F_z3;
  } else {
    r.one_minus_z2 = direct_top > 0 ? direct_top : T(0);
    r.F_z3_minus_one = direct_top > 0 ? T(product / direct_top) : direct_F_z3;
  }
}

template <class T>
void ClosedFormRod<T>::set_top_pair_near_separatrix(const Cubic& cubic, RootOffsets& w) {
  // Near the separatrix (z2, z3 -> 1, m1 -> 0) the pair is a near-double root of Q, which the
  // expansion about z0 rounds by eps |Q| ~ eps |M|^2 at z = 1, where Q(1) = -(Mz - M3)^2: 1 - z2
  // and z3 - 1 would move by eps |M| / |Mz - M3|. Q about z = 1 (separatrix_pair) keeps them to
  // the conditioning of the inputs. Used for m1 = (x + y)/(t1 + y) < 1/32 (x = 1 - z2, y = z3 - 1,
  // t1 = 1 - z1), where it is the more accurate; for larger m1 the pair is no near-double root and
  // the terms of x - y, of order |M|^2 / t1, cancel as much as the expansion about z0 loses.
  CubicRoots<T>& r = roots_;
  const T &F = p_.F, &Mz = p_.Mz, &M3 = p_.M3, &z0 = p_.z0;
  const T& one_minus_z0 = cubic.tilt.one_minus_z0;
  if (!(F > 0 && 32 * (F * r.one_minus_z2 + r.F_z3_minus_one) < F * r.one_minus_z1 + r.F_z3_minus_one)) return;
  const detail::TopPair<T> top =
      detail::separatrix_pair<T>(F, T(Mz - M3), T(cubic.E0 - F * one_minus_z0), M3, r.one_minus_z1);
  // z2 - z0 from the expansion about z0 where z0 is nearer to z2 than 1 is (P -> 0 there).
  if (w.near_is_lower || w.w2 >= top.one_minus_z2) {
    const bool above_z0 = top.one_minus_z2 <= one_minus_z0;  // z2 >= z0, to rounding
    r.one_minus_z2 = above_z0 ? top.one_minus_z2 : one_minus_z0;
    r.F_z3_minus_one = top.F_z3_minus_one;
    w.w2 = above_z0 ? T(one_minus_z0 - top.one_minus_z2) : T(0);
  } else {
    r.one_minus_z2 = one_minus_z0 - w.w2;
    r.F_z3_minus_one = 2 * A_ * A_ / (r.one_minus_z1 * r.one_minus_z2);
  }
  r.z2 = z0 + w.w2;
  r.z2_minus_z1 = w.w2 - w.w1;
  r.one_plus_z2 = cubic.tilt.one_plus_z0 + w.w2;
  r.F_z3_minus_z2 = F * r.one_minus_z2 + r.F_z3_minus_one;
  r.F_z3_minus_z1 = F * r.one_minus_z1 + r.F_z3_minus_one;
  r.F_z3_plus_one = 2 * F + r.F_z3_minus_one;
}

template <class T>
void ClosedFormRod<T>::set_bottom(const detail::InitialTilt<T>& tilt, const RootOffsets& w) {
  CubicRoots<T>& r = roots_;
  const T direct = tilt.one_plus_z0 + w.w1;
  const T denom = r.one_plus_z2 * r.F_z3_plus_one;
  r.one_plus_z1 = (direct < T(0.5) && denom > 0) ? T(2 * B_ * B_ / denom) : direct;
  if (r.one_plus_z1 < 0) r.one_plus_z1 = T(0);
}

template <class T>
void ClosedFormRod<T>::set_modulus() {
  using std::sqrt;
  CubicRoots<T>& r = roots_;
  r.m = p_.F * r.z2_minus_z1 / r.F_z3_minus_z1;
  r.m1 = r.F_z3_minus_z2 / r.F_z3_minus_z1;
  lambda_ = sqrt(r.F_z3_minus_z1 / 2);
  modulus_ = EllipticModulus<T>(r.m, r.m1, with_position_);
  // Removable poles: z2 = 1 with A = 0 (or z1 = -1 with B = 0) is reached and passed through.
  signed_at_top_ = (is_zero(A_) && r.one_minus_z2 == 0);
  signed_at_bottom_ = (is_zero(B_) && r.one_plus_z1 == 0);
  bottom_sign_ = (p_.P > 0) ? T(-1) : T(1);
  if (r.one_minus_z2 == 0) A_ = T(0);  // consistent to rounding: 4A^2 = 2F(1-z1)(1-z2)(z3-1)
  if (r.one_plus_z1 == 0) B_ = T(0);
}

template <class T>
void ClosedFormRod<T>::set_phase(const Cubic& cubic, const RootOffsets& w) {
  using std::abs;
  using std::sqrt;
  const CubicRoots<T>& r = roots_;
  const std::array<T, 4>& c = cubic.c;
  const T &P = p_.P, &sin2_beta0 = cubic.tilt.sin2_beta0;
  // Phase: sn^2(u0) = (z0 - z1)/(z2 - z1); u0 > 0 when z'(0) = -sin(beta0) P > 0. At P = 0, z0 is
  // a root itself: u0 = 0 (z0 = z1) or K (z0 = z2) exactly, with no rounding choosing.
  // z0 at the double root z2 = z3 (the fixed point of the separatrix: the straight rod along
  // the force, or a helix on it): z stays at z0 for all s, and u0 would be infinite.
  stationary_ = !modulus_.periodic() && w.w2 == 0 && r.z2_minus_z1 > 0;
  if (stationary_ || !(r.z2_minus_z1 > 0)) {
    u0_ = T(0);
    return;
  }
  const T sin2 = -w.w1 / r.z2_minus_z1, cos2 = w.w2 / r.z2_minus_z1;
  // u0 is analytic in P through P = 0 (z0 a turning point), but sqrt(sin2) (z0 at z1) and
  // RF's x-derivative at cos2 = 0 (z0 at z2) are not, and ceres::Jet derivatives through them
  // would be NaN or 0 (a solve stuck at P = 0). Where the root next to z0 is still w_near:
  // Q(w_near) = 0 gives |w_near| = P^2 sin^2(beta0) / |D|, D = c1 + c2 w_near + c3 w_near^2, so
  // the root offset's square root is |P| times a smooth factor; at z2, u0 = -sign(P) (K - F(psi))
  // by sn(K - u) = cd(u), with F(psi) = sqrt(cos2) RF(m1 sin2, m1, m1 + m cos2). Same values.
  const T D = c[1] + (c[2] + c[3] * w.w_near) * w.w_near;
  const bool z0_at_z1 = w.near_is_lower && D > 0;
  const bool z0_at_z2 = !w.near_is_lower && D < 0 && w.w2 == w.w_near && modulus_.periodic();
  if (sin2_beta0 > 0 && (z0_at_z1 || z0_at_z2)) {
    const T root_per_P = sqrt(sin2_beta0 / abs(D * r.z2_minus_z1));  // sqrt(|w_near| / (z2 - z1)) / |P|
    if (z0_at_z1)
      u0_ = -P * root_per_P * detail::carlson_rf<T>(cos2, r.m1 + r.m * cos2, T(1));
    else
      u0_ = ((P > 0) ? T(-modulus_.K()) : modulus_.K()) +
            P * root_per_P * detail::carlson_rf<T>(r.m1 * sin2, r.m1, r.m1 + r.m * cos2);
  } else {
    const T F_phi0 = sqrt(sin2) * detail::carlson_rf<T>(cos2, r.m1 + r.m * cos2, T(1));
    u0_ = (P > 0) ? T(-F_phi0) : F_phi0;
  }
}

template <class T>
T ClosedFormRod<T>::set_characteristics() {
  using std::sqrt;
  const CubicRoots<T>& r = roots_;
  // Characteristics: 1 - z = (1 - z1)(1 - n1 sn^2), 1 + z = (1 + z1)(1 - n2 sn^2).
  one_minus_n1_ = r.one_minus_z2 / r.one_minus_z1;
  // I2 through Pi(n2), n2 = -nu = -(z2 - z1)/(1 + z1) <= 0. F + n2 (...) would cancel like |n2|
  // as z1 -> -1; A&S 17.7.15 maps it to N = (m + nu)/(1 + nu) in [m, 1) at the same amplitude,
  // with terms of one sign: Pi(n2) = c1 Pi(N) + c2 F + c3 atan(sqrt(nu N) sn cn / dn).
  const T nu = r.z2_minus_z1 / r.one_plus_z1;
  if (is_zero(nu)) {
    pi2_c1_ = pi2_c3_ = T(0);
    pi2_c2_ = T(1);
    N_ = one_minus_N_ = T(0);
  } else {
    const T m_nu = r.m + nu, one_nu = 1 + nu;
    N_ = m_nu / one_nu;
    one_minus_N_ = r.m1 / one_nu;
    pi2_c1_ = nu * r.m1 / (one_nu * m_nu);
    pi2_c2_ = r.m / m_nu;
    pi2_c3_ = sqrt(nu / (m_nu * one_nu));
    sqrt_nu_N_ = sqrt(nu * N_);
  }
  return nu;
}

template <class T>
void ClosedFormRod<T>::set_complete_integrals() {
  const bool with_N = !is_zero(B_) && !is_zero(pi2_c1_);
  if (!modulus_.periodic()) {
    cpl_pix1_ = cpl_pi2_ = T(0);
    return;
  }
  const std::array<T, 2> complete_rj =
      modulus_.complete_rj(std::array<T, 2>{!is_zero(A_) ? one_minus_n1_ : T(1), with_N ? one_minus_N_ : T(1)});
  cpl_pix1_ = complete_rj[0] / 3;
  // Complete Pi(n2) = c1 (K + N RJ(0, m1, 1, 1 - N)/3) + c2 K (the atan term is 0 at pi/2).
  cpl_pi2_ = pi2_c1_ * (modulus_.K() + N_ * complete_rj[1] / 3) + pi2_c2_ * modulus_.K();
}

template <class T>
void ClosedFormRod<T>::set_theta_series(const T& nu) {
  if (!(detail::use_fast_mpfr<T>() && modulus_.periodic() && !stationary_)) return;
  using Theta = ThetaIntegrals<T>;
  const CubicRoots<T>& r = roots_;
  // n1 - m = (z2 - z1)(z3 - 1) / ((1 - z1)(z3 - z1)) >= 0, from root differences.
  const T n1 = r.z2_minus_z1 / r.one_minus_z1;
  const typename Theta::Circular circular{n1, one_minus_n1_, T(n1 * r.F_z3_minus_one / r.F_z3_minus_z1), cpl_pix1_};
  const typename Theta::Negative negative{nu, cpl_pi2_};
  theta_ = Theta(modulus_, is_zero(A_) ? nullptr : &circular, is_zero(B_) ? nullptr : &negative);
}

template <class T>
void ClosedFormRod<T>::set_initial_frame() {
  phase0_ = phase(u0_);
  // M(0) and d3(0) for the position formulas.
  const RodState<T> s0 = stationary_ ? stationary_frame(T(0))
                                     : frame_state(T(0), p_.alpha0, height(phase0_.at_u), p_.gamma0, phase0_.at_u);
  M0_ = s0.M;
  d10_ = s0.d1;
  d20_ = s0.d2;
  d30_ = s0.d3;
}

}  // namespace kirchhoff
