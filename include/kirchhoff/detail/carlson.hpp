#pragma once
/// Carlson's symmetric elliptic integrals RF, RD, RJ by the duplication theorem, for any
/// scalar of scalar.hpp (Carlson 1995, Numer. Algorithms 10; series to degree 7 as in DLMF 19.36.1).
///
/// Several RJ(x, y, z, p_k) that share x, y, z are computed in one duplication loop: the square
/// roots of x, y, z and the multiplier lambda are common to all of them, which is what makes one
/// state of the rod cost one loop (RD = RJ(x, y, z, z) rides along).
/// Tolerance: the loop stops when the truncated series is below epsilon() of T, so the relative
/// error is a few epsilon for double and MPFR alike (tested against Arb in test_elliptic).

#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <type_traits>

#include "kirchhoff/detail/mpfr_fast.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// RC(1, 1 + e) for e > -1: atan(sqrt e)/sqrt e, atanh(sqrt -e)/sqrt -e, or their series
/// sum_k (-e)^k / (2k + 1) for |e| <= series_limit (the common case late in the duplication
/// loop; the loop passes series_limit from duplication_tolerances()).
template <class T>
T carlson_rc1p(const T& e, const T& series_limit = T(1) / 64) {
  using std::abs;
  using std::atan;
  using std::log1p;
  using std::sqrt;
  if (abs(e) <= series_limit) {
    const T eps = ScalarTraits<T>::epsilon();
    T sum(1), term(1);
    for (int k = 1; k < 10000; ++k) {
      term *= -e;
      const T add = term / (2 * k + 1);
      sum += add;
      if (abs(add) <= eps) break;
    }
    return sum;
  }
  if (e > 0) {
    const T r = sqrt(e);
    return fast_atan(r) / r;  // Arb's atan for Mpfr on the fast engine (mpfr_fast.hpp)
  }
  const T r = sqrt(-e);
  return (log1p(r) - log1p(-r)) / (2 * r);
}

/// The tolerances of the duplication loop at the current precision of T, computed once per
/// precision and thread (a pow at 256 bits costs as much as a sixth of a state evaluation):
/// scale = (eps/4)^(-1/8) (series of degree 7), series_limit = (eps/4)^(1/24): below it the RC
/// series needs at most ~24 terms; against 8 terms (the limit (eps/4)^(1/8)) this takes 5 % fewer
/// instructions for a state at 256 bits (callgrind), atan/log1p being that much dearer.
template <class T>
struct DuplicationTolerances {
  T scale, series_limit;
};

template <class T>
const DuplicationTolerances<T>& duplication_tolerances() {
  using std::pow;
  const auto compute = [] {
    const T quarter_eps = ScalarTraits<T>::epsilon() / 4;
    return DuplicationTolerances<T>{T(pow(quarter_eps, T(-1) / 8)), T(pow(quarter_eps, T(1) / 24))};
  };
  if constexpr (std::is_floating_point_v<T> || IsJet<T>::value) {
    static const DuplicationTolerances<T> tolerances = compute();
    return tolerances;
  } else {
    thread_local int bits = -1;
    thread_local DuplicationTolerances<T> tolerances;
    if (bits != ScalarTraits<T>::bits()) {
      tolerances = compute();
      bits = ScalarTraits<T>::bits();
    }
    return tolerances;
  }
}

/// RF(x, y, z) and RJ(x, y, z, p_k) for x, y, z >= 0 (at most one of them zero) and p_k > 0.
template <class T, std::size_t N>
struct CarlsonValues {
  T rf;
  std::array<T, N> rj;
};

template <class T, std::size_t N>
CarlsonValues<T, N> carlson_rf_rj(T x, T y, T z, std::array<T, N> p) {
  for (const T& pk : p)
    if (!(pk > 0)) throw std::domain_error("carlson_rf_rj: p must be positive");
  if constexpr (std::is_same_v<T, Mpfr>) {
    // From kArbCarlsonBits on, Arb on the fast engine (mpfr_fast.hpp); this loop where it declines.
    if (use_fast_mpfr<T>() && ScalarTraits<T>::bits() >= kArbCarlsonBits) {
      CarlsonValues<T, N> out;
      std::array<mpfr_srcptr, N> p_raw;
      std::array<mpfr_ptr, N> rj_raw;
      for (std::size_t k = 0; k < N; ++k) {
        p_raw[k] = p[k].backend().data();
        rj_raw[k] = out.rj[k].backend().data();
      }
      if (mpfr_arb_carlson(x.backend().data(), y.backend().data(), z.backend().data(), p_raw.data(), N,
                           out.rf.backend().data(), rj_raw.data()))
        return out;
    }
  }
  using std::abs;
  using std::log;
  using std::log1p;
  using std::sqrt;
  const T x0 = x, y0 = y, z0 = z;
  const T af0 = (x + y + z) / 3;
  T af = af0;
  // Series of degree 7: truncation below eps once 4^-n Q < A with Q = (eps)^(-1/8) * spread.
  const DuplicationTolerances<T>& tolerances = duplication_tolerances<T>();
  const T& qscale = tolerances.scale;
  const T& series_limit = tolerances.series_limit;
  T qf = qscale * std::max({abs(af - x), abs(af - y), abs(af - z)});
  std::array<T, N> aj0, aj, delta, rc_sum, qj;
  for (std::size_t k = 0; k < N; ++k) {
    aj0[k] = (x + y + z + 2 * p[k]) / 5;
    aj[k] = aj0[k];
    delta[k] = (p[k] - x) * (p[k] - y) * (p[k] - z);
    rc_sum[k] = T(0);
    qj[k] = qscale * std::max({abs(aj[k] - x), abs(aj[k] - y), abs(aj[k] - z), abs(aj[k] - p[k])});
  }
  T fourn(1);  // 4^n
  // Each pass divides the spread by 4; this many cover argument ratios up to 2^-(2 * 400).
  const int max_passes = 400 + ScalarTraits<T>::bits();
  for (int pass = 0;; ++pass) {
    bool done = qf <= fourn * abs(af);
    for (std::size_t k = 0; k < N && done; ++k) done = qj[k] <= fourn * abs(aj[k]);
    if (done) break;
    if (pass > max_passes) throw std::domain_error("carlson_rf_rj: no convergence (two arguments zero?)");
    // An argument that is exactly 0 (complete integrals) keeps a zero derivative part for Jets.
    const auto root = [](const T& v) { return v == 0 ? T(0) : T(sqrt(v)); };
    const T sx = root(x), sy = root(y), sz = root(z);
    const T lambda = sx * sy + sx * sz + sy * sz;
    const T fourn_cubed = fourn * fourn * fourn;
    for (std::size_t k = 0; k < N; ++k) {
      const T sp = sqrt(p[k]);
      const T dn = (sp + sx) * (sp + sy) * (sp + sz);
      if (is_zero(delta[k])) {  // p = x, y or z (RD rides along as RJ(x, y, z, z)): RC(1, 1) = 1
        rc_sum[k] += 1 / (fourn * dn);
        p[k] = (p[k] + lambda) / 4;
        aj[k] = (aj[k] + lambda) / 4;
        continue;
      }
      const T e = delta[k] / (fourn_cubed * dn * dn);
      if (e < T(-0.5) && e > T(-1.5)) {
        // b = 1 + e directly, without cancellation (as Boost.Math does): duplication of RJ
        // itself; 0 < b < 1/2 here, and RC(1, b) = atanh(t)/t = (2 log1p(t) - log b)/(2t) with
        // t = sqrt(1 - b) keeps b's relative accuracy (b - 1 would lose it).
        const T b = 2 * sp * (p[k] + sx * (sy + sz) + sy * sz) / dn;
        const T t = sqrt(1 - b);
        rc_sum[k] += (2 * log1p(t) - log(b)) / (2 * t) / (fourn * dn);
      } else {
        rc_sum[k] += carlson_rc1p<T>(e, series_limit) / (fourn * dn);
      }
      p[k] = (p[k] + lambda) / 4;
      aj[k] = (aj[k] + lambda) / 4;
    }
    x = (x + lambda) / 4;
    y = (y + lambda) / 4;
    z = (z + lambda) / 4;
    af = (af + lambda) / 4;
    fourn *= 4;
  }
  CarlsonValues<T, N> out;
  {
    const T X = (af0 - x0) / (fourn * af), Y = (af0 - y0) / (fourn * af), Z = -X - Y;
    const T E2 = X * Y - Z * Z, E3 = X * Y * Z;
    out.rf = (1 - E2 / 10 + E3 / 14 + E2 * E2 / 24 - 3 * E2 * E3 / 44 - 5 * E2 * E2 * E2 / 208 +
              3 * E3 * E3 / 104 + E2 * E2 * E3 / 16) /
             sqrt(af);
  }
  for (std::size_t k = 0; k < N; ++k) {
    const T a = aj[k];
    const T X = (aj0[k] - x0) / (fourn * a), Y = (aj0[k] - y0) / (fourn * a),
            Z = (aj0[k] - z0) / (fourn * a);
    const T P = (-X - Y - Z) / 2;
    const T E2 = X * Y + X * Z + Y * Z - 3 * P * P;
    const T E3 = X * Y * Z + 2 * E2 * P + 4 * P * P * P;
    const T E4 = (2 * X * Y * Z + E2 * P + 3 * P * P * P) * P;
    const T E5 = X * Y * Z * P * P;
    const T series = 1 - 3 * E2 / 14 + E3 / 6 + 9 * E2 * E2 / 88 - 3 * E4 / 22 - 9 * E2 * E3 / 52 +
                     3 * E5 / 26 - E2 * E2 * E2 / 16 + 3 * E3 * E3 / 40 + 3 * E2 * E4 / 20 +
                     45 * E2 * E2 * E3 / 272 - 9 * (E3 * E4 + E2 * E5) / 68;
    out.rj[k] = series / (fourn * a * sqrt(a)) + 6 * rc_sum[k];
  }
  return out;
}

template <class T>
T carlson_rf(const T& x, const T& y, const T& z) {
  return carlson_rf_rj<T, 0>(x, y, z, {}).rf;
}

template <class T>
T carlson_rj(const T& x, const T& y, const T& z, const T& p) {
  return carlson_rf_rj<T, 1>(x, y, z, {p}).rj[0];
}

/// RD(x, y, z) = RJ(x, y, z, z).
template <class T>
T carlson_rd(const T& x, const T& y, const T& z) {
  return carlson_rf_rj<T, 1>(x, y, z, {z}).rj[0];
}

}  // namespace kirchhoff::detail
