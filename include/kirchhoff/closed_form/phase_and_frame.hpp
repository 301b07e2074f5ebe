#pragma once
/// \file
/// ClosedFormRod<T>'s phase and frame at u = lambda s + u0: the Jacobi values and the incomplete
/// integrals there from one Carlson loop (or the theta series), z and the square roots of 1 -+ z,
/// the rates of alpha and gamma, and alpha, beta, gamma, the directors, kappa and M
/// (docs/closed-form.md: alpha and gamma through Pi, the frame).

#include <array>
#include <cmath>

#include "kirchhoff/closed_form/rod.hpp"
#include "kirchhoff/detail/carlson.hpp"
#include "kirchhoff/detail/mpfr_fast.hpp"
#include "kirchhoff/elliptic.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

template <class T>
RodState<T> ClosedFormRod<T>::stationary_frame(const T& s) const {
  // sn^2 = 1, cn = 0 puts z at z2 = z0; dn = 0 (sech at u = infinity) makes beta' = 0.
  const JacobiValues<T> at_fixed_point{T(1), T(0), T(0)};
  const Height h = height(at_fixed_point);
  return frame_state(s, p_.alpha0 + alpha_rate(h) * s, h, p_.gamma0 + gamma_rate(h) * s, at_fixed_point);
}

template <class T>
typename ClosedFormRod<T>::Height ClosedFormRod<T>::height(const JacobiValues<T>& j) const {
  using std::sqrt;
  const CubicRoots<T>& r = roots_;
  const T sn2 = j.sn * j.sn, cn2 = j.cn * j.cn;
  Height h;
  h.z = (sn2 <= T(0.5)) ? T(r.z1 + r.z2_minus_z1 * sn2) : T(r.z2 - r.z2_minus_z1 * cn2);
  const T sqrt_delta = sqrt(r.z2_minus_z1);
  h.sqrt_one_minus_z = signed_at_top_ ? T(sqrt_delta * j.cn) : T(sqrt(r.one_minus_z2 + r.z2_minus_z1 * cn2));
  h.sqrt_one_plus_z = signed_at_bottom_ ? T(bottom_sign_ * sqrt_delta * j.sn) : T(sqrt(r.one_plus_z1 + r.z2_minus_z1 * sn2));
  return h;
}

template <class T>
typename ClosedFormRod<T>::Phase ClosedFormRod<T>::phase(const T& u) const {
  const CubicRoots<T>& r = roots_;
  Phase out;
  const ReducedJacobi<T> red = modulus_.reduce(u);
  out.at_u = red.at_u();
  const T &sn = red.at_r.sn, &cn = red.at_r.cn, &dn = red.at_r.dn;
  const T periods = T(static_cast<double>(red.period));
  if (theta_.active()) {
    const typename ThetaIntegrals<T>::Values th = theta_.at(red);
    out.D = th.D + 2 * periods * modulus_.D();
    out.pix1 = !is_zero(A_) ? T(th.pix + 2 * periods * cpl_pix1_) : T(0);
    out.pi2 = !is_zero(B_) ? T(th.pi + 2 * periods * cpl_pi2_) : T(0);
    return out;
  }
  const T sn3 = sn * sn * sn;
  const T cn2 = cn * cn;
  const T p1 = (r.one_minus_z2 + r.z2_minus_z1 * cn2) / r.one_minus_z1;  // 1 - n1 sn^2
  const T pN = one_minus_N_ + N_ * cn2;  // 1 - N sn^2, a sum of non-negative terms
  const bool need1 = !is_zero(A_), need2 = !is_zero(B_), with_N = need2 && !is_zero(pi2_c1_);
  // rj = RJ(cn^2, dn^2, 1, p) for p = 1 (RD: the position's D), p1 and pN; p = 1 stands in for one
  // not needed. Without the position the loop carries two RJ, not three (less work per state);
  // it may then stop a pass sooner, so the state agrees with the full one to rounding only.
  std::array<T, 3> rj;
  if (with_position_) {
    rj = detail::carlson_rf_rj<T, 3>(cn2, dn * dn, T(1), {T(1), need1 ? p1 : T(1), with_N ? pN : T(1)}).rj;
  } else {
    const auto v = detail::carlson_rf_rj<T, 2>(cn2, dn * dn, T(1), {need1 ? p1 : T(1), with_N ? pN : T(1)});
    rj = {T(0), v.rj[0], v.rj[1]};
  }
  const T D_complete = modulus_.periodic() ? modulus_.D() : T(0);
  out.D = with_position_ ? T(sn3 * rj[0] / 3 + 2 * periods * D_complete) : T(0);
  out.pix1 = need1 ? T(sn3 * rj[1] / 3 + 2 * periods * cpl_pix1_) : T(0);
  if (need2) {
    using std::atan;
    // Pi(n2; am u) = 2 j Pi(n2) + c1 Pi(N; phi_r) + c2 F(phi_r) + c3 atan(sqrt(nu N) sn cn / dn).
    const T pi_N = with_N ? T(red.r + N_ * sn3 * rj[2] / 3) : T(0);
    const T turn = is_zero(pi2_c3_) ? T(0) : T(pi2_c3_ * detail::fast_atan(T(sqrt_nu_N_ * sn * cn / dn)));
    out.pi2 = 2 * periods * cpl_pi2_ + pi2_c1_ * pi_N + pi2_c2_ * red.r + turn;
  } else {
    out.pi2 = T(0);
  }
  if constexpr (IsJet<T>::value) {
    // At r = +-K exactly (cn = 0: a rod starting at the turning point z2, P = 0), RJ(cn^2, ...)
    // has an infinite x-derivative times d(cn^2) = 0, and the Carlson loop holds an argument that
    // is exactly 0 constant: each J = int_0^r sn^2 / (1 - n sn^2) du = sn^3 RJ(.., 1 - n sn^2) / 3
    // misses (dr -+ dK) / (1 - n), its integrand at sn^2 = 1 times the Jet of r -+ K (value 0).
    if (cn.a == 0 && modulus_.periodic()) {
      T offset = red.r - ((red.r > 0) ? modulus_.K() : T(-modulus_.K()));
      offset.a = 0;
      if (with_position_) out.D += offset;
      if (need1) out.pix1 += offset / one_minus_n1_;
      if (with_N) out.pi2 += pi2_c1_ * N_ * offset / one_minus_N_;
    }
  }
  return out;
}

template <class T>
T ClosedFormRod<T>::alpha_rate(const Height& h) const {
  // (Mz - M3 z)/(1 - z^2) = A/(1 - z) + B/(1 + z); a zero coefficient drops its pole.
  T rate(0);
  if (!is_zero(A_)) rate += A_ / (h.sqrt_one_minus_z * h.sqrt_one_minus_z);
  if (!is_zero(B_)) rate += B_ / (h.sqrt_one_plus_z * h.sqrt_one_plus_z);
  return rate;
}

template <class T>
T ClosedFormRod<T>::gamma_rate(const Height& h) const {
  T rate = (1 / p_.twist_ratio - 1) * p_.M3;
  if (!is_zero(A_)) rate -= A_ / (h.sqrt_one_minus_z * h.sqrt_one_minus_z);
  if (!is_zero(B_)) rate += B_ / (h.sqrt_one_plus_z * h.sqrt_one_plus_z);
  return rate;
}

template <class T>
RodState<T> ClosedFormRod<T>::frame_state(const T& s, const T& alpha, const Height& h, const T& gamma,
                                          const JacobiValues<T>& j) const {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  RodState<T> st;
  st.s = s;
  st.z = h.z;
  st.one_minus_z = h.sqrt_one_minus_z * h.sqrt_one_minus_z;
  st.one_plus_z = h.sqrt_one_plus_z * h.sqrt_one_plus_z;
  st.alpha = alpha;
  st.gamma = gamma;
  const T sb = h.sqrt_one_minus_z * h.sqrt_one_plus_z, cb = h.z;
  st.beta = detail::fast_atan2(sb, cb);
  const auto [sa, ca] = detail::fast_sincos(alpha);
  const auto [sg, cg] = detail::fast_sincos(gamma);
  st.d1 = Vec3<T>(ca * cb * cg - sa * sg, sa * cb * cg + ca * sg, -sb * cg);
  st.d2 = Vec3<T>(-ca * cb * sg - sa * cg, -sa * cb * sg + ca * cg, sb * sg);
  st.d3 = Vec3<T>(ca * sb, sa * sb, cb);
  // alpha' sin(beta) = A sqrt((1+z)/(1-z)) + B sqrt((1-z)/(1+z)); beta' = -z'/sin(beta) with
  // z' = 2 (z2 - z1) lambda sn cn dn, each factor sqrt(z2 - z1) cn / sqrt(1 - z) etc. bounded.
  const CubicRoots<T>& r = roots_;
  T alpha_sinb(0);
  if (!is_zero(A_)) alpha_sinb += A_ * h.sqrt_one_plus_z / h.sqrt_one_minus_z;
  if (!is_zero(B_)) alpha_sinb += B_ * h.sqrt_one_minus_z / h.sqrt_one_plus_z;
  T beta_rate(0);
  if (r.z2_minus_z1 > 0) {
    const T sqrt_delta = sqrt(r.z2_minus_z1);
    const T top = signed_at_top_ ? T(1) : T(sqrt_delta * j.cn / h.sqrt_one_minus_z);
    const T bottom = signed_at_bottom_ ? bottom_sign_ : T(sqrt_delta * j.sn / h.sqrt_one_plus_z);
    beta_rate = -2 * lambda_ * j.dn * top * bottom;
  }
  const T kappa3 = p_.M3 / p_.twist_ratio;  // = alpha' cos(beta) + gamma' (eqn 2), exactly
  st.kappa = Vec3<T>(-alpha_sinb * cg + beta_rate * sg, alpha_sinb * sg + beta_rate * cg, kappa3);
  st.M = st.kappa[0] * st.d1 + st.kappa[1] * st.d2 + p_.M3 * st.d3;
  return st;
}

template <class T>
RodState<T> ClosedFormRod<T>::angles_and_frame(const T& s, const Phase& ph) const {
  const CubicRoots<T>& r = roots_;
  const Height h = height(ph.at_u);
  // I1 = int ds/(1 - z), I2 = int ds/(1 + z) (docs/closed-form.md: alpha and gamma through Pi).
  T A_I1(0), B_I2(0);
  if (!is_zero(A_))
    A_I1 = A_ * (s + r.z2_minus_z1 * (ph.pix1 - phase0_.pix1) / (lambda_ * r.one_minus_z1)) / r.one_minus_z1;
  if (!is_zero(B_)) {
    B_I2 = B_ * (ph.pi2 - phase0_.pi2) / (lambda_ * r.one_plus_z1);
  }
  const T alpha = p_.alpha0 + A_I1 + B_I2;
  const T gamma = p_.gamma0 + (1 / p_.twist_ratio - 1) * p_.M3 * s - A_I1 + B_I2;
  return frame_state(s, alpha, h, gamma, ph.at_u);
}

}  // namespace kirchhoff
