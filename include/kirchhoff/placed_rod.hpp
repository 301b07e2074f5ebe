#pragma once
/// \file
/// The placement of a closed-form rod in the global frame (paper Sec. 3): PlacedRod (the XYZ
/// axes, the origin R(0) and the closed form's parameters), the placement from a state at the
/// rod's start under a given force (detail::place_from_loads), and the placed rod's states in the
/// global frame. Scaled units (forces and moments divided by EI).

#include <cmath>
#include <vector>

#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// A closed-form rod placed in the global frame: global = origin + axes * (XYZ coordinates).
template <class S>
struct PlacedRod {
  Mat3<S> axes;                 ///< columns X, Y, Z in global coordinates
  Vec3<S> origin;               ///< R(0) in global coordinates
  RodParameters<S> parameters;  ///< the closed form's integrals and initial angles
};

namespace detail {

/// A datum of the working scalar D as an S (D itself, or a ceres::Jet with zero derivative).
template <class S, class D>
S cast(const D& d) {
  return S(d);
}
/// The same for a vector, component by component.
template <class S, class D>
Vec3<S> cast(const Vec3<D>& v) {
  return Vec3<S>(S(v[0]), S(v[1]), S(v[2]));
}

/// The closed-form rod (axes, F, Mz, M3, P, z0, alpha0, gamma0) from a state at its start: the
/// frame d1, d2, d3 and the moment (global, scaled) under the constant force. Z along the force,
/// without force along the (then constant) moment, else along d3; Y = Z x d3, X = Y x Z,
/// alpha0 = 0, gamma0 the angle from Y x d3 to d1. The origin and twist ratio are the caller's.
template <class S>
PlacedRod<S> place_from_loads(const Vec3<S>& d1, const Vec3<S>& d2, const Vec3<S>& d3, const Vec3<S>& force,
                              const Vec3<S>& moment) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  PlacedRod<S> placed;
  RodParameters<S>& p = placed.parameters;
  p.F = sqrt(force.squaredNorm());
  const S Mn = sqrt(moment.squaredNorm());
  const Vec3<S> Z = p.F > 0 ? Vec3<S>(force / p.F) : (Mn > 0 ? Vec3<S>(moment / Mn) : d3);
  const Vec3<S> y = Z.cross(d3);
  const S ny = sqrt(y.squaredNorm());
  const Vec3<S> Y = y / ny;
  placed.axes.col(0) = Y.cross(Z);
  placed.axes.col(1) = Y;
  placed.axes.col(2) = Z;
  p.z0 = Z.dot(d3);
  p.sin_beta0 = ny;
  p.alpha0 = S(0);
  p.gamma0 = atan2(d1.dot(Y), d1.dot(Y.cross(d3)));
  p.Mz = moment.dot(Z);
  p.M3 = moment.dot(d3);
  p.P = moment.dot(d1) * sin(p.gamma0) + moment.dot(d2) * cos(p.gamma0);
  return placed;
}

}  // namespace detail

/// A closed-form state (XYZ of `placed`) in the global frame.
template <class S>
RodIvpState<S> in_global_frame(const PlacedRod<S>& placed, const RodState<S>& st) {
  const Mat3<S>& axes = placed.axes;
  return {placed.origin + axes * st.R, axes * st.d1, axes * st.d2, axes * st.d3, axes * st.M};
}

/// The states of a placed closed-form rod at the arc lengths s, in the global frame.
template <class S>
std::vector<RodIvpState<S>> placed_states(const PlacedRod<S>& placed, const std::vector<S>& s) {
  const ClosedFormRod<S> rod(placed.parameters);
  std::vector<RodIvpState<S>> out;
  out.reserve(s.size());
  for (const S& si : s) out.push_back(in_global_frame(placed, rod.state(si)));
  return out;
}

}  // namespace kirchhoff
