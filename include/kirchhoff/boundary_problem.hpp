#pragma once
/// \file
/// BoundaryProblem<D>: a boundary-value problem of any kind in the working scalar D, validated,
/// with its kind's model (kinds/kind_models.hpp) for the unknowns, the start, the residual and
/// the solved rod.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/frame.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/kinds/kind_models.hpp"
#include "kirchhoff/kinds/rod_at_clamp.hpp"
#include "kirchhoff/left_end_states.hpp"
#include "kirchhoff/placed_rod.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/rod_sample.hpp"
#include "kirchhoff/scalar.hpp"
#include "kirchhoff/validation.hpp"

namespace kirchhoff {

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
  /// The problem's start where it names an unknown, else the kind's default (its model's
  /// default_start: clamped-loaded the straight-rod estimate of the left-end moment,
  /// clamped-position the chord's angle and a small bending rate, the left-load kinds a tension
  /// 1/L^2 along the chord).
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

  Problem<D> problem_;
  double frame_adjustment_ = 0;  // before rod_, whose initialisation sets it
  detail::RodAtClamp<D> rod_;    // scaled, the frame orthonormal
  detail::KindModel<D> model_;
  std::vector<D> start_;
};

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
      model_(detail::make_kind_model(problem, rod_, frame_adjustment_)) {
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

// Compiled once in src/instantiations.cpp (Binary128: binary128.hpp); the member templates
// (place, residual, states for ceres::Jet) instantiate where they are used.
extern template class BoundaryProblem<double>;
extern template class BoundaryProblem<long double>;
extern template class BoundaryProblem<Mpfr>;
}  // namespace kirchhoff
