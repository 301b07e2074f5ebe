#pragma once
/// \file
/// Boundary-value problems (docs/problem-format.md), typed. Each kind is one type, the one place that
/// defines its right-end data, where each datum sits in a problem file, its unknowns and sizes;
/// the models in boundary.hpp give its start, placement and residual.
///
/// A problem is templated on its number type N:
///   Problem<T>        posed in code, in a scalar T (double, Mpfr, ...), vectors Vec3<T>;
///   Problem<Decimal>  as written in a file: every number a Decimal (decimal.hpp: its decimal text
///                     and its double rounding, so that an MPFR run receives every digit), vectors
///                     Decimal3; problem_spec.hpp pairs it with the file's solver settings.
/// to_problem converts a Problem<Decimal> to a Problem<T>; BoundaryProblem<T> validates a
/// Problem<T> (validate_problem: every number finite, frames orthonormal, ... with the field named).
/// Vectors are in the global frame and in the units of the problem (physical units for a rod
/// given by its material, scaled units: forces and moments over EI, when EI = 1).

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// The vector type of the number type N: Decimal3 for Decimal, else Vec3<N>.
template <class N>
using Vector3 = std::conditional_t<std::is_same_v<N, Decimal>, Decimal3, Vec3<N>>;

/// The rod posed in code: length, b = 1/(1 + nu) and EI in the units of the loads (1: scaled).
template <class N>
struct Rod {
  N length{};              ///< L > 0
  N twist_ratio{};         ///< b = 1/(1 + nu) > 0
  N bending_stiffness{1};  ///< EI > 0 (1: scaled units, loads already divided by EI)
};

/// The rod as written in a file: either physical (young_modulus E, poisson_ratio nu, radius r of a
/// circular section: EI = E pi r^4 / 4, b = 1/(1 + nu)) or already scaled (twist_ratio b, EI = 1).
template <>
struct Rod<Decimal> {
  Decimal length;                       ///< L, in the units of the problem
  std::optional<Decimal> twist_ratio;   ///< b, for a scaled rod
  std::optional<Decimal> young_modulus; ///< E, for a physical rod
  std::optional<Decimal> poisson_ratio; ///< nu, for a physical rod
  std::optional<Decimal> radius;        ///< r of the circular section, for a physical rod
  /// True when given by its material (E, nu, r), false when scaled (b).
  bool physical() const { return !twist_ratio.has_value(); }
};
/// The rod as written in a file.
using RodSpec = Rod<Decimal>;

/// A clamped end: position and the frame's first two directors (d3 = d1 x d2).
template <class N>
struct Clamp {
  Vector3<N> position{};  ///< of the clamped end
  Vector3<N> d1{};        ///< first director, unit
  Vector3<N> d2{};        ///< second director, unit and orthogonal to d1 (to 1e-12)
};

/// The four kinds of boundary-value problem, in the order of RightEnd's alternatives.
enum class ProblemKind { ClampedLoaded, ClampedPosition, ClampedPinned, ClampedClamped };

/// What an unknown measures (scaled units): a curvature or moment (1/length), a force
/// (1/length^2), or an angle (radians). Sets the scale its estimated digits are relative to.
enum class UnknownDimension { Curvature, Force, Angle };

// --- the four kinds: right-end data, file fields (paths), unknowns and sizes ---
// `fields` lists the file path of each member of tie(), in order.

/// clamped-loaded (paper Sec. 3.1): the force and moment applied at the right end.
template <class N>
struct LoadedEnd {
  static constexpr ProblemKind kind = ProblemKind::ClampedLoaded;  ///< the kind's enumerator
  static constexpr const char* name = "clamped-loaded";  ///< its \"kind\" in a problem file
  static constexpr int num_unknowns = 2;   ///< size of the solver's vector
  static constexpr int num_residuals = 3;  ///< size of the residual
  /// M3, P; `degenerate` (d3 at the clamp along the force): the initial curvatures kappa1, kappa2.
  static const std::vector<std::string>& unknown_names(bool degenerate = false) {
    static const std::vector<std::string> regular{"M3", "P"}, curvatures{"kappa1", "kappa2"};
    return degenerate ? curvatures : regular;
  }
  static constexpr std::array<UnknownDimension, 2> unknown_dimensions{UnknownDimension::Curvature,
                                                                     UnknownDimension::Curvature};  ///< of each unknown
  static constexpr std::array<const char*, 2> fields{"right.force", "right.moment"};  ///< file path of each member of tie()
  Vector3<N> force{};   ///< applied at the right end, global frame
  Vector3<N> moment{};  ///< applied at the right end, global frame
  /// The right-end data, as references in the order of `fields`.
  auto tie() { return std::tie(force, moment); }
  auto tie() const { return std::tie(force, moment); }  ///< the same, const
};

/// clamped-position (paper Sec. 3.2): the right end's position and the tension F = |force|.
template <class N>
struct PositionEnd {
  static constexpr ProblemKind kind = ProblemKind::ClampedPosition;  ///< the kind's enumerator
  static constexpr const char* name = "clamped-position";  ///< its \"kind\" in a problem file
  static constexpr int num_unknowns = 4;   ///< size of the solver's vector
  static constexpr int num_residuals = 3;  ///< size of the residual
  /// The unknowns, in the order of the solver's vector.
  static const std::vector<std::string>& unknown_names(bool = false) {
    static const std::vector<std::string> names{"Mz", "M3", "beta0", "P"};
    return names;
  }
  static constexpr std::array<UnknownDimension, 4> unknown_dimensions{
      UnknownDimension::Curvature, UnknownDimension::Curvature, UnknownDimension::Angle, UnknownDimension::Curvature};  ///< of each unknown
  static constexpr std::array<const char*, 2> fields{"right.position", "tension"};  ///< file path of each member of tie()
  Vector3<N> position{};  ///< of the right end
  N tension{};            ///< F = |force| >= 0
  /// The right-end data, as references in the order of `fields`.
  auto tie() { return std::tie(position, tension); }
  auto tie() const { return std::tie(position, tension); }  ///< the same, const
};

/// Force, force, force, moment, moment, moment.
inline constexpr std::array<UnknownDimension, 6> kLeftLoadDimensions{
    UnknownDimension::Force,     UnknownDimension::Force,     UnknownDimension::Force,
    UnknownDimension::Curvature, UnknownDimension::Curvature, UnknownDimension::Curvature};

/// The unknowns of the kinds solved for the internal force and moment at the left end.
inline const std::vector<std::string>& left_load_names() {
  static const std::vector<std::string> names{"force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z"};
  return names;
}

/// clamped-pinned: the right end's position; the moment vanishes there.
template <class N>
struct PinnedEnd {
  static constexpr ProblemKind kind = ProblemKind::ClampedPinned;  ///< the kind's enumerator
  static constexpr const char* name = "clamped-pinned";  ///< its \"kind\" in a problem file
  static constexpr int num_unknowns = 6;   ///< size of the solver's vector
  static constexpr int num_residuals = 6;  ///< size of the residual
  /// The unknowns, in the order of the solver's vector.
  static const std::vector<std::string>& unknown_names(bool = false) { return left_load_names(); }
  static constexpr std::array<UnknownDimension, 6> unknown_dimensions = kLeftLoadDimensions;  ///< of each unknown
  static constexpr std::array<const char*, 1> fields{"right.position"};  ///< file path of each member of tie()
  Vector3<N> position{};  ///< of the right end
  /// The right-end data, as references in the order of `fields`.
  auto tie() { return std::tie(position); }
  auto tie() const { return std::tie(position); }  ///< the same, const
};

/// clamped-clamped: the right end's position and frame.
template <class N>
struct ClampedEnd {
  static constexpr ProblemKind kind = ProblemKind::ClampedClamped;  ///< the kind's enumerator
  static constexpr const char* name = "clamped-clamped";  ///< its \"kind\" in a problem file
  static constexpr int num_unknowns = 6;   ///< size of the solver's vector
  static constexpr int num_residuals = 9;  ///< size of the residual
  /// The unknowns, in the order of the solver's vector.
  static const std::vector<std::string>& unknown_names(bool = false) { return left_load_names(); }
  static constexpr std::array<UnknownDimension, 6> unknown_dimensions = kLeftLoadDimensions;  ///< of each unknown
  static constexpr std::array<const char*, 3> fields{"right.position", "right.d1", "right.d2"};  ///< file path of each member of tie()
  Vector3<N> position{};  ///< of the right end
  Vector3<N> d1{};        ///< the right end's first director
  Vector3<N> d2{};        ///< the right end's second director
  /// The right-end data, as references in the order of `fields`.
  auto tie() { return std::tie(position, d1, d2); }
  auto tie() const { return std::tie(position, d1, d2); }  ///< the same, const
};

/// The right end of a problem; the alternative's index is its ProblemKind.
template <class N>
using RightEnd = std::variant<LoadedEnd<N>, PositionEnd<N>, PinnedEnd<N>, ClampedEnd<N>>;
/// The number of kinds.
inline constexpr std::size_t kNumProblemKinds = std::variant_size_v<RightEnd<double>>;
/// The most residuals of any kind.
inline constexpr int kMaxResiduals = 9;
static_assert(kMaxResiduals == ClampedEnd<double>::num_residuals && kMaxResiduals >= LoadedEnd<double>::num_residuals &&
              kMaxResiduals >= PositionEnd<double>::num_residuals && kMaxResiduals >= PinnedEnd<double>::num_residuals);

namespace detail {
template <class N, std::size_t... I>
RightEnd<N> right_end_by_index(std::size_t index, std::index_sequence<I...>) {
  RightEnd<N> out;
  ((I == index ? (out.template emplace<I>(), 0) : 0), ...);
  return out;
}
}  // namespace detail

/// A default right end of `kind`: the one mapping from a kind to its type. Visit it to reach the
/// kind's static definition (`std::visit([](const auto& end) { ... end.name ... }, ...)`).
template <class N = double>
RightEnd<N> right_end_of_kind(ProblemKind kind) {
  return detail::right_end_by_index<N>(static_cast<std::size_t>(kind),
                                       std::make_index_sequence<kNumProblemKinds>());
}

/// Every kind, in the order of the enumeration.
std::array<ProblemKind, kNumProblemKinds> all_problem_kinds();

/// A boundary-value problem. `start`: named unknowns (any subset; the others take the default).
template <class N>
struct Problem {
  Rod<N> rod;                      ///< the rod
  Clamp<N> left;                   ///< the clamp at s = 0
  RightEnd<N> right;               ///< the right end; its type is the kind
  std::map<std::string, N> start;  ///< unknown name -> start value
  /// The kind of `right`.
  ProblemKind kind() const { return static_cast<ProblemKind>(right.index()); }
};

/// The kind's name in a problem file ("clamped-loaded", ...).
std::string to_string(ProblemKind kind);

/// The unknowns of a kind, in the order of the solver's vector. `degenerate`: the clamped-loaded
/// variant with d3 at the clamp along the force, whose unknowns are the initial curvatures.
const std::vector<std::string>& unknown_names(ProblemKind kind, bool degenerate = false);
/// Every name a `start` of that kind may give (both variants of clamped-loaded).
std::vector<std::string> start_names(ProblemKind kind);
/// Throws InvalidInput("kind", ...) for an unknown name.
ProblemKind problem_kind_from_string(const std::string& name);

// --- a problem as written in a file, converted to a scalar T ---

/// The rod in T. A physical rod: EI = E pi r^4 / 4 (the second moment of area of a circular
/// section; pi r^4 / 2 as printed in the paper does not reproduce Table 1: f1 at the start is 5.115
/// with it, 5.091 with pi r^4 / 4) and b = 1 / (1 + nu). Throws InvalidInput naming the material
/// field outside its range (E > 0, -1 < nu <= 1/2, r > 0).
template <class T>
Rod<T> to_rod(const RodSpec& rod) {
  Rod<T> out{to_scalar<T>(rod.length), T(1), T(1)};
  if (!rod.physical()) {
    out.twist_ratio = to_scalar<T>(*rod.twist_ratio);
    return out;
  }
  if (!rod.young_modulus || !rod.poisson_ratio || !rod.radius)
    throw InvalidInput("rod", "needs twist_ratio (scaled rod) or young_modulus, poisson_ratio and radius");
  const T E = to_scalar<T>(*rod.young_modulus), nu = to_scalar<T>(*rod.poisson_ratio), r = to_scalar<T>(*rod.radius);
  if (!(E > 0)) throw InvalidInput("rod.young_modulus", "must be > 0, got " + rod.young_modulus->text);
  if (!(nu > -1 && nu <= T(0.5)))
    throw InvalidInput("rod.poisson_ratio", "must be in (-1, 0.5], got " + rod.poisson_ratio->text);
  if (!(r > 0)) throw InvalidInput("rod.radius", "must be > 0, got " + rod.radius->text);
  out.twist_ratio = 1 / (1 + nu);
  out.bending_stiffness = E * ScalarTraits<T>::pi() * r * r * r * r / 4;
  return out;
}

namespace detail {
template <class T>
T convert_number(const Decimal& d) {
  return to_scalar<T>(d);
}
template <class T>
Vec3<T> convert_number(const Decimal3& v) {
  return to_vec3<T>(v);
}
/// The same right end with every field converted to T.
template <class T, template <class> class End>
End<T> convert_end(const End<Decimal>& end) {
  End<T> out;
  std::apply([&](auto&... to) { std::apply([&](const auto&... from) { ((to = convert_number<T>(from)), ...); }, end.tie()); },
             out.tie());
  return out;
}
}  // namespace detail

/// The problem in T: every number from its decimal text at the precision of T.
template <class T>
Problem<T> to_problem(const Problem<Decimal>& spec) {
  Problem<T> out;
  out.rod = to_rod<T>(spec.rod);
  out.left = {to_vec3<T>(spec.left.position), to_vec3<T>(spec.left.d1), to_vec3<T>(spec.left.d2)};
  out.right = std::visit([](const auto& end) { return RightEnd<T>(detail::convert_end<T>(end)); }, spec.right);
  for (const auto& [name, value] : spec.start) out.start[name] = to_scalar<T>(value);
  return out;
}

}  // namespace kirchhoff
