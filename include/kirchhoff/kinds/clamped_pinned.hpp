#pragma once
/// \file
/// The clamped-pinned kind's model: the left-load unknowns (left_loads.hpp) and its residual.

#include "kirchhoff/ivp.hpp"
#include "kirchhoff/kinds/left_loads.hpp"
#include "kirchhoff/kinds/rod_at_clamp.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// clamped-pinned: residual R(L) - R_R and M(L) (the moment vanishes at the pin), 6 x 6.
template <class D>
class PinnedModel : public LeftLoadsModel<D> {
 public:
  using End = PinnedEnd<D>;
  PinnedModel(const RodAtClamp<D>& /*rod*/, const End& end, const D& /*EI*/, double& /*frame_adjustment*/)
      : LeftLoadsModel<D>(end.position) {}

  template <class S>
  void end_residual(const RodAtClamp<D>& /*rod*/, const RodIvpState<S>& end, S* r) const {
    this->position_residual(end, r);
    for (int i = 0; i < 3; ++i) r[3 + i] = end.M[i];
  }
};

}  // namespace kirchhoff::detail
