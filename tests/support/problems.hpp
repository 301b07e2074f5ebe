#pragma once
// Problems shared by the solver suites.

#include <string>

#include "kirchhoff/errors.hpp"
#include "kirchhoff/problem_spec.hpp"
#include "kirchhoff/solve_options.hpp"

namespace kirchhoff::test {

/// The names of the unknowns of clamped-pinned and clamped-clamped problems, in order.
inline const char* const kForceMomentNames[] = {"force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z"};

/// A scaled rod (b = 0.8) of the given kind and length clamped at the origin with d3 = e_z;
/// the right end is for the caller to fill in.
inline ProblemSpec scaled_problem(ProblemKind kind, double length) {
  ProblemSpec spec;
  spec.right = right_end_of_kind<Decimal>(kind);
  spec.rod.length = length;
  spec.rod.twist_ratio = Decimal(0.8);
  spec.left = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};  // d3 = e_z
  return spec;
}

/// The right end of `spec`, which must be of the kind End (throws std::bad_variant_access).
template <template <class> class End>
End<Decimal>& right(ProblemSpec& spec) {
  return std::get<End<Decimal>>(spec.right);
}

/// The field SolveOptions::validate names for o, "(no error)" where it accepts o.
inline std::string invalid_field(const SolveOptions& o) {
  try {
    o.validate();
  } catch (const InvalidInput& e) {
    return e.field();
  }
  return "(no error)";
}

}  // namespace kirchhoff::test
