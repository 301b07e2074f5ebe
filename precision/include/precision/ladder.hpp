#pragma once
/// The hard-case ladder: the paper's clamped-loaded example along its P > 0 branch (Table 1's
/// L = 20, 30 roots) continued in L towards the separatrix, where 1 - m falls roughly like
/// exp(-2 lambda L), and the other hard cases (other_hard_cases) as clamped-loaded problems whose
/// solution is known from a closed-form rod. Each case is solved at every precision asked for
/// from the same start and measured as in precision_study.hpp.

#include <string>
#include <vector>

#include "precision/precision_study.hpp"

namespace kirchhoff::precision {

/// A problem of the ladder: its start (spec.start, where every precision's solve begins) and its
/// best known root (decimal text; the reference solve polishes from it).
struct HardCase {
  std::string name;
  std::string description;
  ProblemSpec spec;
  std::vector<std::string> solution;
};

/// Natural continuation of the paper's branch (ceres + polish at L = 20 from Table 1's printed
/// start (-0.260, 0.375), then polish only) at this precision, with steps of at most
/// kContinuationStep (halved where Newton does not reach its rounding floor) and a secant predictor.
inline constexpr int kContinuationBits = 512;
inline constexpr double kContinuationStep = 2;

/// The paper's problem on its P > 0 branch at each of `lengths` (any order, each > 0): the start
/// of a rung is the branch's root at the previous continuation step (L - a step of at most 2, or
/// L + one below 20).
std::vector<HardCase> paper_branch(const std::vector<double>& lengths);

/// The other hard cases, each posed from a closed-form rod (b = 0.8, scaled units) whose
/// (M3, P) is the solution, started 0.1 % (P = 0: 1e-3) away from it: z0 at a turning point
/// (P = 0), z through +1 with Mz = M3, z through -1 with Mz = -M3, a weak force (F = 1e-6), and many
/// periods (F = 2, L = 100).
std::vector<HardCase> other_hard_cases();

/// One case measured at every precision.
struct CaseReport {
  std::string name, description;
  double length = 0;
  Reference reference;
  std::vector<PrecisionRow> rows;  ///< closed form, one per precision
  double one_minus_m = 0;          ///< m1 = (z3 - z2)/(z3 - z1) of the reference rod
  std::vector<double> singular_values;  ///< of dr/dx at the reference root (scaled units)
  int bits_for_15_digits = -1;     ///< the smallest precision asked for that solves it to >= 15 digits (-1: none)
  /// (15 + loss) / log10 2, loss the median digits lost (p log10 2 - observed) of the solved rows
  /// below the reference: the precision that 15 digits need.
  double extrapolated_bits_for_15 = 0;
  std::string double_verdict;  ///< what double returns: its answer with its estimate, or that it cannot
};

/// Measures one case at each of `bits` (reference at study_reference_bits(max bits)).
CaseReport run_case(const HardCase& hard_case, const std::vector<int>& bits, int samples, int repeats);

}  // namespace kirchhoff::precision
