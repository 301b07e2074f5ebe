#pragma once
// Problems and solver options shared by the solver suites and probes.

#include <cmath>
#include <string>
#include <utility>
#include <vector>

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

/// The Euclidean norm of a residual.
inline double norm(const std::vector<double>& r) {
  double sum = 0;
  for (double v : r) sum += v * v;
  return std::sqrt(sum);
}

/// Solver options with these stages and, for the multiple-shooting stage, `segments` segments.
inline SolveOptions with_stages(std::vector<Stage> stages, int segments = 2) {
  SolveOptions o;
  o.stages = std::move(stages);
  o.multiple_shooting.segments = segments;
  return o;
}

/// A root (M3, P) of the paper's example at a length.
struct PaperRoot {
  const char* length;
  double M3, P;
};
/// The paper's roots: at L = 10 (its Table 1), and on the P > 0 branch at L = 20 and 30.
inline constexpr PaperRoot kPaperRoots[] = {{"10", -0.25833, -0.37407},
                                            {"20", -0.2616596097803259, 0.37531578228722046},
                                            {"30", -0.26185, 0.37539}};

}  // namespace kirchhoff::test
