#pragma once
/// \file
/// The closed-form static Kirchhoff rod (Shu & Weber, Sec. 2; ../shared/CLOSED_FORM_NOTES.md).
///
/// Scaled units: lengths as given, force and moments divided by EI, b = muJ/EI = 1/(1 + nu).
/// The reference frame XYZ has Z along the (constant) force and its origin at s = 0. Euler angles
/// are z-y-z: (d1 d2 d3) = Rz(alpha) Ry(beta) Rz(gamma), z = cos(beta).
/// Inputs are the integrals F >= 0, Mz, M3, the initial rate P = beta'(0) and the initial angles
/// z0 = cos(beta0), alpha0, gamma0 (and sin(beta0) beside z0 where the caller knows it better:
/// near z0 = +-1). The energy H and the cubic's roots follow from them.
///
/// Every state is O(1) work at any s (no integration from 0): one sn/cn/dn and one Carlson loop.

#include <algorithm>
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "kirchhoff/detail/quadrature.hpp"
#include "kirchhoff/elliptic.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/ivp.hpp"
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

namespace detail {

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

}  // namespace detail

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

/// The roots z1 <= z2 <= z3 of 2F(h - z)(1 - z^2) - (Mz - M3 z)^2 and what is derived from them,
/// kept as differences so that nothing is formed by cancellation (CLOSED_FORM_NOTES.md 1, 2).
/// z3 is infinite when F = 0, so only the finite products F (z3 - .) are kept.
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
  /// The constructor's work after its checks of the parameters.
  void initialise();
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

/// The weak-force regime at arc length s: R across Z from (M(0) - M(s))/F would lose more than 3
/// digits (|M(0)| > 10^3 F max(1, |s|)), or F = 0. There the position is integrated (TaylorIvp), and
/// boundary problems whose unknowns are the force vector integrate the whole state, which is
/// differentiable through force = 0 where Z = force / |force| is not.
template <class T>
bool weak_force_regime(const T& F, const T& moment_norm, const T& s) {
  using std::abs;
  return F == 0 || F * std::max<T>(T(1), T(abs(s))) * 1000 < moment_norm;
}

/// The most Taylor steps of one weak-force state in double (ClosedFormRod::state,
/// BoundaryProblem::states; expected_taylor_steps): |M| |s| <~ 10^4 and |s| <~ 10^5; further is
/// refused instead of costing seconds (50000 steps take ~0.16 s in double, ~0.8 s in Jet<6>).
inline constexpr long kWeakForceSteps = 50000;

/// The most Taylor steps of one weak-force state in T, so that a state costs a bounded time: the
/// work of 64 kWeakForceSteps double steps (~10 s on the 2-core CI machine), at most
/// kWeakForceSteps. The cost of a step in double steps, measured: long double 7 and Jets 5 to 8
/// (both given kWeakForceSteps: a Jacobian must integrate what its residual does); Binary128
/// (software, order 41) ~300 (320 measured); Mpfr at p bits about 150 (N / 21)^2 max(1, p / 256), N the order at
/// p + 16 guard bits (410 at 80 bits, 3700 at 256, 1.5e5 at 1024). So Binary128 gets 10666 steps
/// and Mpfr 7680 at 80 bits, 1020 at 256, 137 at 512, 17 at 1024 and 1 at 4096.
template <class T>
long weak_force_step_limit() {
  double step_cost = 1;
  if constexpr (std::is_same_v<T, Mpfr>) {
    const int bits = ScalarTraits<Mpfr>::bits();
    const double order_ratio = default_taylor_order(bits + TaylorOptions{}.guard_bits) / 21.0;
    step_cost = 150 * order_ratio * order_ratio * std::max(1.0, bits / 256.0);
  } else if constexpr (!std::is_floating_point_v<T> && !IsJet<T>::value) {
    step_cost = 300;  // Binary128
  }
  return std::clamp(static_cast<long>(64 * kWeakForceSteps / step_cost), 1L, kWeakForceSteps);
}

/// TaylorOptions capping a weak-force integration at weak_force_step_limit<T>() steps, for one
/// expected to take `steps` (expected_taylor_steps). Past the cap, refuse(why) is called before
/// any step and throws the caller's error; why = "about N Taylor steps, more than the L allowed
/// at this precision".
template <class T, class Refuse>
TaylorOptions capped_weak_force_options(double steps, const Refuse& refuse) {
  const long limit = weak_force_step_limit<T>();
  if (!(steps <= static_cast<double>(limit)))
    refuse("about " + std::to_string(steps) + " Taylor steps, more than the " + std::to_string(limit) +
           " allowed at this precision");
  TaylorOptions options;
  options.max_steps = limit;
  return options;
}

/// The most bits one raised-precision evaluation in Mpfr adds to the working precision
/// (ClosedFormRod::weak_force_position, mpfr_states_by_closed_form; the largest precision the
/// program takes). Past it the first refuses, naming F, and the second leaves the state to the
/// Taylor route.
inline constexpr int kMostExtraBits = 100000;

namespace detail {

/// evaluate() at the working precision plus extra_bits (<= kMostExtraBits; the inputs it reads
/// are exact there), its result (a Vec3 or states) rounded back to the working precision.
template <class Evaluate>
auto at_extra_bits(int extra_bits, const Evaluate& evaluate) {
  const int bits = ScalarTraits<Mpfr>::bits();
  auto result = [&] {
    const MpfrPrecisionGuard guard(bits + extra_bits);
    return evaluate();
  }();
  set_precision(result, bits);
  return result;
}

}  // namespace detail

/// |v| without the underflow of v.squaredNorm() (components below ~1e-154 in double, whose
/// squares flush to 0): scaled by the largest component.
template <class T>
T norm_without_underflow(const Vec3<T>& v) {
  using std::abs;
  using std::sqrt;
  const T largest = std::max({T(abs(v[0])), T(abs(v[1])), T(abs(v[2]))});
  if (largest == 0) return largest;
  return largest * sqrt(Vec3<T>(v / largest).squaredNorm());
}

/// The Taylor steps a weak-force integration over |s| under `force` from `moment` is expected to
/// take: about 5 per radian turned, and the frame turns by at most |s| (|M| / min(b, 1) + sqrt F)
/// rad (|kappa| <= |M| / min(b, 1): the twist M3 / b spins the frame fast where b is small; the
/// force bends it at a rate ~ sqrt F); and at least |s| / 2, as a step is at most 2 long
/// (TaylorIvp's rounding bound on R's first coefficient, |d3| = 1; a straight rod of length L
/// takes L / 2 steps). Past weak_force_step_limit the integration is refused before it starts (a
/// wild iterate of a solve, a coiled or very long rod): bounded time per state. The norms do not
/// underflow (a force of 2e-308 over s = 8e165 turns 1e12 rad). NaN where an input is.
template <class T>
double expected_taylor_steps_from_norms(const T& force_norm, const T& moment_norm, const T& twist_ratio, const T& s) {
  using std::abs;
  using std::min;
  using std::sqrt;
  return to_double(T(abs(s) * (5 * (moment_norm / min<T>(twist_ratio, T(1)) + sqrt(force_norm)) + 0.5)));
}
/// The same from the vectors, their norms taken without underflow.
template <class T>
double expected_taylor_steps(const Vec3<T>& force, const Vec3<T>& moment, const T& twist_ratio, const T& s) {
  return expected_taylor_steps_from_norms(norm_without_underflow(force), norm_without_underflow(moment),
                                          twist_ratio, s);
}

namespace detail {

/// The root of Q(w) = ((c3 w + c2) w + c1) w + c0 in [lo, hi] where Q changes sign (rising:
/// Q(lo) <= 0 <= Q(hi), else the reverse, known from the analysis and not from rounded values), by
/// Newton's method from w = 0 safeguarded by bisection; one last Newton step (kept when it is a
/// refinement, not a jump) carries Jet derivatives.
template <class T>
T bracketed_cubic_root(const std::array<T, 4>& c, T lo, T hi, bool rising) {
  using std::abs;
  using std::sqrt;
  const auto q = [&](const T& w) { return ((c[3] * w + c[2]) * w + c[1]) * w + c[0]; };
  const auto dq = [&](const T& w) { return (3 * c[3] * w + 2 * c[2]) * w + c[1]; };
  const T eps = ScalarTraits<T>::epsilon();
  T w(0);
  // Bisection alone gains a bit per pass: the cap scales with the precision.
  const int max_iterations = 64 + 2 * ScalarTraits<T>::bits();
  for (int it = 0; it < max_iterations; ++it) {
    const T f = q(w);
    if (f == 0) break;  // the last step below still carries the Jet derivatives
    if ((f < 0) == rising) lo = w; else hi = w;
    const T d = dq(w);
    T next = (d != 0) ? T(w - f / d) : T((lo + hi) / 2);
    if (!(next > lo && next < hi)) next = (lo + hi) / 2;
    const T step = abs(next - w);
    w = next;
    if (step <= 2 * eps * abs(w) || hi - lo <= 2 * eps * (abs(lo) + abs(hi))) break;
  }
  // The last step refines by rounding errors only; at a (near-)double root dq ~ 0 and it could
  // jump by O(1), out of the root's neighbourhood: kept when below sqrt(eps) (1 + |w|).
  const T d = dq(w);
  if (d != 0) {
    const T step = q(w) / d;
    if (abs(step) <= sqrt(eps) * (1 + abs(w))) w -= step;
  }
  return w;
}

/// 1 - z2 and F (z3 - 1) near the separatrix, from Q about z = 1:
///   Q(1 - t) = -a^2 + g1 t + g2 t^2 - 2F t^3,  a = Mz - M3,  g1 = 4 F (h - 1) - 2 a M3,
/// whose roots are t = 1 - z1 (given, simple), x = 1 - z2 >= 0 and -y = 1 - z3 <= 0. Vieta:
///   x y = a^2 / (2 F t1),   x - y = (a^2 / t1 - g1) / (2 F t1),
/// every input formed without cancellation (a and F (h - 1) are differences of the inputs, the
/// only place where the problem itself cancels). F y is kept, not y (F > 0 is required).
template <class T>
struct TopPair {
  T one_minus_z2, F_z3_minus_one;  ///< x >= 0, F y >= 0
};

template <class T>
TopPair<T> separatrix_pair(const T& F, const T& a, const T& F_h_minus_one, const T& M3, const T& t1) {
  using std::sqrt;
  const T F_xy = a * a / (2 * t1);                                  // F x y
  const T F_diff = (a * a / t1 - 4 * F_h_minus_one + 2 * a * M3) / (2 * t1);  // F (x - y)
  const T root = sqrt(F_diff * F_diff + 4 * F * F_xy);             // F (x + y)
  TopPair<T> out;
  if (F_diff >= 0) {  // x >= y: x from the sum, y from the product
    const T F_x = (F_diff + root) / 2;
    out.one_minus_z2 = F_x / F;
    out.F_z3_minus_one = (F_x > 0) ? T(F * F_xy / F_x) : T(0);
  } else {
    out.F_z3_minus_one = (root - F_diff) / 2;
    out.one_minus_z2 = F_xy / out.F_z3_minus_one;
  }
  return out;
}

}  // namespace detail

template <class T>
ClosedFormRod<T>::ClosedFormRod(const RodParameters<T>& parameters) : ClosedFormRod(parameters, true) {}

template <class T>
ClosedFormRod<T>::ClosedFormRod(const RodParameters<T>& parameters, bool with_position)
    : with_position_(with_position), given_(parameters), p_(parameters) {
  // Parameters whose terms over- or underflow T end in a modulus or a Carlson argument out of
  // its domain, or in non-finite roots or energy: refused, never NaN states (found by fuzzing).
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
void ClosedFormRod<T>::initialise() {
  using std::abs;
  using std::sqrt;
  for (T* x : {&p_.twist_ratio, &p_.F, &p_.Mz, &p_.M3, &p_.P, &p_.z0, &p_.alpha0, &p_.gamma0, &p_.sin_beta0})
    *x = at_working_precision(*x);
  const auto require = [](bool ok, const char* field, const char* what) {
    if (!ok) throw InvalidInput(field, what);
  };
  require(is_finite(p_.twist_ratio) && p_.twist_ratio > 0, "twist_ratio", "must be finite and > 0");
  require(is_finite(p_.F) && p_.F >= 0, "F", "must be finite and >= 0");
  require(is_finite(p_.Mz), "Mz", "must be finite");
  require(is_finite(p_.M3), "M3", "must be finite");
  require(is_finite(p_.P), "P", "must be finite");
  require(is_finite(p_.z0) && p_.z0 >= -1 && p_.z0 <= 1, "z0", "must be in [-1, 1]");
  require(is_finite(p_.alpha0), "alpha0", "must be finite");
  require(is_finite(p_.gamma0), "gamma0", "must be finite");
  {
    // A check of a redundant input, not a tolerance of the result: loose (2^-16 in z0^2 + sin^2)
    // so that parameters made at p bits pass when raised to more (weak_force_position).
    using std::abs;
    const T& sb = p_.sin_beta0;
    require(is_finite(sb) && (sb < 0 || abs(p_.z0 * p_.z0 + sb * sb - 1) <= T(1.0 / 65536)), "sin_beta0",
            "must be < 0 (not given) or sin(beta0) = sqrt(1 - z0^2)");
  }
  given_ = p_;
  // Scale invariance: the rod of (F c^2, M c, P c) at s / c is the rod of (F, M, P) at s, with
  // kappa and M times c and R over c. Integrals far from 1 are brought near it by a power of two
  // (exact), so that the cubic's terms, of degree up to 4 in that size, neither overflow nor
  // underflow in double (F = 1e300 or all integrals 1e-300 would otherwise give no modulus).
  {
    using std::abs;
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

  const T &F = p_.F, &Mz = p_.Mz, &M3 = p_.M3, &P = p_.P, &z0 = p_.z0, &b = p_.twist_ratio;
  A_ = (Mz - M3) / 2;
  B_ = (Mz + M3) / 2;
  const detail::InitialTilt<T> tilt = detail::initial_tilt(p_);
  p_.z0 = tilt.z0;  // z0 consistent with sin(beta0) when that is given (z0 is a reference to it)
  const T &one_minus_z0 = tilt.one_minus_z0, &one_plus_z0 = tilt.one_plus_z0;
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
  const std::array<T, 4> c{P * P * sin2_beta0, -4 * E0 * z0 - 2 * F * sin2_beta0 + 2 * q0 * M3,
                           -2 * E0 + 4 * F * z0 - M3 * M3, 2 * F};
  CubicRoots<T>& r = roots_;
  if (c[2] == 0 && c[3] == 0) {  // F = 0 and M = 0: the straight, unstressed rod
    lambda_ = T(0);
    u0_ = T(0);
    r.z1 = r.z2 = z0;
    r.z2_minus_z1 = T(0);
    r.one_minus_z1 = r.one_minus_z2 = one_minus_z0;
    r.one_plus_z1 = r.one_plus_z2 = one_plus_z0;
    r.F_z3_minus_z1 = r.F_z3_minus_z2 = r.F_z3_minus_one = r.F_z3_plus_one = T(0);
    r.m = T(0);
    r.m1 = T(1);
    using std::cos;
    using std::sin;
    // d3 = (cos alpha0 sin beta0, sin alpha0 sin beta0, z0)
    d30_ = Vec3<T>(cos(p_.alpha0) * tilt.sin_beta0, sin(p_.alpha0) * tilt.sin_beta0, z0);
    M0_ = Vec3<T>::Zero();
    return;
  }
  // The root next to z0 first (bracketed, Q(-1 - z0) = -4B^2 <= 0, Q(1 - z0) = -4A^2 <= 0),
  // then the deflated quadratic 2F w^2 + e1 w + e0 by the cancellation-free formula.
  const bool near_is_lower = c[1] > 0;
  // The direction of the sign change is known exactly; from the rounded Q at a bracket end it
  // is not (a root at z = -1 with B = 0, as on every clamped-pinned solution, has Q(lo) = +-eps).
  const T w_near = near_is_lower ? detail::bracketed_cubic_root<T>(c, -one_plus_z0, T(0), true)
                                 : detail::bracketed_cubic_root<T>(c, T(0), one_minus_z0, false);
  const T e1 = c[2] + c[3] * w_near, e0 = c[1] + e1 * w_near;
  T disc = e1 * e1 - 4 * c[3] * e0;
  if (disc < 0) disc = T(0);
  const T sq = sqrt(disc);
  const T qq = (e1 > 0) ? T(-(e1 + sq) / 2) : T((sq - e1) / 2);
  T w_other, F_w3;
  if (e1 > 0) {
    w_other = qq / c[3];
    F_w3 = F * e0 / qq;
  } else {
    w_other = (qq != 0) ? T(e0 / qq) : T(0);
    F_w3 = qq / 2;
  }
  const T F_w3_minus_other = sq / 2;
  T w1, w2;
  if (near_is_lower) {
    w1 = w_near;
    w2 = w_other < 0 ? T(0) : (w_other > one_minus_z0 ? one_minus_z0 : w_other);
  } else {
    w2 = w_near;
    w1 = w_other > 0 ? T(0) : (w_other < -one_plus_z0 ? T(-one_plus_z0) : w_other);
  }
  r.z1 = z0 + w1;
  r.z2 = z0 + w2;
  r.z2_minus_z1 = w2 - w1;
  r.one_minus_z1 = one_minus_z0 - w1;
  r.one_plus_z2 = one_plus_z0 + w2;
  if (near_is_lower) {
    r.F_z3_minus_z2 = F_w3_minus_other;
    r.F_z3_minus_z1 = F_w3_minus_other + F * r.z2_minus_z1;
  } else {
    r.F_z3_minus_z1 = F_w3_minus_other;
    // F (z3 - z2) = F (z3 - z1) - F (z2 - z1), or F w3 - F w2 when that cancels less (z3, z2
    // both near z0, as for a nearly straight rod along the force: m1 ~ P^2).
    using std::abs;
    r.F_z3_minus_z2 = (abs(F * w2) * 2 < abs(F_w3)) ? T(F_w3 - F * w2) : T(F_w3_minus_other - F * r.z2_minus_z1);
    if (r.F_z3_minus_z2 < 0) r.F_z3_minus_z2 = T(0);
  }
  r.F_z3_plus_one = F_w3 + F * one_plus_z0;
  // 1 - z2 and z3 - 1: the smaller of the two from (1 - z2) F (z3 - 1) = 2 A^2 / (1 - z1).
  {
    const T direct_top = one_minus_z0 - w2, direct_F_z3 = F_w3 - F * one_minus_z0;
    const T product = 2 * A_ * A_ / r.one_minus_z1;
    if (F * direct_top <= direct_F_z3 && direct_F_z3 > 0) {
      r.F_z3_minus_one = direct_F_z3;
      r.one_minus_z2 = product / direct_F_z3;
    } else {
      r.one_minus_z2 = direct_top > 0 ? direct_top : T(0);
      r.F_z3_minus_one = direct_top > 0 ? T(product / direct_top) : direct_F_z3;
    }
  }
  // Near the separatrix (z2, z3 -> 1, m1 -> 0) the pair is a near-double root of Q, which the
  // expansion about z0 rounds by eps |Q| ~ eps |M|^2 at z = 1, where Q(1) = -(Mz - M3)^2: 1 - z2
  // and z3 - 1 would move by eps |M| / |Mz - M3|. Q about z = 1 (separatrix_pair) keeps them to
  // the conditioning of the inputs. Used for m1 = (x + y)/(t1 + y) < 1/32 (x = 1 - z2, y = z3 - 1,
  // t1 = 1 - z1): 4000 random rods, double against 256 bits, gain a factor 6 (geometric mean)
  // below m1 = 0.03 and only a factor 2 with one rod in six worse at 0.03 < m1 < 0.125, where the
  // pair is no near-double root and the terms of x - y, of order |M|^2 / t1, cancel as much.
  if (F > 0 && 32 * (F * r.one_minus_z2 + r.F_z3_minus_one) < F * r.one_minus_z1 + r.F_z3_minus_one) {
    const detail::TopPair<T> top =
        detail::separatrix_pair<T>(F, T(Mz - M3), T(E0 - F * one_minus_z0), M3, r.one_minus_z1);
    // z2 - z0 from the expansion about z0 where z0 is nearer to z2 than 1 is (P -> 0 there).
    if (near_is_lower || w2 >= top.one_minus_z2) {
      const bool above_z0 = top.one_minus_z2 <= one_minus_z0;  // z2 >= z0, to rounding
      r.one_minus_z2 = above_z0 ? top.one_minus_z2 : one_minus_z0;
      r.F_z3_minus_one = top.F_z3_minus_one;
      w2 = above_z0 ? T(one_minus_z0 - top.one_minus_z2) : T(0);
    } else {
      r.one_minus_z2 = one_minus_z0 - w2;
      r.F_z3_minus_one = 2 * A_ * A_ / (r.one_minus_z1 * r.one_minus_z2);
    }
    r.z2 = z0 + w2;
    r.z2_minus_z1 = w2 - w1;
    r.one_plus_z2 = one_plus_z0 + w2;
    r.F_z3_minus_z2 = F * r.one_minus_z2 + r.F_z3_minus_one;
    r.F_z3_minus_z1 = F * r.one_minus_z1 + r.F_z3_minus_one;
    r.F_z3_plus_one = 2 * F + r.F_z3_minus_one;
  }
  // 1 + z1 from (1 + z1)(1 + z2) F (z3 + 1) = 2 B^2 when the direct difference cancels.
  {
    const T direct = one_plus_z0 + w1;
    const T denom = r.one_plus_z2 * r.F_z3_plus_one;
    r.one_plus_z1 = (direct < T(0.5) && denom > 0) ? T(2 * B_ * B_ / denom) : direct;
    if (r.one_plus_z1 < 0) r.one_plus_z1 = T(0);
  }
  r.m = F * r.z2_minus_z1 / r.F_z3_minus_z1;
  r.m1 = r.F_z3_minus_z2 / r.F_z3_minus_z1;
  lambda_ = sqrt(r.F_z3_minus_z1 / 2);
  modulus_ = EllipticModulus<T>(r.m, r.m1, with_position_);

  // Removable poles: z2 = 1 with A = 0 (or z1 = -1 with B = 0) is reached and passed through.
  signed_at_top_ = (is_zero(A_) && r.one_minus_z2 == 0);
  signed_at_bottom_ = (is_zero(B_) && r.one_plus_z1 == 0);
  bottom_sign_ = (p_.P > 0) ? T(-1) : T(1);
  if (r.one_minus_z2 == 0) A_ = T(0);  // consistent to rounding: 4A^2 = 2F(1-z1)(1-z2)(z3-1)
  if (r.one_plus_z1 == 0) B_ = T(0);

  // Phase: sn^2(u0) = (z0 - z1)/(z2 - z1); u0 > 0 when z'(0) = -sin(beta0) P > 0. At P = 0, z0 is
  // a root itself: u0 = 0 (z0 = z1) or K (z0 = z2) exactly, with no rounding choosing.
  // z0 at the double root z2 = z3 (the fixed point of the separatrix: the straight rod along
  // the force, or a helix on it): z stays at z0 for all s, and u0 would be infinite.
  stationary_ = !modulus_.periodic() && w2 == 0 && r.z2_minus_z1 > 0;
  if (stationary_) {
    u0_ = T(0);
  } else if (r.z2_minus_z1 > 0) {
    const T sin2 = -w1 / r.z2_minus_z1, cos2 = w2 / r.z2_minus_z1;
    // u0 is analytic in P through P = 0 (z0 a turning point), but sqrt(sin2) (z0 at z1) and
    // RF's x-derivative at cos2 = 0 (z0 at z2) are not, and ceres::Jet derivatives there were NaN
    // or 0 (ceres stuck at P = 0). Where the root next to z0 is still w_near: Q(w_near) = 0 gives
    // |w_near| = P^2 sin^2(beta0) / |D|, D = c1 + c2 w_near + c3 w_near^2, so the root offset's
    // square root is |P| times a smooth factor; at z2, u0 = -sign(P) (K - F(psi)) by
    // sn(K - u) = cd(u), with F(psi) = sqrt(cos2) RF(m1 sin2, m1, m1 + m cos2). Same values.
    const T D = c[1] + (c[2] + c[3] * w_near) * w_near;
    const bool z0_at_z1 = near_is_lower && D > 0;
    const bool z0_at_z2 = !near_is_lower && D < 0 && w2 == w_near && modulus_.periodic();
    if (sin2_beta0 > 0 && (z0_at_z1 || z0_at_z2)) {
      using std::abs;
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
  } else {
    u0_ = T(0);
  }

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
    using std::sqrt;
    const T m_nu = r.m + nu, one_nu = 1 + nu;
    N_ = m_nu / one_nu;
    one_minus_N_ = r.m1 / one_nu;
    pi2_c1_ = nu * r.m1 / (one_nu * m_nu);
    pi2_c2_ = r.m / m_nu;
    pi2_c3_ = sqrt(nu / (m_nu * one_nu));
    sqrt_nu_N_ = sqrt(nu * N_);
  }
  const bool with_N = !is_zero(B_) && !is_zero(pi2_c1_);
  if (modulus_.periodic()) {
    const std::array<T, 2> complete_rj =
        modulus_.complete_rj(std::array<T, 2>{!is_zero(A_) ? one_minus_n1_ : T(1), with_N ? one_minus_N_ : T(1)});
    cpl_pix1_ = complete_rj[0] / 3;
    // Complete Pi(n2) = c1 (K + N RJ(0, m1, 1, 1 - N)/3) + c2 K (the atan term is 0 at pi/2).
    cpl_pi2_ = pi2_c1_ * (modulus_.K() + N_ * complete_rj[1] / 3) + pi2_c2_ * modulus_.K();
  } else {
    cpl_pix1_ = cpl_pi2_ = T(0);
  }
  if (detail::use_fast_mpfr<T>() && modulus_.periodic() && !stationary_) {
    using Theta = ThetaIntegrals<T>;
    // n1 - m = (z2 - z1)(z3 - 1) / ((1 - z1)(z3 - z1)) >= 0, from root differences.
    const T n1 = r.z2_minus_z1 / r.one_minus_z1;
    const typename Theta::Circular circular{n1, one_minus_n1_, T(n1 * r.F_z3_minus_one / r.F_z3_minus_z1), cpl_pix1_};
    const typename Theta::Negative negative{nu, cpl_pi2_};
    theta_ = Theta(modulus_, is_zero(A_) ? nullptr : &circular, is_zero(B_) ? nullptr : &negative);
  }
  phase0_ = phase(u0_);

  // M(0) and d3(0) for the position formulas.
  const RodState<T> s0 = stationary_ ? stationary_frame(T(0))
                                     : frame_state(T(0), p_.alpha0, height(phase0_.at_u), p_.gamma0, phase0_.at_u);
  M0_ = s0.M;
  d10_ = s0.d1;
  d20_ = s0.d2;
  d30_ = s0.d3;
}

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
  // not needed. Without the position the loop carries two RJ, not three (4.6 % fewer instructions
  // for the ceres map of the paper's L = 10 problem); it may then stop a pass sooner.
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

template <class T>
RodState<T> ClosedFormRod<T>::angles_and_frame(const T& s, const Phase& ph) const {
  const CubicRoots<T>& r = roots_;
  const Height h = height(ph.at_u);
  // I1 = int ds/(1 - z), I2 = int ds/(1 + z) (CLOSED_FORM_NOTES.md 5).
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
std::vector<RodState<T>> ClosedFormRod<T>::states(const std::vector<T>& s) const {
  std::vector<RodState<T>> out;
  out.reserve(s.size());
  for (const T& si : s) out.push_back(state(si));
  return out;
}

// Quadrature cross-checks: the same integrands integrated numerically, piecewise between the
// turning points of z (u = lambda s + u0 a multiple of K), where the peaks near z = +-1 sit.

template <class T>
std::vector<T> ClosedFormRod<T>::quadrature_breaks(const T& s) const {
  using std::ceil;
  using std::floor;
  std::vector<T> breaks{T(0)};
  if (!straight() && modulus_.periodic()) {
    const T K = modulus_.K();
    const T u_end = lambda_ * s + u0_;
    const double lo = to_double((s >= 0 ? u0_ : u_end) / K), hi = to_double((s >= 0 ? u_end : u0_) / K);
    for (long j = static_cast<long>(std::floor(lo)) + 1; j <= static_cast<long>(std::ceil(hi)) - 1; ++j) {
      const T sigma = (T(static_cast<double>(j)) * K - u0_) / lambda_;
      if ((s >= 0 && sigma > 0 && sigma < s) || (s < 0 && sigma < 0 && sigma > s)) breaks.push_back(sigma);
    }
    if (s < 0) std::reverse(breaks.begin() + 1, breaks.end());
  }
  breaks.push_back(s);
  return breaks;
}

template <class T>
template <class Integrand>
T ClosedFormRod<T>::integrate_piecewise(const Integrand& f, const T& s) const {
  const detail::GaussLegendre<T> rule(24);
  const T tolerance = 64 * ScalarTraits<T>::epsilon();
  const std::vector<T> breaks = quadrature_breaks(s);
  T sum(0);
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) sum += rule.integrate(f, breaks[i], breaks[i + 1], tolerance);
  return sum;
}

template <class T>
typename ClosedFormRod<T>::Height ClosedFormRod<T>::height_at(const T& sigma) const {
  if (straight()) {
    using std::sqrt;
    return Height{p_.z0, sqrt(roots_.one_minus_z1), sqrt(roots_.one_plus_z1)};
  }
  return height(modulus_.sncndn(lambda_ * sigma + u0_));
}

template <class T>
T ClosedFormRod<T>::alpha_by_quadrature(const T& s) const {
  return p_.alpha0 + integrate_piecewise([&](const T& sigma) { return alpha_rate(height_at(sigma)); }, T(s * scale_));
}

template <class T>
T ClosedFormRod<T>::gamma_by_quadrature(const T& s) const {
  return p_.gamma0 + integrate_piecewise([&](const T& sigma) { return gamma_rate(height_at(sigma)); }, T(s * scale_));
}

template <class T>
Vec3<T> ClosedFormRod<T>::position_by_quadrature(const T& s) const {
  Vec3<T> R;
  for (int i = 0; i < 3; ++i)
    R[i] = integrate_piecewise([&](const T& sigma) { return scaled_state(sigma).d3[i]; }, T(s * scale_));
  return R / scale_;
}

}  // namespace kirchhoff

namespace kirchhoff {
// Compiled once in src/instantiations.cpp (Binary128: binary128.hpp); ceres::Jet instantiates
// where it is used.
extern template class ClosedFormRod<double>;
extern template class ClosedFormRod<long double>;
extern template class ClosedFormRod<Mpfr>;
}  // namespace kirchhoff
