// The closed form against independent references: an rk8pd integration of the Kirchhoff system
// (double), a Taylor-series integration (MPFR), its own quadrature forms, and itself at twice the
// precision. Errors are absolute on quantities of order one (unit vectors, angles in radians,
// curvatures and moments ~ 1, positions relative to max(1, |R|)).

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/shooting.hpp"

namespace kirchhoff {
namespace {

RodParameters<double> random_parameters(std::mt19937& g) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  RodParameters<double> p;
  p.twist_ratio = 0.5 + pos(g);
  p.F = pos(g) * pos(g) * 2;
  p.Mz = u(g);
  p.M3 = u(g);
  p.P = u(g);
  p.z0 = u(g);
  p.alpha0 = 3 * u(g);
  p.gamma0 = 3 * u(g);
  return p;
}

template <class T>
RodIvpState<T> ivp_start(const RodState<T>& s0) {
  return RodIvpState<T>{Vec3<T>::Zero(), s0.d1, s0.d2, s0.d3, s0.M};
}

/// Largest difference over the frame, moment, body curvature and position (relative to
/// max(1, |R|)) between a closed-form state and an integrated one.
template <class T>
double state_difference(const RodState<T>& cf, const RodIvpState<T>& y, const T& b) {
  using std::abs;
  double e = 0;
  const auto upd = [&](const Vec3<T>& a, const Vec3<T>& c, const T& scale) {
    e = std::max(e, to_double(T((a - c).norm() / scale)));
  };
  upd(cf.d1, y.d1, T(1));
  upd(cf.d2, y.d2, T(1));
  upd(cf.d3, y.d3, T(1));
  upd(cf.M, y.M, T(1));
  const Vec3<T> kappa(y.M.dot(y.d1), y.M.dot(y.d2), y.M.dot(y.d3) / b);
  upd(cf.kappa, kappa, T(1));
  upd(cf.R, y.R, std::max<T>(T(1), T(y.R.norm())));
  e = std::max(e, to_double(T(abs(cf.z - y.d3[2]))));
  return e;
}

/// The closed form and rk8pd at rel. tolerance 1e-13 agree to 1e-9 over s in [0, L] at 1000
/// random parameter sets (rk8pd's global error at L <= 20 is below that).
TEST(ClosedForm, AgreesWithRk8pdAtRandomParameters) {
  std::mt19937 g(20261213);
  std::uniform_real_distribution<double> length(1, 20);
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    const RodParameters<double> p = random_parameters(g);
    const ClosedFormRod<double> rod(p);
    const double L = length(g);
    const std::vector<double> s{L / 4, L / 2, L};
    Rk8pdOptions o;
    o.rel_tol = 1e-13;
    o.abs_tol = 1e-15;
    const auto ys = integrate_rk8pd(ivp_start(rod.state(0.0)), Vec3<double>(0, 0, p.F), p.twist_ratio, s, o);
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double e = state_difference(rod.state(s[k]), ys[k], p.twist_ratio);
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-9) << "set " << i << " F=" << p.F << " Mz=" << p.Mz << " M3=" << p.M3 << " P=" << p.P
                         << " z0=" << p.z0 << " s=" << s[k];
    }
  }
  RecordProperty("worst_difference", std::to_string(worst));
}

/// The largest difference seen by expect_same_state_but_position, in eps.
double worst_frame_only_eps = 0;

/// The rod without position (what a clamped-loaded residual builds) holds the same state but R,
/// in double and in the Jets of the ceres stage, to 64 eps relative to max(1, |v|) for values and
/// derivative parts (its Carlson loop carries two RJ, not three, and may stop a pass sooner: the
/// same integrals to rounding; measured at most 12 eps): R is 0 where it would come from M and
/// D(am u), and the full one in the weak-force regime. 300 random rods at five arc lengths.
template <class T>
void expect_same_state_but_position(const RodParameters<T>& p, const std::vector<double>& arc) {
  using std::sqrt;
  const ClosedFormRod<T> full(p), frame_only(p, false);
  const T M0 = sqrt(full.state(T(0)).M.squaredNorm());
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const auto close = [&](double a, double b) {
    const double e = std::abs(a - b) / std::max(1.0, std::abs(a)) / kEps;
    worst_frame_only_eps = std::max(worst_frame_only_eps, e);
    return e <= 64;
  };
  const auto same = [&](const T& a, const T& b) {
    if constexpr (std::is_same_v<T, double>) {
      return close(a, b);
    } else {
      bool ok = close(a.a, b.a);
      for (int k = 0; k < a.v.size(); ++k) ok = close(a.v[k], b.v[k]) && ok;
      return ok;
    }
  };
  for (double sd : arc) {
    const T s(sd);
    const RodState<T> a = full.state(s), b = frame_only.state(s);
    EXPECT_TRUE(same(a.z, b.z) && same(a.alpha, b.alpha) && same(a.beta, b.beta) && same(a.gamma, b.gamma) &&
                same(a.one_minus_z, b.one_minus_z) && same(a.one_plus_z, b.one_plus_z))
        << "s = " << sd;
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(same(a.kappa[i], b.kappa[i]) && same(a.d1[i], b.d1[i]) && same(a.d2[i], b.d2[i]) &&
                  same(a.d3[i], b.d3[i]) && same(a.M[i], b.M[i]))
          << "s = " << sd << ", component " << i;
      const bool computed = weak_force_regime(p.F, M0, s);
      EXPECT_TRUE(same(b.R[i], computed ? a.R[i] : T(0))) << "s = " << sd << ", R[" << i << "]";
    }
  }
  EXPECT_EQ(to_double(frame_only.modulus().K()), to_double(full.modulus().K()));
}

TEST(ClosedForm, WithoutPositionTheSameStateButR) {
  using Jet2 = ceres::Jet<double, 2>;
  std::mt19937 g(29);
  const std::vector<double> arc{0.0, 0.7, 3.1, 10.0, 20.0};
  for (int i = 0; i < 300; ++i) {
    RodParameters<double> p = random_parameters(g);
    if (i % 10 == 0) p.F *= 1e-6;  // into the weak-force regime for some s
    expect_same_state_but_position<double>(p, arc);
    RodParameters<Jet2> pj{Jet2(p.twist_ratio), Jet2(p.F),  Jet2(p.Mz),     Jet2(p.M3, 0),
                           Jet2(p.P, 1),        Jet2(p.z0), Jet2(p.alpha0), Jet2(p.gamma0)};
    expect_same_state_but_position<Jet2>(pj, arc);
  }
  RecordProperty("worst_eps", std::to_string(worst_frame_only_eps));
  std::printf("frame-only rod against the full one: worst %.2f eps\n", worst_frame_only_eps);
}

/// The initial state is the one the parameters describe: z0, d3(0), M3 = M.d3, Mz = M.Z,
/// beta'(0) = P from z' = (kappa x d3).Z = -sin(beta0) P, and the angles alpha0, gamma0.
TEST(ClosedForm, InitialStateMatchesParameters) {
  std::mt19937 g(7);
  for (int i = 0; i < 200; ++i) {
    const RodParameters<double> p = random_parameters(g);
    const ClosedFormRod<double> rod(p);
    const RodState<double> s0 = rod.state(0.0);
    const double sb = std::sqrt(1 - p.z0 * p.z0);
    EXPECT_NEAR(s0.z, p.z0, 1e-15);
    EXPECT_NEAR((s0.d3 - Vec3<double>(sb * std::cos(p.alpha0), sb * std::sin(p.alpha0), p.z0)).norm(), 0, 1e-14);
    EXPECT_NEAR(s0.M.dot(s0.d3), p.M3, 1e-14);
    EXPECT_NEAR(s0.M[2], p.Mz, 1e-14);
    const Vec3<double> kappa = s0.kappa[0] * s0.d1 + s0.kappa[1] * s0.d2 + s0.kappa[2] * s0.d3;
    EXPECT_NEAR(kappa.cross(s0.d3)[2], -sb * p.P, 1e-13);
    EXPECT_NEAR(std::remainder(s0.alpha - p.alpha0, 2 * M_PI), 0, 1e-15);
    EXPECT_NEAR(std::remainder(s0.gamma - p.gamma0, 2 * M_PI), 0, 1e-15);
    EXPECT_NEAR(rod.energy(), s0.M.dot(kappa) / 2 + p.F * p.z0, 1e-13 * (1 + std::abs(rod.energy())));
  }
}

/// Invariants along the closed form: orthonormal frame, M3, Mz, H constant, M = k1 d1 + k2 d2 + b k3 d3.
TEST(ClosedForm, InvariantsAlongTheRod) {
  std::mt19937 g(11);
  for (int i = 0; i < 100; ++i) {
    const RodParameters<double> p = random_parameters(g);
    const ClosedFormRod<double> rod(p);
    for (double s = 0; s <= 30; s += 1.7) {
      const RodState<double> st = rod.state(s);
      Mat3<double> D;
      D << st.d1, st.d2, st.d3;
      EXPECT_LT((D.transpose() * D - Mat3<double>::Identity()).norm(), 1e-14);
      EXPECT_NEAR(st.M.dot(st.d3), p.M3, 1e-13);
      EXPECT_NEAR(st.M[2], p.Mz, 1e-13);
      const Vec3<double> kappa = st.kappa[0] * st.d1 + st.kappa[1] * st.d2 + st.kappa[2] * st.d3;
      EXPECT_NEAR(st.M.dot(kappa) / 2 + p.F * st.z, rod.energy(), 1e-13 * (1 + std::abs(rod.energy())));
      EXPECT_NEAR(st.kappa[2], p.M3 / p.twist_ratio, 1e-15);
    }
  }
}

/// d_i' = kappa x d_i, M' = F x d3, R' = d3 at 256 bits by a central difference with h = 1e-30
/// (truncation h^2 ~ 1e-60, rounding ~ eps |R| / (F h) ~ 1e-45).
TEST(ClosedForm, FrameEquationsHoldAt256Bits) {
  MpfrPrecisionGuard guard(256);
  std::mt19937 g(5);
  for (int i = 0; i < 10; ++i) {
    const RodParameters<double> pd = random_parameters(g);
    const RodParameters<Mpfr> p{Mpfr(pd.twist_ratio), Mpfr(pd.F), Mpfr(pd.Mz), Mpfr(pd.M3), Mpfr(pd.P),
                                Mpfr(pd.z0), Mpfr(pd.alpha0), Mpfr(pd.gamma0)};
    const ClosedFormRod<Mpfr> rod(p);
    const Mpfr s(7.3), h("1e-30");
    const RodState<Mpfr> a = rod.state(s - h), b = rod.state(s + h), c = rod.state(s);
    const Vec3<Mpfr> kappa = c.kappa[0] * c.d1 + c.kappa[1] * c.d2 + c.kappa[2] * c.d3;
    const Vec3<Mpfr> F(Mpfr(0), Mpfr(0), p.F);
    const auto err = [&](const Vec3<Mpfr>& num, const Vec3<Mpfr>& ana) {
      return to_double(Mpfr((num / (2 * h) - ana).norm()));
    };
    EXPECT_LT(err(b.d1 - a.d1, kappa.cross(c.d1)), 1e-40);
    EXPECT_LT(err(b.d2 - a.d2, kappa.cross(c.d2)), 1e-40);
    EXPECT_LT(err(b.d3 - a.d3, kappa.cross(c.d3)), 1e-40);
    EXPECT_LT(err(b.M - a.M, F.cross(c.d3)), 1e-40);
    EXPECT_LT(err(b.R - a.R, c.d3), 1e-40);
  }
}

/// alpha, gamma exactly (through Pi) and by quadrature of eqns 13, 14; R exactly and by
/// quadrature of d3. Long double, so that the quadrature is an independent check at 1e-15.
TEST(ClosedForm, QuadratureAndExactFormsAgree) {
  std::mt19937 g(3);
  for (int i = 0; i < 100; ++i) {
    const RodParameters<double> pd = random_parameters(g);
    const RodParameters<long double> p{pd.twist_ratio, pd.F, pd.Mz, pd.M3, pd.P, pd.z0, pd.alpha0, pd.gamma0};
    const ClosedFormRod<long double> rod(p);
    const long double s = 12.5L;
    const RodState<long double> st = rod.state(s);
    EXPECT_NEAR(static_cast<double>(st.alpha - rod.alpha_by_quadrature(s)), 0, 1e-15) << i;
    EXPECT_NEAR(static_cast<double>(st.gamma - rod.gamma_by_quadrature(s)), 0, 1e-15) << i;
    EXPECT_LT(static_cast<double>((st.R - rod.position_by_quadrature(s)).norm() / std::max(1.0L, st.R.norm())), 1e-14) << i;
  }
}

/// Hard cases of the closed form (near the separatrix, turning points, poles, long rods) against
/// rk8pd: each is compared along the whole rod.
struct HardCase {
  const char* name;
  RodParameters<double> p;
  double length;
  double tolerance;
};

class ClosedFormHardCase : public ::testing::TestWithParam<HardCase> {};

TEST_P(ClosedFormHardCase, AgreesWithRk8pd) {
  const HardCase& c = GetParam();
  const ClosedFormRod<double> rod(c.p);
  std::vector<double> s;
  for (int k = 1; k <= 40; ++k) s.push_back(c.length * k / 40);
  Rk8pdOptions o;
  o.rel_tol = 1e-13;
  o.abs_tol = 1e-15;
  const auto ys = integrate_rk8pd(ivp_start(rod.state(0.0)), Vec3<double>(0, 0, c.p.F), c.p.twist_ratio, s, o);
  double worst = 0;
  for (std::size_t k = 0; k < s.size(); ++k) worst = std::max(worst, state_difference(rod.state(s[k]), ys[k], c.p.twist_ratio));
  EXPECT_LT(worst, c.tolerance) << c.name << ": m1 = " << rod.roots().m1 << ", 1 - z2 = " << rod.roots().one_minus_z2
                                << ", 1 + z1 = " << rod.roots().one_plus_z1;
}

// Separatrix: Mz = M3 and (P^2 + M3^2)/2 = F at z0 = 0 puts z2 = z3 = 1 (k = 1) up to rounding.
// There the flow itself amplifies any difference like exp(lambda s) (lambda ~ 0.7; ~300 at L = 8),
// and the near-double root pair z2, z3 carries a relative error eps/m1 ~ 1e-8 (the cubic's own
// conditioning at m1 ~ 1e-8): together ~1e-6, which is what is asserted.
const double kSepF = 0.5, kSepM3 = 0.3;
const double kSepP = std::sqrt(2 * kSepF - kSepM3 * kSepM3);

INSTANTIATE_TEST_SUITE_P(
    HardCases, ClosedFormHardCase,
    ::testing::Values(
        HardCase{"paper example (m1 ~ 1e-2)", {0.8, 0.1047394998, -0.2618487496, -0.2583, -0.374, 0.0, 0, 0}, 10, 1e-10},
        HardCase{"near separatrix, k -> 1", {0.8, kSepF, kSepM3, kSepM3, kSepP * (1 + 1e-9), 0.0, 0.2, 0.1}, 8, 1e-6},
        HardCase{"separatrix to rounding", {0.8, kSepF, kSepM3, kSepM3, kSepP, 0.0, 0.2, 0.1}, 8, 1e-6},
        HardCase{"z2 -> 1, Mz = M3 (removable pole)", {0.7, 0.4, 0.5, 0.5, 0.3, 0.2, 0.1, 0.3}, 25, 1e-10},
        HardCase{"z1 -> -1, Mz = -M3 (removable pole)", {0.7, 0.4, 0.5, -0.5, 0.3, -0.2, 0.1, 0.3}, 25, 1e-10},
        HardCase{"near the pole z = 1, Mz - M3 = 1e-6", {0.9, 0.6, 0.400001, 0.4, 0.7, 0.5, 0, 0}, 25, 1e-9},
        HardCase{"near the pole z = -1, Mz + M3 = 1e-6", {0.9, 0.6, -0.399999, 0.4, 0.7, -0.5, 0, 0}, 25, 1e-9},
        HardCase{"turning point z0 = z2 (P = 0)", {0.8, 0.3, 0.2, -0.4, 0.0, 0.6, 0.5, -0.5}, 20, 1e-10},
        HardCase{"helix (roots nearly coincide)", {0.8, 0.25, 0.2, 0.5, 1e-9, 0.3, 0, 0}, 20, 1e-9},
        HardCase{"weak force F = 1e-6", {0.8, 1e-6, 0.3, 0.2, 0.5, 0.1, 0, 0}, 15, 1e-8},
        HardCase{"pure moment F = 0", {0.8, 0.0, 0.3, 0.2, 0.5, 0.1, 0.4, 0.2}, 15, 1e-10},
        HardCase{"d3 along F, z0 = 1", {0.8, 0.3, 0.4, 0.4, 0.6, 1.0, 0.2, 0.3}, 15, 1e-10},
        HardCase{"long rod, 100 periods", {0.8, 0.5, 0.1, 0.2, 0.9, 0.0, 0, 0}, 400, 1e-8}),
    [](const ::testing::TestParamInfo<HardCase>& info) { return "case" + std::to_string(info.index); });

/// Double against MPFR 256 at the random set: LRE >= 13 for every output on well-conditioned
/// sets (m1 >= 1e-3; 1 - z2, 1 + z1 >= 1e-2, away from the spikes of alpha near the poles;
/// L <= 20, F >= 0.05); R across Z is (M(0) - M(s))/F and is
/// measured against its condition number |M|/(F |R|).
TEST(ClosedForm, DoubleAgreesWithMpfr256) {
  MpfrPrecisionGuard guard(256);
  std::mt19937 g(99);
  int compared = 0;
  for (int i = 0; i < 300; ++i) {
    const RodParameters<double> pd = random_parameters(g);
    const ClosedFormRod<double> rd(pd);
    const CubicRoots<double>& r = rd.roots();
    if (r.m1 < 1e-3 || r.one_minus_z2 < 1e-2 || r.one_plus_z1 < 1e-2 || pd.F < 0.05) continue;
    const RodParameters<Mpfr> pm{Mpfr(pd.twist_ratio), Mpfr(pd.F), Mpfr(pd.Mz), Mpfr(pd.M3), Mpfr(pd.P),
                                 Mpfr(pd.z0), Mpfr(pd.alpha0), Mpfr(pd.gamma0)};
    const ClosedFormRod<Mpfr> rm(pm);
    for (double s : {3.0, 11.0, 20.0}) {
      const RodState<double> a = rd.state(s);
      const RodState<Mpfr> b = rm.state(Mpfr(s));
      double e = 0;
      const auto upd = [&](const Vec3<double>& x, const Vec3<Mpfr>& y, double scale) {
        for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(x[k] - to_double(y[k])) / scale);
      };
      upd(a.d1, b.d1, 1);
      upd(a.d2, b.d2, 1);
      upd(a.d3, b.d3, 1);
      upd(a.M, b.M, 1);
      upd(a.kappa, b.kappa, 1);
      // R across Z is (M(s) - M(0))/F: its condition number is |M|/(F |R|).
      upd(a.R, b.R, std::max(1.0, a.R.norm()) * std::max(1.0, a.M.norm() / (pd.F * std::max(1.0, a.R.norm()))));
      e = std::max({e, std::abs(a.alpha - to_double(b.alpha)) / std::max(1.0, std::abs(a.alpha)),
                    std::abs(a.gamma - to_double(b.gamma)) / std::max(1.0, std::abs(a.gamma)),
                    std::abs(a.z - to_double(b.z))});
      EXPECT_GE(-std::log10(std::max(e, 1e-300)), 13.0) << "set " << i << " s " << s;
    }
    ++compared;
  }
  EXPECT_GT(compared, 100);
}

/// MPFR at p bits against 2p bits: >= p - 20 bits (p = 128, 256, 1024).
TEST(ClosedForm, MpfrPrecisionAgreesWithTwicePrecision) {
  for (int bits : {128, 256, 1024}) {
    std::vector<Mpfr> low;
    const auto run = [&](int b) {
      MpfrPrecisionGuard guard(b);
      const RodParameters<Mpfr> p{Mpfr("0.8"), Mpfr("0.1047394998"), Mpfr("-0.2618487496"), Mpfr("-0.2583"),
                                  Mpfr("-0.374"), Mpfr(0), Mpfr(0), Mpfr(0)};
      const RodState<Mpfr> st = ClosedFormRod<Mpfr>(p).state(Mpfr(10));
      return std::vector<Mpfr>{st.alpha, st.gamma, st.z, st.R[0], st.R[1], st.R[2], st.M[0], st.M[1], st.d1[0], st.d2[2]};
    };
    low = run(bits);
    const std::vector<Mpfr> high = run(2 * bits);
    MpfrPrecisionGuard guard(2 * bits);
    for (std::size_t k = 0; k < low.size(); ++k) {
      const Mpfr diff = abs(Mpfr(low[k]) - high[k]) / std::max<Mpfr>(Mpfr(1), abs(high[k]));
      const double lost_bits = diff == 0 ? 0.0 : bits + to_double(Mpfr(log2(diff)));
      EXPECT_LE(lost_bits, 20.0) << "p = " << bits << ", output " << k;
    }
  }
}

/// The fast MPFR engine (theta series, Arb's elementary functions) against the Carlson path, both
/// at p bits against the Carlson path at 2p bits, over the random set (s = 10, 0.37, -3, 57): z,
/// the angles, the frame and M within 128 (1 + lambda |s|) eps, and the worst of the fast engine
/// within 1.25 times the Carlson path's + 4 (R across Z is left out: (M(0) - M(s))/F amplifies
/// both alike by |M| / (F s)). These rods take the theta series (checked: 60 of 60).
TEST(ClosedForm, FastMpfrEngineAgreesWithTheCarlsonPath) {
  for (const int bits : {128, 256}) {
    std::mt19937 g(4242);
    double worst_fast = 0, worst_carlson = 0;
    int with_theta = 0;
    for (int i = 0; i < 60; ++i) {
      const RodParameters<double> pd = random_parameters(g);
      const auto parameters = [&] {
        return RodParameters<Mpfr>{Mpfr(pd.twist_ratio), Mpfr(pd.F), Mpfr(pd.Mz), Mpfr(pd.M3), Mpfr(pd.P),
                                   Mpfr(pd.z0), Mpfr(pd.alpha0), Mpfr(pd.gamma0)};
      };
      const auto outputs = [](const RodState<Mpfr>& st) {
        return std::vector<Mpfr>{st.z,     st.alpha,  st.gamma,  st.beta,   st.d1[0], st.d1[1], st.d1[2],
                                 st.d2[0], st.d2[1],  st.d2[2],  st.M[0],   st.M[1],  st.M[2]};
      };
      for (const double s : {10.0, 0.37, -3.0, 57.0}) {
        std::vector<Mpfr> reference, fast, carlson;
        double scale = 1;
        {
          MpfrPrecisionGuard guard(2 * bits);
          MpfrEngineGuard engine(MpfrEngine::carlson);
          const ClosedFormRod<Mpfr> rod(parameters());
          reference = outputs(rod.state(Mpfr(s)));
          scale = 1 + std::abs(to_double(rod.lambda()) * s);
        }
        MpfrPrecisionGuard guard(bits);
        {
          MpfrEngineGuard engine(MpfrEngine::carlson);
          carlson = outputs(ClosedFormRod<Mpfr>(parameters()).state(Mpfr(s)));
        }
        {
          const ClosedFormRod<Mpfr> rod(parameters());  // the default engine: fast
          fast = outputs(rod.state(Mpfr(s)));
          if (s == 10.0 && rod.theta_series()) ++with_theta;
        }
        const double eps = to_double(ScalarTraits<Mpfr>::epsilon());
        MpfrPrecisionGuard wide(2 * bits);
        for (std::size_t k = 0; k < reference.size(); ++k) {
          const double e_fast = to_double(Mpfr(abs(Mpfr(fast[k] - reference[k])))) / eps / scale;
          const double e_carlson = to_double(Mpfr(abs(Mpfr(carlson[k] - reference[k])))) / eps / scale;
          worst_fast = std::max(worst_fast, e_fast);
          worst_carlson = std::max(worst_carlson, e_carlson);
          EXPECT_LE(e_fast, 128) << "p = " << bits << ", set " << i << ", s = " << s << ", output " << k;
        }
      }
    }
    std::printf("[ engines  ] %d bits: worst fast %.3g, Carlson %.3g eps (1 + lambda |s|); theta series on %d of 60\n",
                bits, worst_fast, worst_carlson, with_theta);
    EXPECT_GE(with_theta, 50);
    EXPECT_LE(worst_fast, 1.25 * worst_carlson + 4) << "p = " << bits;
  }
}

/// MPFR closed form against the MPFR Taylor integration at 256 bits: 1e-70.
TEST(ClosedForm, AgreesWithTaylorIntegrationAt256Bits) {
  MpfrPrecisionGuard guard(256);
  const RodParameters<Mpfr> p{Mpfr("0.8"), Mpfr("0.1047394998"), Mpfr("-0.2618487496"), Mpfr("-0.2583"),
                              Mpfr("-0.374"), Mpfr(0), Mpfr(0), Mpfr(0)};
  const ClosedFormRod<Mpfr> rod(p);
  TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), p.F), p.twist_ratio);
  const std::vector<Mpfr> s{Mpfr(2.5), Mpfr(5), Mpfr(10)};
  const auto ys = ivp.integrate(ivp_start(rod.state(Mpfr(0))), s);
  for (std::size_t k = 0; k < s.size(); ++k) EXPECT_LT(state_difference(rod.state(s[k]), ys[k], p.twist_ratio), 1e-70);
}

/// Bad parameter sets raise InvalidInput naming the parameter, never a NaN. (z0 outside [z1, z2]
/// cannot be posed: the roots are found around z0, which Q(z0) = (1 - z0^2) P^2 >= 0 puts between
/// z1 and z2; |z0| > 1 is the bad case left.)
TEST(ClosedForm, BadParametersNameTheField) {
  const RodParameters<double> good{0.8, 0.1, -0.26, -0.25, -0.37, 0.0, 0, 0};
  const auto field_of = [](RodParameters<double> p) {
    try {
      ClosedFormRod<double> rod(p);
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return std::string("none");
  };
  auto p = good;
  p.twist_ratio = 0;
  EXPECT_EQ(field_of(p), "twist_ratio");
  p = good;
  p.F = -1;
  EXPECT_EQ(field_of(p), "F");
  p = good;
  p.z0 = 1.5;
  EXPECT_EQ(field_of(p), "z0");
  p = good;
  p.M3 = std::nan("");
  EXPECT_EQ(field_of(p), "M3");
  p = good;
  p.P = INFINITY;
  EXPECT_EQ(field_of(p), "P");
  p = good;
  p.z0 = 1;  // d3 along Z needs Mz = M3
  EXPECT_EQ(field_of(p), "Mz");
  EXPECT_THROW(ClosedFormRod<double>(good).state(std::nan("")), InvalidInput);
}

/// What the closed_form fuzzer found (tests/fuzz/regressions/closed_form): parameters or an s
/// whose terms over- or underflow double are refused with the field named, never a NaN state,
/// an undefined period count or a million-step integration.
TEST(ClosedForm, FuzzFindingsAreRefused) {
  const auto field_of = [](const RodParameters<double>& p, double s) {
    try {
      const RodState<double> st = ClosedFormRod<double>(p).state(s);
      return std::string(std::isfinite(st.R[0]) && std::isfinite(st.gamma) ? "finite" : "NaN");
    } catch (const InvalidInput& e) {
      return e.field();
    }
  };
  const RodParameters<double> paper{0.8, 0.1047394998, -0.2618487496, -0.2583, -0.374, 0, 0, 0};
  EXPECT_EQ(field_of(paper, 10), "finite");
  // s = -2e29: u / 2K beyond 2^63 would overflow lround's period count (UB); beyond 2^52 periods
  // no digit of the phase is left.
  EXPECT_EQ(field_of(paper, -1.9807070851711575e+29), "s");
  EXPECT_EQ(field_of(paper, 1e13), "finite");  // ~10^12 periods: still below K / eps
  // The rod refused ("integrals") or its state at s ("s"), whichever sees the overflow first.
  const auto refused = [&](const RodParameters<double>& p, double s) {
    const std::string field = field_of(p, s);
    return field == "integrals" || field == "s";
  };
  // Integrals far from 1 (the closed form brings them near 1 by a power of two, test_extremes),
  // where domain_error, runtime_error or -inf could come out: each is answered (a finite state;
  // at s = 0 the rod's own start, R = 0) or refused naming the field, never a NaN.
  const auto answered_or_refused = [&](const RodParameters<double>& p, double s) {
    const std::string field = field_of(p, s);
    if (field == "finite" && s == 0) return ClosedFormRod<double>(p).state(0).R.norm() == 0;
    return field == "finite" || field == "integrals" || field == "s";
  };
  // F = 1.2e-307 (M = P = 0): m + m1 != 1 after underflow (EllipticModulus's domain_error).
  EXPECT_TRUE(answered_or_refused({0.8, 1.2371057213751297e-307, 0, 0, 0, 0, 0, 0}, 0));
  // b = 4.9e-310: gamma' = (1/b - 1) M3 overflows (gamma would be -inf).
  EXPECT_TRUE(refused({4.9274961795422707e-310, 0.0468, -0.33, -0.1988, -0.9256, 0.9112, -1.556, -2.026}, 0.5));
  // Mz = 1.2e29 with F = 0.13 (weak force): the Taylor series overflows (a runtime_error).
  EXPECT_TRUE(answered_or_refused({0.836, 0.1311, 1.2474440969905429e+29, 4.9e-304, 0, 0, 0, 0}, 0));
  // Mz = -1.4e292: the roots overflow (EllipticModulus's domain_error).
  EXPECT_TRUE(answered_or_refused({0.559, 0.924, -1.3686882761689551e+292, -486539264, 0, 0, 0, 0}, 0));
  // Weak force far along s: past kWeakForceSteps Taylor steps, refused instead of ~1e6 steps.
  // (F s 1000 < |M|: the weak-force regime; ~5 |M| s = 5e6 steps would be needed.)
  EXPECT_EQ(field_of({0.8, 1e-12, 1, 0.5, 0, 0, 0, 0}, 1e6), "s");
}

}  // namespace
}  // namespace kirchhoff
