#pragma once
/// \file
/// The states of a rod from its left end: the clamp's state at s = 0 and the constant internal
/// force (global frame, scaled units) give the rod at any arc length, by the closed form where
/// its axes are defined and by the Taylor integration where they are not (force 0, force along
/// d3). The route of the kinds whose unknowns are the left-end loads and of each segment of the
/// multiple-shooting stage.

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/frame.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/placed_rod.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

namespace detail {

/// states_from_left_end's route in Mpfr: the closed form (place_from_loads) wherever its axis Z
/// (along the force, or along the moment at force 0) is not along d3, the weak-force regime
/// included (ClosedFormRod takes the bits its position loses there) and force 0 (the helix about
/// the moment). At the angle theta = |Z x d3| / |Z| from d3 the decomposition of M(0) into
/// (Mz, M3, P) loses log2(1 / theta) bits, and the frame's own rounding (orthonormal to 2^-p)
/// is amplified as much: 2 log2(1 / theta) + 32 bits are added, and the frame is made
/// orthonormal at them (it moves by 2^-p). The unloaded rod is straight: R = R(0) + s d3.
/// Nothing (the caller integrates) where Z is along d3 to the working precision.
template <class S>
std::optional<std::vector<RodIvpState<S>>> mpfr_states_by_closed_form(const RodIvpState<S>& left,
                                                                      const Vec3<S>& force, const S& F,
                                                                      const S& across, const S& twist_ratio,
                                                                      const std::vector<S>& s) {
  const bool axis_is_force = F > 0;
  const S axis_norm = axis_is_force ? F : norm_without_underflow(left.M);
  const S axis_across = axis_is_force ? across : norm_without_underflow(Vec3<S>(left.M.cross(left.d3)));
  if (axis_norm == 0) {  // no force, no moment
    std::vector<RodIvpState<S>> states;
    for (const S& si : s) states.push_back({Vec3<S>(left.R + si * left.d3), left.d1, left.d2, left.d3, left.M});
    return states;
  }
  // At 256 bits, Z 1e-2 to 1e-60 rad from d3 and the frame rounded to 256 bits: with the frame
  // made orthonormal at p + k bits, M(0) is off by 2^-(p + k - log2(1 / theta)) and the frame by
  // its 2^-p move; without, M(0) by 2^-p / theta whatever k. The test
  // WeakForceMpfr.LeftEndStatesByTheClosedFormMatchTaylorAtTwiceTheBits holds the states at those
  // angles to the Taylor IVP at 2p bits.
  if (!(axis_across > 0)) return std::nullopt;
  using std::log2;
  const double extra_bits = 2 * std::ceil(std::max(0.0, to_double(S(log2(S(axis_norm / axis_across)))))) + 32;
  if (!(extra_bits <= kMostExtraBits)) return std::nullopt;
  return at_extra_bits(static_cast<int>(extra_bits), [&] {
    const OrthonormalPair<S> frame = nearest_orthonormal(left.d1, left.d2);
    PlacedRod<S> placed = place_from_loads<S>(frame.d1, frame.d2, Vec3<S>(frame.d1.cross(frame.d2)), force, left.M);
    placed.origin = left.R;
    placed.parameters.twist_ratio = twist_ratio;
    return placed_states(placed, s);
  });
}

}  // namespace detail

/// The states at the arc lengths s (0 <= s[0] <= ... <= length) of a rod of `length` from its
/// state `left` at s = 0 under the constant internal force (global frame, scaled units): by the
/// closed form (place_from_loads); in the weak-force regime (weak_force_regime over `length`) or
/// with the force within 1e-3 rad of left.d3, by the Taylor integration, which is differentiable
/// through force = 0 and force || d3, where the closed form's axes are not (Mpfr, which carries
/// no derivatives, integrates only with its axis along d3: mpfr_states_by_closed_form). The route of
/// BoundaryProblem::states for the kinds whose unknowns are the left-end loads, and of each
/// segment of the multiple-shooting stage.
template <class S>
std::vector<RodIvpState<S>> states_from_left_end(const RodIvpState<S>& left, const Vec3<S>& force,
                                                 const S& twist_ratio, const S& length, const std::vector<S>& s) {
  // Integrated in the weak-force regime, and where the force lies within 1e-3 rad of d3: there
  // the closed form's axis Y = Z x d3 / |Z x d3| (place_from_loads) would lose 3 digits, and
  // along d3 (the straight rod under axial load) it is undefined. The norms, taken without
  // underflow, only decide the regime and the step estimate (their derivatives at 0 are not used).
  const S F = norm_without_underflow(force), across = norm_without_underflow(Vec3<S>(force.cross(left.d3)));
  if constexpr (std::is_same_v<S, Mpfr>) {
    // Mpfr has no Jets to carry through force = 0: the closed form everywhere it is defined, as a
    // Taylor step costs 400 to 10^5 double steps there (weak_force_step_limit).
    if (auto states = detail::mpfr_states_by_closed_form(left, force, F, across, twist_ratio, s)) return *states;
  }
  const S moment_norm = norm_without_underflow(left.M);
  if (weak_force_regime(F, moment_norm, length) || across * 1000 <= F) {
    // At most weak_force_step_limit steps (expected_taylor_steps): an iterate coiled further is
    // refused (not evaluable) before the integration starts, instead of costing seconds per evaluation.
    const TaylorOptions options = capped_weak_force_options<S>(
        expected_taylor_steps_from_norms(F, moment_norm, twist_ratio, length),
        [](const std::string& why) { throw std::runtime_error("the rod's Taylor integration would take " + why); });
    TaylorIvp<S> ivp(force, twist_ratio, options);
    return ivp.integrate(left, s);
  }
  PlacedRod<S> placed = detail::place_from_loads<S>(left.d1, left.d2, left.d3, force, left.M);
  placed.origin = left.R;
  placed.parameters.twist_ratio = twist_ratio;
  return placed_states(placed, s);
}

}  // namespace kirchhoff
