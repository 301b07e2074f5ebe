#pragma once
/// Problem descriptions as read from a problem file (../shared/PROBLEM_FORMAT.md), before they are
/// converted to a scalar type. Every number keeps the decimal text it was written with, so that an
/// MPFR run receives every digit; `value` is the same number rounded to double.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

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

/// The rod: either physical (young_modulus E, poisson_ratio nu, radius r of a circular section:
/// EI = E pi r^4 / 4, b = 1/(1 + nu)) or already scaled (twist_ratio b, EI = 1).
struct RodSpec {
  Decimal length;
  std::optional<Decimal> twist_ratio;
  std::optional<Decimal> young_modulus, poisson_ratio, radius;
  bool physical() const { return !twist_ratio.has_value(); }
};

struct SolverSpec {
  std::vector<std::string> stages{"simplex", "ceres"};  ///< subset of simplex, ceres, polish
  int precision_bits = 53;    ///< 53 double, 64 long double, 113 binary128, else MPFR
  double tolerance = 1e-12;   ///< target for the residual norm
  int max_evaluations = 5000; ///< per stage
};

enum class ProblemKind { ClampedLoaded, ClampedPosition, ClampedPinned, ClampedClamped };

/// A boundary-value problem (kinds of PROBLEM_FORMAT.md). Vectors are in the global frame and in
/// the units of the file (physical units for a physical rod).
struct ProblemSpec {
  ProblemKind kind = ProblemKind::ClampedLoaded;
  RodSpec rod;
  Decimal3 left_position{}, left_d1{}, left_d2{};
  std::optional<Decimal3> right_force, right_moment;        ///< clamped-loaded
  std::optional<Decimal3> right_position;                   ///< clamped-position, -pinned, -clamped
  std::optional<Decimal3> right_d1, right_d2;               ///< clamped-clamped
  std::optional<Decimal> tension;                           ///< clamped-position: F
  std::map<std::string, Decimal> start;                     ///< named unknowns; may be empty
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

/// The unknowns of a kind, in the order of the solver's vector (the one list the library and the
/// reader share). `degenerate`: the clamped-loaded variant with d3 at the clamp along the force,
/// whose unknowns are the initial bending curvatures.
const std::vector<std::string>& unknown_names(ProblemKind kind, bool degenerate = false);
/// Every name a problem file's `start` of that kind may give (both variants of clamped-loaded).
std::vector<std::string> start_names(ProblemKind kind);
/// Throws InvalidInput("kind", ...) for an unknown name.
ProblemKind problem_kind_from_string(const std::string& name);

}  // namespace kirchhoff
