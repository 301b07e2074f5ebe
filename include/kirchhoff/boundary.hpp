#pragma once
/// Boundary conditions as residual vectors over named unknowns (paper Sec. 3), one interface for
/// every kind of PROBLEM_FORMAT.md. A BoundaryProblem<D> holds the data in the working scalar D
/// (scaled units: forces and moments divided by EI); residual<S>() evaluates in S = D or in
/// ceres::Jet<D, N> for exact derivatives.
///
/// Kinds, unknowns and residuals (all scaled units):
///  clamped-loaded (Sec. 3.1): Z along the right-end force (along the right-end moment when the
///    force is zero), Y = Z x d3L, X = Y x Z; alpha0 = 0, gamma0 the angle from Y x d3L to d1L.
///    Unknowns M3, P = beta'(0). Residual kappa(L) - kappa_bar(L) (eqn 18); cost f1 = |r|^2 / 2.
///    Degenerate variant, d3L parallel to Z: M3 = +-Mz is known, and the unknowns are the initial
///    bending curvatures kappa1, kappa2 (body frame at s = 0).
///  clamped-position (Sec. 3.2): tension F given; unknowns Mz, M3, beta0, P. Y is fixed as the
///    normal of the plane of d3L and the chord R_R - R_L (d2L when they are parallel); Z is d3L
///    turned by -beta0 about Y. Residual R(L) - R_R (eqn 21); three equations in four unknowns.
///  clamped-pinned: unknowns the internal force and moment at the left end in the global frame,
///    force_x, force_y, force_z, moment_x, moment_y, moment_z. Residual R(L) - R_R and M(L) (the
///    moment vanishes at the pin): six equations in six unknowns.
///  clamped-clamped: the same unknowns; residual R(L) - R_R, d1(L) - d1_R, d2(L) - d2_R (nine
///    consistent equations, rank six).
/// The frames (left, and right for clamped-clamped) are checked (1e-12) and replaced by the
/// nearest orthonormal pairs at the precision of D (frame.hpp), so that a rotation can match them.

#include <algorithm>
#include <cmath>
#include <string>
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
  Mat3<S> axes;  ///< columns X, Y, Z in global coordinates
  Vec3<S> origin;
  RodParameters<S> parameters;
};

/// The state of one end in the global frame: position, frame, internal force and moment.
template <class T>
struct EndState {
  Vec3<T> position, d1, d2, force, moment;
};

template <class D>
class BoundaryProblem {
 public:
  /// From a problem file: converts every number to D and scales forces and moments by 1/EI.
  /// Throws InvalidInput naming the field for missing or inconsistent data (frames: check_frame).
  /// The frames are replaced by the nearest orthonormal pairs at the precision of D.
  explicit BoundaryProblem(const ProblemSpec& spec);

  ProblemKind kind() const { return kind_; }
  int num_unknowns() const { return static_cast<int>(names_.size()); }
  int num_residuals() const;
  const std::vector<std::string>& unknown_names() const { return names_; }
  /// The start of the file, else the default: the straight-rod estimate of the left-end moment,
  /// M(0) = M_R + L d3L x F (clamped-loaded), or a small tension along the chord (the others).
  const std::vector<D>& start() const { return start_; }
  const D& length() const { return length_; }
  const D& twist_ratio() const { return twist_ratio_; }
  /// EI in the units of the file (1 for a scaled rod).
  const D& bending_stiffness() const { return bending_stiffness_; }
  /// Largest component change made to make the given frames orthonormal (nearest_orthonormal).
  double frame_adjustment() const { return frame_adjustment_; }

  /// The closed-form rod for the unknowns x.
  template <class S>
  PlacedRod<S> place(const S* x) const;
  /// The residual vector (num_residuals() entries) for the unknowns x.
  template <class S>
  void residual(const S* x, S* r) const;
  /// The state at s = L in the global frame (what residual() and ends() use): by the closed form;
  /// for the kinds whose unknowns are the left-end force and moment, in the weak-force regime
  /// (weak_force_regime: |moment| > 10^3 |force| max(1, L), or force = 0) or with the force within
  /// 1e-3 rad of d3L, by the Taylor integration from the left end instead, which is
  /// differentiable through force = 0 and force || d3L, where the closed form's axes are not.
  template <class S>
  RodIvpState<S> end_state(const S* x) const;
  /// The states at the arc lengths s (0 <= s[0] <= s[1] <= ... <= L) in the global frame, by the
  /// same route as end_state (closed form, or one integration with dense output).
  template <class S>
  std::vector<RodIvpState<S>> states(const S* x, const std::vector<S>& s) const;
  /// The integrals F, Mz, M3 and H (scaled units) of the rod for the unknowns x, from the state at
  /// s = 0 and the force, so that they exist wherever end_state does (also at force = 0 and force
  /// along d3L, where the closed form's axes do not).
  struct Integrals {
    D F, Mz, M3, H;
  };
  Integrals integrals(const std::vector<D>& x) const;
  /// The residual from the state at s = L in the global frame (shared by the closed form and the
  /// shooting baseline, so that both solve exactly the same equations).
  template <class S>
  void end_residual(const RodIvpState<S>& end, S* r) const;
  /// The state at s = 0 in the global frame (R, d_i of the clamp, M(0) from eqn 2 at s = 0),
  /// from which an initial-value integration reproduces the rod: the shooting baseline's start.
  RodIvpState<D> initial_state(const std::vector<D>& x) const;
  /// The constant internal force in the global frame, scaled units.
  Vec3<D> force(const std::vector<D>& x) const;
  /// Half the squared residual norm: the paper's cost f1 or f2.
  D cost(const std::vector<D>& x) const;

  /// Both ends for the unknowns x, in the global frame and the units of the file.
  std::pair<EndState<D>, EndState<D>> ends(const std::vector<D>& x) const;

 private:
  /// True for the kinds whose unknowns are the internal force and moment at the left end.
  bool unknowns_are_left_loads() const {
    return kind_ == ProblemKind::ClampedPinned || kind_ == ProblemKind::ClampedClamped;
  }
  template <class S>
  static S cast(const D& d) {
    return S(d);
  }
  template <class S>
  static Vec3<S> cast(const Vec3<D>& v) {
    return Vec3<S>(S(v[0]), S(v[1]), S(v[2]));
  }
  /// The left-end frame and Euler data for Z known: Y = Z x d3L, alpha0 = 0, gamma0 from d1L.
  template <class S>
  void place_with_axis(const Vec3<S>& Z, PlacedRod<S>& rod) const;

  ProblemKind kind_;
  D length_, twist_ratio_, bending_stiffness_;
  Vec3<D> left_position_, left_d1_, left_d2_, left_d3_;
  Vec3<D> right_force_, right_moment_;  // clamped-loaded, scaled
  Vec3<D> right_position_, right_d1_, right_d2_;
  double frame_adjustment_ = 0;
  D tension_{0};
  // clamped-loaded: the fixed frame; clamped-position: the fixed Y.
  Mat3<D> loaded_axes_;
  bool degenerate_ = false;  // clamped-loaded with d3L parallel to Z
  Vec3<D> position_axis_y_;
  std::vector<std::string> names_;
  std::vector<D> start_;
};

// ---------------------------------------------------------------------------------------------

namespace detail {

template <class T>
Vec3<T> to_vec3(const Decimal3& v) {
  return Vec3<T>(to_scalar<T>(v[0]), to_scalar<T>(v[1]), to_scalar<T>(v[2]));
}

/// EI = E pi r^4 / 4 (the second moment of area of a circular section; pi r^4 / 2 as printed in
/// the paper does not reproduce Table 1: f1 at the start is 5.115 with it, 5.091 with pi r^4/4).
template <class T>
T bending_stiffness(const RodSpec& rod) {
  if (!rod.physical()) return T(1);
  const T r = to_scalar<T>(*rod.radius);
  return to_scalar<T>(*rod.young_modulus) * ScalarTraits<T>::pi() * r * r * r * r / 4;
}

template <class T>
T twist_ratio(const RodSpec& rod) {
  if (!rod.physical()) return to_scalar<T>(*rod.twist_ratio);
  return 1 / (1 + to_scalar<T>(*rod.poisson_ratio));
}

/// The frame of end `where` ("left", "right"): checked, then made orthonormal at the precision of
/// T; `adjustment` becomes the larger of itself and this frame's adjustment.
template <class T>
void set_frame(const Decimal3& d1, const Decimal3& d2, const std::string& where, Vec3<T>& out_d1,
               Vec3<T>& out_d2, double& adjustment) {
  const Vec3<T> v1 = to_vec3<T>(d1), v2 = to_vec3<T>(d2);
  check_frame(v1, v2, where + ".d1", where + ".d2");
  const OrthonormalPair<T> pair = nearest_orthonormal(v1, v2);
  out_d1 = pair.d1;
  out_d2 = pair.d2;
  adjustment = std::max(adjustment, pair.adjustment);
}

}  // namespace detail

template <class D>
BoundaryProblem<D>::BoundaryProblem(const ProblemSpec& spec) : kind_(spec.kind) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  length_ = to_scalar<D>(spec.rod.length);
  twist_ratio_ = detail::twist_ratio<D>(spec.rod);
  bending_stiffness_ = detail::bending_stiffness<D>(spec.rod);
  if (!(length_ > 0)) throw InvalidInput("rod.length", "must be > 0");
  if (!(twist_ratio_ > 0)) throw InvalidInput("rod", "twist ratio b must be > 0");
  if (!(bending_stiffness_ > 0)) throw InvalidInput("rod", "bending stiffness EI must be > 0");
  left_position_ = detail::to_vec3<D>(spec.left_position);
  detail::set_frame(spec.left_d1, spec.left_d2, "left", left_d1_, left_d2_, frame_adjustment_);
  left_d3_ = left_d1_.cross(left_d2_);
  const D& EI = bending_stiffness_;
  const auto need = [](bool ok, const char* field) {
    if (!ok) throw InvalidInput(field, "is required for this kind");
  };

  Vec3<D> left_moment_guess = Vec3<D>::Zero();
  switch (kind_) {
    case ProblemKind::ClampedLoaded: {
      need(spec.right_force.has_value(), "right.force");
      need(spec.right_moment.has_value(), "right.moment");
      right_force_ = detail::to_vec3<D>(*spec.right_force) / EI;
      right_moment_ = detail::to_vec3<D>(*spec.right_moment) / EI;
      const D F = sqrt(right_force_.squaredNorm());
      const D Mn = sqrt(right_moment_.squaredNorm());
      Vec3<D> Z = F > 0 ? Vec3<D>(right_force_ / F) : (Mn > 0 ? Vec3<D>(right_moment_ / Mn) : left_d3_);
      const Vec3<D> y = Z.cross(left_d3_);
      const D ny = sqrt(y.squaredNorm());
      degenerate_ = !(ny > 64 * ScalarTraits<D>::epsilon());
      const Vec3<D> Y = degenerate_ ? Vec3<D>(Z.cross(left_d1_).normalized()) : Vec3<D>(y / ny);
      loaded_axes_.col(0) = Y.cross(Z);
      loaded_axes_.col(1) = Y;
      loaded_axes_.col(2) = Z;
      left_moment_guess = right_moment_ + length_ * left_d3_.cross(right_force_);
      const D k1 = left_moment_guess.dot(left_d1_), k2 = left_moment_guess.dot(left_d2_);
      if (degenerate_) {
        names_ = kirchhoff::unknown_names(kind_, true);
        start_ = {k1, k2};
      } else {
        // P = beta'(0) = kappa1 sin(gamma0) + kappa2 cos(gamma0) (eqn 2 at s = 0, alpha0 = 0).
        const D g0 = atan2(left_d1_.dot(Y), left_d1_.dot(Y.cross(left_d3_)));
        names_ = kirchhoff::unknown_names(kind_);
        start_ = {left_moment_guess.dot(left_d3_), k1 * sin(g0) + k2 * cos(g0)};
      }
      break;
    }
    case ProblemKind::ClampedPosition: {
      need(spec.right_position.has_value(), "right.position");
      need(spec.tension.has_value(), "tension");
      right_position_ = detail::to_vec3<D>(*spec.right_position);
      tension_ = to_scalar<D>(*spec.tension) / EI;
      if (!(tension_ >= 0)) throw InvalidInput("tension", "must be >= 0");
      const Vec3<D> chord = right_position_ - left_position_;
      const Vec3<D> n = left_d3_.cross(chord);
      const D nn = sqrt(n.squaredNorm());
      position_axis_y_ = (nn > 1e-8 * sqrt(chord.squaredNorm())) ? Vec3<D>(n / nn) : left_d2_;
      names_ = kirchhoff::unknown_names(kind_);
      // beta0: the angle from Z to d3L, Z along the chord; a small bending rate.
      const D cn = sqrt(chord.squaredNorm());
      const D beta0 = cn > 0 ? D(atan2(nn, left_d3_.dot(chord))) : D(0);
      start_ = {D(0), D(0), beta0, D(D(1) / (10 * length_))};
      break;
    }
    case ProblemKind::ClampedPinned:
    case ProblemKind::ClampedClamped: {
      need(spec.right_position.has_value(), "right.position");
      right_position_ = detail::to_vec3<D>(*spec.right_position);
      if (kind_ == ProblemKind::ClampedClamped) {
        need(spec.right_d1.has_value(), "right.d1");
        need(spec.right_d2.has_value(), "right.d2");
        detail::set_frame(*spec.right_d1, *spec.right_d2, "right", right_d1_, right_d2_, frame_adjustment_);
      }
      names_ = kirchhoff::unknown_names(kind_);
      // A tension of the order of the bending scale 1/L^2 along the chord, no moment.
      Vec3<D> chord = right_position_ - left_position_;
      const D cn = sqrt(chord.squaredNorm());
      const Vec3<D> dir = cn > 0 ? Vec3<D>(chord / cn) : left_d3_;
      const Vec3<D> f = dir / (length_ * length_);
      start_ = {f[0], f[1], f[2], D(0), D(0), D(0)};
      break;
    }
  }
  // A start given in the file replaces the default, unknown by unknown.
  for (const auto& [name, value] : spec.start) {
    bool found = false;
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == name) {
        start_[i] = to_scalar<D>(value);
        found = true;
      }
    }
    if (!found) throw InvalidInput("start." + name, "is not an unknown of " + to_string(kind_));
  }
  for (std::size_t i = 0; i < start_.size(); ++i)
    if (!is_finite(start_[i])) throw InvalidInput("start." + names_[i], "must be finite");
}

template <class D>
int BoundaryProblem<D>::num_residuals() const {
  switch (kind_) {
    case ProblemKind::ClampedLoaded: return 3;
    case ProblemKind::ClampedPosition: return 3;
    case ProblemKind::ClampedPinned: return 6;
    case ProblemKind::ClampedClamped: return 9;
  }
  return 0;
}

template <class D>
template <class S>
void BoundaryProblem<D>::place_with_axis(const Vec3<S>& Z, PlacedRod<S>& rod) const {
  using std::atan2;
  using std::sqrt;
  const Vec3<S> d3 = cast<S>(left_d3_), d1 = cast<S>(left_d1_);
  const Vec3<S> y = Z.cross(d3);
  const Vec3<S> Y = y / sqrt(y.squaredNorm());
  rod.axes.col(0) = Y.cross(Z);
  rod.axes.col(1) = Y;
  rod.axes.col(2) = Z;
  rod.parameters.z0 = Z.dot(d3);
  rod.parameters.alpha0 = S(0);
  rod.parameters.gamma0 = atan2(d1.dot(Y), d1.dot(Y.cross(d3)));
}

template <class D>
template <class S>
PlacedRod<S> BoundaryProblem<D>::place(const S* x) const {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  PlacedRod<S> rod;
  rod.origin = cast<S>(left_position_);
  RodParameters<S>& p = rod.parameters;
  p.twist_ratio = cast<S>(twist_ratio_);
  const Vec3<S> d1 = cast<S>(left_d1_), d2 = cast<S>(left_d2_), d3 = cast<S>(left_d3_);
  switch (kind_) {
    case ProblemKind::ClampedLoaded: {
      rod.axes = loaded_axes_.template cast<S>();
      const Vec3<S> Z = rod.axes.col(2);
      p.F = sqrt(cast<S>(right_force_).squaredNorm());
      p.Mz = cast<S>(right_moment_).dot(Z);
      if (!degenerate_) {
        p.z0 = Z.dot(d3);
        p.alpha0 = S(0);
        const Vec3<S> Y = rod.axes.col(1);
        p.gamma0 = atan2(d1.dot(Y), d1.dot(Y.cross(d3)));
        p.M3 = x[0];
        p.P = x[1];
      } else {
        // d3L = +-Z: M3 = +-Mz; the bending kappa1 d1 + kappa2 d2 sets beta'(0) and alpha0 through
        // d3'(0) = kappa x d3 = kappa2 d1 - kappa1 d2 = +-P (cos alpha0, sin alpha0, 0) in XYZ.
        const bool top = Z.dot(d3) > 0;
        p.z0 = top ? S(1) : S(-1);
        p.M3 = top ? p.Mz : S(-p.Mz);
        const Vec3<S> bend = rod.axes.transpose() * Vec3<S>(x[1] * d1 - x[0] * d2);
        p.P = sqrt(bend[0] * bend[0] + bend[1] * bend[1]);
        p.alpha0 = top ? atan2(bend[1], bend[0]) : atan2(-bend[1], -bend[0]);
        const Vec3<S> d1_xyz = rod.axes.transpose() * d1;
        const S psi = atan2(d1_xyz[1], d1_xyz[0]);
        // z0 = 1: d1 = Rz(alpha0 + gamma0) e1; z0 = -1: d1 = -Rz(alpha0 - gamma0) e1.
        p.gamma0 = top ? S(psi - p.alpha0) : S(p.alpha0 - psi - ScalarTraits<S>::pi());
      }
      break;
    }
    case ProblemKind::ClampedPosition: {
      // beta0 wrapped to (-pi, pi]; beta0 < 0 is beta = -beta0 seen from alpha0 = pi.
      const S pi = ScalarTraits<S>::pi();
      S beta0 = x[2];
      const double turns = std::floor(to_double(beta0 / (2 * pi)) + 0.5);
      beta0 -= 2 * pi * S(turns);
      const Vec3<S> Y = cast<S>(position_axis_y_);
      const Vec3<S> across = Y.cross(d3);
      const Vec3<S> Z = cos(beta0) * d3 - sin(beta0) * across;
      rod.axes.col(0) = Y.cross(Z);
      rod.axes.col(1) = Y;
      rod.axes.col(2) = Z;
      p.F = cast<S>(tension_);
      p.Mz = x[0];
      p.M3 = x[1];
      p.P = x[3];
      p.z0 = cos(beta0);
      p.alpha0 = beta0 >= 0 ? S(0) : pi;
      // gamma0: from the frame (alpha0, |beta0|, 0) to d1L about d3L.
      const S ca = cos(p.alpha0), sa = sin(p.alpha0), cb = p.z0, sb = sqrt((1 - cb) * (1 + cb));
      const Vec3<S> e1 = rod.axes * Vec3<S>(ca * cb, sa * cb, -sb);
      const Vec3<S> e2 = rod.axes * Vec3<S>(-sa, ca, S(0));
      p.gamma0 = atan2(d1.dot(e2), d1.dot(e1));
      break;
    }
    case ProblemKind::ClampedPinned:
    case ProblemKind::ClampedClamped: {
      const Vec3<S> force(x[0], x[1], x[2]), moment(x[3], x[4], x[5]);
      p.F = sqrt(force.squaredNorm());
      // Z along the force; without force along the moment (then constant), else along d3L.
      const S Mn = sqrt(moment.squaredNorm());
      place_with_axis<S>(p.F > 0 ? Vec3<S>(force / p.F) : (Mn > 0 ? Vec3<S>(moment / Mn) : d3), rod);
      const Vec3<S> Z = rod.axes.col(2);
      p.Mz = moment.dot(Z);
      p.M3 = moment.dot(d3);
      p.P = moment.dot(d1) * sin(p.gamma0) + moment.dot(d2) * cos(p.gamma0);
      break;
    }
  }
  return rod;
}

template <class D>
template <class S>
RodIvpState<S> BoundaryProblem<D>::end_state(const S* x) const {
  return states<S>(x, {cast<S>(length_)})[0];
}

template <class D>
template <class S>
std::vector<RodIvpState<S>> BoundaryProblem<D>::states(const S* x, const std::vector<S>& s) const {
  using std::sqrt;
  if (unknowns_are_left_loads()) {
    const Vec3<S> force(x[0], x[1], x[2]), moment(x[3], x[4], x[5]);
    // Integrated in the weak-force regime, and where the force lies within 1e-3 rad of d3L: there
    // the closed form's axis Y = Z x d3L / |Z x d3L| (place_with_axis) would lose 3 digits, and
    // along d3L (the straight rod under axial load) it is undefined. The norms only decide the
    // regime (their derivatives at 0 are not used).
    const S F = sqrt(force.squaredNorm()), across = sqrt(force.cross(cast<S>(left_d3_)).squaredNorm());
    if (weak_force_regime(F, S(sqrt(moment.squaredNorm())), cast<S>(length_)) || across * 1000 <= F) {
      const RodIvpState<S> left{cast<S>(left_position_), cast<S>(left_d1_), cast<S>(left_d2_), cast<S>(left_d3_),
                                moment};
      TaylorIvp<S> ivp(force, cast<S>(twist_ratio_));
      return ivp.integrate(left, s);
    }
  }
  const PlacedRod<S> placed = place<S>(x);
  const ClosedFormRod<S> rod(placed.parameters);
  const Mat3<S>& axes = placed.axes;
  std::vector<RodIvpState<S>> out;
  for (const S& si : s) {
    const RodState<S> st = rod.state(si);
    out.push_back({placed.origin + axes * st.R, axes * st.d1, axes * st.d2, axes * st.d3, axes * st.M});
  }
  return out;
}

template <class D>
typename BoundaryProblem<D>::Integrals BoundaryProblem<D>::integrals(const std::vector<D>& x) const {
  using std::sqrt;
  const RodIvpState<D> left = initial_state(x);
  const Vec3<D> f = force(x);
  const D F = sqrt(f.squaredNorm()), Mn = sqrt(left.M.squaredNorm());
  // Z as the closed form takes it: along the force, without one along the (then constant) moment.
  const Vec3<D> Z = F > 0 ? Vec3<D>(f / F) : (Mn > 0 ? Vec3<D>(left.M / Mn) : left_d3_);
  return {F, left.M.dot(Z), left.M.dot(left_d3_), rod_invariants(left, f, twist_ratio_).H};
}

template <class D>
template <class S>
void BoundaryProblem<D>::residual(const S* x, S* r) const {
  end_residual<S>(end_state<S>(x), r);
}

template <class D>
template <class S>
void BoundaryProblem<D>::end_residual(const RodIvpState<S>& end, S* r) const {
  switch (kind_) {
    case ProblemKind::ClampedLoaded: {
      // kappa(L) - kappa_bar(L) with kappa_i = M . d_i, kappa_3 = M . d3 / b and kappa_bar from M_R
      // (Sec. 3.1, eqn 18).
      const Vec3<S> dM = end.M - cast<S>(right_moment_);
      r[0] = dM.dot(end.d1);
      r[1] = dM.dot(end.d2);
      r[2] = dM.dot(end.d3) / cast<S>(twist_ratio_);
      break;
    }
    case ProblemKind::ClampedPosition:
    case ProblemKind::ClampedPinned:
    case ProblemKind::ClampedClamped: {
      const Vec3<S> dR = end.R - cast<S>(right_position_);
      for (int i = 0; i < 3; ++i) r[i] = dR[i];
      if (kind_ == ProblemKind::ClampedPinned) {
        for (int i = 0; i < 3; ++i) r[3 + i] = end.M[i];
      } else if (kind_ == ProblemKind::ClampedClamped) {
        const Vec3<S> e1 = end.d1 - cast<S>(right_d1_), e2 = end.d2 - cast<S>(right_d2_);
        for (int i = 0; i < 3; ++i) {
          r[3 + i] = e1[i];
          r[6 + i] = e2[i];
        }
      }
      break;
    }
  }
}

template <class D>
RodIvpState<D> BoundaryProblem<D>::initial_state(const std::vector<D>& x) const {
  using std::cos;
  using std::sin;
  using std::sqrt;
  RodIvpState<D> y{left_position_, left_d1_, left_d2_, left_d3_, Vec3<D>::Zero()};
  if (unknowns_are_left_loads()) {
    y.M = Vec3<D>(x[3], x[4], x[5]);  // the unknowns are M(0) itself
    return y;
  }
  // kappa(0) from eqn 2 at s = 0: alpha'(0) sin(beta0) = (Mz - M3 z0)/sin(beta0), beta'(0) = P,
  // in the frame (alpha0, beta0, gamma0); no elliptic function is involved.
  const PlacedRod<D> placed = place<D>(x.data());
  const RodParameters<D>& p = placed.parameters;
  const D sb = sqrt((1 - p.z0) * (1 + p.z0));
  const D alpha_sinb = sb > 0 ? D((p.Mz - p.M3 * p.z0) / sb) : D(0);
  const D cg = cos(p.gamma0), sg = sin(p.gamma0);
  const D k1 = -alpha_sinb * cg + p.P * sg, k2 = alpha_sinb * sg + p.P * cg;
  y.M = k1 * left_d1_ + k2 * left_d2_ + p.M3 * left_d3_;
  return y;
}

template <class D>
Vec3<D> BoundaryProblem<D>::force(const std::vector<D>& x) const {
  if (unknowns_are_left_loads()) return Vec3<D>(x[0], x[1], x[2]);
  const PlacedRod<D> placed = place<D>(x.data());
  return placed.axes.col(2) * placed.parameters.F;
}

template <class D>
D BoundaryProblem<D>::cost(const std::vector<D>& x) const {
  std::vector<D> r(num_residuals());
  residual<D>(x.data(), r.data());
  D sum(0);
  for (const D& ri : r) sum += ri * ri;
  return sum / 2;
}

template <class D>
std::pair<EndState<D>, EndState<D>> BoundaryProblem<D>::ends(const std::vector<D>& x) const {
  const Vec3<D> force = this->force(x) * bending_stiffness_;
  const auto in_file_units = [&](const RodIvpState<D>& y) {
    return EndState<D>{y.R, y.d1, y.d2, force, y.M * bending_stiffness_};
  };
  return {in_file_units(initial_state(x)), in_file_units(end_state<D>(x.data()))};
}

}  // namespace kirchhoff
