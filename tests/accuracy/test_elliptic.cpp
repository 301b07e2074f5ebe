/// Accuracy of carlson.hpp and elliptic.hpp in double, long double, binary128 and ceres::Jet
/// against the Arb oracle; comparisons with Boost.Math and GSL; identities.
/// Errors in ulps of the type tested (see support/elliptic_accuracy.hpp for the bounds).

#include <gsl/gsl_errno.h>
#include <gsl/gsl_mode.h>
#include <gsl/gsl_sf_elljac.h>
#include <gsl/gsl_sf_ellint.h>
#include <gtest/gtest.h>

#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/ellint_2.hpp>
#include <boost/math/special_functions/ellint_3.hpp>
#include <boost/math/special_functions/jacobi_elliptic.hpp>

#include <cmath>
#include <array>
#include <cstdio>
#include <limits>
#include <string>

#include <ceres/jet.h>

#include "support/elliptic_accuracy.hpp"

namespace kirchhoff {
namespace {

using test::arb_ellint_E;
using test::arb_ellint_F;
using test::arb_ellint_Pi;
using test::arb_jacobi;
using test::arb_K;
using test::ArbJacobi;
using test::CaseGen;
using test::ErrorStats;
using test::exact_mpfr;
using test::ulps;

// Bound A of err <= A (1 + kappa), in ulps; measured maxima are printed by each test.
constexpr double kIntegralUlps = 8;
constexpr double kJacobiUlps = 8;

// ---------------------------------------------------------------- the oracle itself

TEST(ArbOracle, ClosedForms) {
  MpfrPrecisionGuard guard(256);
  const int bits = 300;
  const Mpfr phi("0.7"), zero(0), one(1);
  // m = 0: F = E = phi; Pi(n; phi|0) = atan(sqrt(1 - n) tan phi) / sqrt(1 - n) (Boost's sign).
  EXPECT_LT(ulps(phi, arb_ellint_F(phi, zero, one, bits)), 1);
  EXPECT_LT(ulps(phi, arb_ellint_E(phi, zero, one, bits)), 1);
  const Mpfr n("0.36"), r = sqrt(Mpfr(1 - n));
  EXPECT_LT(ulps(Mpfr(atan(r * tan(phi)) / r), arb_ellint_Pi(n, phi, zero, one, bits)), 4);
  // m = 1, |phi| < pi/2: F = atanh(sin phi).
  EXPECT_LT(ulps(Mpfr(atanh(sin(phi))), arb_ellint_F(phi, one, zero, bits)), 4);
  // sn(K/2 | m) = 1 / sqrt(1 + k') (DLMF 22.5.2), from the theta route; am(K) = pi/2.
  const Mpfr m("0.3"), m1("0.7");
  const Mpfr K = arb_K(m, m1, bits);
  const ArbJacobi half = arb_jacobi(Mpfr(K / 2), m, m1, bits);
  EXPECT_LT(ulps(Mpfr(1 / sqrt(1 + sqrt(m1))), half.sn), 4);
  EXPECT_LT(ulps(boost::math::constants::pi<Mpfr>() / 2, arb_jacobi(K, m, m1, bits).am), 4);
  // am(u + 20K) = am(u) + 10 pi.
  const ArbJacobi far = arb_jacobi(Mpfr(K / 2 + 20 * K), m, m1, bits);
  EXPECT_LT(ulps(Mpfr(half.am + 10 * boost::math::constants::pi<Mpfr>()), far.am), 4);
}

// ---------------------------------------------------------------- accuracy in each type

template <class T>
class EllipticAccuracy : public ::testing::Test {};
using NativeTypes = ::testing::Types<double, long double, Binary128>;
TYPED_TEST_SUITE(EllipticAccuracy, NativeTypes);

TYPED_TEST(EllipticAccuracy, Carlson) { test::check_carlson<TypeParam>(kIntegralUlps, 200, 11); }
TYPED_TEST(EllipticAccuracy, Integrals) { test::check_integrals<TypeParam>(kIntegralUlps, 12); }
TYPED_TEST(EllipticAccuracy, Jacobi) { test::check_jacobi<TypeParam>(kJacobiUlps, 13); }

// The default modulus (what a ClosedFormRod holds before its own) is m = 0: the same K, AGM and
// Jacobi functions as EllipticModulus(0, 1) to the bit, D = pi/4 within an ulp of the Carlson value;
// a modulus built without D has D() = 0 and the same K and Jacobi functions.
TEST(EllipticModulus, DefaultIsParameterZeroAndDIsOptional) {
  const EllipticModulus<double> by_default, zero(0.0, 1.0), no_D(0.3, 0.7, false), with_D(0.3, 0.7);
  EXPECT_EQ(by_default.m(), 0.0);
  EXPECT_EQ(by_default.m1(), 1.0);
  EXPECT_EQ(by_default.K(), zero.K());
  EXPECT_EQ(by_default.agm(), zero.agm());
  EXPECT_EQ(by_default.kprime(), zero.kprime());
  EXPECT_LE(ulps(by_default.D(), exact_mpfr(zero.D())), 1.0);
  EXPECT_EQ(no_D.D(), 0.0);
  EXPECT_GT(with_D.D(), 0.0);
  EXPECT_EQ(no_D.K(), with_D.K());
  for (double u : {-7.5, -1.0, 0.0, 0.3, 2.0, 11.0}) {
    const JacobiValues<double> a = by_default.sncndn(u), b = zero.sncndn(u), c = no_D.sncndn(u), d = with_D.sncndn(u);
    EXPECT_TRUE(a.sn == b.sn && a.cn == b.cn && a.dn == b.dn) << "u = " << u;
    EXPECT_TRUE(c.sn == d.sn && c.cn == d.cn && c.dn == d.dn) << "u = " << u;
  }
}

// ---------------------------------------------------------------- ceres::Jet derivatives

using Jet2 = ceres::Jet<double, 2>;

/// Derivative of f in x and in m (m1 moving as -m) by central differences of the oracle at
/// 320 bits, step 2^-64 relative: truncation ~2^-128, cancellation ~2^-256.
template <class F>
std::array<double, 2> oracle_gradient(F f, double x, double m, double m1) {
  MpfrPrecisionGuard guard(320);
  const Mpfr X(x), M(m), M1(m1);
  const Mpfr hx = ldexp(Mpfr(std::max(1.0, std::abs(x))), -64);
  const Mpfr hm = ldexp(Mpfr(std::min(m, m1)), -64);
  const Mpfr dx = (f(Mpfr(X + hx), M, M1) - f(Mpfr(X - hx), M, M1)) / (2 * hx);
  const Mpfr dm = (f(X, Mpfr(M + hm), Mpfr(M1 - hm)) - f(X, Mpfr(M - hm), Mpfr(M1 + hm))) / (2 * hm);
  return {dx.convert_to<double>(), dm.convert_to<double>()};
}

/// Error of a derivative in ulps of max(|ref|, 1) (derivatives pass through zero).
double derivative_ulps(double d, double ref) {
  return std::abs(d - ref) / std::max(std::abs(ref), 1.0) / std::numeric_limits<double>::epsilon();
}

// sn, cn, dn at and near u = 0 (a rod starting at a turning point has u0 = 0 or |u0| tiny): the
// values sn = u, cn = dn = 1 to rounding, and the Jet derivatives sn' = cn dn = 1, cn' = -sn dn,
// dn' = -m sn cn. They were agm instead of 1 at u = 0 (Bulirsch's recursion returned
// sin(agm u)), and NaN below |u| ~ 1e-154 (its cot overflowed).
TEST(EllipticJet, AtAndNearZero) {
  for (double m : {0.0, 0.3, 0.9, 1 - 1e-12}) {
    const EllipticModulus<Jet2> mod(Jet2(m), Jet2(1 - m));
    for (double u : {0.0, 1e-300, -1e-200, 1e-160, 1e-100, 1e-9, -1e-8}) {
      const JacobiValues<Jet2> j = mod.sncndn(Jet2(u, 0));
      EXPECT_EQ(j.sn.a, u) << "m = " << m << ", u = " << u;
      EXPECT_NEAR(j.cn.a, 1.0, 1e-16) << "m = " << m << ", u = " << u;
      EXPECT_NEAR(j.dn.a, 1.0, 1e-16) << "m = " << m << ", u = " << u;
      EXPECT_NEAR(j.sn.v[0], 1.0, 1e-15) << "m = " << m << ", u = " << u;
      EXPECT_NEAR(j.cn.v[0], -u, 1e-15 * std::abs(u)) << "m = " << m << ", u = " << u;
      EXPECT_NEAR(j.dn.v[0], -m * u, 1e-15 * std::abs(u)) << "m = " << m << ", u = " << u;
    }
  }
  // Just above the switch u^2 = eps the recursion and the series agree to rounding.
  const EllipticModulus<double> mod(0.5, 0.5);
  for (double u : {1.4e-8, 1.5e-8, 1.6e-8}) {
    EXPECT_NEAR(mod.sncndn(u).sn, u - 1.5 * u * u * u / 6, 1e-16 * u) << u;
    EXPECT_NEAR(mod.sncndn(u).cn, 1 - u * u / 2, 2.3e-16) << u;
  }
}

TEST(EllipticJet, DerivativesMatchOracle) {
  CaseGen<double> gen(21);
  // Bound in ulps of max(|f'|, 1) times (1 + |x|): the derivative part inherits the same
  // reduction error as the value, scaled by the argument.
  const double a = 64;
  ErrorStats sn_u("Jet dsn/du", a), sn_m_mid("Jet dsn/dm", a), f_phi("Jet dF/dphi", a),
      f_m("Jet dF/dm", a), e_phi("Jet dE/dphi", a), e_m_mid("Jet dE/dm", a), pi_phi("Jet dPi/dphi", a),
      pi_m("Jet dPi/dm", a);
  const int bits = 320;
  // Near m = 1 the m-derivatives of K and of the complete parts are ~1/m1 and cancel to O(1):
  // there the error grows like 1/m1 (measured, printed; asserted only as a relative 1e-6).
  ErrorStats near_m("Jet d/dm, m1 in 1e-9..1e-4 (rel. err 1e-6 = 4.5e9 ulps)", 4.5e9);
  for (int i = 0; i < 40; ++i) {
    const bool near_one = i % 4 == 0;
    const double m1 = near_one ? gen.log_uniform(1e-9, 1e-4) : gen.uniform(0.02, 0.98);
    ErrorStats& sn_m = near_one ? near_m : sn_m_mid;
    ErrorStats& e_m = near_one ? near_m : e_m_mid;
    const double m = 1 - m1;  // exact for m1 >= 1/2, else m1 rounds the pair (both sides see it)
    const double u = gen.uniform(-20, 20), phi = gen.uniform(-10, 10), n = gen.uniform(-5, 0.9);
    Jet2 jm(m, 1), jm1(m1);
    jm1.v[1] = -1;
    const std::string what = "m1 = " + std::to_string(m1) + ", u = " + std::to_string(u) +
                             ", phi = " + std::to_string(phi) + ", n = " + std::to_string(n);
    const EllipticModulus<Jet2> mod(jm, jm1);
    const Jet2 sn = mod.sncndn(Jet2(u, 0)).sn;
    const auto gsn = oracle_gradient(
        [&](const Mpfr& x, const Mpfr& mm, const Mpfr& mm1) { return test::arb_jacobi(x, mm, mm1, bits).sn; },
        u, m, m1);
    sn_u.add(derivative_ulps(sn.v[0], gsn[0]), std::abs(u), what);
    sn_m.add(derivative_ulps(sn.v[1], gsn[1]), std::abs(u), what);
    const Jet2 jphi(phi, 0);
    const Jet2 F = ellint_F<Jet2>(jphi, jm, jm1);
    const auto gf = oracle_gradient(
        [&](const Mpfr& x, const Mpfr& mm, const Mpfr& mm1) { return arb_ellint_F(x, mm, mm1, bits); }, phi, m, m1);
    f_phi.add(derivative_ulps(F.v[0], gf[0]), std::abs(phi), what);
    f_m.add(derivative_ulps(F.v[1], gf[1]), std::abs(phi), what);
    const Jet2 E = ellint_E<Jet2>(jphi, jm, jm1);
    const auto ge = oracle_gradient(
        [&](const Mpfr& x, const Mpfr& mm, const Mpfr& mm1) { return arb_ellint_E(x, mm, mm1, bits); }, phi, m, m1);
    e_phi.add(derivative_ulps(E.v[0], ge[0]), std::abs(phi), what);
    e_m.add(derivative_ulps(E.v[1], ge[1]), std::abs(phi), what);
    const Jet2 P = ellint_Pi<Jet2>(Jet2(n), jphi, jm, jm1);
    const Mpfr N(n);
    const auto gp = oracle_gradient(
        [&](const Mpfr& x, const Mpfr& mm, const Mpfr& mm1) { return arb_ellint_Pi(N, x, mm, mm1, bits); }, phi, m,
        m1);
    pi_phi.add(derivative_ulps(P.v[0], gp[0]), std::abs(phi), what);
    pi_m.add(derivative_ulps(P.v[1], gp[1]), std::abs(phi), what);
  }
}

/// Complete integrals have RF(0, m1, 1): sqrt(0) of a Jet must not turn 0 * inf into NaN.
TEST(EllipticJet, CompleteIntegralsHaveFiniteDerivatives) {
  Jet2 m(0.5, 1), m1(0.5);
  m1.v[1] = -1;
  const EllipticModulus<Jet2> mod(m, m1);
  EXPECT_TRUE(std::isfinite(mod.D().v[1]));
  const Jet2 F = ellint_F<Jet2>(Jet2(4.0, 0), m, m1);
  EXPECT_TRUE(std::isfinite(F.v[0]) && std::isfinite(F.v[1]));
}

// ---------------------------------------------------------------- Boost.Math and GSL

/// m = k^2 with k on a 2^-26 grid: k, m and 1 - m are exact doubles, so Boost (modulus k),
/// GSL (k, or m for elljac) and ours (m, m1) get the same mathematical parameter.
TEST(EllipticReference, BoostAndGslAgreeInTheirGoodRange) {
  CaseGen<double> gen(31);
  const int bits = 140;
  ErrorStats ours_f("ours F", kIntegralUlps), boost_f("Boost ellint_1", 16), gsl_f("GSL ellint_F", 16);
  ErrorStats ours_e("ours E", kIntegralUlps), boost_e("Boost ellint_2", 16), gsl_e("GSL ellint_E", 16);
  ErrorStats ours_p("ours Pi", kIntegralUlps), boost_p("Boost ellint_3", 16), gsl_p("GSL ellint_P", 16);
  ErrorStats ours_sn("ours sn", kJacobiUlps), boost_sn("Boost jacobi sn", 16), gsl_sn("GSL elljac sn", 16);
  ErrorStats ours_dn("ours dn", kJacobiUlps), boost_dn("Boost jacobi dn", 16), gsl_dn("GSL elljac dn", 16);
  for (int i = 0; i < 60; ++i) {
    const double k = std::ldexp(std::round(gen.uniform(0, 0.95) * 0x1p26), -26);
    const double m = k * k, m1 = 1 - m;
    const double phi = gen.uniform(-1.5, 1.5), n = gen.uniform(-2, 0.9), u = gen.uniform(0.05, 3);
    const Mpfr M(m), M1(m1), PHI(phi), N(n), U(u);
    const std::string what = "k = " + std::to_string(k) + ", phi = " + std::to_string(phi) +
                             ", n = " + std::to_string(n) + ", u = " + std::to_string(u);
    const Mpfr F = arb_ellint_F(PHI, M, M1, bits), E = arb_ellint_E(PHI, M, M1, bits),
               P = arb_ellint_Pi(N, PHI, M, M1, bits);
    ours_f.add(ulps(ellint_F(phi, m, m1), F), 0, what);
    boost_f.add(ulps(boost::math::ellint_1(k, phi), F), 0, what);
    gsl_f.add(ulps(gsl_sf_ellint_F(phi, k, GSL_PREC_DOUBLE), F), 0, what);
    ours_e.add(ulps(ellint_E(phi, m, m1), E), 0, what);
    boost_e.add(ulps(boost::math::ellint_2(k, phi), E), 0, what);
    gsl_e.add(ulps(gsl_sf_ellint_E(phi, k, GSL_PREC_DOUBLE), E), 0, what);
    ours_p.add(ulps(ellint_Pi(n, phi, m, m1), P), 0, what);
    boost_p.add(ulps(boost::math::ellint_3(k, n, phi), P), 0, what);
    gsl_p.add(ulps(gsl_sf_ellint_P(phi, k, -n, GSL_PREC_DOUBLE), P), 0, what);  // GSL: 1 + n sin^2
    const ArbJacobi J = arb_jacobi(U, M, M1, bits);
    const JacobiValues<double> ours = EllipticModulus<double>(m, m1).sncndn(u);
    const double sn = J.sn.convert_to<double>(), cn = J.cn.convert_to<double>(), dn = J.dn.convert_to<double>();
    ours_sn.add(ulps(ours.sn, J.sn), std::abs(u * cn * dn / sn), what);
    ours_dn.add(ulps(ours.dn, J.dn), std::abs(u * m * sn * cn / dn), what);
    double bcn = 0, bdn = 0;
    const double bsn = boost::math::jacobi_elliptic(k, u, &bcn, &bdn);
    boost_sn.add(ulps(bsn, J.sn), std::abs(u * cn * dn / sn), what);
    boost_dn.add(ulps(bdn, J.dn), std::abs(u * m * sn * cn / dn), what);
    gsl_sf_result gs, gc, gd;
    gsl_sf_elljac_e(u, m, &gs.val, &gc.val, &gd.val);
    gsl_sn.add(ulps(gs.val, J.sn), std::abs(u * cn * dn / sn), what);
    gsl_dn.add(ulps(gd.val, J.dn), std::abs(u * m * sn * cn / dn), what);
  }
}

/// GSL's known defects: ours is accurate where GSL is not (GSL's error printed only).
TEST(EllipticReference, AccurateWhereGslIsNot) {
  const int bits = 140;
  // gsl_sf_elljac_e at |m - 1| < 2 eps with u > K: m = 1 - 2^-53, K = 19.75; u = 30 has cn < 0.
  {
    const double m1 = 0x1p-53, m = 1 - m1, u = 30;
    const ArbJacobi J = arb_jacobi(Mpfr(u), Mpfr(m), Mpfr(m1), bits);
    const JacobiValues<double> ours = EllipticModulus<double>(m, m1).sncndn(u);
    const double sn = J.sn.convert_to<double>(), cn = J.cn.convert_to<double>(), dn = J.dn.convert_to<double>();
    EXPECT_LT(cn, 0);
    EXPECT_LE(ulps(ours.sn, J.sn), kJacobiUlps * (1 + std::abs(u * cn * dn / sn)));
    EXPECT_LE(ulps(ours.cn, J.cn), kJacobiUlps * (1 + std::abs(u * sn * dn / cn)));
    EXPECT_LE(ulps(ours.dn, J.dn), kJacobiUlps * (1 + std::abs(u * m * sn * cn / dn)));
    double gs = 0, gc = 0, gd = 0;
    gsl_sf_elljac_e(u, m, &gs, &gc, &gd);
    std::printf("[ defect   ] GSL elljac m = 1 - 2^-53, u = 30: cn %.6g (true %.6g), dn %.6g (true %.6g); "
                "ours cn %.3g ulps, dn %.3g ulps\n",
                gc, cn, gd, dn, ulps(ours.cn, J.cn), ulps(ours.dn, J.dn));
  }
  // gsl_sf_ellint_F at k = 1 - 1e-10, phi near pi/2: m = k^2 rounded, m1 = (1 - k)(1 + k) rounded;
  // the oracle takes m1 as given, and F's conditioning in m1 is 1/(2F) (small).
  {
    const double k = 1 - 1e-10, m1 = (1 - k) * (1 + k), m = 1 - m1;
    for (double phi : {1.5707963, 1.57079632679, 1.5707963267948966}) {
      const Mpfr F = arb_ellint_F(Mpfr(phi), Mpfr(m), Mpfr(m1), bits);
      const double ours = ulps(ellint_F(phi, m, m1), F);
      EXPECT_LE(ours, kIntegralUlps);
      // GSL sees k, i.e. m = k^2 exactly: compare it with its own parameter.
      const Mpfr Fk = arb_ellint_F(Mpfr(phi), Mpfr(Mpfr(k) * k), Mpfr(1 - Mpfr(k) * k), bits);
      std::printf("[ defect   ] GSL ellint_F k = 1-1e-10, phi = %.17g: GSL error %.3g ulps; ours %.3g ulps\n",
                  phi, ulps(gsl_sf_ellint_F(phi, k, GSL_PREC_DOUBLE), Fk), ours);
    }
  }
}

// ---------------------------------------------------------------- identities

TEST(EllipticIdentities, JacobiAndAmplitude) {
  CaseGen<double> gen(41);
  const double eps = std::numeric_limits<double>::epsilon();
  for (const auto& p : gen.parameters()) {
    if (p.m1 == 0) continue;
    const EllipticModulus<double> mod(p.m, p.m1);
    const double K = mod.K();
    for (double u : gen.arguments(K)) {
      const JacobiValues<double> v = mod.sncndn(u);
      EXPECT_LE(std::abs(v.sn * v.sn + v.cn * v.cn - 1), 4 * eps) << u;
      EXPECT_LE(std::abs(v.dn * v.dn + p.m * v.sn * v.sn - 1), 4 * eps) << u;
      // dn^2 = m1 + m cn^2 relative to itself (dn is tiny near odd multiples of K as m -> 1).
      const double dn2 = p.m1 + p.m * v.cn * v.cn;
      EXPECT_LE(std::abs(v.dn * v.dn - dn2), 8 * eps * dn2 * (1 + std::abs(u))) << u;
      // am(u + 2K) = am(u) + pi; u + 2K rounds by eps |u + 2K| / 2, am' = dn <= 1.
      const double u2 = u + 2 * K, du = u2 - 2 * K - u;  // the rounding, exactly
      const double shift = mod.am(u2) - mod.am(u) - M_PI;
      EXPECT_LE(std::abs(shift - du * v.dn), 8 * eps * (std::abs(u) + 2 * K + std::abs(mod.am(u)))) << u;
      // F(am(u)) = u: am has error ~ eps (|am| + |u| dn), and F' = 1/dn.
      const double am = mod.am(u);
      EXPECT_LE(std::abs(ellint_F(am, p.m, p.m1) - u), 8 * eps * (std::abs(u) + std::abs(am) / v.dn)) << u;
    }
  }
}

}  // namespace
}  // namespace kirchhoff
