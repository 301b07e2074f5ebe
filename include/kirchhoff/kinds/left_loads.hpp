#pragma once
/// \file
/// What the kinds solved for the left-end force and moment share (clamped-pinned,
/// clamped-clamped): their unknowns, start, placement and the position part of the residual.

#include <cmath>
#include <string>
#include <vector>

#include "kirchhoff/ivp.hpp"
#include "kirchhoff/kinds/rod_at_clamp.hpp"
#include "kirchhoff/placed_rod.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// The kinds whose unknowns are the internal force and moment at the left end (global frame):
/// Z along the force, without force along the (then constant) moment, else along d3L. Start: a
/// tension of the order of the bending scale 1/L^2 along the chord, no moment.
template <class D>
class LeftLoadsModel {
 public:
  static constexpr bool unknowns_are_left_loads = true;
  static constexpr bool residual_needs_position = true;  ///< R(L) - R_R (position_residual)

  explicit LeftLoadsModel(const Vec3<D>& right_position) : position_(right_position) {}
  const std::vector<std::string>& unknown_names() const { return left_load_names(); }

  std::vector<D> default_start(const RodAtClamp<D>& rod) const {
    using std::sqrt;
    const Vec3<D> chord = position_ - rod.position;
    const D cn = sqrt(chord.squaredNorm());
    const Vec3<D> f = (cn > 0 ? Vec3<D>(chord / cn) : rod.d3) / (rod.length * rod.length);
    return {f[0], f[1], f[2], D(0), D(0), D(0)};
  }

  template <class S>
  PlacedRod<S> place(const RodAtClamp<D>& rod, const S* x) const {
    return place_from_loads<S>(cast<S>(rod.d1), cast<S>(rod.d2), cast<S>(rod.d3), Vec3<S>(x[0], x[1], x[2]),
                               Vec3<S>(x[3], x[4], x[5]));
  }

 protected:
  template <class S>
  void position_residual(const RodIvpState<S>& end, S* r) const {
    const Vec3<S> dR = end.R - cast<S>(position_);
    for (int i = 0; i < 3; ++i) r[i] = dR[i];
  }

 private:
  Vec3<D> position_;
};

}  // namespace kirchhoff::detail
