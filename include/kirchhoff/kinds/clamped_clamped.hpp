#pragma once
/// \file
/// The clamped-clamped kind's model: the left-load unknowns (left_loads.hpp), the right frame
/// and its residual.

#include "kirchhoff/frame.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/kinds/left_loads.hpp"
#include "kirchhoff/kinds/rod_at_clamp.hpp"
#include "kirchhoff/placed_rod.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// clamped-clamped: residual R(L) - R_R, d1(L) - d1_R, d2(L) - d2_R (nine consistent equations,
/// rank six). The right frame is checked and made orthonormal like the left one.
template <class D>
class ClampedModel : public LeftLoadsModel<D> {
 public:
  using End = ClampedEnd<D>;
  ClampedModel(const RodAtClamp<D>& /*rod*/, const End& end, const D& /*EI*/, double& frame_adjustment)
      : LeftLoadsModel<D>(end.position) {
    const OrthonormalPair<D> frame = clamp_frame(end.d1, end.d2, "right", frame_adjustment);
    d1_ = frame.d1;
    d2_ = frame.d2;
  }

  template <class S>
  void end_residual(const RodAtClamp<D>& /*rod*/, const RodIvpState<S>& end, S* r) const {
    this->position_residual(end, r);
    const Vec3<S> e1 = end.d1 - cast<S>(d1_), e2 = end.d2 - cast<S>(d2_);
    for (int i = 0; i < 3; ++i) {
      r[3 + i] = e1[i];
      r[6 + i] = e2[i];
    }
  }

 private:
  Vec3<D> d1_, d2_;
};

}  // namespace kirchhoff::detail
