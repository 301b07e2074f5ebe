#pragma once
/// Precision studies: speed against error over working precisions, for the closed form
/// and the two shooting baselines, with the error measured against a reference solved at a higher
/// precision and the digits the estimator of accuracy.hpp predicts.
///
/// Digits are those of accuracy.hpp (solve_digits_against, sample_digits): -log10(|error| /
/// scale) with the scales documented there, capped at p log10 2 for a p-bit result. The observed
/// digits compare with an independently solved reference root at reference_bits >= 2 p_max; the
/// predicted ones are the estimator's (solve_digits at reference_bits(p) = p + max(32, p/2)).

#include <limits>
#include <string>
#include <vector>

#include "kirchhoff/problem_spec.hpp"
#include "kirchhoff/solve_options.hpp"

namespace kirchhoff::precision {

/// One solve at one working precision, measured.
struct PrecisionRow {
  std::string method = "closed-form";  ///< closed-form, rk8pd (GSL, double) or taylor (Taylor IVP shooting)
  int bits = 53;                       ///< working precision
  double ivp_tolerance = 0;            ///< rk8pd: its relative and absolute tolerance; 0 otherwise
  std::string status;                  ///< the solve's status (converged, not-converged, failed)
  /// Newton reached the rounding floor or the tolerance, and the result is the reference's root
  /// (>= 1 observed digit): the precision solves the problem.
  bool solved = false;
  /// Fewest observed digits over everything reported: the unknowns, both ends and the shape
  /// samples (closed form); the unknowns only for the shooting baselines.
  double digits_correct = 0;
  double digits_unknowns = 0;
  double digits_ends = std::numeric_limits<double>::quiet_NaN();     ///< closed form only
  double digits_samples = std::numeric_limits<double>::quiet_NaN();  ///< closed form only
  /// The estimator's fewest digits over the unknowns and ends (closed form only).
  double predicted_digits = std::numeric_limits<double>::quiet_NaN();
  double residual_norm = 0;  ///< |r| at the result, scaled units, at the working precision
  double seconds = 0;        ///< median over the repeats: the solve and the rod at the samples
  int evaluations = 0;       ///< residual evaluations of all stages (a Jacobian counts as one, or 2 n in polish)
  std::vector<std::string> unknowns;  ///< decimal text, every digit of the working precision
};

/// The reference solution: the closed form at `bits`, every stage of the problem plus polish.
struct Reference {
  int bits = 0;
  std::vector<std::string> unknowns;  ///< decimal text, every digit at `bits`
  std::string status;
  double residual_norm = 0;
  double seconds = 0;
};

/// The condition of the solved unknowns with respect to one group of boundary data, from the
/// Jacobians: dx/dd = -J_x^+ dr/dd by central differences (step 2^(-bits/3) relative) at
/// kSensitivityBits; condition = |dx/dd| |d| / |x| (Frobenius, |d| the group's norm; 1 rad for
/// the clamp frame's rotations), digits_lost = log10(max(1, condition)).
struct Sensitivity {
  std::string datum;  ///< right.force, right.moment, ..., rod.length, left.frame
  double condition = 0;
  double digits_lost = 0;
};

/// Working precision of the sensitivity Jacobians.
inline constexpr int kSensitivityBits = 256;

struct StudyOptions {
  std::vector<int> bits{53, 64, 113, 128, 256, 512, 1024};
  int repeats = 3;   ///< timings are the median of this many runs
  int samples = 20;  ///< shape samples at s_i = L i / samples, i = 0..samples
  /// rk8pd baseline: relative = absolute tolerance of each run; empty: none.
  std::vector<double> rk8pd_tolerances{1e-6, 1e-8, 1e-10, 1e-12, 1e-14};
  /// Taylor-shooting baseline precisions (Newton at each from the rk8pd 1e-14 result); empty: none.
  /// It costs ~1 s at 128 bits, ~7 s at 256, ~30-70 s at 512 on the L = 10 problem (shared machine).
  std::vector<int> taylor_bits{128, 256};
  bool sensitivity = true;
};

struct StudyResult {
  Reference reference;
  std::vector<PrecisionRow> closed_form;  ///< one per StudyOptions::bits, in that order
  std::vector<PrecisionRow> baselines;    ///< rk8pd rows, then taylor rows
  std::vector<Sensitivity> sensitivity;
  /// The loss observed between precisions: the median over the closed-form rows below the
  /// reference of p log10 2 - digits_unknowns (digits lost to the conditioning and the solve).
  double observed_digits_lost = 0;
  double closed_form_seconds = 0;  ///< wall time of the closed-form rows with their estimates
  double total_seconds = 0;        ///< the whole study: reference, rows, baselines, sensitivity
};

/// The precision of the reference for results up to `max_bits`: at least 2 max_bits and at least
/// accuracy.hpp's reference_bits(max_bits).
int study_reference_bits(int max_bits);

/// The solver options of a study at `bits`: the problem's stages with polish appended (a study
/// solves at the working precision), the tolerance scaled with the precision's epsilon
/// (tolerance 2^(53 - bits), at least the smallest normal double).
SolveOptions study_options(const SolveOptions& file_options, int bits);

/// Solves `spec` (from its start) at `bits` by the closed form.
Reference solve_reference(const ProblemSpec& spec, int bits);

/// The closed-form row at `bits`: solve from the spec's start, evaluate the rod at the samples,
/// `repeats` times (median time); observed digits against `reference`, predicted digits.
PrecisionRow measure_closed_form(const ProblemSpec& spec, int bits, const Reference& reference, int samples,
                                 int repeats);

/// The sensitivity of the unknowns at the reference root to every group of boundary data.
std::vector<Sensitivity> sensitivity(const ProblemSpec& spec, const Reference& reference);

/// The whole study of one problem (kirchhoff precision FILE).
StudyResult run_study(const ProblemSpec& spec, const StudyOptions& options);

}  // namespace kirchhoff::precision
