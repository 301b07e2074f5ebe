#pragma once
/// Test oracle for the elliptic machinery, on Arb's rigorous ball arithmetic and independent of
/// the project's code: integrals from `acb_elliptic_*`, sn, cn, dn from theta functions.
///
/// Inputs are exact Mpfr values (any precision; converted to Arb without rounding). `bits` is the
/// accuracy asked for: the working precision is raised until the ball's relative radius is below
/// 2^-bits, and the midpoint comes back as an Mpfr of bits + 16 bits. Throws std::runtime_error
/// when that cannot be reached (e.g. a result that is exactly zero with a non-exact ball).
///
/// Parameter pair (m, m1) as in elliptic.hpp: the oracle takes m exactly when m <= 1/2 and
/// 1 - m1 exactly otherwise, i.e. the smaller of the two is the one known to full precision.
/// Pi uses Boost's sign of n (integrand 1/((1 - n sin^2 t) sqrt(1 - m sin^2 t))), as Arb does.

#include <string>

#include "kirchhoff/scalar.hpp"

namespace kirchhoff::test {

/// Carlson's symmetric integrals (DLMF 19.16.1, 19.16.2, 19.16.5).
Mpfr arb_rf(const Mpfr& x, const Mpfr& y, const Mpfr& z, int bits);
Mpfr arb_rd(const Mpfr& x, const Mpfr& y, const Mpfr& z, int bits);
Mpfr arb_rj(const Mpfr& x, const Mpfr& y, const Mpfr& z, const Mpfr& p, int bits);

/// Incomplete integrals of any real amplitude phi (radians).
Mpfr arb_ellint_F(const Mpfr& phi, const Mpfr& m, const Mpfr& m1, int bits);
Mpfr arb_ellint_E(const Mpfr& phi, const Mpfr& m, const Mpfr& m1, int bits);
/// D = (F - E)/m, and phi/2 - sin(2 phi)/4 at m = 0.
Mpfr arb_ellint_D(const Mpfr& phi, const Mpfr& m, const Mpfr& m1, int bits);
/// n < 1.
Mpfr arb_ellint_Pi(const Mpfr& n, const Mpfr& phi, const Mpfr& m, const Mpfr& m1, int bits);

/// Complete K(m), E(m) and D(m) = (K - E)/m (pi/4 at m = 0); m1 > 0 for K and D.
Mpfr arb_K(const Mpfr& m, const Mpfr& m1, int bits);
Mpfr arb_complete_E(const Mpfr& m, const Mpfr& m1, int bits);
Mpfr arb_complete_D(const Mpfr& m, const Mpfr& m1, int bits);

/// sn, cn, dn through theta functions, tau = i K'/K (DLMF 22.2.4-22.2.6), and am continuous
/// in u: atan2(sn, cn) plus the multiple of 2 pi closest to pi u / (2K) - atan2(sn, cn)
/// (|am(u) - pi u/(2K)| < pi/2 for all u). m = 0: sin, cos, 1, u; m1 = 0: tanh, sech, sech, gd.
struct ArbJacobi {
  Mpfr sn, cn, dn, am;
};
ArbJacobi arb_jacobi(const Mpfr& u, const Mpfr& m, const Mpfr& m1, int bits);

/// A decimal string read exactly to `bits` bits (rounded to nearest once).
Mpfr mpfr_from_decimal(const std::string& s, int bits);
/// Decimal string of x with `digits` significant digits.
std::string to_decimal(const Mpfr& x, int digits);

}  // namespace kirchhoff::test
