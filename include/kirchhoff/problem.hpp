#pragma once
/// Boundary-value problems (docs/problem-format.md), typed. Each kind is one type, the one place that
/// defines its right-end data, where each datum sits in a problem file, its unknowns and sizes;
/// the models in boundary.hpp give its start, placement and residual.
///
/// A problem is templated on its number type N:
///   Problem<T>   posed in code, in a scalar T (double, Mpfr, ...), vectors Vec3<T>;
///   ProblemSpec  as written in a file: every number a Decimal (its decimal text and its double
///                rounding, so that an MPFR run receives every digit), vectors Decimal3.
/// decimal.hpp converts a ProblemSpec to a Problem<T>; BoundaryProblem<T> validates a Problem<T>
/// (validate_problem: every number finite, frames orthonormal, ... with the field named).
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

#include "kirchhoff/scalar.hpp"
#include "kirchhoff/solve_options.hpp"

namespace kirchhoff {

/// A number as written in the input: decimal text and its double rounding.
struct Decimal {
  std::string text;
  double value = 0;
  Decimal() = default;
  Decimal(double v);  // NOLINT: implicit from double is the common case in code and tests
  Decimal(std::string t, double v) : text(std::move(t)), value(v) {}
};
using Decimal3 = std::array<Decimal, 3>;

/// The vector type of the number type N: Decimal3 for Decimal, else Vec3<N>.
template <class N>
using Vector3 = std::conditional_t<std::is_same_v<N, Decimal>, Decimal3, Vec3<N>>;

/// The rod posed in code: length, b = 1/(1 + nu) and EI in the units of the loads (1: scaled).
template <class N>
struct Rod {
  N length{};
  N twist_ratio{};
  N bending_stiffness{1};
};

/// The rod as written in a file: either physical (young_modulus E, poisson_ratio nu, radius r of a
/// circular section: EI = E pi r^4 / 4, b = 1/(1 + nu)) or already scaled (twist_ratio b, EI = 1).
template <>
struct Rod<Decimal> {
  Decimal length;
  std::optional<Decimal> twist_ratio;
  std::optional<Decimal> young_modulus, poisson_ratio, radius;
  bool physical() const { return !twist_ratio.has_value(); }
};
using RodSpec = Rod<Decimal>;

/// A clamped end: position and the frame's first two directors (d3 = d1 x d2).
template <class N>
struct Clamp {
  Vector3<N> position{}, d1{}, d2{};
};

enum class ProblemKind { ClampedLoaded, ClampedPosition, ClampedPinned, ClampedClamped };

/// What an unknown measures (scaled units): a curvature or moment (1/length), a force
/// (1/length^2), or an angle (radians). Sets the scale its estimated digits are relative to.
enum class UnknownDimension { Curvature, Force, Angle };

// --- the four kinds: right-end data, file fields (paths), unknowns and sizes ---
// `fields` lists the file path of each member of tie(), in order.

/// clamped-loaded (paper Sec. 3.1): the force and moment applied at the right end.
template <class N>
struct LoadedEnd {
  static constexpr ProblemKind kind = ProblemKind::ClampedLoaded;
  static constexpr const char* name = "clamped-loaded";
  static constexpr int num_unknowns = 2, num_residuals = 3;
  /// M3, P; `degenerate` (d3 at the clamp along the force): the initial curvatures kappa1, kappa2.
  static const std::vector<std::string>& unknown_names(bool degenerate = false) {
    static const std::vector<std::string> regular{"M3", "P"}, curvatures{"kappa1", "kappa2"};
    return degenerate ? curvatures : regular;
  }
  static constexpr std::array<UnknownDimension, 2> unknown_dimensions{UnknownDimension::Curvature,
                                                                     UnknownDimension::Curvature};
  static constexpr std::array<const char*, 2> fields{"right.force", "right.moment"};
  Vector3<N> force{}, moment{};
  auto tie() { return std::tie(force, moment); }
  auto tie() const { return std::tie(force, moment); }
};

/// clamped-position (paper Sec. 3.2): the right end's position and the tension F = |force|.
template <class N>
struct PositionEnd {
  static constexpr ProblemKind kind = ProblemKind::ClampedPosition;
  static constexpr const char* name = "clamped-position";
  static constexpr int num_unknowns = 4, num_residuals = 3;
  static const std::vector<std::string>& unknown_names(bool = false) {
    static const std::vector<std::string> names{"Mz", "M3", "beta0", "P"};
    return names;
  }
  static constexpr std::array<UnknownDimension, 4> unknown_dimensions{
      UnknownDimension::Curvature, UnknownDimension::Curvature, UnknownDimension::Angle, UnknownDimension::Curvature};
  static constexpr std::array<const char*, 2> fields{"right.position", "tension"};
  Vector3<N> position{};
  N tension{};
  auto tie() { return std::tie(position, tension); }
  auto tie() const { return std::tie(position, tension); }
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
  static constexpr ProblemKind kind = ProblemKind::ClampedPinned;
  static constexpr const char* name = "clamped-pinned";
  static constexpr int num_unknowns = 6, num_residuals = 6;
  static const std::vector<std::string>& unknown_names(bool = false) { return left_load_names(); }
  static constexpr std::array<UnknownDimension, 6> unknown_dimensions = kLeftLoadDimensions;
  static constexpr std::array<const char*, 1> fields{"right.position"};
  Vector3<N> position{};
  auto tie() { return std::tie(position); }
  auto tie() const { return std::tie(position); }
};

/// clamped-clamped: the right end's position and frame.
template <class N>
struct ClampedEnd {
  static constexpr ProblemKind kind = ProblemKind::ClampedClamped;
  static constexpr const char* name = "clamped-clamped";
  static constexpr int num_unknowns = 6, num_residuals = 9;
  static const std::vector<std::string>& unknown_names(bool = false) { return left_load_names(); }
  static constexpr std::array<UnknownDimension, 6> unknown_dimensions = kLeftLoadDimensions;
  static constexpr std::array<const char*, 3> fields{"right.position", "right.d1", "right.d2"};
  Vector3<N> position{}, d1{}, d2{};
  auto tie() { return std::tie(position, d1, d2); }
  auto tie() const { return std::tie(position, d1, d2); }
};

/// The right end of a problem; the alternative's index is its ProblemKind.
template <class N>
using RightEnd = std::variant<LoadedEnd<N>, PositionEnd<N>, PinnedEnd<N>, ClampedEnd<N>>;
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
  Rod<N> rod;
  Clamp<N> left;
  RightEnd<N> right;
  std::map<std::string, N> start;
  ProblemKind kind() const { return static_cast<ProblemKind>(right.index()); }
};

/// The "solver" of a problem file: the pipeline's options and the working precision.
struct SolverSpec {
  SolveOptions options;
  int precision_bits = 53;  ///< 53 double, 64 long double, 113 binary128, else MPFR
};

/// A problem as read from a file, with its solver settings.
struct ProblemSpec : Problem<Decimal> {
  SolverSpec solver;
};

/// A closed-form evaluation ("kind": "closed-form"): scaled integrals and initial angles.
struct ClosedFormSpec {
  RodSpec rod;
  Decimal F, Mz, M3, P;
  Decimal z0, alpha0, gamma0;
  std::vector<Decimal> s;
  int precision_bits = 53;
};

std::string to_string(ProblemKind kind);

/// The unknowns of a kind, in the order of the solver's vector. `degenerate`: the clamped-loaded
/// variant with d3 at the clamp along the force, whose unknowns are the initial curvatures.
const std::vector<std::string>& unknown_names(ProblemKind kind, bool degenerate = false);
/// Every name a `start` of that kind may give (both variants of clamped-loaded).
std::vector<std::string> start_names(ProblemKind kind);
/// Throws InvalidInput("kind", ...) for an unknown name.
ProblemKind problem_kind_from_string(const std::string& name);

}  // namespace kirchhoff
