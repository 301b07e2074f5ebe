#pragma once
/// \file
/// Jacobi elliptic functions and incomplete elliptic integrals for every scalar of scalar.hpp.
///
/// Conventions (DLMF ch. 19, 22; Boost.Math's sign of n):
///   parameter m = k^2 in [0, 1] and complementary parameter m1 = 1 - m, both passed by the
///   caller, because near the separatrix m1 is known to full relative precision only from root
///   differences, never as 1 - m;
///   F(phi|m) = int_0^phi dt / sqrt(1 - m sin^2 t),   E(phi|m) = int_0^phi sqrt(1 - m sin^2 t) dt,
///   D(phi|m) = int_0^phi sin^2 t / sqrt(1 - m sin^2 t) dt = (F - E) / m,
///   Pi(n; phi|m) = int_0^phi dt / ((1 - n sin^2 t) sqrt(1 - m sin^2 t)), n < 1.
/// Any real amplitude: phi = j pi + phi_r, |phi_r| <= pi/2, and each integral adds 2 j times its
/// complete value. Jacobi functions reduce u = 2 j K + r, |r| <= K, so am(u) = j pi + am(r) is
/// continuous and increasing with the branch fixed exactly (no nearest-multiple guess).
/// Algorithms: AGM/descending Landen for sn, cn, dn (Bulirsch 1965, one sin and one cos per call,
/// the AGM sequence precomputed per modulus), Carlson's RF, RD, RJ for the integrals.
/// m1 = 0 exactly (the separatrix k = 1) is exact: sn = tanh, cn = dn = sech, K infinite.
///
/// This header includes the Jacobi functions of one modulus (elliptic_modulus.hpp) and the theta
/// series of the fast MPFR path (theta_integrals.hpp), and holds the incomplete integrals.

#include <cmath>
#include <stdexcept>

#include "kirchhoff/detail/carlson.hpp"
#include "kirchhoff/detail/mpfr_fast.hpp"
#include "kirchhoff/elliptic_modulus.hpp"
#include "kirchhoff/scalar.hpp"
#include "kirchhoff/theta_integrals.hpp"

namespace kirchhoff {

/// Amplitude reduction phi = j pi + phi_r with |phi_r| <= pi/2, and the Carlson arguments there.
template <class T>
struct ReducedAmplitude {
  long period;
  T sin_r, cos_r;  ///< sin and cos of phi_r; cos_r >= 0
};

template <class T>
ReducedAmplitude<T> reduce_amplitude(const T& phi) {
  using std::cos;
  using std::sin;
  using std::abs;
  const T pi = ScalarTraits<T>::pi();
  // No reduction for |phi| <= pi/2: phi = fl(pi/2) would round to j = 1 and lose r's accuracy.
  // Otherwise j from the double rounding of phi / pi, corrected at the working precision so that
  // |r| <= pi/2 (within double's epsilon of a half-integer the rounding may miss by one).
  const T half_pi = pi / 2;
  long j = (abs(phi) <= half_pi) ? 0 : std::lround(to_double(phi / pi));
  T r = phi - T(static_cast<double>(j)) * pi;
  if (r > half_pi) {
    ++j;
    r -= pi;
  } else if (r < -half_pi) {
    --j;
    r += pi;
  }
  const auto [sin_r, cos_r] = detail::fast_sincos(r);
  return {j, sin_r, cos_r};
}

/// F(phi|m) with m1 = 1 - m given.
template <class T>
T ellint_F(const T& phi, const T& m, const T& m1) {
  const ReducedAmplitude<T> a = reduce_amplitude(phi);
  const T s = a.sin_r, c = a.cos_r;
  T value = s * detail::carlson_rf<T>(c * c, m1 + m * c * c, T(1));
  if (a.period != 0) {
    if (m1 == 0) throw std::domain_error("ellint_F: |phi| > pi/2 at m = 1 diverges");
    value += 2 * T(static_cast<double>(a.period)) * detail::carlson_rf<T>(T(0), m1, T(1));
  }
  return value;
}

/// D(phi|m) = (F - E)/m, finite as m -> 0.
template <class T>
T ellint_D(const T& phi, const T& m, const T& m1) {
  const ReducedAmplitude<T> a = reduce_amplitude(phi);
  const T s = a.sin_r, c = a.cos_r;
  T value = s * s * s * detail::carlson_rd<T>(c * c, m1 + m * c * c, T(1)) / 3;
  if (a.period != 0) {
    if (m1 == 0) throw std::domain_error("ellint_D: |phi| > pi/2 at m = 1 diverges");
    value += 2 * T(static_cast<double>(a.period)) * detail::carlson_rd<T>(T(0), m1, T(1)) / 3;
  }
  return value;
}

/// E(phi|m) = m1 F + (m m1/3) sin^3 RD(c^2, 1, Delta^2) + m sin cos / Delta (DLMF 19.25.10 form;
/// every term has the sign of phi, so nothing cancels as m -> 1, unlike F - m D).
template <class T>
T ellint_E(const T& phi, const T& m, const T& m1) {
  using std::sqrt;
  const ReducedAmplitude<T> a = reduce_amplitude(phi);
  const T s = a.sin_r, c = a.cos_r;
  const T d2 = m1 + m * c * c;
  if (m1 == 0) {  // E(phi|1) = sin phi_r + 2 j
    return s + 2 * T(static_cast<double>(a.period));
  }
  // RJ(c^2, d2, 1, d2) = RD(c^2, 1, d2).
  const auto v = detail::carlson_rf_rj<T, 1>(c * c, d2, T(1), {d2});
  T value = m1 * s * v.rf + m * m1 * s * s * s * v.rj[0] / 3 + m * s * c / sqrt(d2);
  if (a.period != 0) {
    // Complete E = m1 RF(0, m1, 1) + (m m1/3) RD(0, 1, m1).
    const auto w = detail::carlson_rf_rj<T, 1>(T(0), m1, T(1), {m1});
    value += 2 * T(static_cast<double>(a.period)) * (m1 * w.rf + m * m1 * w.rj[0] / 3);
  }
  return value;
}

/// Pi(n; phi|m) for n < 1 (Boost's sign: the integrand has 1 - n sin^2).
/// For n < 0, F + n (...) would cancel (by a factor ~ sqrt(-n)); A&S 17.7.15 maps it to
/// N = (m - n)/(1 - n) in [m, 1), 1 - N = m1/(1 - n), with terms of one sign:
///   Pi(n) = -n m1/((1 - n)(m - n)) Pi(N) + m/(m - n) F
///           + sqrt(-n/((m - n)(1 - n))) atan(sqrt(-n N) sin cos / Delta).
template <class T>
T ellint_Pi(const T& n, const T& phi, const T& m, const T& m1) {
  using std::atan;
  using std::sqrt;
  if (!(n < 1)) throw std::domain_error("ellint_Pi: need n < 1 (n >= 1 is a principal value)");
  const ReducedAmplitude<T> a = reduce_amplitude(phi);
  const T s = a.sin_r, c = a.cos_r;
  const T d2 = m1 + m * c * c;
  const bool negative = n < 0;
  const T nu = -n;  // > 0 when negative
  const T N = negative ? T((m + nu) / (1 + nu)) : n;
  const T N1 = negative ? T(m1 / (1 + nu)) : T(1 - n);
  const T p = N1 + N * c * c;  // 1 - N sin^2, a sum of non-negative terms for 0 <= N < 1
  const auto v = detail::carlson_rf_rj<T, 1>(c * c, d2, T(1), {p});
  T value = s * v.rf + N * s * s * s * v.rj[0] / 3;  // Pi(N; phi_r)
  T complete_pi(0), complete_k(0);
  if (a.period != 0) {
    if (m1 == 0) throw std::domain_error("ellint_Pi: |phi| > pi/2 at m = 1 diverges");
    const auto w = detail::carlson_rf_rj<T, 1>(T(0), m1, T(1), {N1});
    complete_pi = w.rf + N * w.rj[0] / 3;
    complete_k = w.rf;
  }
  if (negative) {
    const T mn = m + nu, n1 = 1 + nu;
    const T cpi = nu * m1 / (n1 * mn), cf = m / mn;
    value = cpi * value + cf * s * v.rf + sqrt(nu / (mn * n1)) * atan(sqrt(nu * N) * s * c / sqrt(d2));
    complete_pi = cpi * complete_pi + cf * complete_k;  // the atan term vanishes at pi/2
  }
  return value + 2 * T(static_cast<double>(a.period)) * complete_pi;
}

}  // namespace kirchhoff
