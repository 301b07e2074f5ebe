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
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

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
/// precision and thread (a pow at 256 bits is dear beside one state evaluation):
/// scale = (eps/4)^(-1/8) (series of degree 7), series_limit = (eps/4)^(1/24): below it the RC
/// series needs at most ~24 terms, which cost less than the atan or log1p that the tighter limit
/// (eps/4)^(1/8) (at most 8 terms) would call instead wherever |e| lies between the two limits.
template <class T>
struct DuplicationTolerances {
  T scale;         ///< (eps/4)^(-1/8): the series is below eps once 4^-n scale * spread <= |A|
  T series_limit;  ///< (eps/4)^(1/24): |e| below it takes carlson_rc1p's series
};

/// The tolerances at the current precision of T (see DuplicationTolerances).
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

/// RF and the RJ by Arb on the fast engine (mpfr_fast.hpp), from kArbCarlsonBits on; nothing where
/// the fast engine is off, below those bits, or where Arb declines (the duplication loop then).
template <std::size_t N>
std::optional<CarlsonValues<Mpfr, N>> carlson_by_arb(const Mpfr& x, const Mpfr& y, const Mpfr& z,
                                                     const std::array<Mpfr, N>& p) {
  if (!(use_fast_mpfr<Mpfr>() && ScalarTraits<Mpfr>::bits() >= kArbCarlsonBits)) return std::nullopt;
  CarlsonValues<Mpfr, N> out;
  std::array<mpfr_srcptr, N> p_raw;
  std::array<mpfr_ptr, N> rj_raw;
  for (std::size_t k = 0; k < N; ++k) {
    p_raw[k] = p[k].backend().data();
    rj_raw[k] = out.rj[k].backend().data();
  }
  if (!mpfr_arb_carlson(x.backend().data(), y.backend().data(), z.backend().data(), p_raw.data(), N,
                        out.rf.backend().data(), rj_raw.data()))
    return std::nullopt;
  return out;
}

/// The duplication loop's state after n passes: every argument moved n times to (v + lambda)/4,
/// the means A of RF (af) and of each RJ (aj), 4^n, each RJ's sum of RC terms, and what the
/// closing series reads of the start (the arguments, the means, the stopping bounds).
template <class T, std::size_t N>
struct Duplication {
  T x0, y0, z0;       ///< the arguments as given
  T x, y, z;          ///< the arguments after n passes
  std::array<T, N> p; ///< the p_k after n passes
  T af0, af;          ///< RF's mean (x + y + z)/3: at the start, after n passes
  T qf;               ///< RF's bound Q = scale * spread: the series is below eps once Q <= 4^n |A|
  std::array<T, N> aj0, aj, delta, rc_sum, qj;  ///< each RJ's means, (p - x)(p - y)(p - z), RC sum, bound Q
  T fourn;            ///< 4^n
};

/// The state before the first pass; qscale = DuplicationTolerances::scale.
template <class T, std::size_t N>
Duplication<T, N> duplication_start(const T& x, const T& y, const T& z, const std::array<T, N>& p, const T& qscale) {
  using std::abs;
  Duplication<T, N> d;
  d.x0 = x;
  d.y0 = y;
  d.z0 = z;
  d.x = x;
  d.y = y;
  d.z = z;
  d.p = p;
  d.af0 = (x + y + z) / 3;
  d.af = d.af0;
  d.qf = qscale * std::max({abs(d.af - x), abs(d.af - y), abs(d.af - z)});
  for (std::size_t k = 0; k < N; ++k) {
    d.aj0[k] = (x + y + z + 2 * p[k]) / 5;
    d.aj[k] = d.aj0[k];
    d.delta[k] = (p[k] - x) * (p[k] - y) * (p[k] - z);
    d.rc_sum[k] = T(0);
    d.qj[k] = qscale * std::max({abs(d.aj[k] - x), abs(d.aj[k] - y), abs(d.aj[k] - z), abs(d.aj[k] - p[k])});
  }
  d.fourn = T(1);
  return d;
}

/// True once every truncated series (RF's and each RJ's, degree 7) is below eps: 4^-n Q <= |A|.
template <class T, std::size_t N>
bool duplication_converged(const Duplication<T, N>& d) {
  using std::abs;
  bool done = d.qf <= d.fourn * abs(d.af);
  for (std::size_t k = 0; k < N && done; ++k) done = d.qj[k] <= d.fourn * abs(d.aj[k]);
  return done;
}

/// RJ k's RC term of this pass, RC(1, 1 + e) / (4^n d_n) with e = delta / (4^(3n) d_n^2) and
/// d_n = (sqrt p + sqrt x)(sqrt p + sqrt y)(sqrt p + sqrt z).
template <class T, std::size_t N>
T duplication_rc_term(const Duplication<T, N>& d, std::size_t k, const T& sx, const T& sy, const T& sz,
                      const T& fourn_cubed, const T& series_limit) {
  using std::log;
  using std::log1p;
  using std::sqrt;
  const T sp = sqrt(d.p[k]);
  const T dn = (sp + sx) * (sp + sy) * (sp + sz);
  if (is_zero(d.delta[k]))  // p = x, y or z (RD rides along as RJ(x, y, z, z)): RC(1, 1) = 1
    return 1 / (d.fourn * dn);
  const T e = d.delta[k] / (fourn_cubed * dn * dn);
  if (e < T(-0.5) && e > T(-1.5)) {
    // b = 1 + e directly, without cancellation (as Boost.Math does): duplication of RJ itself;
    // 0 < b < 1/2 here, and RC(1, b) = atanh(t)/t = (2 log1p(t) - log b)/(2t) with
    // t = sqrt(1 - b) keeps b's relative accuracy (b - 1 would lose it).
    const T b = 2 * sp * (d.p[k] + sx * (sy + sz) + sy * sz) / dn;
    const T t = sqrt(1 - b);
    return (2 * log1p(t) - log(b)) / (2 * t) / (d.fourn * dn);
  }
  return carlson_rc1p<T>(e, series_limit) / (d.fourn * dn);
}

/// One pass: lambda = sqrt(x y) + sqrt(x z) + sqrt(y z), each RJ adds its RC term, every argument
/// and mean moves to (v + lambda)/4, and 4^n grows by 4.
template <class T, std::size_t N>
void duplication_pass(Duplication<T, N>& d, const T& series_limit) {
  using std::sqrt;
  // An argument that is exactly 0 (complete integrals) keeps a zero derivative part for Jets.
  const auto root = [](const T& v) { return v == 0 ? T(0) : T(sqrt(v)); };
  const T sx = root(d.x), sy = root(d.y), sz = root(d.z);
  const T lambda = sx * sy + sx * sz + sy * sz;
  const T fourn_cubed = d.fourn * d.fourn * d.fourn;
  for (std::size_t k = 0; k < N; ++k) {
    d.rc_sum[k] += duplication_rc_term(d, k, sx, sy, sz, fourn_cubed, series_limit);
    d.p[k] = (d.p[k] + lambda) / 4;
    d.aj[k] = (d.aj[k] + lambda) / 4;
  }
  d.x = (d.x + lambda) / 4;
  d.y = (d.y + lambda) / 4;
  d.z = (d.z + lambda) / 4;
  d.af = (d.af + lambda) / 4;
  d.fourn *= 4;
}

/// RF from the converged state: the series of degree 7 in X, Y, Z = -X - Y (DLMF 19.36.1).
template <class T, std::size_t N>
T duplication_rf(const Duplication<T, N>& d) {
  using std::sqrt;
  const T X = (d.af0 - d.x0) / (d.fourn * d.af), Y = (d.af0 - d.y0) / (d.fourn * d.af), Z = -X - Y;
  const T E2 = X * Y - Z * Z, E3 = X * Y * Z;
  return (1 - E2 / 10 + E3 / 14 + E2 * E2 / 24 - 3 * E2 * E3 / 44 - 5 * E2 * E2 * E2 / 208 +
          3 * E3 * E3 / 104 + E2 * E2 * E3 / 16) /
         sqrt(d.af);
}

/// RJ k from the converged state: its series of degree 7 plus 6 times its sum of RC terms.
template <class T, std::size_t N>
T duplication_rj(const Duplication<T, N>& d, std::size_t k) {
  using std::sqrt;
  const T a = d.aj[k];
  const T X = (d.aj0[k] - d.x0) / (d.fourn * a), Y = (d.aj0[k] - d.y0) / (d.fourn * a),
          Z = (d.aj0[k] - d.z0) / (d.fourn * a);
  const T P = (-X - Y - Z) / 2;
  const T E2 = X * Y + X * Z + Y * Z - 3 * P * P;
  const T E3 = X * Y * Z + 2 * E2 * P + 4 * P * P * P;
  const T E4 = (2 * X * Y * Z + E2 * P + 3 * P * P * P) * P;
  const T E5 = X * Y * Z * P * P;
  const T series = 1 - 3 * E2 / 14 + E3 / 6 + 9 * E2 * E2 / 88 - 3 * E4 / 22 - 9 * E2 * E3 / 52 +
                   3 * E5 / 26 - E2 * E2 * E2 / 16 + 3 * E3 * E3 / 40 + 3 * E2 * E4 / 20 +
                   45 * E2 * E2 * E3 / 272 - 9 * (E3 * E4 + E2 * E5) / 68;
  return series / (d.fourn * a * sqrt(a)) + 6 * d.rc_sum[k];
}

/// RF(x, y, z) and every RJ(x, y, z, p_k) in one duplication loop (file comment); Arb instead on
/// the fast MPFR engine from kArbCarlsonBits on. Throws std::domain_error for a p_k <= 0 or a
/// loop that does not converge (two arguments zero).
template <class T, std::size_t N>
CarlsonValues<T, N> carlson_rf_rj(T x, T y, T z, std::array<T, N> p) {
  for (const T& pk : p)
    if (!(pk > 0)) throw std::domain_error("carlson_rf_rj: p must be positive");
  if constexpr (std::is_same_v<T, Mpfr>) {
    if (std::optional<CarlsonValues<T, N>> by_arb = carlson_by_arb<N>(x, y, z, p)) return std::move(*by_arb);
  }
  // Series of degree 7: truncation below eps once 4^-n Q < A with Q = (eps)^(-1/8) * spread.
  const DuplicationTolerances<T>& tolerances = duplication_tolerances<T>();
  Duplication<T, N> d = duplication_start(x, y, z, p, tolerances.scale);
  // Each pass divides the spread by 4; this many cover argument ratios up to 2^-(2 * 400).
  const int max_passes = 400 + ScalarTraits<T>::bits();
  for (int pass = 0; !duplication_converged(d); ++pass) {
    if (pass > max_passes) throw std::domain_error("carlson_rf_rj: no convergence (two arguments zero?)");
    duplication_pass(d, tolerances.series_limit);
  }
  CarlsonValues<T, N> out;
  out.rf = duplication_rf(d);
  for (std::size_t k = 0; k < N; ++k) out.rj[k] = duplication_rj(d, k);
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
