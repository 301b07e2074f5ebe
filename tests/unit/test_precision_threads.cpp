// Precision as a property of the call: the Mpfr working precision is per
// thread and in bits, every new number and every result is at it, and solves and closed-form
// evaluations at 128, 256 and 512 bits running at once in threads give the same bits as alone.

#include <gtest/gtest.h>

#include <mpfr.h>

#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff {
namespace {

long precision_of(const Mpfr& x) { return static_cast<long>(mpfr_get_prec(x.backend().data())); }

/// Same precision and the same value bit for bit (NaN equal to NaN, signed zeros distinguished).
::testing::AssertionResult identical(const Mpfr& a, const Mpfr& b) {
  const mpfr_srcptr x = a.backend().data(), y = b.backend().data();
  const bool same_value = (mpfr_nan_p(x) && mpfr_nan_p(y)) ||
                          (mpfr_equal_p(x, y) && mpfr_signbit(x) == mpfr_signbit(y));
  if (mpfr_get_prec(x) == mpfr_get_prec(y) && same_value) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << to_decimal_string(a) << " (" << mpfr_get_prec(x) << " bits) vs "
                                       << to_decimal_string(b) << " (" << mpfr_get_prec(y) << " bits)";
}

/// Runs every task in a thread of its own, all released at once (so that they overlap).
void run_concurrently(const std::vector<std::function<void()>>& tasks) {
  std::mutex mutex;
  std::condition_variable go;
  bool released = false;
  std::vector<std::thread> threads;
  for (const auto& task : tasks)
    threads.emplace_back([&, task] {
      {
        std::unique_lock<std::mutex> lock(mutex);
        go.wait(lock, [&] { return released; });
      }
      task();
    });
  {
    std::lock_guard<std::mutex> lock(mutex);
    released = true;
    go.notify_all();
  }
  for (std::thread& t : threads) t.join();
}

TEST(MpfrPrecision, ThreadStateIsThreadLocalInThisMpfrBuild) {
  // MPFR's exponent range, flags and constant caches are per thread only in a TLS build.
  EXPECT_NE(mpfr_buildopt_tls_p(), 0);
}

TEST(MpfrPrecision, NewNumbersTakeTheGuardsBitsExactly) {
  for (int bits : {2, 53, 100, 127, 256, 257, 1000}) {
    MpfrPrecisionGuard guard(bits);
    EXPECT_EQ(mpfr_working_bits(), bits);
    EXPECT_EQ(ScalarTraits<Mpfr>::bits(), bits);
    EXPECT_EQ(precision_of(Mpfr()), bits);
    EXPECT_EQ(precision_of(Mpfr(3)), bits);
    EXPECT_EQ(precision_of(Mpfr(0.1)), bits);
    EXPECT_EQ(precision_of(Mpfr(0.1L)), bits);
    EXPECT_EQ(precision_of(Mpfr("0.1")), bits);
    EXPECT_EQ(precision_of(to_scalar<Mpfr>(Decimal("0.1", 0.1))), bits);
    EXPECT_EQ(precision_of(ScalarTraits<Mpfr>::epsilon()), bits);
    EXPECT_EQ(precision_of(ScalarTraits<Mpfr>::pi()), bits);
    // epsilon is 2^(1 - bits) exactly
    Mpfr two_to(1);
    mpfr_mul_2si(two_to.backend().data(), two_to.backend().data(), 1 - bits, MPFR_RNDN);
    EXPECT_TRUE(identical(ScalarTraits<Mpfr>::epsilon(), two_to));
    EXPECT_TRUE(identical(Eigen::NumTraits<Mpfr>::epsilon(), two_to));
    // pi is MPFR's, correctly rounded at the working precision, by either route
    mpfr_t pi;
    mpfr_init2(pi, bits);
    mpfr_const_pi(pi, MPFR_RNDN);
    EXPECT_TRUE(mpfr_equal_p(ScalarTraits<Mpfr>::pi().backend().data(), pi));
#ifndef __clang__  // Boost 1.74's constants of Mpfr do not compile under clang with its float128
                   // switch (the sanitizer build): checked in the gcc build
    EXPECT_TRUE(identical(boost::math::constants::pi<Mpfr>(), ScalarTraits<Mpfr>::pi()));
#endif
    // decimal text is correctly rounded (mpfr_set_str)
    mpfr_t tenth;
    mpfr_init2(tenth, bits);
    mpfr_set_str(tenth, "0.1", 10, MPFR_RNDN);
    EXPECT_TRUE(mpfr_equal_p(Mpfr("0.1").backend().data(), tenth));
    mpfr_clear(tenth);
    mpfr_clear(pi);
  }
}

TEST(MpfrPrecision, A256BitNumberIs256BitsNot257) {
  MpfrPrecisionGuard guard(256);
  const Mpfr x("1.5");
  EXPECT_EQ(mpfr_get_prec(x.backend().data()), 256);
  EXPECT_EQ(precision_of(sqrt(x)), 256);
  EXPECT_EQ(precision_of(x * x + 1), 256);
}

TEST(MpfrPrecision, ResultsTakeTheWorkingPrecisionNotTheLargestOperand) {
  Mpfr a, b, third;
  {
    MpfrPrecisionGuard high(512);
    a = Mpfr(1) / 3;
    third = a;
  }
  {
    MpfrPrecisionGuard low(256);
    b = Mpfr(2) / 3;
  }
  ASSERT_EQ(precision_of(a), 512);
  ASSERT_EQ(precision_of(b), 256);
  MpfrPrecisionGuard guard(256);
  // the exact sum rounded once to 256 bits
  mpfr_t expected;
  mpfr_init2(expected, 256);
  mpfr_add(expected, a.backend().data(), b.backend().data(), MPFR_RNDN);
  const Mpfr sum = a + b;
  EXPECT_EQ(precision_of(sum), 256);
  EXPECT_TRUE(mpfr_equal_p(sum.backend().data(), expected));
  EXPECT_EQ(precision_of(b + a), 256);
  EXPECT_EQ(precision_of(Mpfr(a) + b), 256);  // the rvalue overloads as well
  EXPECT_EQ(precision_of(a * b), 256);
  EXPECT_EQ(precision_of(a / 7), 256);
  EXPECT_EQ(precision_of(2.5 - a), 256);
  EXPECT_EQ(precision_of(-a), 256);
  EXPECT_EQ(precision_of(abs(a)), 256);
  EXPECT_EQ(precision_of(sqrt(a)), 256);
  EXPECT_EQ(precision_of(sin(a)), 256);
  EXPECT_EQ(precision_of(atan2(a, b)), 256);
  EXPECT_EQ(precision_of(pow(a, b)), 256);
  EXPECT_EQ(precision_of(log1p(a)), 256);
  EXPECT_EQ(precision_of(ldexp(a, 3)), 256);
  Mpfr c = a;  // a copy keeps the source's precision
  EXPECT_EQ(precision_of(c), 512);
  c += b;  // a compound assignment is a result: the working precision
  EXPECT_EQ(precision_of(c), 256);
  EXPECT_TRUE(mpfr_equal_p(c.backend().data(), expected));
  EXPECT_EQ(precision_of(at_working_precision(third)), 256);
  EXPECT_EQ(precision_of(third), 512);
  mpfr_clear(expected);
  // Eigen arithmetic on mixed-precision entries
  const Vec3<Mpfr> u(a, b, Mpfr(1)), v(b, a, Mpfr(2));
  EXPECT_EQ(precision_of(u.dot(v)), 256);
  EXPECT_EQ(precision_of(u.cross(v)[2]), 256);
  EXPECT_EQ(precision_of(u.norm()), 256);
}

TEST(MpfrPrecision, AGuardChangesOnlyItsOwnThread) {
  MpfrPrecisionGuard main_guard(200);
  std::mutex mutex;
  std::condition_variable cv;
  int stage = 0;
  int fresh_thread_bits = 0, other_thread_bits = 0;
  long other_thread_number = 0;
  std::thread other([&] {
    fresh_thread_bits = mpfr_working_bits();  // a new thread starts at the default
    MpfrPrecisionGuard guard(512);
    {
      std::lock_guard<std::mutex> lock(mutex);
      stage = 1;
      cv.notify_all();
    }
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return stage == 2; });
    other_thread_bits = mpfr_working_bits();
    other_thread_number = precision_of(Mpfr(1) / 3);
  });
  {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return stage == 1; });
    // the other thread holds a 512-bit guard now
    EXPECT_EQ(mpfr_working_bits(), 200);
    EXPECT_EQ(precision_of(Mpfr(1) / 3), 200);
    {
      MpfrPrecisionGuard inner(64);
      EXPECT_EQ(precision_of(Mpfr(1) / 3), 64);
    }
    EXPECT_EQ(mpfr_working_bits(), 200);
    stage = 2;
    cv.notify_all();
  }
  other.join();
  EXPECT_EQ(fresh_thread_bits, kMpfrDefaultBits);
  EXPECT_EQ(other_thread_bits, 512);
  EXPECT_EQ(other_thread_number, 512);
  EXPECT_EQ(mpfr_working_bits(), 200);
}

TEST(MpfrPrecision, TheGuardRejectsImpossiblePrecisions) {
  EXPECT_THROW(MpfrPrecisionGuard(0), std::invalid_argument);
  EXPECT_THROW(MpfrPrecisionGuard(-5), std::invalid_argument);
  EXPECT_EQ(mpfr_working_bits(), kMpfrDefaultBits);
}

/// Every function the library calls goes to MPFR (correctly rounded at the working precision),
/// not to Boost.Math's generic code.
TEST(MpfrPrecision, FunctionsAreMpfrsCorrectlyRoundedOnes) {
  MpfrPrecisionGuard guard(200);
  const Mpfr x("0.7390851332151606416553120876738734040134117589007574649656806357732846548835475945993761069317"),
      y("-2.5");
  const auto expect_mpfr = [](const Mpfr& got, auto&& f, const char* what) {
    mpfr_t want;
    mpfr_init2(want, 200);
    f(want);
    EXPECT_EQ(precision_of(got), 200) << what;
    EXPECT_TRUE(mpfr_equal_p(got.backend().data(), want)) << what << ": " << to_decimal_string(got);
    mpfr_clear(want);
  };
  const mpfr_srcptr a = x.backend().data(), b = y.backend().data();
#define KIRCHHOFF_EXPECT_UNARY(f) expect_mpfr(f(x), [&](mpfr_ptr w) { mpfr_##f(w, a, MPFR_RNDN); }, #f)
  KIRCHHOFF_EXPECT_UNARY(sqrt);
  KIRCHHOFF_EXPECT_UNARY(cbrt);
  KIRCHHOFF_EXPECT_UNARY(exp);
  KIRCHHOFF_EXPECT_UNARY(log);
  KIRCHHOFF_EXPECT_UNARY(log1p);
  KIRCHHOFF_EXPECT_UNARY(expm1);
  KIRCHHOFF_EXPECT_UNARY(log2);
  KIRCHHOFF_EXPECT_UNARY(log10);
  KIRCHHOFF_EXPECT_UNARY(sin);
  KIRCHHOFF_EXPECT_UNARY(cos);
  KIRCHHOFF_EXPECT_UNARY(tan);
  KIRCHHOFF_EXPECT_UNARY(asin);
  KIRCHHOFF_EXPECT_UNARY(acos);
  KIRCHHOFF_EXPECT_UNARY(atan);
  KIRCHHOFF_EXPECT_UNARY(sinh);
  KIRCHHOFF_EXPECT_UNARY(cosh);
  KIRCHHOFF_EXPECT_UNARY(tanh);
  KIRCHHOFF_EXPECT_UNARY(asinh);
  KIRCHHOFF_EXPECT_UNARY(atanh);
#undef KIRCHHOFF_EXPECT_UNARY
  expect_mpfr(abs(y), [&](mpfr_ptr w) { mpfr_abs(w, b, MPFR_RNDN); }, "abs");
  expect_mpfr(fabs(y), [&](mpfr_ptr w) { mpfr_abs(w, b, MPFR_RNDN); }, "fabs");
  expect_mpfr(floor(y), [&](mpfr_ptr w) { mpfr_floor(w, b); }, "floor");
  expect_mpfr(ceil(y), [&](mpfr_ptr w) { mpfr_ceil(w, b); }, "ceil");
  expect_mpfr(trunc(y), [&](mpfr_ptr w) { mpfr_trunc(w, b); }, "trunc");
  expect_mpfr(round(y), [&](mpfr_ptr w) { mpfr_round(w, b); }, "round");  // -3: away from zero
  expect_mpfr(atan2(y, x), [&](mpfr_ptr w) { mpfr_atan2(w, b, a, MPFR_RNDN); }, "atan2");
  expect_mpfr(pow(x, y), [&](mpfr_ptr w) { mpfr_pow(w, a, b, MPFR_RNDN); }, "pow");
  expect_mpfr(pow(x, 7), [&](mpfr_ptr w) { mpfr_pow_si(w, a, 7, MPFR_RNDN); }, "pow int");
  expect_mpfr(fmod(y, x), [&](mpfr_ptr w) { mpfr_fmod(w, b, a, MPFR_RNDN); }, "fmod");
  expect_mpfr(x * 0.1, [&](mpfr_ptr w) { mpfr_mul_d(w, a, 0.1, MPFR_RNDN); }, "x * 0.1");
  expect_mpfr(1 - x, [&](mpfr_ptr w) { mpfr_si_sub(w, 1, a, MPFR_RNDN); }, "1 - x");
  expect_mpfr(3 / x, [&](mpfr_ptr w) { mpfr_si_div(w, 3, a, MPFR_RNDN); }, "3 / x");
  expect_mpfr(ldexp(x, -70), [&](mpfr_ptr w) { mpfr_mul_2si(w, a, -70, MPFR_RNDN); }, "ldexp");
  int e = 0;
  const Mpfr m = frexp(y, &e);
  EXPECT_EQ(e, 2);
  EXPECT_EQ(m, Mpfr("-0.625"));
  const auto [s, c] = sincos(x);
  expect_mpfr(s, [&](mpfr_ptr w) { mpfr_sin(w, a, MPFR_RNDN); }, "sincos: sin");
  expect_mpfr(c, [&](mpfr_ptr w) { mpfr_cos(w, a, MPFR_RNDN); }, "sincos: cos");
  EXPECT_EQ(lround(y), -3);
  EXPECT_EQ(y.convert_to<long long>(), -2);  // toward zero
  EXPECT_EQ(static_cast<int>(Mpfr(7.9)), 7);
  EXPECT_EQ(x.convert_to<double>(), mpfr_get_d(a, MPFR_RNDN));
  EXPECT_EQ(x.convert_to<long double>(), mpfr_get_ld(a, MPFR_RNDN));
  EXPECT_TRUE(isfinite(x));
  EXPECT_TRUE(isnan(std::numeric_limits<Mpfr>::quiet_NaN()));
  EXPECT_FALSE(isfinite(std::numeric_limits<Mpfr>::infinity()));
  EXPECT_FALSE(std::numeric_limits<Mpfr>::quiet_NaN() == std::numeric_limits<Mpfr>::quiet_NaN());
  EXPECT_TRUE(x < 1 && x > 0.5 && y <= -2.5 && y == -2.5 && x != y && -y >= 2);
  EXPECT_EQ(y.str(3, std::ios_base::scientific), "-2.500e+00");
  EXPECT_EQ(y.str(2, std::ios_base::fixed), "-2.50");
  EXPECT_EQ(y.str(), "-2.5");
}

TEST(MpfrPrecision, DecimalTextRoundTripsEveryBit) {
  for (int bits : {24, 113, 256, 1023}) {
    MpfrPrecisionGuard guard(bits);
    const Mpfr x = ScalarTraits<Mpfr>::pi() / 7;
    const std::string text = to_decimal_string(x);
    EXPECT_TRUE(identical(Mpfr(text), x)) << text;
    EXPECT_EQ(static_cast<long>(text.find('e')), static_cast<long>(mpfr_get_str_ndigits(10, bits)) + 1) << text;
  }
}

// ---- Concurrent solves and evaluations ------------------------------------------------------

double tolerance_for(int bits) { return std::ldexp(1.0, -(7 * bits) / 8); }

struct SolveBits {
  SolveStatus status = SolveStatus::Failed;
  int precision_bits = 0;
  std::vector<Mpfr> unknowns, residuals;
  Mpfr residual_norm, cost;
};

/// The paper's problem at L = 10 from its start (-2, -2): simplex, ceres, polish at `bits`.
SolveBits solve_paper_at(int bits) {
  MpfrPrecisionGuard guard(bits);
  SolveOptions options;
  options.stages = {Stage::Simplex, Stage::Ceres, Stage::Polish};
  options.tolerance = tolerance_for(bits);
  const SolveSummary<Mpfr> s = solve<Mpfr>(paper_example("10", "-2", "-2"), options);
  return {s.status, s.precision_bits, s.unknowns, s.residuals, s.residual_norm, s.cost};
}

void expect_identical(const SolveBits& alone, const SolveBits& threaded, int bits) {
  EXPECT_EQ(threaded.status, alone.status) << bits;
  EXPECT_EQ(threaded.precision_bits, bits);
  ASSERT_EQ(threaded.unknowns.size(), alone.unknowns.size());
  ASSERT_EQ(threaded.residuals.size(), alone.residuals.size());
  for (std::size_t i = 0; i < alone.unknowns.size(); ++i) {
    EXPECT_EQ(precision_of(threaded.unknowns[i]), bits);
    EXPECT_TRUE(identical(threaded.unknowns[i], alone.unknowns[i])) << bits << " bits, unknown " << i;
  }
  for (std::size_t i = 0; i < alone.residuals.size(); ++i) {
    EXPECT_EQ(precision_of(threaded.residuals[i]), bits);
    EXPECT_TRUE(identical(threaded.residuals[i], alone.residuals[i])) << bits << " bits, residual " << i;
  }
  EXPECT_TRUE(identical(threaded.residual_norm, alone.residual_norm)) << bits;
  EXPECT_TRUE(identical(threaded.cost, alone.cost)) << bits;
}

TEST(ConcurrentPrecisions, SolvesAt128_256_512BitsInThreadsMatchSoloRunsBitForBit) {
  const std::vector<int> precisions{128, 256, 512};
  std::vector<SolveBits> alone;
  for (int bits : precisions) {
    alone.push_back(solve_paper_at(bits));
    const SolveBits& s = alone.back();
    ASSERT_EQ(s.status, SolveStatus::Converged) << bits;
    EXPECT_EQ(s.precision_bits, bits);  // reported exactly as requested
    EXPECT_LE(to_double(s.residual_norm), tolerance_for(bits)) << bits;
  }
  // Two threads per precision, all at once, and the calling thread at yet another precision.
  MpfrPrecisionGuard caller(80);
  std::vector<SolveBits> threaded(2 * precisions.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t k = 0; k < threaded.size(); ++k)
    tasks.push_back([&, k] { threaded[k] = solve_paper_at(precisions[k % precisions.size()]); });
  run_concurrently(tasks);
  for (std::size_t k = 0; k < threaded.size(); ++k)
    expect_identical(alone[k % precisions.size()], threaded[k], precisions[k % precisions.size()]);
  EXPECT_EQ(mpfr_working_bits(), 80);
}

/// The paper's L = 10 root A (accuracy/test_turning_points.cpp) at the working precision.
RodParameters<Mpfr> root_a() {
  const auto d = [](const char* text) { return to_scalar<Mpfr>(Decimal(text, std::stod(text))); };
  return {d("0.8"), d("0.10473949982397225181705461034283721511779349436904"),
          d("-0.2618487495599306295426365258570930377944837359226"), d("-0.258331853603794953922106858597"),
          d("-0.374072367726705276371726245284"), Mpfr(0), Mpfr(0), Mpfr(0)};
}

/// Every output of the closed-form state at a few s (the loaded end among them), and of the
/// Taylor IVP at s = 0.25 (up to 512 bits: its order grows with the precision), at `bits`.
std::vector<Mpfr> evaluate_at(int bits) {
  MpfrPrecisionGuard guard(bits);
  const RodParameters<Mpfr> p = root_a();
  const ClosedFormRod<Mpfr> rod(p);
  std::vector<Mpfr> out;
  for (const char* s : {"0", "0.3", "2.75", "9.99", "10"}) {
    const RodState<Mpfr> st = rod.state(Mpfr(s));
    for (const Mpfr* x : {&st.s, &st.z, &st.alpha, &st.beta, &st.gamma, &st.one_minus_z, &st.one_plus_z})
      out.push_back(*x);
    for (const Vec3<Mpfr>* v : {&st.kappa, &st.d1, &st.d2, &st.d3, &st.M, &st.R})
      for (int i = 0; i < 3; ++i) out.push_back((*v)[i]);
  }
  if (bits > 512) return out;
  const RodState<Mpfr> s0 = rod.state(Mpfr(0));
  TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), p.F), p.twist_ratio);
  const RodIvpState<Mpfr> y =
      ivp.integrate(RodIvpState<Mpfr>{Vec3<Mpfr>::Zero(), s0.d1, s0.d2, s0.d3, s0.M}, {Mpfr("0.25")})[0];
  for (const Vec3<Mpfr>* v : {&y.R, &y.d1, &y.d2, &y.d3, &y.M})
    for (int i = 0; i < 3; ++i) out.push_back((*v)[i]);
  return out;
}

TEST(ConcurrentPrecisions, ClosedFormAndIvpInThreadsMatchSoloRunsBitForBit) {
  const std::vector<int> precisions{128, 256, 512, 1024};
  std::vector<std::vector<Mpfr>> alone;
  for (int bits : precisions) alone.push_back(evaluate_at(bits));
  std::vector<std::vector<Mpfr>> threaded(2 * precisions.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t k = 0; k < threaded.size(); ++k)
    tasks.push_back([&, k] { threaded[k] = evaluate_at(precisions[k % precisions.size()]); });
  run_concurrently(tasks);
  for (std::size_t k = 0; k < threaded.size(); ++k) {
    const int bits = precisions[k % precisions.size()];
    const std::vector<Mpfr>& a = alone[k % precisions.size()];
    ASSERT_EQ(threaded[k].size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(precision_of(threaded[k][i]), bits) << "output " << i;
      EXPECT_TRUE(identical(threaded[k][i], a[i])) << bits << " bits, output " << i;
    }
  }
}

}  // namespace
}  // namespace kirchhoff
