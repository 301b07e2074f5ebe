#pragma once
/// Accuracy checks of elliptic.hpp and carlson.hpp against the Arb oracle, for any scalar T.
///
/// Error of a value x against the oracle: |x - ref| / |ref| in units of epsilon() of T (ulps).
/// Bound asserted: err <= A (1 + kappa), with kappa = |x f'(x) / f(x)| the conditioning in the
/// argument x that the algorithm reduces in working precision (u of the Jacobi functions always:
/// u agm and u - 2jK; phi of the integrals only when |phi| > pi/2: phi - j pi). The parameters
/// m, m1 and n are exact inputs and enter Carlson's arguments through sums of non-negative terms,
/// which relative perturbations change by at most 3/2 of their size (homogeneity of RF, RJ).
/// The oracle runs at 2 bits(T) + 32 bits and is given exactly the same inputs as T.

#include <gtest/gtest.h>

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/elliptic.hpp"
#include "support/arb_oracle.hpp"

namespace kirchhoff::test {

/// x exactly as an Mpfr (Binary128 as the sum of three doubles, each difference exact).
template <class T>
Mpfr exact_mpfr(const T& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    return x;
  } else {
    MpfrPrecisionGuard guard(256);
    if constexpr (std::is_same_v<T, Binary128>) {
      const double hi = x.template convert_to<double>();
      const Binary128 r1 = x - hi;
      const double mid = r1.template convert_to<double>();
      const double lo = (r1 - mid).template convert_to<double>();
      return Mpfr(hi) + Mpfr(mid) + Mpfr(lo);
    } else {
      return Mpfr(x);
    }
  }
}

/// Precision of the oracle for T.
template <class T>
int oracle_bits() {
  return 2 * ScalarTraits<T>::bits() + 32;
}

/// |x - ref| / |ref| / eps(T); |x - ref| / eps(T) when ref = 0.
template <class T>
double ulps(const T& x, const Mpfr& ref) {
  const Mpfr eps = exact_mpfr(ScalarTraits<T>::epsilon());  // below double's range past 1074 bits
  const Mpfr xe = exact_mpfr(x);
  MpfrPrecisionGuard guard(static_cast<int>(std::max(mpfr_get_prec(ref.backend().data()),
                                                     mpfr_get_prec(xe.backend().data()))));
  Mpfr d = abs(Mpfr(xe - ref));
  if (ref != 0) d /= abs(ref);
  return Mpfr(d / eps).template convert_to<double>();
}

/// Maximum error and maximum error/bound of one function over a set of cases.
class ErrorStats {
 public:
  ErrorStats(std::string name, double a) : name_(std::move(name)), a_(a) {}
  /// Records one error (ulps) with its conditioning, and EXPECTs err <= A (1 + kappa).
  void add(double err, double kappa, const std::string& what) {
    const double bound = a_ * (1 + kappa);
    max_err_ = std::max(max_err_, err);
    max_ratio_ = std::max(max_ratio_, err / (1 + kappa));
    if (kappa <= 1) max_err_well_ = std::max(max_err_well_, err);
    ++count_;
    EXPECT_LE(err, bound) << name_ << " at " << what << " (kappa " << kappa << ")";
  }
  ~ErrorStats() {
    std::printf("[ accuracy ] %-28s %4d cases: max %.3g ulps, max at kappa<=1 %.3g ulps, "
                "max err/(1+kappa) %.3g (bound %g)\n",
                name_.c_str(), count_, max_err_, max_err_well_, max_ratio_, a_);
  }
  ErrorStats(const ErrorStats&) = delete;
  ErrorStats& operator=(const ErrorStats&) = delete;

 private:
  std::string name_;
  double a_;
  double max_err_ = 0, max_err_well_ = 0, max_ratio_ = 0;
  int count_ = 0;
};

/// A parameter pair as the library takes it: the smaller one exact, the other 1 - it in T.
template <class T>
struct ParamPair {
  T m, m1;
};

/// Fixed-seed inputs in T; random doubles get random bits below double precision in wider T.
template <class T>
class CaseGen {
 public:
  explicit CaseGen(unsigned seed) : rng_(seed) {}

  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }

  T widen(double d) {
    const T x(d);
    return x + x * T(uniform(-1, 1)) * T(0x1p-54);
  }

  ParamPair<T> from_m(const T& m) { return {m, T(1 - m)}; }
  ParamPair<T> from_m1(const T& m1) { return {T(1 - m1), m1}; }

  /// m near 0 (m = 0 included), in the middle, and near 1 through m1 = 1e-6, 1e-12, 1e-15, 2^-60.
  std::vector<ParamPair<T>> parameters() {
    std::vector<ParamPair<T>> out;
    out.push_back(from_m(T(0)));
    out.push_back(from_m(T(0x1p-40)));
    out.push_back(from_m(widen(1e-8)));
    out.push_back(from_m(widen(log_uniform(1e-6, 1e-2))));
    for (int i = 0; i < 4; ++i) {
      const double m = uniform(0.05, 0.95);
      out.push_back(m < 0.5 ? from_m(widen(m)) : from_m1(widen(1 - m)));
    }
    for (double m1 : {1e-6, 1e-12, 1e-15}) out.push_back(from_m1(widen(m1)));
    out.push_back(from_m1(T(0x1p-60)));
    out.push_back(from_m1(widen(log_uniform(1e-15, 1e-3))));
    return out;
  }

  /// Amplitudes: |phi| <= pi/2 (near +-pi/2 too), near j pi + pi/2, and uniform in +-50 pi.
  std::vector<T> amplitudes() {
    const T pi = ScalarTraits<T>::pi();
    std::vector<T> out;
    out.push_back(widen(uniform(-1.5707, 1.5707)));
    out.push_back(widen(uniform(0.1, 1)));
    out.push_back(pi / 2 - widen(log_uniform(1e-12, 1e-2)));
    out.push_back(-(pi / 2 - widen(log_uniform(1e-12, 1e-2))));
    const double j = std::round(uniform(-20, 20));
    out.push_back(T(j) * pi + pi / 2 - widen(log_uniform(1e-8, 1e-2)));
    out.push_back(widen(uniform(-3 * 3.14159, 3 * 3.14159)));
    out.push_back(widen(uniform(-50 * 3.14159, 50 * 3.14159)));
    out.push_back(widen(uniform(-50 * 3.14159, 50 * 3.14159)));
    return out;
  }

  /// n in (-1e6, 1): large negative, |n| < 1, and 1 - 10^-(1..15).
  T characteristic(int kind) {
    switch (kind % 3) {
      case 0: return -widen(log_uniform(1, 1e6));
      case 1: return widen(uniform(-1, 1));
      default: return 1 - widen(std::pow(10.0, -uniform(1, 15)));
    }
  }

  /// Jacobi arguments at quarter period K: |u| <= K, |u| <= 4K, |u| <= 1000K, near K.
  std::vector<T> arguments(double K) {
    std::vector<T> out;
    out.push_back(widen(uniform(-1, 1) * K));
    out.push_back(widen(uniform(0.9, 1.0) * K));
    out.push_back(widen(uniform(-4, 4) * K));
    out.push_back(widen(uniform(-4, 4) * K));
    out.push_back(widen(uniform(-1000, 1000) * K));
    out.push_back(widen(uniform(-1000, 1000) * K));
    return out;
  }

 private:
  std::mt19937_64 rng_;
};

template <class T>
std::string describe(const ParamPair<T>& p, const T& x) {
  return "m = " + to_decimal(exact_mpfr(p.m), 20) + ", m1 = " + to_decimal(exact_mpfr(p.m1), 20) +
         ", x = " + to_decimal(exact_mpfr(x), 20);
}

/// RF, RD, RJ at arguments spread over 1e-10..1e10, one of x, y, z zero in a third of the cases.
template <class T>
void check_carlson(double a, int count, unsigned seed) {
  CaseGen<T> gen(seed);
  const int bits = oracle_bits<T>();
  ErrorStats rf("RF", a), rd("RD", a), rj("RJ", a);
  for (int i = 0; i < count; ++i) {
    const T x = (i % 3 == 0) ? T(0) : gen.widen(gen.log_uniform(1e-10, 1e10));
    const T y = gen.widen(gen.log_uniform(1e-10, 1e10));
    const T z = gen.widen(gen.log_uniform(1e-10, 1e10));
    const T p = gen.widen(gen.log_uniform(1e-10, 1e10));
    const Mpfr X = exact_mpfr(x), Y = exact_mpfr(y), Z = exact_mpfr(z), P = exact_mpfr(p);
    const std::string what = to_decimal(X, 17) + ", " + to_decimal(Y, 17) + ", " + to_decimal(Z, 17) +
                             ", " + to_decimal(P, 17);
    rf.add(ulps(detail::carlson_rf<T>(x, y, z), arb_rf(X, Y, Z, bits)), 0, what);
    rd.add(ulps(detail::carlson_rd<T>(x, y, z), arb_rd(X, Y, Z, bits)), 0, what);
    rj.add(ulps(detail::carlson_rj<T>(x, y, z, p), arb_rj(X, Y, Z, P, bits)), 0, what);
  }
}

/// |1 - m sin^2 phi|^(1/2) in double, from m1 + m cos^2 (no cancellation).
inline double delta(double phi, double m, double m1) {
  const double c = std::cos(phi);
  return std::sqrt(m1 + m * c * c);
}

/// F, E, D, Pi over parameters() x amplitudes(); kappa = |phi f'(phi) / f| when |phi| > pi/2.
template <class T>
void check_integrals(double a, unsigned seed) {
  CaseGen<T> gen(seed);
  const int bits = oracle_bits<T>();
  ErrorStats sf("F", a), se("E", a), sd("D", a), spi("Pi", a), sk("K", a), skd("complete D", a);
  int kind = 0;
  for (const ParamPair<T>& p : gen.parameters()) {
    const Mpfr M = exact_mpfr(p.m), M1 = exact_mpfr(p.m1);
    const double md = to_double(p.m), m1d = to_double(p.m1);
    if (p.m1 != 0) {
      const EllipticModulus<T> mod(p.m, p.m1);
      sk.add(ulps(mod.K(), arb_K(M, M1, bits)), 0, describe(p, T(0)));
      skd.add(ulps(mod.D(), arb_complete_D(M, M1, bits)), 0, describe(p, T(0)));
    }
    for (const T& phi : gen.amplitudes()) {
      const Mpfr PHI = exact_mpfr(phi);
      const double phid = to_double(phi);
      const bool reduced = std::abs(phid) > 1.5707963267948966;
      const double dl = delta(phid, md, m1d), s2 = std::pow(std::sin(phid), 2);
      const auto kappa = [&](double deriv, const Mpfr& ref) {
        return reduced ? std::abs(phid * deriv / ref.template convert_to<double>()) : 0.0;
      };
      const std::string what = describe(p, phi);
      const Mpfr F = arb_ellint_F(PHI, M, M1, bits);
      sf.add(ulps(ellint_F<T>(phi, p.m, p.m1), F), kappa(1 / dl, F), what);
      const Mpfr E = arb_ellint_E(PHI, M, M1, bits);
      se.add(ulps(ellint_E<T>(phi, p.m, p.m1), E), kappa(dl, E), what);
      const Mpfr D = arb_ellint_D(PHI, M, M1, bits);
      sd.add(ulps(ellint_D<T>(phi, p.m, p.m1), D), kappa(s2 / dl, D), what);
      const T n = gen.characteristic(kind++);
      const Mpfr PI = arb_ellint_Pi(exact_mpfr(n), PHI, M, M1, bits);
      const double nd = to_double(n);
      spi.add(ulps(ellint_Pi<T>(n, phi, p.m, p.m1), PI), kappa(1 / ((1 - nd * s2) * dl), PI),
              what + ", n = " + to_decimal(exact_mpfr(n), 20));
    }
  }
}

/// sn, cn, dn, am over parameters() (and the separatrix m1 = 0) x arguments();
/// kappa = |u f'(u) / f| with sn' = cn dn, cn' = -sn dn, dn' = -m sn cn, am' = dn.
template <class T>
void check_jacobi(double a, unsigned seed) {
  CaseGen<T> gen(seed);
  const int bits = oracle_bits<T>();
  ErrorStats ssn("sn", a), scn("cn", a), sdn("dn", a), sam("am", a);
  std::vector<ParamPair<T>> params = gen.parameters();
  params.push_back({T(1), T(0)});
  for (const ParamPair<T>& p : params) {
    const EllipticModulus<T> mod(p.m, p.m1);
    const Mpfr M = exact_mpfr(p.m), M1 = exact_mpfr(p.m1);
    const double K = mod.periodic() ? to_double(mod.K()) : 40.0 / 1000;
    for (const T& u : gen.arguments(K)) {
      const ArbJacobi ref = arb_jacobi(exact_mpfr(u), M, M1, bits);
      const JacobiValues<T> v = mod.sncndn(u);
      const double ud = to_double(u), md = to_double(p.m);
      const double sn = ref.sn.template convert_to<double>(), cn = ref.cn.template convert_to<double>(),
                   dn = ref.dn.template convert_to<double>(), am = ref.am.template convert_to<double>();
      const std::string what = describe(p, u);
      ssn.add(ulps(v.sn, ref.sn), std::abs(ud * cn * dn / sn), what);
      scn.add(ulps(v.cn, ref.cn), std::abs(ud * sn * dn / cn), what);
      sdn.add(ulps(v.dn, ref.dn), std::abs(ud * md * sn * cn / dn), what);
      sam.add(ulps(mod.am(u), ref.am), std::abs(ud * dn / am), what);
    }
  }
}

}  // namespace kirchhoff::test

namespace kirchhoff::test {

/// ThetaIntegrals (the fast MPFR engine) against Arb: D(am r), (Pi(n; am r) - r)/n for circular
/// n in (m, 1) (1 - n down to 1.5 2^-10, n - m down to 1e-6 m1) and Pi(-nu; am r) for nu in
/// [1e-6, 1e3], at r in [-K, K] (near 0 and +-K too). Inputs exact for the oracle: n = m + (n - m)
/// at the oracle's precision, 1 - n and n the roundings of that. The bound is A (1 + kappa) ulps
/// with kappa = |r f'(r)/f| (r enters through v = r agm) + |r complete/K| / |f| (the engine's
/// linear and periodic parts cancel by that factor, ThetaIntegrals' error statement); the
/// complete integrals are the oracle's. Where the engine is not used (q > 1/2: m1 <~ 1e-5) it
/// must say so (active() false). Returns the number of active moduli.
inline int check_theta(double a, unsigned seed, int parameter_limit = 1000) {
  using T = Mpfr;
  CaseGen<T> gen(seed);
  const int bits = oracle_bits<T>();
  ErrorStats sd("theta D", a), sp("theta (Pi(n) - r)/n", a), sn("theta Pi(-nu)", a);
  int active = 0, count = 0;
  for (const ParamPair<T>& p : gen.parameters()) {
    if (count++ >= parameter_limit) break;
    if (p.m1 == 0 || p.m == 0) continue;
    const EllipticModulus<T> mod(p.m, p.m1);
    const Mpfr M = exact_mpfr(p.m), M1 = exact_mpfr(p.m1);
    const double K = to_double(mod.K());
    for (int c = 0; c < 4; ++c) {
      // n - m = m1 t; nu log-uniform in [1e-6, 1e3].
      // c = 1: 1 - n = 1.5 2^-10, next to the engine's limit 2^-10.
      const double m1d = to_double(p.m1);
      const double t = (c == 0) ? 1e-6 : (c == 1 && m1d > 0x1p-8) ? 1 - 0x1.8p-10 / m1d : gen.uniform(0.01, 0.99);
      const T n_minus_m = p.m1 * T(t);
      // The oracle's m is m when m <= 1/2 and 1 - m1 otherwise; n and 1 - n from that, exactly.
      Mpfr n_exact, one_minus_n_exact;
      {
        MpfrPrecisionGuard g(bits + 64);
        const Mpfr m_oracle = (M <= Mpfr(0.5)) ? M : Mpfr(1 - M1);
        n_exact = m_oracle + exact_mpfr(n_minus_m);
        one_minus_n_exact = 1 - n_exact;
      }
      const T n = at_working_precision(n_exact), one_minus_n = at_working_precision(one_minus_n_exact);
      const T nu = T(gen.log_uniform(1e-6, 1e3));
      const Mpfr half_pi = [&] {
        MpfrPrecisionGuard g(bits + 64);
        return Mpfr(ScalarTraits<Mpfr>::pi() / 2);
      }();
      const Mpfr pi_n = arb_ellint_Pi(n_exact, half_pi, M, M1, bits), pi_nu = arb_ellint_Pi(-nu, half_pi, M, M1, bits);
      Mpfr complete_pix_exact;
      {
        MpfrPrecisionGuard g(bits);
        complete_pix_exact = (pi_n - arb_K(M, M1, bits)) / n_exact;
      }
      const typename ThetaIntegrals<T>::Circular circular{n, one_minus_n, n_minus_m, T(complete_pix_exact)};
      const typename ThetaIntegrals<T>::Negative negative{nu, T(pi_nu)};
      const ThetaIntegrals<T> theta(mod, &circular, &negative);
      // q <= 1/2 exactly where K'/K >= ln 2 / pi; m1 >= 1e-4 is well inside, 1e-6 well outside.
      if (to_double(p.m1) >= 1e-4) {
        EXPECT_TRUE(theta.active()) << describe(p, n);
      }
      if (to_double(p.m1) <= 1e-6) {
        EXPECT_FALSE(theta.active()) << describe(p, n);
      }
      if (!theta.active()) continue;
      if (c == 0) ++active;
      const double lin_d = to_double(mod.D()) / K, lin_1 = to_double(complete_pix_exact) / K,
                   lin_2 = pi_nu.convert_to<double>() / K;
      std::vector<T> rs{gen.widen(gen.uniform(-1, 1) * K), gen.widen(gen.uniform(0.999, 1) * K),
                        -gen.widen(gen.uniform(0.999, 1) * K), gen.widen(gen.log_uniform(1e-12, 1e-3)),
                        mod.K(), T(-mod.K())};
      for (const T& r : rs) {
        const ReducedJacobi<T> j = mod.reduce(r);
        if (j.period != 0) continue;  // r = +-K may round to the next period
        const typename ThetaIntegrals<T>::Values v = theta.at(j);
        const ArbJacobi ref = arb_jacobi(exact_mpfr(r), M, M1, bits);
        const double rd = to_double(r), sn2 = std::pow(ref.sn.convert_to<double>(), 2);
        const std::string what = describe(p, r) + ", n = " + to_decimal(n_exact, 20) + ", nu = " + to_decimal(nu, 20);
        const auto check = [&](ErrorStats& stats, const T& x, const Mpfr& f, double rate, double lin) {
          const double fd = std::abs(f.convert_to<double>());
          stats.add(ulps(x, f), (std::abs(rd * rate) + std::abs(rd * lin)) / fd, what);
        };
        const Mpfr D = arb_ellint_D(ref.am, M, M1, bits);
        check(sd, v.D, D, sn2, lin_d);
        Mpfr pix;
        {
          MpfrPrecisionGuard g(bits);
          pix = (arb_ellint_Pi(n_exact, ref.am, M, M1, bits) - exact_mpfr(r)) / n_exact;
        }
        check(sp, v.pix, pix, sn2 / (1 - n_exact.convert_to<double>() * sn2), lin_1);
        check(sn, v.pi, arb_ellint_Pi(-nu, ref.am, M, M1, bits), 1 / (1 + to_double(nu) * sn2), lin_2);
      }
    }
  }
  return active;
}

}  // namespace kirchhoff::test
