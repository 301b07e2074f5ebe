#pragma once
/// \file
/// Estimated correct digits of every reported result (issue 8, section 2).
///
/// A result at p bits is compared with the same quantity at reference_bits(p) = p + max(32, p/2)
/// bits (MPFR), computed from the problem as given (decimal inputs are read again at the higher
/// precision, so the rounding of the inputs to p bits counts as error). Every fixed-precision step
/// of the closed form has been removed and is tested against independent integrations (README,
/// "Figures"), so the error at the reference precision is smaller than at p by about 2^-(p/2):
/// the difference estimates the error at p. For a solve, the unknowns' error is the Newton
/// correction to the nearest root at the reference precision, dx = J^+ r(x) (minimum norm, so a
/// solution family gives the distance to its nearest member); the other outputs are compared at
/// x and at x - dx.
///
/// Digits are relative to a scale (documented with each quantity): -log10(|error| / scale),
/// at most p log10(2), at least 0.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// The precision of the reference for a result at `bits`.
inline int reference_bits(int bits) { return bits + std::max(32, bits / 2); }

/// Below this many estimated digits a result carries a warning.
inline constexpr double kFewDigits = 6;

/// -log10(error / scale) within [0, bits log10 2]; an error of 0 gives the cap.
inline double correct_digits(double error, double scale, int bits) {
  const double cap = bits * std::log10(2.0);
  if (!(error > 0)) return error == 0 ? cap : 0;
  if (!(scale > 0)) return 0;
  return std::clamp(-std::log10(error / scale), 0.0, cap);
}

/// x at the current (reference) MPFR precision: exact for double, long double and Mpfr of a
/// lower precision; Binary128 through its 36-digit decimal text (within 1e-36 relative).
template <class T>
Mpfr to_reference(const T& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    return at_working_precision(x);
  } else if constexpr (std::is_floating_point_v<T>) {
    return Mpfr(x);
  } else {
    return Mpfr(to_decimal_string(x));
  }
}

template <class T>
Vec3<Mpfr> to_reference(const Vec3<T>& v) {
  return Vec3<Mpfr>(to_reference(v[0]), to_reference(v[1]), to_reference(v[2]));
}

/// Digits of `value` against `reference`, relative to `scale`.
template <class T>
double digits_against(const T& value, const Mpfr& reference, double scale, int bits) {
  return correct_digits(to_double(Mpfr(abs(to_reference(value) - reference))), scale, bits);
}

/// |v| as a double.
inline double norm_of(const Vec3<Mpfr>& v) {
  using std::sqrt;
  return to_double(Mpfr(sqrt(v.squaredNorm())));
}

/// Digits of a vector against its reference, relative to `scale`.
template <class T>
double digits_against(const Vec3<T>& value, const Vec3<Mpfr>& reference, double scale, int bits) {
  return correct_digits(norm_of(to_reference(value) - reference), scale, bits);
}

/// Digits of a vector against its reference, relative to the reference's norm.
template <class T>
double digits_against(const Vec3<T>& value, const Vec3<Mpfr>& reference, int bits) {
  return digits_against(value, reference, norm_of(reference), bits);
}

/// Digits of a closed-form state. Scales: z and beta 1 (z is a cosine); alpha, gamma
/// max(1, |angle|) (radians); the vectors their own norm.
struct StateDigits {
  double z = 0, alpha = 0, beta = 0, gamma = 0;
  double kappa = 0, d1 = 0, d2 = 0, d3 = 0, M = 0, R = 0;
  /// The quantities with their names, in the order of the result files.
  std::vector<std::pair<std::string, double>> named() const {
    return {{"z", z},         {"alpha", alpha}, {"beta", beta}, {"gamma", gamma}, {"kappa", kappa},
            {"d1", d1},       {"d2", d2},       {"d3", d3},     {"M", M},         {"R", R}};
  }
};

template <class T>
StateDigits state_digits(const RodState<T>& value, const RodState<Mpfr>& reference, int bits) {
  using std::abs;
  const auto angle_scale = [](const Mpfr& a) { return std::max(1.0, std::abs(to_double(a))); };
  StateDigits d;
  d.z = digits_against(value.z, reference.z, 1.0, bits);
  d.alpha = digits_against(value.alpha, reference.alpha, angle_scale(reference.alpha), bits);
  d.beta = digits_against(value.beta, reference.beta, 1.0, bits);
  d.gamma = digits_against(value.gamma, reference.gamma, angle_scale(reference.gamma), bits);
  d.kappa = digits_against(value.kappa, reference.kappa, bits);
  d.d1 = digits_against(value.d1, reference.d1, bits);
  d.d2 = digits_against(value.d2, reference.d2, bits);
  d.d3 = digits_against(value.d3, reference.d3, bits);
  d.M = digits_against(value.M, reference.M, bits);
  d.R = digits_against(value.R, reference.R, bits);
  return d;
}

/// Digits of a solve's results, relative to the rod's own scales (L the length, EI, in the units
/// of the problem; scaled units inside): a curvature or moment to max(|m|, |f| L, EI/L), a force
/// to max(|f|, |m|/L, EI/L^2), where |m| and |f| are the norms of the moment- and force-like
/// quantities of the same group (the unknowns, the integrals, an end); an angle to max(1, |angle|);
/// H to max(|H|, 1/L^2); a position to max(|R|, L); d1, d2 to 1.
struct SolveDigits {
  std::vector<double> unknowns;  ///< in the order of the unknown names
  double F = 0, Mz = 0, M3 = 0, H = 0;
  struct End {
    double position = 0, d1 = 0, d2 = 0, force = 0, moment = 0;
    double fewest() const { return std::min({position, d1, d2, force, moment}); }
  } left, right;
  bool evaluable = false;  ///< false: the reference residual could not be evaluated (all digits 0)
  /// false: the Newton step from x exceeds kNearRootStep of max(1, |x_j|) (x is no near-root,
  /// as where a solve stalled in a local minimum): no estimate, all digits 0, and nothing is
  /// evaluated at the far point the step would reach.
  bool near_root = true;
  /// The fewest digits over the unknowns and both ends (0 when not evaluable or not near a root).
  double fewest() const {
    double least = evaluable && near_root ? std::min(left.fewest(), right.fewest()) : 0;
    for (double u : unknowns) least = std::min(least, u);
    return least;
  }
};

/// Digits of a sample of the solved rod against its reference, with the scales of SolveDigits
/// (position max(|R|, L), d1, d2 1, force and moment the rod's scales of the sample's own loads);
/// L and EI in the units of the problem.
template <class T>
SolveDigits::End sample_digits(const RodSample<T>& value, const RodSample<Mpfr>& reference, double L, double EI,
                               int bits);

/// Estimates the digits of the p-bit solution x of `problem` (bits: its precision) against
/// `reference`, the same problem at reference_bits(bits); call with the Mpfr precision set to
/// reference_bits(bits) (MpfrPrecisionGuard). Defined in src/accuracy.cpp for the library's scalars.
/// The largest Newton correction, relative to max(1, |x_j|), that solve_digits follows.
inline constexpr double kNearRootStep = 1e-2;

template <class T>
SolveDigits solve_digits(const BoundaryProblem<T>& problem, const std::vector<T>& x,
                         const BoundaryProblem<Mpfr>& reference, int bits);

/// The same against a given root of `reference` (at the current Mpfr precision): solve_digits
/// passes the Newton-corrected root; a precision study passes a root solved independently at a
/// higher precision, so that the digits are the observed ones. `evaluable` is true.
template <class T>
SolveDigits solve_digits_against(const BoundaryProblem<T>& problem, const std::vector<T>& x,
                                 const BoundaryProblem<Mpfr>& reference, const std::vector<Mpfr>& root, int bits);

}  // namespace kirchhoff
