#pragma once
/// \file
/// ClosedFormRod<T>: the class, its constructors and its states. Its parts are defined in the
/// headers beside this one (closed_form.hpp includes them all): the set-up of its constants
/// (initialise.hpp), the phase and the frame (phase_and_frame.hpp), the position
/// (position.hpp) and the quadrature cross-checks (quadrature_checks.hpp).

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "kirchhoff/closed_form/cubic_roots.hpp"
#include "kirchhoff/closed_form/rod_state.hpp"
#include "kirchhoff/detail/initial_tilt.hpp"
#include "kirchhoff/elliptic.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// The rod of given integrals (F, Mz, M3, H through P) and initial angles in closed form (paper
/// Sec. 2): z(s) = z1 + (z2 - z1) sn^2(lambda s + u0 | m), alpha and gamma through elliptic
/// integrals of the third kind, the frame, kappa, M and R, each O(1) at any s. Scaled units, XYZ
/// with Z along the force. Compiled for double, long double, Binary128 and Mpfr.
template <class T>
class ClosedFormRod {
 public:
  /// Throws InvalidInput naming the parameter ("F", "twist_ratio", "z0", ...) for non-finite
  /// numbers, b <= 0, F < 0, |z0| > 1, and InvalidInput("integrals", ...) for parameters whose
  /// terms over- or underflow T (no finite rod: |M|, |P| near sqrt of T's largest, b near 0).
  explicit ClosedFormRod(const RodParameters<T>& parameters);
  /// Without `with_position`, states leave R = 0 where it would come from M and R_Z (in the
  /// weak-force regime and at F = 0 it is still computed, and a rod coiled too far refused): no
  /// complete D, no D(am u) (its phase's Carlson loop carries two RJ, not three); everything else
  /// the same to rounding, within 64 eps (what a residual of the end frame and moment needs).
  ClosedFormRod(const RodParameters<T>& parameters, bool with_position);

  /// The state at s (any real s; s < 0 continues the rod backwards); every number finite, else
  /// InvalidInput("s", ...): s not finite, a phase with no digit left (|u| eps > K), a weak-force
  /// position past weak_force_step_limit, or a state that overflows T; in Mpfr InvalidInput("F")
  /// where the weak-force position would need more than 100000 extra bits.
  RodState<T> state(const T& s) const;
  /// States at many s, each O(1).
  std::vector<RodState<T>> states(const std::vector<T>& s) const;

  /// alpha(s), gamma(s) by adaptive Gauss-Legendre quadrature of eqns 13, 14 (a cross-check).
  T alpha_by_quadrature(const T& s) const;
  T gamma_by_quadrature(const T& s) const;  ///< the same for gamma
  /// R(s) by quadrature of d3 built from the closed-form angles (a cross-check of R).
  Vec3<T> position_by_quadrature(const T& s) const;

  const RodParameters<T>& parameters() const { return given_; }  ///< as given
  /// The power of two c by which the integrals were brought near 1 (1 unless sqrt(F), |Mz|, |M3|
  /// or |P| is beyond 2^+-64): roots(), energy(), lambda() and u0() are those of the rod of
  /// (F / c^2, Mz / c, M3 / c, P / c) in the arc length c s.
  const T& scale() const { return scale_; }
  const CubicRoots<T>& roots() const { return roots_; }        ///< of the cubic in z
  /// H = (P^2 + M3^2/b + (Mz - M3 z0)^2/(1 - z0^2))/2 + F z0 (eqn 20 at s = 0).
  const T& energy() const { return H_; }
  /// lambda = sqrt(F (z3 - z1)/2); the argument of sn is u = lambda s + u0.
  const T& lambda() const { return lambda_; }
  const T& u0() const { return u0_; }  ///< phase: z(0) = z0 and the sign of beta'(0) = P
  const EllipticModulus<T>& modulus() const { return modulus_; }  ///< m and 1 - m of sn
  /// True when states take their integrals from theta series (the fast MPFR engine, ThetaIntegrals).
  bool theta_series() const { return theta_.active(); }
  /// True when the rod is straight and unstressed (F = 0, M = 0): z, alpha, gamma constant.
  bool straight() const { return lambda_ == 0; }

 private:
  /// What state(s) needs of u = lambda s + u0: Jacobi values at u and the incomplete integrals
  /// there, all from one Carlson loop.
  struct Phase {
    JacobiValues<T> at_u;
    T D, pix1, pi2;  ///< D(am u), (Pi(n1; am u) - u)/n1, Pi(n2; am u)
  };
  Phase phase(const T& u) const;
  /// z, sqrt(1 - z), sqrt(1 + z) with the sign continued through z = +-1 where the pole there is
  /// removable (A = 0 at z2 = 1, B = 0 at z1 = -1), so that beta passes through 0 or pi smoothly.
  struct Height {
    T z, sqrt_one_minus_z, sqrt_one_plus_z;
  };
  Height height(const JacobiValues<T>& j) const;
  /// alpha, gamma and everything but R at s.
  RodState<T> angles_and_frame(const T& s, const Phase& ph) const;
  /// The same when z stays at z0 (stationary_): uniform rates.
  RodState<T> stationary_frame(const T& s) const;
  /// R(s) in the weak-force regime. Mpfr: (M(0) - M(s)) / F across Z from this rod built again at
  /// the working precision plus the bits that formula loses, O(1) in s. The other types:
  /// position_by_integration.
  Vec3<T> weak_force_position(const T& s) const;
  /// R(s) by the Taylor integration of the whole state from s = 0.
  Vec3<T> position_by_integration(const T& s) const;

  /// The energy's parts at s = 0 and the cubic expanded about z0 (energy_and_cubic).
  struct Cubic {
    detail::InitialTilt<T> tilt;  ///< z0, 1 -+ z0, sin(beta0) and q0 of p_
    T E0;                         ///< F (h - z0) = (P^2 + q0 alpha'(0)) / 2 >= 0, H's "kinetic" part
    std::array<T, 4> c;           ///< Q(w) = 2F w^3 + c2 w^2 + c1 w + c0 = (the cubic at z0 + w)
  };
  /// The offsets w = z - z0 of the roots from the expansion about z0 (roots_about_z0).
  struct RootOffsets {
    bool near_is_lower;    ///< the root next to z0 (found first, bracketed) is z1, else z2
    T w_near;              ///< that root's offset
    T w1, w2;              ///< z1 - z0 in [-(1 + z0), 0], z2 - z0 in [0, 1 - z0]
    T F_w3;                ///< F (z3 - z0)
    T F_w3_minus_other;    ///< F (z3 - the root found second) >= 0
  };
  /// The constructor's work after its checks of the parameters: the steps below, in order.
  void initialise();
  /// Rounds p_ to the working precision and refuses (InvalidInput naming the field) non-finite
  /// numbers, b <= 0, F < 0, |z0| > 1 and a sin_beta0 inconsistent with z0; given_ = p_.
  void check_parameters();
  /// Scales F, Mz, M3 and P by a power of two c = scale_ (exact) when sqrt(F), |Mz|, |M3| or |P|
  /// is beyond 2^+-64, so that the cubic's terms (degree 4 in that size) stay in double's range.
  void scale_integrals();
  /// A = (Mz - M3)/2, B = (Mz + M3)/2, z0 made consistent with sin(beta0), the energy H and the
  /// cubic about z0 with Q(0) = P^2 sin^2(beta0) >= 0 exactly. Refuses Mz != +-M3 at z0 = +-1.
  Cubic energy_and_cubic();
  /// The straight, unstressed rod (F = 0, M = 0): z1 = z2 = z0, lambda = u0 = 0, m = 0, and d3(0).
  void set_straight(const detail::InitialTilt<T>& tilt);
  /// The root next to z0 (bracketed between z0 and -1 or +1, where Q <= 0), then the other two
  /// from the deflated quadratic by the cancellation-free formula; w1, w2 clamped into [-1, 1].
  RootOffsets roots_about_z0(const Cubic& cubic) const;
  /// roots_ from the offsets: z1, z2, their differences and F (z3 - .), each without cancellation.
  void set_roots(const detail::InitialTilt<T>& tilt, const RootOffsets& w);
  /// 1 - z2 and F (z3 - 1), the smaller from the product (1 - z2) F (z3 - 1) = 2 A^2 / (1 - z1).
  void set_top_pair(const Cubic& cubic, const RootOffsets& w);
  /// Near the separatrix (m1 < 1/32) the pair z2, z3 again, from the cubic about z = 1, and what
  /// depends on it in roots_; w2 follows.
  void set_top_pair_near_separatrix(const Cubic& cubic, RootOffsets& w);
  /// 1 + z1 >= 0, from (1 + z1)(1 + z2) F (z3 + 1) = 2 B^2 where 1 + z0 + w1 would cancel.
  void set_bottom(const detail::InitialTilt<T>& tilt, const RootOffsets& w);
  /// m and m1 from root differences, lambda = sqrt(F (z3 - z1) / 2), the modulus, the removable
  /// poles (A = 0 exactly when z2 = 1, B = 0 when z1 = -1) and the sign of sqrt(1 + z) there.
  void set_modulus();
  /// u0 (z(0) = z0, sign of z'(0) = -sin(beta0) P), exactly 0 or +-K at a turning point, and
  /// whether z stays at the double root z2 = z3 (stationary_).
  void set_phase(const Cubic& cubic, const RootOffsets& w);
  /// 1 - n1 and the constants of Pi(n2) by A&S 17.7.15 (its characteristic N in [m, 1), terms of
  /// one sign); returns nu = -n2 = (z2 - z1)/(1 + z1) >= 0.
  T set_characteristics();
  /// The complete integrals of one period of 2K: RJ(0, m1, 1, 1 - n1)/3 and Pi(n2) (0 when the
  /// modulus is not periodic).
  void set_complete_integrals();
  /// The theta series of the fast MPFR path, where it applies (periodic, not stationary).
  void set_theta_series(const T& nu);
  /// The phase at u0, M(0) and the frame at s = 0 (what the position formulas start from).
  void set_initial_frame();
  /// The check of a parameter: InvalidInput(field, what) unless ok.
  static void require(bool ok, const char* field, const char* what);

  /// state(s) before its check that every number is finite.
  RodState<T> unchecked_state(const T& s) const;
  RodState<T> frame_state(const T& s, const T& alpha, const Height& h, const T& gamma,
                          const JacobiValues<T>& j) const;
  T alpha_rate(const Height& h) const;
  T gamma_rate(const Height& h) const;
  Height height_at(const T& sigma) const;
  std::vector<T> quadrature_breaks(const T& s) const;
  template <class Integrand>
  T integrate_piecewise(const Integrand& f, const T& s) const;

  /// The state at sigma = scale() s of the rod of p_.
  RodState<T> scaled_state(const T& sigma) const;

  bool with_position_ = true;
  /// R across Z from M at every s, the weak-force regime too (the rod of weak_force_position).
  bool position_from_moment_ = false;
  RodParameters<T> given_;   ///< as given
  RodParameters<T> p_;       ///< F / c^2, Mz / c, M3 / c, P / c (c = scale_), the angles as given
  T scale_{1};
  CubicRoots<T> roots_;
  T H_, lambda_, u0_;
  T A_, B_;                  ///< (Mz - M3)/2, (Mz + M3)/2; A = 0 when z2 = 1, B = 0 when z1 = -1
  bool signed_at_top_ = false, signed_at_bottom_ = false;  ///< removable poles reached
  /// Sign of sqrt(1 + z) = sqrt(z2 - z1) sn(u) through z1 = -1: sn(u0) has the sign of u0, which is
  /// -sign(P), and sin(beta0) >= 0; at z0 = -1 (u0 = 0) it makes beta'(0) = P.
  T bottom_sign_{1};
  bool stationary_ = false;  ///< z0 at the double root z2 = z3: z = z0 for all s
  T one_minus_n1_;           ///< 1 - n1 = (1 - z2)/(1 - z1), n1 the characteristic of Pi for I1
  T N_{0}, one_minus_N_{0};  ///< A&S 17.7.15's characteristic for I2
  T pi2_c1_{0}, pi2_c2_{1}, pi2_c3_{0}, sqrt_nu_N_{0};  ///< its coefficients
  T cpl_pix1_, cpl_pi2_;     ///< complete RJ(0, m1, 1, 1 - n1)/3 and complete Pi(n2)
  /// The incomplete integrals by theta series (the fast MPFR path; inactive elsewhere).
  ThetaIntegrals<T> theta_;
  Phase phase0_;             ///< phase at u0
  Vec3<T> M0_, d10_, d20_, d30_;  ///< M(0) and the frame at s = 0 in XYZ (for the position)
  EllipticModulus<T> modulus_;  ///< the default (m = 0) until initialise() sets it; kept by the straight rod
};

template <class T>
ClosedFormRod<T>::ClosedFormRod(const RodParameters<T>& parameters) : ClosedFormRod(parameters, true) {}

template <class T>
ClosedFormRod<T>::ClosedFormRod(const RodParameters<T>& parameters, bool with_position)
    : with_position_(with_position), given_(parameters), p_(parameters) {
  // Parameters whose terms over- or underflow T end in a modulus or a Carlson argument out of
  // its domain, or in non-finite roots or energy: refused, never NaN states.
  const char* const out_of_range = "the closed form over- or underflows at this precision (|Mz|, |M3|, |P| "
                                   "near the square root of the largest number, F near it, or b near 0)";
  try {
    initialise();
  } catch (const std::domain_error&) {
    throw InvalidInput("integrals", out_of_range);
  }
  bool finite = is_finite(H_) && is_finite(lambda_) && is_finite(u0_) && is_finite(roots_.m) && is_finite(roots_.m1);
  for (int i = 0; i < 3; ++i) finite = finite && is_finite(M0_[i]) && is_finite(d30_[i]);
  if (!finite) throw InvalidInput("integrals", out_of_range);
}

template <class T>
RodState<T> ClosedFormRod<T>::state(const T& s) const {
  RodState<T> st;
  try {
    st = unchecked_state(s);
  } catch (const std::domain_error& error) {  // e.g. Carlson's loop on two arguments that underflowed to 0
    throw InvalidInput("s", std::string("the closed form cannot be evaluated at this s: ") + error.what());
  }
  bool finite = is_finite(st.z) && is_finite(st.alpha) && is_finite(st.beta) && is_finite(st.gamma) &&
                is_finite(st.one_minus_z) && is_finite(st.one_plus_z);
  for (const Vec3<T>* v : {&st.kappa, &st.d1, &st.d2, &st.d3, &st.M, &st.R})
    for (int i = 0; i < 3; ++i) finite = finite && is_finite((*v)[i]);
  if (!finite) throw InvalidInput("s", "the state at this s over- or underflows at this precision");
  return st;
}

template <class T>
RodState<T> ClosedFormRod<T>::unchecked_state(const T& s_in) const {
  if (!is_finite(s_in)) throw InvalidInput("s", "must be finite");
  if (scale_ == 1) return scaled_state(s_in);
  const T sigma = at_working_precision(s_in) * scale_;
  if (!is_finite(sigma)) throw InvalidInput("s", "s sqrt(F) or s |M| is beyond the range of the working precision");
  RodState<T> st = scaled_state(sigma);
  st.s = s_in;
  st.kappa *= scale_;
  st.M *= scale_;
  st.R /= scale_;
  return st;
}

template <class T>
std::vector<RodState<T>> ClosedFormRod<T>::states(const std::vector<T>& s) const {
  std::vector<RodState<T>> out;
  out.reserve(s.size());
  for (const T& si : s) out.push_back(state(si));
  return out;
}

}  // namespace kirchhoff
