#pragma once
/// \file
/// RodSample: the solved rod at one arc length in the global frame and the units of the problem,
/// and its conversion from a scaled integrator state (detail::to_sample).

#include "kirchhoff/ivp.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// The solved rod at one arc length, in the global frame and the units of the problem: the
/// state a user of the library, the result files and the pictures read (the integrators' scaled
/// RodIvpState stays inside the library).
template <class T>
struct RodSample {
  T s{0};                        ///< arc length from the left end
  Vec3<T> position;              ///< centreline
  Vec3<T> d1;                    ///< first director
  Vec3<T> d2;                    ///< second director
  Vec3<T> d3;                    ///< tangent, d3 = d1 x d2
  Vec3<T> kappa;                 ///< body-frame curvatures kappa1, kappa2 and twist kappa3, 1/length
  Vec3<T> force;                 ///< internal force (constant along the rod)
  Vec3<T> moment;                ///< internal moment
};

namespace detail {
/// A scaled integrator state at s as a RodSample in the units of the problem (EI), with kappa from
/// M = kappa1 d1 + kappa2 d2 + b kappa3 d3.
template <class D>
RodSample<D> to_sample(const D& s, const RodIvpState<D>& y, const Vec3<D>& force, const D& EI, const D& b) {
  return RodSample<D>{s,     y.R,   y.d1, y.d2, y.d3, Vec3<D>(y.M.dot(y.d1), y.M.dot(y.d2), y.M.dot(y.d3) / b),
                      force, y.M * EI};
}
}  // namespace detail

}  // namespace kirchhoff
