// The Kirchhoff initial-value integrators: rk8pd (double, GSL) and the Taylor series (any T).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/shooting.hpp"

namespace kirchhoff {
namespace {

/// Initial data drawn in double (so every precision starts from the same numbers); the frame is a
/// rotation built at the working precision from a random quaternion.
struct RawCase {
  double q[4], R[3], M[3], F[3], b;
};

std::vector<RawCase> random_cases(int count, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1), ub(0.5, 1);
  std::vector<RawCase> cases(count);
  for (RawCase& c : cases) {
    for (double& x : c.q) x = u(gen);
    for (double& x : c.R) x = u(gen);
    for (double& x : c.M) x = u(gen);
    for (double& x : c.F) x = u(gen);
    c.b = ub(gen);
  }
  return cases;
}

template <class T>
struct Case {
  RodIvpState<T> y0;
  Vec3<T> F;
  T b;
};

template <class T>
Case<T> make_case(const RawCase& raw) {
  using std::sqrt;
  T q[4];
  for (int i = 0; i < 4; ++i) q[i] = T(raw.q[i]);
  const T norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (T& x : q) x /= norm;
  const T &w = q[0], &x = q[1], &y = q[2], &z = q[3];
  Case<T> c;
  c.y0.d1 = Vec3<T>(1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y));
  c.y0.d2 = Vec3<T>(2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x));
  c.y0.d3 = Vec3<T>(2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y));
  for (int i = 0; i < 3; ++i) {
    c.y0.R[i] = T(raw.R[i]);
    c.y0.M[i] = T(raw.M[i]);
    c.F[i] = T(raw.F[i]);
  }
  c.b = T(raw.b);
  return c;
}

template <class T>
std::vector<T> uniform_grid(double length, int intervals) {
  std::vector<T> s;
  for (int i = 0; i <= intervals; ++i) s.push_back(T(length) * i / intervals);
  return s;
}

template <class To, class From>
RodIvpState<To> convert(const RodIvpState<From>& y) {
  RodIvpState<To> out;
  for (int i = 0; i < 5; ++i)
    for (int a = 0; a < 3; ++a) detail::block(out, i)[a] = static_cast<To>(detail::block(y, i)[a]);
  return out;
}

/// Distance of a from the reference b, relative per vector: max over R, d1, d2, d3, M of
/// |a - b|_inf / max(1, |b|_inf).
template <class T>
T relative_distance(const RodIvpState<T>& a, const RodIvpState<T>& b) {
  T d(0);
  for (int i = 0; i < 5; ++i) {
    const Vec3<T>& ref = detail::block(b, i);
    const T scale = std::max<T>(T(1), ref.cwiseAbs().maxCoeff());
    d = std::max<T>(d, (detail::block(a, i) - ref).cwiseAbs().maxCoeff() / scale);
  }
  return d;
}

template <class T>
T max_relative_distance(const std::vector<RodIvpState<T>>& a, const std::vector<RodIvpState<T>>& b) {
  EXPECT_EQ(a.size(), b.size());
  T d(0);
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) d = std::max<T>(d, relative_distance(a[k], b[k]));
  return d;
}

/// The exact solution for F = 0: M constant, the frame turns about M at rate |M| and about d3 at
/// rate c = (1/b - 1) M3: (d1 d2 d3)(s) = A(s) (d1 d2 d3)(0) B(s), A = rotation by |M| s about M,
/// B = rotation by c s about the body axis 3.
template <class T>
RodIvpState<T> force_free_exact(const RodIvpState<T>& y0, const T& b, const T& s) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T omega = sqrt(y0.M.squaredNorm());
  const Vec3<T> n = y0.M / omega;
  const T c = (1 / b - 1) * y0.M.dot(y0.d3);
  const T co = cos(omega * s), si = sin(omega * s);
  auto A = [&](const Vec3<T>& v) -> Vec3<T> { return co * v + si * n.cross(v) + ((1 - co) * n.dot(v)) * n; };
  const T cb = cos(c * s), sb = sin(c * s);
  RodIvpState<T> y;
  y.d1 = A(cb * y0.d1 + sb * y0.d2);
  y.d2 = A(cb * y0.d2 - sb * y0.d1);
  y.d3 = A(y0.d3);
  y.M = y0.M;
  const T p = n.dot(y0.d3);
  const Vec3<T> q = y0.d3 - p * n;
  y.R = y0.R + (p * s) * n + (si / omega) * q + ((1 - co) / omega) * n.cross(q);
  return y;
}

double log2_of(double x) { return x > 0 ? std::log2(x) : -1e9; }

TEST(IvpState, PackUnpackRoundTrip) {
  const Case<double> c = make_case<double>(random_cases(1, 1)[0]);
  const auto flat = pack_state(c.y0);
  EXPECT_EQ(flat[0], c.y0.R[0]);
  EXPECT_EQ(flat[9 + 2], c.y0.d3[2]);
  EXPECT_EQ(flat[14], c.y0.M[2]);
  EXPECT_EQ(relative_distance(unpack_state(flat), c.y0), 0.0);
}

TEST(TaylorIvp, FirstCoefficientIsTheRightHandSide) {
  const Case<double> c = make_case<double>(random_cases(1, 2)[0]);
  TaylorIvp<double> ivp(c.F, c.b);
  std::vector<RodIvpState<double>> coef(ivp.order() + 1);
  ivp.coefficients(c.y0, coef);
  RodIvpState<double> dy;
  kirchhoff_rhs(c.y0, c.F, c.b, dy);
  EXPECT_LT(relative_distance(coef[1], dy), 8 * ScalarTraits<double>::epsilon());
  EXPECT_EQ(ivp.order(), 21);
}

TEST(Rk8pd, KeepsInvariantsOnRandomData) {
  const std::vector<double> s = uniform_grid<double>(10, 40);
  double worst_frame = 0, worst_moment = 0, worst_m3 = 0, worst_h = 0;
  for (const RawCase& raw : random_cases(6, 20240601)) {
    const Case<double> c = make_case<double>(raw);
    Rk8pdStats stats;
    const auto ys = integrate_rk8pd(c.y0, c.F, c.b, s, {}, &stats);
    ASSERT_EQ(ys.size(), s.size());
    EXPECT_GT(stats.rhs_evaluations, 13 * stats.steps - 1);
    const RodInvariants<double> i0 = rod_invariants(c.y0, c.F, c.b);
    for (const auto& y : ys) {
      const RodInvariants<double> i = rod_invariants(y, c.F, c.b);
      worst_frame = std::max(worst_frame, i.frame_defect);
      worst_moment = std::max(worst_moment, (i.moment_about_origin - i0.moment_about_origin).cwiseAbs().maxCoeff() /
                                                std::max(1.0, i0.moment_about_origin.cwiseAbs().maxCoeff()));
      worst_m3 = std::max(worst_m3, std::abs(i.M3 - i0.M3));
      worst_h = std::max(worst_h, std::abs(i.H - i0.H) / std::max(1.0, std::abs(i0.H)));
    }
  }
  std::cout << "rk8pd (rel 1e-12) invariant drift over L = 10: frame " << worst_frame << ", M + R x F "
            << worst_moment << ", M3 " << worst_m3 << ", H " << worst_h << "\n";
  EXPECT_LT(worst_frame, 1e-11);
  EXPECT_LT(worst_moment, 1e-11);
  EXPECT_LT(worst_m3, 1e-11);
  EXPECT_LT(worst_h, 1e-11);
}

TEST(Rk8pd, ForceFreeHelixMatchesExactRotation) {
  const std::vector<double> s = uniform_grid<double>(20, 40);
  for (const RawCase& raw : random_cases(3, 7)) {
    Case<double> c = make_case<double>(raw);
    c.F.setZero();
    const auto ys = integrate_rk8pd(c.y0, c.F, c.b, s, {1e-13, 1e-15});
    double worst = 0;
    for (std::size_t k = 0; k < s.size(); ++k)
      worst = std::max(worst, relative_distance(ys[k], force_free_exact(c.y0, c.b, s[k])));
    EXPECT_LT(worst, 1e-11);
    // The helix axis: d3 turns about M, so d3 . M is constant.
    EXPECT_NEAR(ys.back().d3.dot(c.y0.M), c.y0.d3.dot(c.y0.M), 1e-12);
  }
}

TEST(TaylorIvp, ForceFreeHelixMatchesExactRotationAt256Bits) {
  MpfrPrecisionGuard guard(256);
  const Mpfr eps = ScalarTraits<Mpfr>::epsilon();
  const std::vector<Mpfr> s = uniform_grid<Mpfr>(20, 10);
  Case<Mpfr> c = make_case<Mpfr>(random_cases(1, 7)[0]);
  c.F.setZero();
  // The exact formula holds for an orthonormal frame; the only exact ones in binary are signed
  // permutations. M stays random, so the helix is still a general one.
  c.y0.d1 = Vec3<Mpfr>(0, 1, 0);
  c.y0.d2 = Vec3<Mpfr>(0, 0, 1);
  c.y0.d3 = Vec3<Mpfr>(1, 0, 0);
  TaylorIvp<Mpfr> ivp(c.F, c.b);
  const auto ys = ivp.integrate(c.y0, s);
  Mpfr worst(0);
  {
    MpfrPrecisionGuard exact_precision(512);  // the exact solution of the same (256-bit) data
    for (std::size_t k = 0; k < s.size(); ++k)
      worst = std::max(worst, relative_distance(ys[k], force_free_exact(c.y0, c.b, s[k])));
  }
  std::cout << "Taylor 256 bits, F = 0, L = 20: error " << to_double(worst / eps) << " eps in "
            << ivp.stats().steps << " steps of order " << ivp.stats().order << "\n";
  EXPECT_LT(worst, 4 * eps);
}

/// The Taylor integrator in every plain scalar type on the exact helix (signed-permutation frame,
/// random M, F = 0), reference at twice the precision (>= 512 bits); error in eps of that type, at most `limit`.
template <class T>
void check_force_free_helix(double length, double limit, const char* name) {
  Case<double> cd = make_case<double>(random_cases(1, 11)[0]);
  cd.F.setZero();
  cd.y0.d1 = Vec3<double>(0, 0, 1);
  cd.y0.d2 = Vec3<double>(1, 0, 0);
  cd.y0.d3 = Vec3<double>(0, 1, 0);
  const Case<T> c{convert<T>(cd.y0), cd.F.cast<T>(), T(cd.b)};
  TaylorIvp<T> ivp(c.F, c.b);
  const std::vector<T> s = uniform_grid<T>(length, 5);
  const auto ys = ivp.integrate(c.y0, s);
  const double eps = to_double(ScalarTraits<T>::epsilon());
  MpfrPrecisionGuard guard(std::max(512, 2 * ScalarTraits<T>::bits()));
  const Case<Mpfr> cm{convert<Mpfr>(cd.y0), cd.F.cast<Mpfr>(), Mpfr(cd.b)};
  double worst = 0;
  for (std::size_t k = 0; k < s.size(); ++k)
    worst = std::max(worst, to_double(relative_distance(convert<Mpfr>(ys[k]),
                                                        force_free_exact(cm.y0, cm.b, Mpfr(s[k])))));
  std::cout << "Taylor " << name << ", F = 0, L = " << length << ": " << worst / eps << " eps, order "
            << ivp.stats().order << ", " << ivp.stats().steps << " steps\n";
  EXPECT_LT(worst, limit * eps) << name;
}

TEST(TaylorIvp, ForceFreeHelixInEveryScalarType) {
  check_force_free_helix<double>(10, 100, "double");
  check_force_free_helix<long double>(10, 100, "long double");
  check_force_free_helix<Binary128>(10, 100, "binary128");
  MpfrPrecisionGuard guard(1024);
  check_force_free_helix<Mpfr>(2, 4, "mpfr 1024 bits");
}

TEST(Rk8pd, ThrowsOnGslFailureAndBadArguments) {
  const Case<double> c = make_case<double>(random_cases(1, 3)[0]);
  Rk8pdOptions opt;
  opt.max_steps = 2;
  EXPECT_THROW(integrate_rk8pd(c.y0, c.F, c.b, {0.0, 50.0}, opt), std::runtime_error);
  EXPECT_THROW(integrate_rk8pd(c.y0, c.F, c.b, {1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(integrate_rk8pd(c.y0, c.F, -1.0, {1.0}), std::invalid_argument);
  EXPECT_THROW(TaylorIvp<double>(c.F, 0.0), std::invalid_argument);
  TaylorIvp<double> ivp(c.F, c.b);
  EXPECT_THROW(ivp.integrate(c.y0, {-1.0}), std::invalid_argument);
  EXPECT_TRUE(ivp.integrate(c.y0, {}).empty());
}

/// rk8pd and the Taylor series in double against the Taylor series at 256 bits, all from the same
/// (double) initial data.
TEST(TaylorIvp, Mpfr256AgreesWithRk8pdAndDoubleTaylor) {
  MpfrPrecisionGuard guard(256);
  const std::vector<double> s = uniform_grid<double>(10, 20);
  const std::vector<Mpfr> s_mp = uniform_grid<Mpfr>(10, 20);
  double worst_rk8pd = 0, worst_taylor = 0;
  for (const RawCase& raw : random_cases(3, 99)) {
    const Case<double> c = make_case<double>(raw);
    const auto yr = integrate_rk8pd(c.y0, c.F, c.b, s, {1e-13, 1e-15});
    const auto yt = integrate_taylor(c.y0, c.F, c.b, s);
    const auto ym = integrate_taylor(convert<Mpfr>(c.y0), Vec3<Mpfr>(c.F.cast<Mpfr>()), Mpfr(c.b), s_mp);
    std::vector<RodIvpState<double>> ref;
    for (const auto& y : ym) ref.push_back(convert<double>(y));
    worst_rk8pd = std::max(worst_rk8pd, max_relative_distance(yr, ref));
    worst_taylor = std::max(worst_taylor, max_relative_distance(yt, ref));
  }
  const double eps = ScalarTraits<double>::epsilon();
  std::cout << "against Taylor 256 bits, L = 10: rk8pd (rel 1e-13) " << worst_rk8pd << ", Taylor double "
            << worst_taylor / eps << " eps\n";
  EXPECT_LT(worst_rk8pd, 1e-11);
  EXPECT_LT(worst_taylor, 500 * eps);
}

TEST(TaylorIvp, DoubleAgreesWithRk8pd) {
  const std::vector<double> s = uniform_grid<double>(10, 20);
  double worst = 0;
  for (const RawCase& raw : random_cases(4, 5)) {
    const Case<double> c = make_case<double>(raw);
    const auto yr = integrate_rk8pd(c.y0, c.F, c.b, s, {1e-13, 1e-15});
    const auto yt = integrate_taylor(c.y0, c.F, c.b, s);
    worst = std::max(worst, max_relative_distance(yt, yr));
  }
  std::cout << "Taylor double against rk8pd (rel 1e-13), L = 10: " << worst << "\n";
  EXPECT_LT(worst, 1e-11);
}

/// Bits (relative) in which Taylor at 128 bits agrees with Taylor at 256 bits from the same
/// (128-bit) initial data, over [0, length]; the worst H drift at 256 bits goes to h_drift.
double taylor_128_against_256_bits(const std::vector<RawCase>& raws, double length, double& h_drift) {
  std::vector<Case<Mpfr>> cases;
  std::vector<std::vector<RodIvpState<Mpfr>>> lo;
  {
    MpfrPrecisionGuard guard(128);
    for (const RawCase& raw : raws) {
      cases.push_back(make_case<Mpfr>(raw));
      lo.push_back(integrate_taylor(cases.back().y0, cases.back().F, cases.back().b, uniform_grid<Mpfr>(length, 20)));
    }
  }
  MpfrPrecisionGuard guard(256);
  double bits = 1e9;
  h_drift = 0;
  for (std::size_t i = 0; i < raws.size(); ++i) {
    const Case<Mpfr>& c = cases[i];  // 128-bit numbers; the integrator rounds them to 256 exactly
    const auto hi = integrate_taylor(c.y0, c.F, c.b, uniform_grid<Mpfr>(length, 20));
    bits = std::min(bits, -log2_of(to_double(max_relative_distance(lo[i], hi))));
    const Mpfr h0 = rod_invariants(hi.front(), c.F, c.b).H;
    for (const auto& y : hi) h_drift = std::max(h_drift, to_double(abs(rod_invariants(y, c.F, c.b).H - h0)));
  }
  return bits;
}

/// Taylor at 128 bits against 256 bits on the same data: at least `min_bits` agree, and H drifts
/// by less than 2^max_drift_exponent at 256 bits.
void expect_taylor_128_reaches(int cases, unsigned seed, double length, double min_bits, int max_drift_exponent) {
  double h_drift = 0;
  const double bits = taylor_128_against_256_bits(random_cases(cases, seed), length, h_drift);
  std::cout << "Taylor 128 bits against 256 bits, L = " << length << ": " << bits
            << " bits agree; H drift at 256 bits: 2^" << log2_of(h_drift) << "\n";
  EXPECT_GE(bits, min_bits);
  EXPECT_LT(h_drift, std::ldexp(1.0, max_drift_exponent));
}

TEST(TaylorIvp, Mpfr128ReachesItsPrecision) { expect_taylor_128_reaches(3, 31415, 10, 126, -248); }

TEST(TaylorIvp, Mpfr128ReachesItsPrecisionOnALongRod) { expect_taylor_128_reaches(1, 2718, 100, 125, -245); }

}  // namespace
}  // namespace kirchhoff
