#pragma once
/// \file
/// The weak-force policy: where the position across Z is integrated instead of taken from the
/// moment (weak_force_regime), how many Taylor steps one such state may take (bounded time per
/// state) and how many extra bits an MPFR evaluation may add instead (kMostExtraBits).

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include "kirchhoff/detail/extra_bits.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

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
/// refused, so that one state costs under a second (in double and in Jets), never more.
inline constexpr long kWeakForceSteps = 50000;

/// The most Taylor steps of one weak-force state in T, so that a state costs a bounded time: the
/// work of 64 kWeakForceSteps double steps, at most kWeakForceSteps. A step costs about this many
/// double steps: long double and Jets under 10 (both given kWeakForceSteps: a Jacobian must
/// integrate what its residual does); Binary128 (software, order 41) 300; Mpfr at p bits
/// 150 (N / 21)^2 max(1, p / 256), N the order at p + 16 guard bits (410 at 80 bits, 3700 at 256,
/// 1.5e5 at 1024). So Binary128 gets 10666 steps and Mpfr 7680 at 80 bits, 1020 at 256, 137 at
/// 512, 17 at 1024 and 1 at 4096.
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

}  // namespace kirchhoff
