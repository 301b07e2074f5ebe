#pragma once
/// \file
/// Boundary conditions as residual vectors over named unknowns (paper Sec. 3), one interface for
/// every kind of problem.hpp. A BoundaryProblem<D> is built from a typed Problem<D> (or a
/// Problem<Decimal>, converted by to_problem), validates it naming the field, and holds the data in the
/// working scalar D (scaled units: forces and moments divided by EI); residual<S>() evaluates in
/// S = D or in ceres::Jet<D, N> for exact derivatives. Each kind's start, placement and residual
/// is one model class below (detail::LoadedModel, ...), selected by the problem's right end.
///
/// The frames (left, and right for clamped-clamped) are checked (1e-12) and replaced by the
/// nearest orthonormal pairs at the precision of D (frame.hpp), so that a rotation can match them.

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <variant>
#include <vector>

#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/frame.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// A closed-form rod placed in the global frame: global = origin + axes * (XYZ coordinates).
template <class S>
struct PlacedRod {
  Mat3<S> axes;                 ///< columns X, Y, Z in global coordinates
  Vec3<S> origin;               ///< R(0) in global coordinates
  RodParameters<S> parameters;  ///< the closed form's integrals and initial angles
};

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

template <class S, class D>
S cast(const D& d) {
  return S(d);
}
template <class S, class D>
Vec3<S> cast(const Vec3<D>& v) {
  return Vec3<S>(S(v[0]), S(v[1]), S(v[2]));
}

/// What every kind's model shares: the rod and its left clamp at the working precision (the frame
/// orthonormal, d3 = d1 x d2), scaled units.
template <class D>
struct RodAtClamp {
  D length, twist_ratio;
  Vec3<D> position, d1, d2, d3;
};

/// The frame of a clamp, checked (check_frame, fields `where`.d1, `where`.d2), then made orthonormal
/// at the precision of T; `adjustment` becomes the larger of itself and this frame's adjustment.
template <class T>
OrthonormalPair<T> clamp_frame(const Vec3<T>& d1, const Vec3<T>& d2, const std::string& where, double& adjustment) {
  check_frame(d1, d2, where + ".d1", where + ".d2");
  OrthonormalPair<T> pair = nearest_orthonormal(d1, d2);
  adjustment = std::max(adjustment, pair.adjustment);
  return pair;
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

// Each kind's model: `End` (its type in problem.hpp), unknowns_are_left_loads, unknown_names(),
// default_start(rod), place<S>(rod, x) (the axes and F, Mz, M3, P, z0, alpha0, gamma0;
// BoundaryProblem::place adds the origin and b) and end_residual<S>(rod, end state, r).

/// clamped-loaded (Sec. 3.1): Z along the right-end force (along the right-end moment when the
/// force is zero), Y = Z x d3L, X = Y x Z; alpha0 = 0, gamma0 the angle from Y x d3L to d1L.
/// Unknowns M3, P = beta'(0); residual kappa(L) - kappa_bar(L) (eqn 18). Degenerate variant, d3L
/// parallel to Z: M3 = +-Mz is known, and the unknowns are the initial bending curvatures.
template <class D>
class LoadedModel {
 public:
  using End = LoadedEnd<D>;
  static constexpr bool unknowns_are_left_loads = false;
  static constexpr bool residual_needs_position = false;  ///< end_residual reads M and the frame only

  LoadedModel(const RodAtClamp<D>& rod, const End& end, const D& EI, double& /*frame_adjustment*/) {
    using std::atan2;
    using std::sqrt;
    force_ = end.force / EI;
    moment_ = end.moment / EI;
    const D F = sqrt(force_.squaredNorm()), Mn = sqrt(moment_.squaredNorm());
    const Vec3<D> Z = F > 0 ? Vec3<D>(force_ / F) : (Mn > 0 ? Vec3<D>(moment_ / Mn) : rod.d3);
    const Vec3<D> y = Z.cross(rod.d3);
    const D ny = sqrt(y.squaredNorm());
    degenerate_ = !(ny > 64 * ScalarTraits<D>::epsilon());
    const Vec3<D> Y = degenerate_ ? Vec3<D>(Z.cross(rod.d1).normalized()) : Vec3<D>(y / ny);
    axes_.col(0) = Y.cross(Z);
    axes_.col(1) = Y;
    axes_.col(2) = Z;
    F_ = F;
    Mz_ = moment_.dot(Z);
    z0_ = Z.dot(rod.d3);
    sin_beta0_ = ny;
    if (!degenerate_) gamma0_ = atan2(rod.d1.dot(Y), rod.d1.dot(Y.cross(rod.d3)));
  }
  const std::vector<std::string>& unknown_names() const { return End::unknown_names(degenerate_); }

  /// The straight-rod estimate of the left-end moment, M(0) = M_R + l d3L x F with the lever
  /// l = L; under a tension so strong that the rod turns into the force within a boundary layer
  /// (sqrt(F) L cos(beta0 / 2) > 100, beta0 the angle from F to d3L), the layer's lever
  /// l = 1 / (sqrt(F) cos(beta0 / 2)), which makes |P| = 2 sqrt(F) sin(beta0 / 2), the separatrix's.
  std::vector<D> default_start(const RodAtClamp<D>& rod) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    const D F = sqrt(force_.squaredNorm());
    D lever = rod.length;
    if (F > 0) {
      const D cos_half = sqrt(std::max<D>(D(0), (1 + rod.d3.dot(force_) / F) / 2));
      if (sqrt(F) * rod.length * cos_half > 100) lever = 1 / (sqrt(F) * cos_half);
    }
    const Vec3<D> guess = moment_ + lever * rod.d3.cross(force_);
    const D k1 = guess.dot(rod.d1), k2 = guess.dot(rod.d2);
    if (degenerate_) return {k1, k2};
    // P = beta'(0) = kappa1 sin(gamma0) + kappa2 cos(gamma0) (eqn 2 at s = 0, alpha0 = 0).
    const Vec3<D> Y = axes_.col(1);
    const D g0 = atan2(rod.d1.dot(Y), rod.d1.dot(Y.cross(rod.d3)));
    return {guess.dot(rod.d3), k1 * sin(g0) + k2 * cos(g0)};
  }

  template <class S>
  PlacedRod<S> place(const RodAtClamp<D>& rod, const S* x) const {
    using std::atan2;
    using std::sqrt;
    PlacedRod<S> placed;
    RodParameters<S>& p = placed.parameters;
    placed.axes = axes_.template cast<S>();
    p.F = cast<S>(F_);
    p.Mz = cast<S>(Mz_);
    if (!degenerate_) {
      p.z0 = cast<S>(z0_);
      p.sin_beta0 = cast<S>(sin_beta0_);
      p.alpha0 = S(0);
      p.gamma0 = cast<S>(gamma0_);
      p.M3 = x[0];
      p.P = x[1];
      return placed;
    }
    const Vec3<S> d1 = cast<S>(rod.d1), d2 = cast<S>(rod.d2), d3 = cast<S>(rod.d3);
    const Vec3<S> Z = placed.axes.col(2);
    // d3L = +-Z: M3 = +-Mz; the bending kappa1 d1 + kappa2 d2 sets beta'(0) and alpha0 through
    // d3'(0) = kappa x d3 = kappa2 d1 - kappa1 d2 = +-P (cos alpha0, sin alpha0, 0) in XYZ.
    const bool top = Z.dot(d3) > 0;
    p.z0 = top ? S(1) : S(-1);
    p.sin_beta0 = S(0);
    p.M3 = top ? p.Mz : S(-p.Mz);
    const Vec3<S> bend = placed.axes.transpose() * Vec3<S>(x[1] * d1 - x[0] * d2);
    p.P = sqrt(bend[0] * bend[0] + bend[1] * bend[1]);
    p.alpha0 = top ? atan2(bend[1], bend[0]) : atan2(-bend[1], -bend[0]);
    const Vec3<S> d1_xyz = placed.axes.transpose() * d1;
    const S psi = atan2(d1_xyz[1], d1_xyz[0]);
    // z0 = 1: d1 = Rz(alpha0 + gamma0) e1; z0 = -1: d1 = -Rz(alpha0 - gamma0) e1.
    p.gamma0 = top ? S(psi - p.alpha0) : S(p.alpha0 - psi - ScalarTraits<S>::pi());
    return placed;
  }

  /// kappa(L) - kappa_bar(L): kappa_i = M . d_i, kappa_3 = M . d3 / b, kappa_bar from M_R.
  template <class S>
  void end_residual(const RodAtClamp<D>& rod, const RodIvpState<S>& end, S* r) const {
    const Vec3<S> dM = end.M - cast<S>(moment_);
    r[0] = dM.dot(end.d1);
    r[1] = dM.dot(end.d2);
    r[2] = dM.dot(end.d3) / cast<S>(rod.twist_ratio);
  }

 private:
  Vec3<D> force_, moment_;  // scaled
  Mat3<D> axes_;            // the fixed X, Y, Z
  // What place() reads that the unknowns do not change: |F|, Mz = M_R . Z, and the tilt of d3L,
  // z0 = Z . d3L, sin(beta0) = |Z x d3L|, gamma0 (not degenerate).
  D F_, Mz_, z0_, sin_beta0_, gamma0_ = D(0);
  bool degenerate_ = false;
};

/// clamped-position (Sec. 3.2): tension F given; unknowns Mz, M3, beta0, P. Y is fixed as the
/// normal of the plane of d3L and the chord R_R - R_L (d2L when they are parallel); Z is d3L
/// turned by -beta0 about Y. Residual R(L) - R_R (eqn 21): three equations in four unknowns.
template <class D>
class PositionModel {
 public:
  using End = PositionEnd<D>;
  static constexpr bool unknowns_are_left_loads = false;
  static constexpr bool residual_needs_position = true;

  PositionModel(const RodAtClamp<D>& rod, const End& end, const D& EI, double& /*frame_adjustment*/)
      : position_(end.position), tension_(end.tension / EI) {
    using std::sqrt;
    if (!(end.tension >= 0)) throw InvalidInput("tension", "must be >= 0");
    const Vec3<D> chord = position_ - rod.position;
    const Vec3<D> n = rod.d3.cross(chord);
    const D nn = sqrt(n.squaredNorm());
    axis_y_ = (nn > 1e-8 * sqrt(chord.squaredNorm())) ? Vec3<D>(n / nn) : rod.d2;
  }
  const std::vector<std::string>& unknown_names() const { return End::unknown_names(); }

  /// beta0 the angle from the chord to d3L, no moment, a small bending rate 1/(10 L).
  std::vector<D> default_start(const RodAtClamp<D>& rod) const {
    using std::atan2;
    using std::sqrt;
    const Vec3<D> chord = position_ - rod.position;
    const D beta0 = chord.squaredNorm() > 0 ? D(atan2(D(sqrt(rod.d3.cross(chord).squaredNorm())), rod.d3.dot(chord))) : D(0);
    return {D(0), D(0), beta0, D(D(1) / (10 * rod.length))};
  }

  template <class S>
  PlacedRod<S> place(const RodAtClamp<D>& rod, const S* x) const {
    using std::abs;
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    PlacedRod<S> placed;
    RodParameters<S>& p = placed.parameters;
    const Vec3<S> d1 = cast<S>(rod.d1), d3 = cast<S>(rod.d3);
    // beta0 wrapped to (-pi, pi]; beta0 < 0 is beta = -beta0 seen from alpha0 = pi.
    const S pi = ScalarTraits<S>::pi();
    S beta0 = x[2];
    const double turns = std::floor(to_double(beta0 / (2 * pi)) + 0.5);
    beta0 -= 2 * pi * S(turns);
    const Vec3<S> Y = cast<S>(axis_y_);
    const Vec3<S> across = Y.cross(d3);
    const Vec3<S> Z = cos(beta0) * d3 - sin(beta0) * across;
    placed.axes.col(0) = Y.cross(Z);
    placed.axes.col(1) = Y;
    placed.axes.col(2) = Z;
    p.F = cast<S>(tension_);
    p.Mz = x[0];
    p.M3 = x[1];
    p.P = x[3];
    p.z0 = cos(beta0);
    p.sin_beta0 = abs(sin(beta0));
    p.alpha0 = beta0 >= 0 ? S(0) : pi;
    // gamma0: from the frame (alpha0, |beta0|, 0) to d1L about d3L.
    const S ca = cos(p.alpha0), sa = sin(p.alpha0), cb = p.z0, sb = p.sin_beta0;
    const Vec3<S> e1 = placed.axes * Vec3<S>(ca * cb, sa * cb, -sb);
    const Vec3<S> e2 = placed.axes * Vec3<S>(-sa, ca, S(0));
    p.gamma0 = atan2(d1.dot(e2), d1.dot(e1));
    return placed;
  }

  template <class S>
  void end_residual(const RodAtClamp<D>& /*rod*/, const RodIvpState<S>& end, S* r) const {
    const Vec3<S> dR = end.R - cast<S>(position_);
    for (int i = 0; i < 3; ++i) r[i] = dR[i];
  }

 private:
  Vec3<D> position_;
  D tension_;  // scaled
  Vec3<D> axis_y_;
};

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

/// The model of each right end, in the order of RightEnd.
template <class D>
using KindModel = std::variant<LoadedModel<D>, PositionModel<D>, PinnedModel<D>, ClampedModel<D>>;

/// Throws InvalidInput(path, "must be finite") for the first non-finite component.
template <class T>
void require_finite(const T& x, const std::string& path) {
  if (!is_finite(x)) throw InvalidInput(path, "must be finite");
}
template <class T>
void require_finite(const Vec3<T>& v, const std::string& path) {
  for (int i = 0; i < 3; ++i) require_finite(v[i], path + "[" + std::to_string(i) + "]");
}

}  // namespace detail

/// Throws InvalidInput naming "rod.length", "rod.twist_ratio" or "rod.bending_stiffness" unless
/// each is finite and > 0.
template <class T>
void validate_rod(const Rod<T>& rod) {
  const auto positive = [](const T& x, const char* field) {
    if (!(is_finite(x) && x > 0)) throw InvalidInput(field, "must be finite and > 0, got " + Decimal(to_double(x)).text);
  };
  positive(rod.length, "rod.length");
  positive(rod.twist_ratio, "rod.twist_ratio");
  positive(rod.bending_stiffness, "rod.bending_stiffness");
}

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
  // Measured (a probe at 256 bits, Z 1e-2 to 1e-60 rad from d3, the frame rounded to 256 bits):
  // with the frame made orthonormal at p + k bits, M(0) is off by 2^-(p + k - log2(1 / theta))
  // and the frame by its 2^-p move; without, M(0) by 2^-p / theta whatever k. Asserted at those
  // angles against the Taylor IVP at 2p bits: WeakForceMpfr.LeftEndStatesByTheClosedForm....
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

/// A boundary-value problem in the scalar D, validated, with one model per kind: its unknowns,
/// default start, residual (for any S: D, or ceres::Jet for derivatives) and the solved rod
/// (samples(), ends()). Scaled units inside, problem units in what it returns as RodSample.
/// Compiled for double, long double, Binary128 and Mpfr.
template <class D>
class BoundaryProblem {
 public:
  /// A problem posed in code. Throws InvalidInput naming the field ("rod.length", "left.d1",
  /// "right.force[2]", "tension", "start.P") for a number that is not finite, a length, twist
  /// ratio or EI not > 0, a frame that is not orthonormal to 1e-12 (check_frame), a negative
  /// tension, or a start naming no unknown. The frames are then replaced by the nearest
  /// orthonormal pairs at the precision of D (frame_adjustment() says by how much).
  explicit BoundaryProblem(const Problem<D>& problem);
  /// A problem from a file: every number converted to D from its decimal text (to_problem).
  explicit BoundaryProblem(const Problem<Decimal>& spec) : BoundaryProblem(to_problem<D>(spec)) {}

  /// The problem as posed (units of the problem, frames as given).
  const Problem<D>& problem() const { return problem_; }
  ProblemKind kind() const { return problem_.kind(); }  ///< of the problem
  /// Size of the solver's vector (the kind's, or 2 for degenerate clamped-loaded).
  int num_unknowns() const { return static_cast<int>(unknown_names().size()); }
  /// Size of the residual.
  int num_residuals() const {
    return std::visit([](const auto& end) { return end.num_residuals; }, problem_.right);
  }
  /// The unknowns, in the order of the solver's vector.
  const std::vector<std::string>& unknown_names() const {
    return std::visit([](const auto& model) -> const std::vector<std::string>& { return model.unknown_names(); },
                      model_);
  }
  /// What each unknown measures (the kind's unknown_dimensions).
  std::vector<UnknownDimension> unknown_dimensions() const {
    return std::visit(
        [](const auto& end) {
          return std::vector<UnknownDimension>(end.unknown_dimensions.begin(), end.unknown_dimensions.end());
        },
        problem_.right);
  }
  /// The problem's start where it names an unknown, else the kind's default (LoadedModel: the
  /// straight-rod estimate of the left-end moment; the others: a tension 1/L^2 along the chord).
  const std::vector<D>& start() const { return start_; }
  const D& length() const { return rod_.length; }            ///< L, scaled
  const D& twist_ratio() const { return rod_.twist_ratio; }  ///< b
  /// EI in the units of the problem (1 for a scaled rod).
  const D& bending_stiffness() const { return problem_.rod.bending_stiffness; }
  /// Largest component change made to make the given frames orthonormal (nearest_orthonormal).
  double frame_adjustment() const { return frame_adjustment_; }

  /// The closed-form rod for the unknowns x.
  template <class S>
  PlacedRod<S> place(const S* x) const {
    return std::visit([&](const auto& model) { return place_by<S>(model, x); }, model_);
  }
  /// The residual vector (num_residuals() entries) for the unknowns x.
  template <class S>
  void residual(const S* x, S* r) const {
    end_residual<S>(end_state<S>(x, residual_needs_position()), r);
  }
  /// The state at s = L in the global frame (what residual() and ends() use): by the closed form;
  /// for the kinds whose unknowns are the left-end force and moment, in the weak-force regime
  /// (weak_force_regime: |moment| > 10^3 |force| max(1, L), or force = 0) or with the force within
  /// 1e-3 rad of d3L, by the Taylor integration from the left end instead, which is
  /// differentiable through force = 0 and force || d3L, where the closed form's axes are not.
  /// Without `with_position` (the residual of a kind whose residual has no position), R is the
  /// origin where the closed form would take it from M (ClosedFormRod(parameters, false)).
  template <class S>
  RodIvpState<S> end_state(const S* x, bool with_position = true) const {
    // By the model's type, so that a kind's x is read only as that kind's (a 2-unknown x never
    // meets the left-load kinds' six reads, not even in the compiler's bounds analysis).
    return std::visit(
        [&](const auto& model) -> RodIvpState<S> {
          if constexpr (std::decay_t<decltype(model)>::unknowns_are_left_loads) {
            return states<S>(x, {detail::cast<S>(rod_.length)})[0];
          } else {  // one closed-form state, without the vectors of states() (the residual's path)
            const PlacedRod<S> placed = place_by<S>(model, x);
            return in_global_frame(
                placed, ClosedFormRod<S>(placed.parameters, with_position).state(detail::cast<S>(rod_.length)));
          }
        },
        model_);
  }
  /// The states at the arc lengths s (0 <= s[0] <= s[1] <= ... <= L) in the global frame, by the
  /// same route as end_state (closed form, or one integration with dense output). Scaled units.
  template <class S>
  std::vector<RodIvpState<S>> states(const S* x, const std::vector<S>& s) const;
  /// The integrals F, Mz, M3 and H (scaled units) of the rod for the unknowns x, from the state at
  /// s = 0 and the force, so that they exist wherever end_state does (also at force = 0 and force
  /// along d3L, where the closed form's axes do not).
  struct Integrals {
    D F;   ///< |force|
    D Mz;  ///< moment along the force
    D M3;  ///< twisting moment M . d3
    D H;   ///< energy (eqn 20)
  };
  /// The integrals for the unknowns x (see Integrals).
  Integrals integrals(const std::vector<D>& x) const;
  /// The residual from the state at s = L in the global frame (shared by the closed form and the
  /// shooting baseline, so that both solve exactly the same equations).
  template <class S>
  void end_residual(const RodIvpState<S>& end, S* r) const {
    std::visit([&](const auto& model) { model.template end_residual<S>(rod_, end, r); }, model_);
  }
  /// The state at s = 0 in the global frame (R, d_i of the clamp, M(0) from eqn 2 at s = 0),
  /// from which an initial-value integration reproduces the rod: the shooting baseline's start.
  RodIvpState<D> initial_state(const std::vector<D>& x) const;
  /// The constant internal force in the global frame, scaled units.
  Vec3<D> force(const std::vector<D>& x) const { return force<D>(x.data()); }
  /// The same for any S (D, or ceres::Jet for derivatives).
  template <class S>
  Vec3<S> force(const S* x) const {
    if (unknowns_are_left_loads()) return Vec3<S>(x[0], x[1], x[2]);
    const PlacedRod<S> placed = place<S>(x);
    return Vec3<S>(placed.axes.col(2) * placed.parameters.F);
  }
  /// Half the squared residual norm: the paper's cost f1 or f2.
  D cost(const std::vector<D>& x) const;

  /// Both ends for the unknowns x (samples at 0 and L; the left end from initial_state, without
  /// an elliptic function).
  std::pair<RodSample<D>, RodSample<D>> ends(const std::vector<D>& x) const;
  /// The rod for the unknowns x at the arc lengths s (0 <= s[0] <= ... <= L), by the route of
  /// states(): the one routine behind result samples, pictures and scenes.
  std::vector<RodSample<D>> samples(const std::vector<D>& x, const std::vector<D>& s) const;
  /// The same at n + 1 equally spaced arc lengths s_i = L i / n (n >= 1).
  std::vector<RodSample<D>> samples(const std::vector<D>& x, int n) const;

 private:
  bool unknowns_are_left_loads() const {
    return std::visit([](const auto& model) { return model.unknowns_are_left_loads; }, model_);
  }
  /// The closed-form rod of `model` (the problem's own) for the unknowns x.
  template <class S, class Model>
  PlacedRod<S> place_by(const Model& model, const S* x) const {
    PlacedRod<S> placed = model.template place<S>(rod_, x);
    placed.origin = detail::cast<S>(rod_.position);
    placed.parameters.twist_ratio = detail::cast<S>(rod_.twist_ratio);
    return placed;
  }
  bool residual_needs_position() const {
    return std::visit([](const auto& model) { return model.residual_needs_position; }, model_);
  }
  static detail::KindModel<D> make_model(const Problem<D>& problem, const detail::RodAtClamp<D>& rod,
                                         double& frame_adjustment);

  Problem<D> problem_;
  double frame_adjustment_ = 0;  // before rod_, whose initialisation sets it
  detail::RodAtClamp<D> rod_;    // scaled, the frame orthonormal
  detail::KindModel<D> model_;
  std::vector<D> start_;
};

// ---------------------------------------------------------------------------------------------

template <class D>
detail::KindModel<D> BoundaryProblem<D>::make_model(const Problem<D>& problem, const detail::RodAtClamp<D>& rod,
                                                    double& frame_adjustment) {
  return std::visit(
      [&](const auto& end) -> detail::KindModel<D> {
        using End = std::decay_t<decltype(end)>;
        using Model = std::variant_alternative_t<static_cast<std::size_t>(End::kind), detail::KindModel<D>>;
        static_assert(std::is_same_v<typename Model::End, End>, "KindModel and RightEnd list the kinds in one order");
        return Model(rod, end, problem.rod.bending_stiffness, frame_adjustment);
      },
      problem.right);
}

template <class D>
BoundaryProblem<D>::BoundaryProblem(const Problem<D>& problem)
    : problem_(problem),
      rod_([&] {
        const Rod<D>& r = problem.rod;
        validate_rod(r);
        detail::require_finite(problem.left.position, "left.position");
        detail::require_finite(problem.left.d1, "left.d1");
        detail::require_finite(problem.left.d2, "left.d2");
        std::visit(
            [](const auto& end) {
              std::size_t i = 0;
              std::apply([&](const auto&... field) { (detail::require_finite(field, end.fields[i++]), ...); }, end.tie());
            },
            problem.right);
        const OrthonormalPair<D> frame =
            detail::clamp_frame(problem.left.d1, problem.left.d2, "left", frame_adjustment_);
        return detail::RodAtClamp<D>{r.length, r.twist_ratio, problem.left.position, frame.d1, frame.d2,
                                     frame.d1.cross(frame.d2)};
      }()),
      model_(make_model(problem, rod_, frame_adjustment_)) {
  start_ = std::visit([&](const auto& model) { return model.default_start(rod_); }, model_);
  // A start given in the problem replaces the default, unknown by unknown.
  const std::vector<std::string>& names = unknown_names();
  for (const auto& [name, value] : problem.start) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InvalidInput("start." + name, "is not an unknown of " + to_string(kind()));
    start_[static_cast<std::size_t>(it - names.begin())] = value;
  }
  for (std::size_t i = 0; i < start_.size(); ++i)
    if (!is_finite(start_[i])) throw InvalidInput("start." + names[i], "must be finite");
}

template <class D>
template <class S>
std::vector<RodIvpState<S>> BoundaryProblem<D>::states(const S* x, const std::vector<S>& s) const {
  using detail::cast;
  if (unknowns_are_left_loads()) {
    const RodIvpState<S> left{cast<S>(rod_.position), cast<S>(rod_.d1), cast<S>(rod_.d2), cast<S>(rod_.d3),
                              Vec3<S>(x[3], x[4], x[5])};
    return states_from_left_end<S>(left, Vec3<S>(x[0], x[1], x[2]), cast<S>(rod_.twist_ratio),
                                   cast<S>(rod_.length), s);
  }
  return placed_states(place<S>(x), s);
}

template <class D>
typename BoundaryProblem<D>::Integrals BoundaryProblem<D>::integrals(const std::vector<D>& x) const {
  using std::sqrt;
  const RodIvpState<D> left = initial_state(x);
  const Vec3<D> f = force(x);
  const D F = sqrt(f.squaredNorm()), Mn = sqrt(left.M.squaredNorm());
  // Z as the closed form takes it: along the force, without one along the (then constant) moment.
  const Vec3<D> Z = F > 0 ? Vec3<D>(f / F) : (Mn > 0 ? Vec3<D>(left.M / Mn) : rod_.d3);
  return {F, left.M.dot(Z), left.M.dot(rod_.d3), rod_invariants(left, f, rod_.twist_ratio).H};
}

template <class D>
RodIvpState<D> BoundaryProblem<D>::initial_state(const std::vector<D>& x) const {
  using std::cos;
  using std::sin;
  using std::sqrt;
  RodIvpState<D> y{rod_.position, rod_.d1, rod_.d2, rod_.d3, Vec3<D>::Zero()};
  if (unknowns_are_left_loads()) {
    y.M = Vec3<D>(x[3], x[4], x[5]);  // the unknowns are M(0) itself
    return y;
  }
  // kappa(0) from eqn 2 at s = 0: alpha'(0) sin(beta0) = (Mz - M3 z0)/sin(beta0), beta'(0) = P,
  // in the frame (alpha0, beta0, gamma0); no elliptic function is involved.
  const PlacedRod<D> placed = place<D>(x.data());
  const RodParameters<D>& p = placed.parameters;
  const detail::InitialTilt<D> tilt = detail::initial_tilt(p);
  const D alpha_sinb = tilt.sin_beta0 > 0 ? D(tilt.q0 / tilt.sin_beta0) : D(0);
  const D cg = cos(p.gamma0), sg = sin(p.gamma0);
  const D k1 = -alpha_sinb * cg + p.P * sg, k2 = alpha_sinb * sg + p.P * cg;
  y.M = k1 * rod_.d1 + k2 * rod_.d2 + p.M3 * rod_.d3;
  return y;
}

template <class D>
D BoundaryProblem<D>::cost(const std::vector<D>& x) const {
  std::vector<D> r(num_residuals());
  residual<D>(x.data(), r.data());
  D sum(0);
  for (const D& ri : r) sum += ri * ri;
  return sum / 2;
}

namespace detail {
/// A scaled integrator state at s as a RodSample in the units of the problem (EI), with kappa from
/// M = kappa1 d1 + kappa2 d2 + b kappa3 d3.
template <class D>
RodSample<D> to_sample(const D& s, const RodIvpState<D>& y, const Vec3<D>& force, const D& EI, const D& b) {
  return RodSample<D>{s,     y.R,   y.d1, y.d2, y.d3, Vec3<D>(y.M.dot(y.d1), y.M.dot(y.d2), y.M.dot(y.d3) / b),
                      force, y.M * EI};
}
}  // namespace detail

template <class D>
std::pair<RodSample<D>, RodSample<D>> BoundaryProblem<D>::ends(const std::vector<D>& x) const {
  const Vec3<D> f = force(x) * bending_stiffness();
  return {detail::to_sample(D(0), initial_state(x), f, bending_stiffness(), rod_.twist_ratio),
          detail::to_sample(rod_.length, end_state<D>(x.data()), f, bending_stiffness(), rod_.twist_ratio)};
}

template <class D>
std::vector<RodSample<D>> BoundaryProblem<D>::samples(const std::vector<D>& x, const std::vector<D>& s) const {
  const Vec3<D> f = force(x) * bending_stiffness();
  const std::vector<RodIvpState<D>> y = states<D>(x.data(), s);
  std::vector<RodSample<D>> out;
  for (std::size_t i = 0; i < s.size(); ++i)
    out.push_back(detail::to_sample(s[i], y[i], f, bending_stiffness(), rod_.twist_ratio));
  return out;
}

template <class D>
std::vector<RodSample<D>> BoundaryProblem<D>::samples(const std::vector<D>& x, int n) const {
  if (n < 1) throw InvalidInput("samples", "needs n >= 1, got " + std::to_string(n));
  std::vector<D> s;
  for (int i = 0; i <= n; ++i) s.push_back(rod_.length * D(i) / D(n));
  return samples(x, s);
}

}  // namespace kirchhoff

namespace kirchhoff {
// Compiled once in src/instantiations.cpp (Binary128: binary128.hpp); the member templates
// (place, residual, states for ceres::Jet) instantiate where they are used.
extern template class BoundaryProblem<double>;
extern template class BoundaryProblem<long double>;
extern template class BoundaryProblem<Mpfr>;
}  // namespace kirchhoff
