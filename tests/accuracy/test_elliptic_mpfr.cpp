/// Accuracy of carlson.hpp and elliptic.hpp in Mpfr at 128, 256 and 1024 bits against the Arb
/// oracle at 2p + 32 bits (support/elliptic_accuracy.hpp). The bound A = 8 ulps (times 1 + kappa)
/// is stricter than the requirement of p - 10 bits (1024 ulps), which is asserted as well.

#include <gtest/gtest.h>

#include "support/elliptic_accuracy.hpp"

namespace kirchhoff {
namespace {

constexpr double kUlps = 8;

class EllipticMpfr : public ::testing::TestWithParam<int> {
 protected:
  EllipticMpfr() : guard_(GetParam()) {}
  MpfrPrecisionGuard guard_;
};

/// On the fast engine from kArbCarlsonBits (512) on these are Arb's own RF, RD, RJ: the
/// duplication loop is checked on the Carlson engine as well, at every precision.
TEST_P(EllipticMpfr, Carlson) { test::check_carlson<Mpfr>(kUlps, 30, 51); }
TEST_P(EllipticMpfr, CarlsonLoop) {
  const MpfrEngineGuard engine(MpfrEngine::carlson);
  test::check_carlson<Mpfr>(kUlps, 30, 51);
}

/// EllipticModulus::complete_rj: the AGM of Pi on the fast engine (2^-10 <= p <= 1; the Carlson
/// loop below, at p = 2^-11 and 1e-6) against Arb, from m1 near 0 to m1 near 1 and p near m1.
TEST_P(EllipticMpfr, CompleteRj) {
  const int bits = 2 * ScalarTraits<Mpfr>::bits() + 32;
  test::ErrorStats stats("complete RJ(0, m1, 1, p)", kUlps);
  for (const char* m1_text : {"1e-18", "1e-9", "0.01", "0.3", "0.7", "0.99", "0.999999999"}) {
    const Mpfr m1(m1_text), m = 1 - m1;
    const EllipticModulus<Mpfr> mod(m, m1);
    for (const Mpfr& p : {ldexp(Mpfr(1), -11), ldexp(Mpfr(1), -10), Mpfr("1e-6"), Mpfr("0.01"), Mpfr("0.3"), m1,
                          Mpfr(m1 * Mpfr("1.0000001")), Mpfr("0.999"), Mpfr(1)}) {
      if (!(p > 0) || p > 1) continue;
      const Mpfr reference = test::arb_rj(Mpfr(0), m1, Mpfr(1), p, bits);
      stats.add(test::ulps(mod.complete_rj(std::array<Mpfr, 1>{p})[0], reference), 0,
                std::string("m1 ") + m1_text + ", p " + test::to_decimal(p, 17));
    }
  }
}
TEST_P(EllipticMpfr, Integrals) { test::check_integrals<Mpfr>(kUlps, 52); }
TEST_P(EllipticMpfr, Jacobi) { test::check_jacobi<Mpfr>(kUlps, 53); }
/// The fast engine's theta series (ThetaIntegrals) against Arb, m near 0 and 1, n near m and 1.
TEST_P(EllipticMpfr, ThetaIntegrals) { EXPECT_GE(test::check_theta(kUlps, 54), 6); }

/// p - 10 bits at conditioning 1: F and sn at m1 = 2^-60, near the quarter period.
TEST_P(EllipticMpfr, AgreesToPMinus10Bits) {
  const int p = ScalarTraits<Mpfr>::bits();
  const Mpfr m1 = ldexp(Mpfr(1), -60), m = 1 - m1;
  const Mpfr phi = ScalarTraits<Mpfr>::pi() / 2 - Mpfr("1e-9");
  const Mpfr F = test::arb_ellint_F(phi, m, m1, 2 * p + 32);
  const Mpfr err_f = abs(Mpfr((ellint_F<Mpfr>(phi, m, m1) - F) / F));
  EXPECT_LE(err_f, ldexp(Mpfr(1), 10 - p));
  const EllipticModulus<Mpfr> mod(m, m1);
  const Mpfr u = mod.K() * Mpfr("0.75");
  const test::ArbJacobi J = test::arb_jacobi(u, m, m1, 2 * p + 32);
  EXPECT_LE(abs(Mpfr((mod.sncndn(u).sn - J.sn) / J.sn)), ldexp(Mpfr(1), 10 - p));
  EXPECT_LE(abs(Mpfr((mod.sncndn(u).dn - J.dn) / J.dn)), ldexp(Mpfr(1), 10 - p) * (1 + u));
}

INSTANTIATE_TEST_SUITE_P(Bits, EllipticMpfr, ::testing::Values(128, 256, 1024));

/// The theta engine at 3000 bits (series of ~40 terms), on the first moduli of the generator.
TEST(EllipticMpfr3000, ThetaIntegrals) {
  const MpfrPrecisionGuard guard(3000);
  EXPECT_GE(test::check_theta(kUlps, 55, 8), 4);
}

}  // namespace
}  // namespace kirchhoff
