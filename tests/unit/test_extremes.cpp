// Extremes of valid input and no false success. Every answer is checked
// by an independent reference: an rk8pd integration from a left-end state built here from the
// Euler angles (not from the closed form), an analytic rod (straight, helix, planar separatrix),
// the scale invariance of the equations, or a higher precision. Where no right answer can be
// given, the refusal is asserted: InvalidInput naming the field, or a status other than
// `converged` with the best residual reached. The program on the same files:
// program/test_eval_solve_precision.cpp.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/problem_io.hpp"
#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/shooting.hpp"
#include "kirchhoff/solver.hpp"
#include "support/problem_files.hpp"
#include "support/problems.hpp"

namespace kirchhoff {
namespace {

using Params = RodParameters<double>;
using test::hair_problem;
using test::kTooFarPosition;
using test::paper_with;

/// The left-end state of the rod of p in XYZ from the Euler angles (z-y-z) and the integrals:
/// M(0) = M3 d3 + d3 x d3'(0), d3' = P e_beta + alpha' sin(beta) e_alpha with
/// alpha' sin(beta) = (Mz - M3 z0) / sin(beta0) (0 at z0 = +-1, where Mz = +-M3).
template <class T>
RodIvpState<T> independent_start(const RodParameters<T>& p) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T cb = p.z0, sb = sqrt((1 - p.z0) * (1 + p.z0));
  const T ca = cos(p.alpha0), sa = sin(p.alpha0), cg = cos(p.gamma0), sg = sin(p.gamma0);
  RodIvpState<T> y;
  y.R = Vec3<T>::Zero();
  y.d1 = Vec3<T>(ca * cb * cg - sa * sg, sa * cb * cg + ca * sg, -sb * cg);
  y.d2 = Vec3<T>(-ca * cb * sg - sa * cg, -sa * cb * sg + ca * cg, sb * sg);
  y.d3 = Vec3<T>(ca * sb, sa * sb, cb);
  const Vec3<T> e_beta(ca * cb, sa * cb, -sb), e_alpha(-sa, ca, T(0));
  const T alpha_sinb = sb > 0 ? T((p.Mz - p.M3 * p.z0) / sb) : T(0);
  const Vec3<T> d3_rate = p.P * e_beta + alpha_sinb * e_alpha;
  y.M = p.M3 * y.d3 + y.d3.cross(d3_rate);
  return y;
}

/// Largest difference of frame, moment (relative to max(1, |M|)) and position (relative to
/// max(1, |R|)) between the closed form and rk8pd (rel. tolerance 1e-13) at each s.
double difference_to_rk8pd(const Params& p, const std::vector<double>& s) {
  const ClosedFormRod<double> rod(p);
  Rk8pdOptions o;
  o.rel_tol = 1e-13;
  o.abs_tol = 1e-15;
  const auto ys = integrate_rk8pd(independent_start(p), Vec3<double>(0, 0, p.F), p.twist_ratio, s, o);
  double worst = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const RodState<double> st = rod.state(s[k]);
    const auto upd = [&](const Vec3<double>& a, const Vec3<double>& b, double scale) {
      worst = std::max(worst, (a - b).norm() / scale);
    };
    upd(st.d1, ys[k].d1, 1);
    upd(st.d2, ys[k].d2, 1);
    upd(st.d3, ys[k].d3, 1);
    upd(st.M, ys[k].M, std::max(1.0, ys[k].M.norm()));
    upd(st.R, ys[k].R, std::max(1.0, ys[k].R.norm()));
  }
  return worst;
}

std::vector<double> grid(double length, int n) {
  std::vector<double> s;
  for (int k = 1; k <= n; ++k) s.push_back(length * k / n);
  return s;
}

// ---------------------------------------------------------------------------------------------
// The closed form at the extremes

/// F = 0 and M = 0: the straight rod R(s) = s d3(0), frame constant, at s from 1e-6 to 1e6 and
/// with d3 along +-Z (z0 = +-1).
TEST(ExtremesClosedForm, StraightRodIsExact) {
  for (double z0 : {0.3, 1.0, -1.0}) {
    const Params p{0.8, 0, 0, 0, 0, z0, 0.4, -0.2};
    const ClosedFormRod<double> rod(p);
    const RodIvpState<double> y = independent_start(p);
    for (double s : {1e-6, 1.0, 1e6}) {
      const RodState<double> st = rod.state(s);
      EXPECT_LT((st.R - s * y.d3).norm(), 1e-15 * s) << z0 << " " << s;
      EXPECT_LT((st.d1 - y.d1).norm(), 1e-15) << z0 << " " << s;
      EXPECT_LT((st.d3 - y.d3).norm(), 1e-15) << z0 << " " << s;
      EXPECT_EQ(st.M.norm(), 0.0);
    }
  }
}

/// F = 0: M is constant and d3 turns about it at the rate |M| (d3' = M x d3), a helix, here
/// built by Rodrigues' formula from the independent start; s up to 1e6 (1e5 turns). Error bound:
/// 1e-15 per radian turned (the closed form's phase), measured 1e-16.
TEST(ExtremesClosedForm, PureMomentIsTheAnalyticHelix) {
  for (const Params& p : {Params{0.8, 0, 0.3, 0.2, 0.5, 0.1, 0.4, 0.2}, Params{0.7, 0, 0.4, 0.4, 0.6, 1.0, 0, 0},
                          Params{0.7, 0, -0.4, 0.4, -0.6, -1.0, 0.3, 0}, Params{0.9, 0, 1.5, -0.5, 0, 0.2, 0, 1}}) {
    const ClosedFormRod<double> rod(p);
    const RodIvpState<double> y = independent_start(p);
    const double w = y.M.norm();
    const Vec3<double> n = y.M / w;
    const Vec3<double> along = n.dot(y.d3) * n, across = y.d3 - along;
    for (double s : {1e-6, 1.0, 10.0, 1e3, 1e6}) {
      const Vec3<double> d3 = along + std::cos(w * s) * across + std::sin(w * s) * n.cross(y.d3);
      const Vec3<double> R = along * s + (std::sin(w * s) * across + (1 - std::cos(w * s)) * n.cross(y.d3)) / w;
      const RodState<double> st = rod.state(s);
      const double bound = 1e-15 * std::max(1.0, w * s);
      EXPECT_LT((st.d3 - d3).norm(), bound) << p.z0 << " s " << s;
      EXPECT_LT((st.R - R).norm(), bound * std::max(1.0, R.norm())) << p.z0 << " s " << s;
      EXPECT_LT((st.M - y.M).norm(), bound * std::max(1.0, w)) << p.z0 << " s " << s;
    }
  }
}

/// k = 0 exactly: F = Mz M3 at z0 = 0 with P = 0 makes z = 0 a double root (m = 0): the helix
/// about Z with alpha' = Mz, d3 = (cos Mz s, sin Mz s, 0).
TEST(ExtremesClosedForm, HelixAboutTheForceAtModulusZero) {
  const Params p{0.8, 0.25, 0.5, 0.5, 0, 0, 0, 0};
  const ClosedFormRod<double> rod(p);
  EXPECT_EQ(rod.modulus().m(), 0.0);
  for (double s : {1.0, 100.0, 1e6}) {
    const RodState<double> st = rod.state(s);
    const double bound = 1e-15 * std::max(1.0, 0.5 * s);
    EXPECT_LT((st.d3 - Vec3<double>(std::cos(s / 2), std::sin(s / 2), 0)).norm(), bound) << s;
    EXPECT_LT((st.R - Vec3<double>(2 * std::sin(s / 2), 2 * (1 - std::cos(s / 2)), 0)).norm(), bound * 2) << s;
  }
}

/// k = 1 exactly: the planar separatrix Mz = M3 = 0, P^2 / 2 = F (1 - z0) at z0 = 0, F = 1/2,
/// P = 1 (m1 = 0). beta' = 2 sqrt(F) sin(beta / 2) gives tan(beta / 4) = tan(pi / 8) e^(s sqrt F):
/// the rod passes through z = -1 (Mz = -M3 = 0, the removable pole) and creeps to z = 1.
template <class T>
T number(const char* text) {
  if constexpr (std::is_same_v<T, double>) return std::stod(text); else return T(text);
}

template <class T>
void expect_planar_separatrix(double tolerance) {
  using std::abs;
  using std::sin;
  using std::atan;
  using std::cos;
  using std::exp;
  using std::sqrt;
  using std::tan;
  const T pi = ScalarTraits<T>::pi();
  const RodParameters<T> p{number<T>("0.8"), number<T>("0.5"), T(0), T(0), T(1), T(0), T(0), T(0)};
  const ClosedFormRod<T> rod(p);
  EXPECT_EQ(to_double(rod.modulus().m1()), 0.0);
  for (const char* s_text : {"0.5", "2", "3", "10", "30"}) {
    const T s = number<T>(s_text);
    const T beta = 4 * atan(tan(pi / 8) * exp(s * sqrt(number<T>("0.5"))));
    const RodState<T> st = rod.state(s);
    EXPECT_LT(to_double(T(abs(T(st.z - cos(beta))))), tolerance) << s_text;
    EXPECT_LT(to_double(T(abs(st.d3[1]))), tolerance) << s_text;  // planar: d3 in the XZ plane
    EXPECT_LT(to_double(T(abs(T(st.d3[0] - sin(beta))))), tolerance) << s_text;
  }
}

TEST(ExtremesClosedForm, PlanarSeparatrixAtModulusOne) { expect_planar_separatrix<double>(1e-14); }

/// The removable poles and turning points against rk8pd from the independent start over s in
/// [0, 12]: z0 = +-1 exactly (Mz = +-M3), rods through z = 1 (Mz = M3) and z = -1 (Mz = -M3)
/// with either sign of P, P = 0 at both kinds of turning point. Bound 1e-9 (rk8pd at 1e-13 over
/// 12 lengths; measured below 1e-11).
TEST(ExtremesClosedForm, PolesAndTurningPointsMatchRk8pd) {
  const std::vector<std::pair<const char*, Params>> cases{
      {"z0 = 1, P > 0", {0.8, 0.3, 0.4, 0.4, 0.6, 1.0, 0.2, 0.3}},
      {"z0 = 1, P < 0", {0.8, 0.3, 0.4, 0.4, -0.6, 1.0, 0.2, 0.3}},
      {"z0 = -1, P > 0", {0.8, 0.3, -0.4, 0.4, 0.6, -1.0, 0.2, 0.3}},
      {"z0 = -1, P < 0", {0.8, 0.3, -0.4, 0.4, -0.6, -1.0, 0.2, 0.3}},
      {"through z = -1 (Mz = -M3), P > 0", {0.8, 0.4, -0.3, 0.3, 0.8, -0.5, 0, 0}},
      {"through z = -1 (Mz = -M3), P < 0", {0.8, 0.4, -0.3, 0.3, -0.8, -0.5, 0.1, 0.7}},
      {"through z = -1 (Mz = -M3 = 0)", {0.8, 0.5, 0, 0, 1, 0, 0, 0}},
      {"through z = 1 (Mz = M3), P > 0", {0.8, 0.4, 0.3, 0.3, 0.8, 0.5, 0, 0}},
      {"through z = 1 (Mz = M3), P < 0", {0.8, 0.4, 0.3, 0.3, -0.8, 0.5, 0.4, -0.2}},
      {"P = 0 at z0 = 0.6", {0.8, 0.3, 0.2, -0.4, 0, 0.6, 0.5, -0.5}},
      {"P = 0 at z0 = -0.6", {0.8, 0.3, 0.2, -0.4, 0, -0.6, 0.5, -0.5}},
      {"P = 0, F = 0", {0.8, 0, 0.2, -0.4, 0, -0.6, 0.5, -0.5}},
      {"P = 0, z0 = 1", {0.8, 0.3, 0.4, 0.4, 0, 1.0, 0.2, 0.3}},
  };
  for (const auto& [name, p] : cases) EXPECT_LT(difference_to_rk8pd(p, grid(12, 24)), 1e-9) << name;
}

/// Scale invariance: the rod of (F c^2, M c, P c) at s / c is the rod of (F, M, P) at s with
/// kappa, M times c and R over c. F from 1e-300 to 1e300 and M, P from 1e-150 to 1e150 against
/// the rod at c = 1 (itself checked against rk8pd). Bound 1e-13 (the decimal c rounds the inputs).
TEST(ExtremesClosedForm, ForcesAndMomentsFrom1em300To1e300) {
  const Params base{0.8, 0.4, 0.3, 0.2, 0.5, 0.1, 0.2, 0.1};
  EXPECT_LT(difference_to_rk8pd(base, grid(10, 10)), 1e-10);
  const ClosedFormRod<double> reference(base);
  int compared = 0;
  for (int e = -150; e <= 150; e += 10) {
    const double c = std::pow(10.0, e);
    const Params p{base.twist_ratio, base.F * c * c, base.Mz * c, base.M3 * c, base.P * c, base.z0, base.alpha0, base.gamma0};
    const ClosedFormRod<double> rod(p);
    for (double s : {0.5, 3.0, 10.0}) {
      const RodState<double> a = rod.state(s / c), b = reference.state(s);
      EXPECT_NEAR(a.z, b.z, 1e-13) << "c = 1e" << e;
      EXPECT_NEAR(a.alpha, b.alpha, 1e-13 * std::max(1.0, std::abs(b.alpha))) << "c = 1e" << e;
      EXPECT_LT((a.d1 - b.d1).norm(), 1e-13) << "c = 1e" << e;
      EXPECT_LT((a.R * c - b.R).norm(), 1e-13 * std::max(1.0, b.R.norm())) << "c = 1e" << e;
      EXPECT_LT((a.M / c - b.M).norm(), 1e-13) << "c = 1e" << e;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 93);
}

/// One magnitude extreme and the others O(1): F = 1e-300 with M ~ 1 is the pure-moment helix
/// (F s^2 ~ 1e-298 is below rounding); M = 1e300 with F ~ 1 likewise at s ~ 1 / |M|.
TEST(ExtremesClosedForm, OneExtremeMagnitudeIsThePureMomentRod) {
  const Params pure{0.8, 0, 0.3, 0.2, 0.5, 0.1, 0, 0};
  const ClosedFormRod<double> helix(pure);
  Params weak = pure;
  weak.F = 1e-300;
  const ClosedFormRod<double> weak_rod(weak);
  for (double s : {1.0, 10.0}) {
    EXPECT_LT((weak_rod.state(s).R - helix.state(s).R).norm(), 1e-13) << s;
    EXPECT_LT((weak_rod.state(s).d1 - helix.state(s).d1).norm(), 1e-13) << s;
  }
  const double c = 1e300;
  const Params huge{0.8, 0.4, 0.3 * c, 0.2 * c, 0.5 * c, 0.1, 0, 0};
  const ClosedFormRod<double> huge_rod(huge);
  for (double s : {1.0, 10.0}) {
    EXPECT_LT((huge_rod.state(s / c).R * c - helix.state(s).R).norm(), 1e-13) << s;
    EXPECT_LT((huge_rod.state(s / c).d3 - helix.state(s).d3).norm(), 1e-13) << s;
  }
}

/// F = 1e300 at s = 1: lambda s ~ 1e150 periods of z, beyond what any precision reduces; refused
/// naming s and the reason.
TEST(ExtremesClosedForm, TooManyPeriodsIsRefusedNamingS) {
  const ClosedFormRod<double> rod(Params{0.8, 1e300, 0.3, 0.2, 0.5, 0.1, 0, 0});
  try {
    rod.state(1.0);
    FAIL() << "no refusal";
  } catch (const InvalidInput& error) {
    EXPECT_EQ(error.field(), "s");
    EXPECT_NE(std::string(error.what()).find("periods"), std::string::npos) << error.what();
  }
  EXPECT_NO_THROW(rod.state(0.0));
}

/// 10^6 periods of z (F = 1, L ~ 3.5e6): periodicity, z(s + N T) = z(s) and alpha(s + N T) -
/// alpha(s) = N (alpha(T) - alpha(0)), T = 2 K / lambda, at 256 bits to 1e-60, and double against
/// 256 bits to 1e-8 (the phase lambda s = 7e6 carries 7e6 eps).
TEST(ExtremesClosedForm, MillionPeriods) {
  MpfrPrecisionGuard guard(256);
  const RodParameters<Mpfr> p{Mpfr("0.8"), Mpfr(1), Mpfr("0.1"), Mpfr("0.2"), Mpfr("0.9"), Mpfr(0), Mpfr(0), Mpfr(0)};
  const ClosedFormRod<Mpfr> rod(p);
  const Mpfr T = 2 * rod.modulus().K() / rod.lambda();
  const Mpfr N(1000000), s0("0.37");
  const RodState<Mpfr> a = rod.state(s0), b = rod.state(Mpfr(s0 + N * T)), one = rod.state(Mpfr(s0 + T));
  EXPECT_LT(to_double(Mpfr(abs(Mpfr(b.z - a.z)))), 1e-60);
  EXPECT_LT(to_double(Mpfr(abs(Mpfr(b.alpha - a.alpha - N * (one.alpha - a.alpha))))), 1e-60);
  EXPECT_LT(to_double(Mpfr(abs(Mpfr(b.gamma - a.gamma - N * (one.gamma - a.gamma))))), 1e-60);
  const Params pd{0.8, 1, 0.1, 0.2, 0.9, 0, 0, 0};
  const RodState<double> d = ClosedFormRod<double>(pd).state(to_double(Mpfr(s0 + N * T)));
  const RodState<Mpfr> exact = rod.state(Mpfr(to_double(Mpfr(s0 + N * T))));
  EXPECT_NEAR(d.z, to_double(exact.z), 1e-8);
  EXPECT_NEAR(d.alpha, to_double(exact.alpha), 1e-8 * std::abs(d.alpha));
  EXPECT_LT((d.R - Vec3<double>(to_double(exact.R[0]), to_double(exact.R[1]), to_double(exact.R[2]))).norm(),
            1e-8 * d.R.norm());
}

/// 24 bits (the smallest precision) against double: 2^-24 = 6e-8 times the conditioning
/// (|dz/dinputs| ~ 10 here); bound 1e-5.
TEST(ExtremesClosedForm, TwentyFourBitsAgreeWithDouble) {
  MpfrPrecisionGuard guard(24);
  const RodParameters<Mpfr> p{Mpfr("0.8"), Mpfr("0.4"), Mpfr("0.3"), Mpfr("0.2"), Mpfr("0.5"), Mpfr("0.1"), Mpfr(0),
                              Mpfr(0)};
  const ClosedFormRod<Mpfr> rod(p);
  const ClosedFormRod<double> reference(Params{0.8, 0.4, 0.3, 0.2, 0.5, 0.1, 0, 0});
  for (double s : {1.0, 5.0, 10.0}) {
    const RodState<Mpfr> a = rod.state(Mpfr(s));
    const RodState<double> b = reference.state(s);
    EXPECT_NEAR(to_double(a.z), b.z, 1e-5) << s;
    EXPECT_NEAR(to_double(a.R[0]), b.R[0], 1e-5 * std::max(1.0, b.R.norm())) << s;
    EXPECT_NEAR(to_double(a.d1[1]), b.d1[1], 1e-5) << s;
  }
}

/// 100000 bits (the largest precision): the rod and its states on the fast engine (theta series,
/// the complete Pi by the AGM, Carlson's integrals by Arb) against two independent references:
/// the Carlson engine (duplication loop, MPFR's elementary functions) at 3000 bits, to 2^-2985;
/// and dR/ds = d3 by a central difference of step h = 2^-20000 at 100000 bits, which holds to
/// h^2 |R'''| ~ 2^-40000 only if the position integrals (the Pi of alpha and gamma) and the frame
/// (Jacobi functions) hold ~40000 bits: bound 2^-39000. The times are printed, not asserted.
TEST(ExtremesClosedForm, HundredThousandBits) {
  const auto parameters = [] {
    return RodParameters<Mpfr>{Mpfr("0.8"), Mpfr("0.4"), Mpfr("0.3"), Mpfr("0.2"), Mpfr("0.5"), Mpfr("0.1"),
                               Mpfr("0.2"), Mpfr("0.3")};
  };
  const char* s_text = "5.5";
  RodState<Mpfr> reference;
  {
    const MpfrPrecisionGuard guard(3000);
    const MpfrEngineGuard engine(MpfrEngine::carlson);
    reference = ClosedFormRod<Mpfr>(parameters()).state(Mpfr(s_text));
  }
  const MpfrPrecisionGuard guard(100000);
  const auto t0 = std::chrono::steady_clock::now();
  const ClosedFormRod<Mpfr> rod(parameters());
  const auto t1 = std::chrono::steady_clock::now();
  const Mpfr s(s_text), h = ldexp(Mpfr(1), -20000);
  const RodState<Mpfr> at = rod.state(s);
  const auto t2 = std::chrono::steady_clock::now();
  const RodState<Mpfr> ahead = rod.state(Mpfr(s + h)), behind = rod.state(Mpfr(s - h));
  std::printf("[ timing ] 100000 bits: rod %.2f s, one state %.2f s\n",
              std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
  const auto log2_of = [](const Mpfr& x) { return x == 0 ? -1e9 : to_double(Mpfr(log2(abs(x)))); };
  double worst_reference = -1e9, worst_derivative = -1e9;
  for (int i = 0; i < 3; ++i) {
    worst_reference = std::max({worst_reference, log2_of(Mpfr(at.R[i] - reference.R[i])),
                                log2_of(Mpfr(at.d1[i] - reference.d1[i])), log2_of(Mpfr(at.M[i] - reference.M[i]))});
    worst_derivative = std::max(worst_derivative, log2_of(Mpfr((ahead.R[i] - behind.R[i]) / (2 * h) - at.d3[i])));
  }
  std::printf("[ accuracy ] 100000 bits: log2 |state - Carlson engine at 3000 bits| = %.0f, "
              "log2 |dR/ds - d3| = %.0f\n", worst_reference, worst_derivative);
  EXPECT_LT(worst_reference, -2985);
  EXPECT_LT(worst_derivative, -39000);
}

// ---------------------------------------------------------------------------------------------
// Boundary-value problems at the extremes (library)

/// |shooting residual| / the residual's scale max(1/L, |M|/EI, F L/EI) at the solution (rk8pd,
/// rel. tolerance 1e-12, independent of the closed form).
double relative_shooting_residual(const BoundaryProblem<double>& problem, const std::vector<double>& x) {
  Rk8pdOptions o;
  o.rel_tol = 1e-12;
  o.abs_tol = 1e-14;
  const std::vector<double> r = shooting_residual(problem, x, o);
  double norm = 0;
  for (double v : r) norm += v * v;
  return std::sqrt(norm);
}

/// Forces 0 and 1e-300 to 1e300 (physical units, the planar hair with no end moment): small
/// forces checked by rk8pd shooting; where F L^2 / EI >= 1e4 the rod follows the separatrix
/// into the force within a boundary layer of 1 / sqrt(F), and P = -2 sqrt(F) sin(beta0 / 2)
/// exactly to exp(-sqrt(F) L) (analytic, since rk8pd cannot resolve a layer of 1e-150). Up to
/// f = 1e3 every solve converges; beyond, a converged result is the analytic one, and the rest
/// end not converged (or failed) with the reason: never a false success.
TEST(ExtremesSolve, ForcesFrom1em300To1e300) {
  int right = 0, refused = 0;
  for (double f : {0.0, 1e-300, 1e-200, 1e-100, 1e-10, 1e-3, 1.0, 1e3, 1e10, 1e100, 1e200, 1e300}) {
    const ProblemSpec spec = io::parse_problem_text(hair_problem(f, 0));
    const BoundaryProblem<double> problem(spec);
    const SolveSummary<double> summary = solve<double>(spec);
    if (f > 1e3 && summary.status != SolveStatus::Converged) {
      EXPECT_FALSE(summary.message.empty());
      std::printf("f = %g: %s: %s\n", f, to_string(summary.status).c_str(), summary.message.c_str());
      ++refused;
      continue;
    }
    ASSERT_EQ(summary.status, SolveStatus::Converged) << "f = " << f << ": " << summary.message;
    const double EI = problem.bending_stiffness(), F = f / EI, L = 10;
    if (F * L * L < 1e4) {
      EXPECT_LT(relative_shooting_residual(problem, summary.unknowns), 1e-9 * std::max(1 / L, F * L)) << "f = " << f;
    } else {
      const double beta0 = 3 * ScalarTraits<double>::pi() / 4;  // d3L at 135 degrees from the force
      EXPECT_NEAR(summary.unknowns[1] / std::sqrt(F), -2 * std::sin(beta0 / 2), 1e-10) << "f = " << f;
      EXPECT_NEAR(summary.unknowns[0] / std::sqrt(F), 0, 1e-10) << "f = " << f;
    }
    ++right;
  }
  std::printf("forces: %d right, %d refused\n", right, refused);
  EXPECT_GE(right, 8);
  EXPECT_EQ(right + refused, 12);
}

/// Lengths 1e-6 to 1e6 under loads scaled by the invariance (F L^2 and M L fixed): the same
/// shape, so M3 L and P L are those of L = 1 (itself checked by rk8pd shooting).
TEST(ExtremesSolve, LengthsFrom1em6To1e6) {
  const auto problem_text = [](double L) {
    char text[768];
    std::snprintf(text, sizeof text,
                  R"({"kind": "clamped-loaded", "rod": {"length": %.17g, "twist_ratio": 0.8},
                     "left": {"position": [0, 0, 0], "d1": [1, 0, 0], "d2": [0, 1, 0]},
                     "right": {"force": [%.17g, 0, %.17g], "moment": [%.17g, %.17g, 0]},
                     "solver": {"tolerance": %.17g}})",
                  L, 0.3 / (L * L), -0.5 / (L * L), 0.2 / L, 0.1 / L, 1e-12 / L);
    return std::string(text);
  };
  const ProblemSpec unit = io::parse_problem_text(problem_text(1));
  const SolveSummary<double> reference = solve<double>(unit);
  ASSERT_EQ(reference.status, SolveStatus::Converged) << reference.message;
  EXPECT_LT(relative_shooting_residual(BoundaryProblem<double>(unit), reference.unknowns), 1e-10);
  for (double L : {1e-6, 1e-3, 1e3, 1e6}) {
    const SolveSummary<double> summary = solve<double>(io::parse_problem_text(problem_text(L)));
    ASSERT_EQ(summary.status, SolveStatus::Converged) << "L = " << L << ": " << summary.message;
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(summary.unknowns[j] * L, reference.unknowns[j], 1e-9) << "L = " << L;
  }
}

/// A rod of L = 3, b = 0.8, EI = 1 clamped at the origin with d3L = e_z (d1L = e_x), in T.
template <class T, class End>
Problem<T> clamped_along_z(End right) {
  Problem<T> p;
  p.rod = {T(3), T(0.8), T(1)};
  p.left = {Vec3<T>(T(0), T(0), T(0)), Vec3<T>(T(1), T(0), T(0)), Vec3<T>(T(0), T(1), T(0))};
  p.right = std::move(right);
  return p;
}

/// The clamped-loaded problem clamped_along_z with the end force 0.7 (sin theta, 0, cos theta):
/// d3L within theta of Z (z0 = cos theta), end moment (0.1, -0.2, 0.3).
template <class T>
Problem<T> force_near_d3(double theta) {
  return clamped_along_z<T>(LoadedEnd<T>{Vec3<T>(T(0.7 * std::sin(theta)), T(0), T(0.7 * std::cos(theta))),
                                         Vec3<T>(T(0.1), T(-0.2), T(0.3))});
}

/// The largest |r_i - r_i(512 bits)| of a problem's residual at x in T, from the same input
/// numbers; make(S()) poses the problem in the scalar S.
template <class T, class Make>
double residual_error_against_512_bits(const Make& make, const std::vector<double>& x) {
  const auto residual = [&](auto scalar) {
    using S = decltype(scalar);
    const BoundaryProblem<S> problem(make(scalar));
    std::vector<S> xs, r(problem.num_residuals());
    for (double v : x) xs.push_back(S(v));
    problem.template residual<S>(xs.data(), r.data());
    return r;
  };
  std::vector<Mpfr> reference;
  {
    MpfrPrecisionGuard high(512);
    reference = residual(Mpfr(0));
  }
  const std::vector<T> r = residual(T(0));
  MpfrPrecisionGuard high(512);
  double worst = 0;
  for (std::size_t i = 0; i < r.size(); ++i)
    worst = std::max(worst, to_double(Mpfr(abs(Mpfr(Mpfr(r[i]) - reference[i])))));
  return worst;
}

/// The clamped-loaded residual of force_near_d3 at (M3, P) = (0.3, 0.2) in T against 512 bits.
template <class T>
double residual_error_near_d3(double theta) {
  return residual_error_against_512_bits<T>([theta](auto s) { return force_near_d3<decltype(s)>(theta); },
                                            {0.3, 0.2});
}

/// d3L within theta of the force (z0 -> 1 off the pole): the residual at fixed unknowns within
/// 64 eps / theta of 512 bits, in double for theta = 1e-2 to 1e-13 and at 256 bits to 1e-30.
/// 1 / theta is the unknowns' conditioning: P = beta'(0) is the tilt rate in the plane of Z and
/// d3L, which turns by delta / theta when the force's direction moves by delta (its rounding).
/// Before sin(beta0) was passed to the closed form beside z0 (RodParameters::sin_beta0), 1 - z0
/// from z0 was off by eps, alpha'(0) by eps / theta^2: 1.4e-5 in double at theta = 1e-6, the
/// problem refused ("Mz: must equal M3") for 1e-13 <= theta <= 1e-8 where z0 rounds to 1, and
/// 2^-220 at 256 bits at theta = 1e-6.
TEST(ExtremesNearPole, ClampedLoadedResidualWithinTheConditioning) {
  const double eps = std::numeric_limits<double>::epsilon();
  for (double theta : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-13}) {
    const double error = residual_error_near_d3<double>(theta);
    std::printf("theta %g: double %.3g (bound %.3g)\n", theta, error, 64 * eps / theta);
    EXPECT_LE(error, 64 * eps / theta) << "theta = " << theta;
  }
  MpfrPrecisionGuard guard(256);
  const double eps256 = std::ldexp(1.0, -255);
  for (double theta : {1e-2, 1e-6, 1e-15, 1e-30}) {
    const double error = residual_error_near_d3<Mpfr>(theta);
    std::printf("theta %g: 256 bits 2^%.1f (bound 2^%.1f)\n", theta, std::log2(error), std::log2(64 * eps256 / theta));
    EXPECT_LE(error, 64 * eps256 / theta) << "theta = " << theta;
  }
}

/// clamped-position (clamped_along_z, right end (0.5, 0.2, 2.5), tension 0.7) with its unknown
/// beta0 = theta (d3L turned by theta from Z) and Mz = M3 + 0.1 theta (the bending at s = 0 of
/// order 0.1): the residual at (Mz, M3, beta0, P) =
/// (0.3 + 0.1 theta, 0.3, theta, 0.2) within 64 eps / theta of 512 bits, double from theta =
/// 1e-2 to 1e-12. 1 / theta is the conditioning in Mz and M3, whose difference sets the bending
/// as (Mz - M3) / theta. Before sin(beta0) was passed, cos(beta0) rounded to 1 from theta = 1e-8
/// and the residual was refused ("Mz: must equal M3").
TEST(ExtremesNearPole, ClampedPositionResidualAtSmallBeta0WithinTheConditioning) {
  const auto position_problem = [](auto scalar) {
    using S = decltype(scalar);
    return clamped_along_z<S>(PositionEnd<S>{Vec3<S>(S(0.5), S(0.2), S(2.5)), S(0.7)});
  };
  const double eps = std::numeric_limits<double>::epsilon();
  for (double theta : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
    const double error = residual_error_against_512_bits<double>(position_problem, {0.3 + 0.1 * theta, 0.3, theta, 0.2});
    std::printf("beta0 %g: double %.3g (bound %.3g)\n", theta, error, 64 * eps / theta);
    EXPECT_LE(error, 64 * eps / theta) << "beta0 = " << theta;
  }
}

/// The same problem solved in double at theta = 1e-6 and 1e-9 to the
/// residual's floor there, tolerance 100 eps / theta (measured floor: 1.4e-10 at 1e-6): the end
/// position and frame within one tolerance of the 256-bit solve.
TEST(ExtremesNearPole, ClampedLoadedSolvesWithTheForceWithinTheta) {
  for (double theta : {1e-6, 1e-9}) {
    SolveOptions options;
    options.stages = {Stage::Ceres, Stage::Polish};
    options.tolerance = 100 * std::numeric_limits<double>::epsilon() / theta;
    const BoundaryProblem<double> problem(force_near_d3<double>(theta));
    const SolveSummary<double> summary = solve(problem, {0.3, 0.1}, options);
    ASSERT_TRUE(summary.IsSolutionUsable()) << "theta = " << theta << ": " << summary.BriefReport();
    const RodSample<double> end = problem.ends(summary.unknowns).second;
    MpfrPrecisionGuard guard(256);
    SolveOptions high = options;
    high.tolerance = 1e-60;
    const BoundaryProblem<Mpfr> problem256(force_near_d3<Mpfr>(theta));
    const std::vector<Mpfr> start{Mpfr(summary.unknowns[0]), Mpfr(summary.unknowns[1])};
    const SolveSummary<Mpfr> reference = solve<Mpfr>(problem256, problem, start, high);
    ASSERT_TRUE(reference.IsSolutionUsable()) << reference.BriefReport();
    const RodSample<Mpfr> end256 = problem256.ends(reference.unknowns).second;
    double worst = 0;
    for (int i = 0; i < 3; ++i)
      for (const auto& [a, b] : {std::pair{end.position[i], end256.position[i]}, std::pair{end.d1[i], end256.d1[i]},
                                 std::pair{end.d2[i], end256.d2[i]}})
        worst = std::max(worst, std::abs(a - to_double(b)));
    std::printf("theta %g: tolerance %.3g, end state within %.3g of 256 bits\n", theta, options.tolerance, worst);
    EXPECT_LT(worst, options.tolerance) << "theta = " << theta;
  }
}

// ---------------------------------------------------------------------------------------------
// No false success: unsolvable problems end not-converged with the best residual

/// The right end 1.53 from the left of a rod of length 1: no root exists, |R(L) - R_R| >= 0.53.
TEST(NoFalseSuccess, NoRootExists) {
  const SolveSummary<double> summary = solve<double>(io::parse_problem_text(kTooFarPosition));
  EXPECT_EQ(summary.status, SolveStatus::NotConverged) << summary.message;
  EXPECT_GE(to_double(summary.residual_norm), std::hypot(0.3, 1.5) - 1 - 1e-12);
  EXPECT_TRUE(std::isfinite(to_double(summary.residual_norm)));
}

TEST(NoFalseSuccess, TooFewEvaluations) {
  const SolveSummary<double> summary =
      solve<double>(io::parse_problem_text(paper_with(R"({"stages": ["simplex", "ceres"], "max_evaluations": 3})")));
  EXPECT_EQ(summary.status, SolveStatus::NotConverged) << summary.message;
  EXPECT_EQ(summary.termination, Termination::MaxEvaluations);
  EXPECT_GT(to_double(summary.residual_norm), 1e-12);
}

/// 1e-30 in double (rounding floor ~1e-16), and 1e-12 at 24 bits (floor ~1e-7): stalled.
TEST(NoFalseSuccess, ToleranceBelowThePrecision) {
  const SolveSummary<double> in_double =
      solve<double>(io::parse_problem_text(paper_with(R"({"stages": ["simplex", "ceres", "polish"], "tolerance": 1e-30})")));
  EXPECT_EQ(in_double.status, SolveStatus::NotConverged) << in_double.message;
  EXPECT_LT(in_double.residual_norm, 1e-13);  // the best residual reached is reported
  MpfrPrecisionGuard guard(24);
  const SolveSummary<Mpfr> at_24 =
      solve<Mpfr>(io::parse_problem_text(paper_with(R"({"stages": ["simplex", "ceres", "polish"], "tolerance": 1e-12})")));
  EXPECT_EQ(at_24.status, SolveStatus::NotConverged) << at_24.message;
  EXPECT_LT(to_double(at_24.residual_norm), 1e-4);
}

/// A start past the divergence bound (P = 1e9 against 1e8): the rod would span ~1e10 turns;
/// it ends diverged (not converged) or failed with the reason, never converged, and at once: a rod
/// needing more than kWeakForceSteps Taylor steps for its weak-force position is refused up front
/// (integrated, it would take up to 1e6 steps per evaluation, minutes).
TEST(NoFalseSuccess, DivergingStart) {
  ProblemSpec spec = io::parse_problem_text(paper_with(R"({"stages": ["simplex", "ceres"]})"));
  spec.start = {{"M3", Decimal(0.0)}, {"P", Decimal(1e9)}};
  const SolveSummary<double> summary = solve<double>(spec);
  EXPECT_NE(summary.status, SolveStatus::Converged) << summary.message;
  EXPECT_FALSE(summary.message.empty());
  std::printf("diverging start: %s: %s\n", to_string(summary.status).c_str(), summary.message.c_str());
}

/// A hair of the head scene (examples/scenes/make_scenes.py head, strand 5400) solved by ceres
/// alone stalls in a local minimum (|r| = 0.12) in 1.5 ms. A digit estimate's Newton step from
/// there, through a near-singular J, would reach a rod coiled so often that its position at 85
/// bits (Taylor) runs for minutes: no estimate is made away from a root (near_root false,
/// nothing evaluated at the far point), and the call returns at once.
TEST(ReportedHang, DigitsOfAStalledSolveEvaluateNothingFarAway) {
  const ProblemSpec spec = io::parse_problem_text(R"({"kind": "clamped-loaded",
    "rod": {"young_modulus": 38900000000.0, "poisson_ratio": 0.25, "radius": 0.005, "length": 13.785223},
    "right": {"moment": [0, 0, 0], "force": [0, 0, -0.517782418]}, "solver": {"stages": ["ceres"], "tolerance": 1e-10},
    "left": {"position": [-5.886054829025773, -5.286054141228597, 1.1882719241412574],
             "d1": [0.6681685591145661, -0.7440099304517142, 0.0],
             "d2": [0.11051076395475769, 0.09924574242371961, 0.9889073028655924]}})");
  const BoundaryProblem<double> problem(spec);
  const SolveSummary<double> summary = solve<double>(spec);
  ASSERT_EQ(summary.status, SolveStatus::NotConverged);
  MpfrPrecisionGuard guard(reference_bits(53));
  const BoundaryProblem<Mpfr> reference(spec);
  const SolveDigits digits = solve_digits(problem, summary.unknowns, reference, 53);
  EXPECT_TRUE(digits.evaluable);
  EXPECT_FALSE(digits.near_root);
  EXPECT_EQ(digits.fewest(), 0.0);
}

}  // namespace
}  // namespace kirchhoff
