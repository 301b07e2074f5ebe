// The closed form near the separatrix (m1 = 1 - m -> 0, z2, z3 -> 1) against the conditioning of
// the problem: at each working precision (53, 64, 113 bits, MPFR 128, 192, 256) the inputs, given
// as 40+-digit decimals, are rounded to it; the reference is the state of those rounded inputs
// from an independent method, the Taylor IVP at twice the precision (plus its 16 guard bits),
// started from the state at s = 0. The condition number C of each output is measured by
// perturbing each nonzero input at 4x the precision, by eps^2 relative (the derivative) and by
// eps (one ulp, where the problem is not linear at that scale); C is the larger of the two sums
// over inputs. Each output must be within 10^3 C eps of the reference.
// Outputs: z, 1 - z, 1 + z (relative), alpha, gamma (radians), R, d1, d2, d3, M (components).

#include <gtest/gtest.h>
#include <mpfr.h>

#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/ivp.hpp"

namespace kirchhoff {
namespace {

/// b, F, Mz, M3, P, z0, alpha0, gamma0 as decimal text, and the arc lengths compared.
struct SeparatrixCase {
  const char* name;
  std::array<const char*, 8> inputs;
  std::vector<double> s;
};

// The paper's clamped-loaded problem (kirchhoff paper, P > 0 root near (M3, P) = (-0.26166,
// 0.375316) at L = 20) continued in L to 60 (steps of 3, then 2; ceres + polish at 320 bits,
// |r| < 1e-78): m1 = 2.69e-14, 1 - z2 = 3.76e-14, Mz - M3 = -9.85e-15; z(60) = 1 - 3.8e-14.
// The others: near-separatrix rods with Mz = M3 + a and P set so that F (h - 1) = g (both ~ m1),
// z0 on either side of 0 and z'(0) of either sign; "loop" also has 1 + z1 = 8e-19 (Mz + M3 small).
// Every case has an s past the first top (u = lambda s + u0 > K), where the phase counts most.
const SeparatrixCase kCases[] = {
    {"paper_L60",
     {"0.8", "0.1047394998239722518170546103428372151178", "-0.2618487495599306295426365258570930377945",
      "-0.2618487495599207805134568083979070811695", "0.3753854445790919465284357134588109081732", "0", "0", "0"},
     {20, 60}},
    {"m1_2em6",  // a = 2e-6, g = -1e-6, z0 = 0.3, P < 0
     {"0.7", "0.5", "0.300002", "0.3", "-0.8071775135973145140045994530924153860600129237", "0.3", "0.2", "-0.4"},
     {5, 11}},
    {"m1_1em12",  // a = -3e-12, g = 2e-12, z0 = -0.6, P > 0
     {"0.9", "1.3", "-0.450000000003", "-0.45", "1.830300521771561425568943195442061541498529308", "-0.6", "1.1", "0.3"},
     {7, 16}},
    {"m1_9em21",  // a = 1e-20, g = 1e-20, z0 = 0.9, P < 0
     {"0.75", "0.8", "0.60000000000000000001", "0.6", "-0.3755697426297110112217198855857005251278991599", "0.9", "-0.5", "2.0"},
     {10, 29}},
    {"m1_4em30",  // a = -4e-30, g = -2e-30, z0 = -0.2, P > 0
     {"0.8", "0.35", "0.199999999999999999999999999996", "0.2", "0.8831760866327846854764042726947931193833193523",
      "-0.2", "0", "0.7"},
     {20, 65}},
    {"loop_1em16",  // M3 = 1e-9, a = 2e-16, g = 1e-16: z from 1 - 7e-17 down to -1 + 8e-19
     {"0.8", "0.6", "0.0000000010000002", "0.000000001", "1.039230484541326471947864584075391477504282666", "0.1", "0.3",
      "0.1"},
     {1.231, 25, 40}},
    {"z0_near_top",  // z0 = 1 - 1e-6, 1 - z2 = 1.1e-13, P > 0
     {"0.85", "0.45", "0.3500000000000005", "0.35", "0.0009158328951697327449995856170610564712481385053", "0.999999",
      "0", "0"},
     {12.2, 40}},
};

constexpr int kOutputs = 21;
const char* const kOutputNames[kOutputs] = {"z",   "1-z", "1+z", "alpha", "gamma", "Rx",  "Ry",
                                            "Rz",  "d1x", "d1y", "d1z",   "d2x",   "d2y", "d2z",
                                            "d3x", "d3y", "d3z", "Mx",    "My",    "Mz",  "(unused)"};
bool relative_output(int k) { return k == 1 || k == 2; }

/// x exactly, at the working precision (which must hold x's bits).
Mpfr exact(const Mpfr& x) {
  Mpfr r;
  mpfr_set(r.backend().data(), x.backend().data(), MPFR_RNDN);
  return r;
}
Mpfr exact(double x) { return Mpfr(x); }
Mpfr exact(long double x) {
  const double hi = static_cast<double>(x);
  return Mpfr(hi) + Mpfr(static_cast<double>(x - hi));
}
Mpfr exact(const Binary128& x) {
  const double hi = x.convert_to<double>();
  const Binary128 rest = x - hi;
  const double mid = rest.convert_to<double>();
  return Mpfr(hi) + Mpfr(mid) + Mpfr(Binary128(rest - mid).convert_to<double>());
}

/// The outputs of a closed-form state, exactly, at the working precision.
template <class T>
std::vector<Mpfr> closed_form_outputs(const RodState<T>& st) {
  std::vector<Mpfr> o{exact(st.z), exact(st.one_minus_z), exact(st.one_plus_z), exact(st.alpha), exact(st.gamma)};
  for (const Vec3<T>* v : {&st.R, &st.d1, &st.d2, &st.d3, &st.M})
    for (int i = 0; i < 3; ++i) o.push_back(exact((*v)[i]));
  o.push_back(Mpfr(0));
  return o;
}

/// The same from an IVP state; alpha and gamma on the branch nearest to `near`.
std::vector<Mpfr> ivp_outputs(const RodIvpState<Mpfr>& y, const std::vector<Mpfr>& near) {
  const Mpfr two_pi = 2 * ScalarTraits<Mpfr>::pi();
  const auto branch = [&](const Mpfr& a, const Mpfr& guess) { return a + two_pi * round((guess - a) / two_pi); };
  const Vec3<Mpfr>& d3 = y.d3;
  const Mpfr n = sqrt(d3.squaredNorm()), across = d3[0] * d3[0] + d3[1] * d3[1];
  const Mpfr z = d3[2] / n;
  // 1 -+ z = (d3x^2 + d3y^2) / (|d3| (|d3| +- d3z)), without cancellation on its small side.
  const Mpfr one_minus_z = z > 0 ? Mpfr(across / (n * (n + d3[2]))) : Mpfr(1 - z);
  const Mpfr one_plus_z = z < 0 ? Mpfr(across / (n * (n - d3[2]))) : Mpfr(1 + z);
  std::vector<Mpfr> o{z, one_minus_z, one_plus_z, branch(atan2(d3[1], d3[0]), near[3]),
                      branch(atan2(y.d2[2], -y.d1[2]), near[4])};
  for (const Vec3<Mpfr>* v : {&y.R, &y.d1, &y.d2, &y.d3, &y.M})
    for (int i = 0; i < 3; ++i) o.push_back((*v)[i]);
  o.push_back(Mpfr(0));
  return o;
}

RodParameters<Mpfr> mpfr_parameters(const std::array<Mpfr, 8>& x) {
  return RodParameters<Mpfr>{x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]};
}

/// The inputs of a case rounded to double.
RodParameters<double> double_parameters(const SeparatrixCase& c) {
  const auto d = [&](int i) { return std::stod(c.inputs[static_cast<std::size_t>(i)]); };
  return RodParameters<double>{d(0), d(1), d(2), d(3), d(4), d(5), d(6), d(7)};
}

/// Closed-form outputs at s for the inputs x, at `bits`, returned at the current precision.
std::vector<Mpfr> high_precision_outputs(const std::array<Mpfr, 8>& x, const std::vector<double>& s, int bits) {
  std::vector<RodState<Mpfr>> st;
  {
    MpfrPrecisionGuard guard(bits);
    std::array<Mpfr, 8> xb;
    for (int i = 0; i < 8; ++i) xb[i] = exact(x[i]);
    const ClosedFormRod<Mpfr> rod(mpfr_parameters(xb));
    for (double si : s) st.push_back(rod.state(Mpfr(si)));
  }
  std::vector<Mpfr> out;
  for (const auto& state : st)
    for (const Mpfr& v : closed_form_outputs(state)) out.push_back(exact(v));
  return out;
}

/// What one working precision gives on one case.
struct PrecisionResult {
  double worst_ratio = 0;  ///< max over outputs and s of error / (C eps)
  std::string worst;       ///< where
  int compared = 0, skipped = 0;
  double m1 = 0;           ///< of the rounded inputs
};

/// Rounds the inputs to T, evaluates the closed form in T and compares with the Taylor IVP of the
/// rounded inputs at 2 * bits. `round` maps a decimal to T; the comparison runs at 4 * bits + 64.
template <class T, class Round>
PrecisionResult compare_at(const SeparatrixCase& c, int bits, const Round& round_input, const T& eps_t) {
  // The inputs rounded to T and the closed form in T, at the caller's precision (Mpfr: bits).
  EXPECT_LT(ScalarTraits<T>::bits(), bits + 8) << "T must run at the working precision";
  std::array<T, 8> xt;
  for (int i = 0; i < 8; ++i) xt[i] = round_input(c.inputs[i]);
  std::vector<RodState<T>> states;
  {
    const ClosedFormRod<T> rod(RodParameters<T>{xt[0], xt[1], xt[2], xt[3], xt[4], xt[5], xt[6], xt[7]});
    for (double si : c.s) states.push_back(rod.state(T(si)));
  }
  const int high = 4 * bits + 64;
  MpfrPrecisionGuard outer(high);
  const Mpfr eps = exact(eps_t);
  std::array<Mpfr, 8> x;  // the rounded inputs, exactly
  for (int i = 0; i < 8; ++i) x[i] = exact(xt[i]);
  std::vector<Mpfr> ours;
  for (const RodState<T>& st : states)
    for (const Mpfr& v : closed_form_outputs(st)) ours.push_back(v);
  // The closed form of the rounded inputs at 4x the precision: the base of the condition numbers
  // and the branch (multiple of 2 pi) of the reference's alpha, gamma.
  const std::vector<Mpfr> base = high_precision_outputs(x, c.s, high);
  // The reference: Taylor IVP at 2 bits from the state at s = 0.
  std::vector<Mpfr> ref;
  {
    MpfrPrecisionGuard guard(2 * bits);
    std::array<Mpfr, 8> xr;
    for (int i = 0; i < 8; ++i) xr[i] = exact(x[i]);
    const RodParameters<Mpfr> p = mpfr_parameters(xr);
    const ClosedFormRod<Mpfr> rod(p);
    const RodState<Mpfr> s0 = rod.state(Mpfr(0));
    TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), p.F), p.twist_ratio);
    std::vector<Mpfr> s;
    for (double si : c.s) s.push_back(Mpfr(si));
    const auto ys = ivp.integrate(RodIvpState<Mpfr>{Vec3<Mpfr>::Zero(), s0.d1, s0.d2, s0.d3, s0.M}, s);
    for (std::size_t j = 0; j < ys.size(); ++j) {
      MpfrPrecisionGuard back(high);
      const std::vector<Mpfr> near(base.begin() + static_cast<long>(j) * kOutputs,
                                   base.begin() + static_cast<long>(j + 1) * kOutputs);
      for (const Mpfr& v : ivp_outputs(ys[j], near)) ref.push_back(exact(v));
    }
  }
  // Condition numbers at the rounded inputs.
  std::vector<Mpfr> c_lin(base.size(), Mpfr(0)), c_ulp(base.size(), Mpfr(0));
  for (int i = 0; i < 8; ++i) {
    if (x[i] == 0) continue;  // exact at every precision
    for (const Mpfr& delta : {Mpfr(eps * eps), eps}) {
      std::array<Mpfr, 8> xp = x;
      xp[i] = x[i] * (1 + delta);
      const std::vector<Mpfr> o = high_precision_outputs(xp, c.s, high);
      for (std::size_t k = 0; k < o.size(); ++k) {
        Mpfr d = abs(o[k] - base[k]) / delta;
        if (relative_output(static_cast<int>(k % kOutputs))) d /= abs(base[k]);
        (delta == eps ? c_ulp : c_lin)[k] += d;
      }
    }
  }
  // At the separatrix to rounding (m1 of the rounded inputs within 2^10 eps of 0) a sub-ulp
  // change of the inputs reaches m1 = 0, where K is infinite: past the first top (u = K) no
  // digit is determined, and those s are skipped.
  PrecisionResult result;
  {
    MpfrPrecisionGuard guard(high);
    const ClosedFormRod<Mpfr> rod(mpfr_parameters(x));
    result.m1 = to_double(rod.roots().m1);
    const bool resolved = rod.roots().m1 > 1024 * eps;
    for (std::size_t j = 0; j < c.s.size(); ++j) {
      if (!resolved && rod.lambda() * Mpfr(c.s[j]) + rod.u0() > rod.modulus().K() - 1) {
        ++result.skipped;
        continue;
      }
      for (int k = 0; k + 1 < kOutputs; ++k) {
        const std::size_t idx = j * kOutputs + static_cast<std::size_t>(k);
        const Mpfr scale = relative_output(k) ? abs(ref[idx]) : Mpfr(1);
        const Mpfr err = abs(ours[idx] - ref[idx]) / scale;
        const Mpfr cond = std::max({c_lin[idx], c_ulp[idx], Mpfr(1)});
        const double ratio = to_double(Mpfr(err / (cond * eps)));
        ++result.compared;
        EXPECT_LE(ratio, 1e3) << c.name << " at " << bits << " bits, s = " << c.s[j] << ", " << kOutputNames[k]
                              << ": error " << to_double(err) << ", condition " << to_double(cond);
        if (ratio > result.worst_ratio) {
          result.worst_ratio = ratio;
          result.worst = std::string(kOutputNames[k]) + " at s = " + std::to_string(c.s[j]);
        }
      }
    }
  }
  return result;
}

class SeparatrixCaseTest : public ::testing::TestWithParam<SeparatrixCase> {};

/// Every output within 10^3 C eps of the Taylor IVP of the rounded inputs, at six precisions.
TEST_P(SeparatrixCaseTest, WithinConditioningAtEveryPrecision) {
  const SeparatrixCase& c = GetParam();
  const auto decimal = [](const char* text) { return Decimal(text, std::stod(text)); };
  std::vector<PrecisionResult> results;
  results.push_back(compare_at<double>(c, 53, [&](const char* t) { return to_scalar<double>(decimal(t)); },
                                       ScalarTraits<double>::epsilon()));
  results.push_back(compare_at<long double>(c, 64, [&](const char* t) { return to_scalar<long double>(decimal(t)); },
                                            ScalarTraits<long double>::epsilon()));
  results.push_back(compare_at<Binary128>(c, 113, [&](const char* t) { return to_scalar<Binary128>(decimal(t)); },
                                          ScalarTraits<Binary128>::epsilon()));
  for (int bits : {128, 192, 256}) {
    MpfrPrecisionGuard guard(bits);
    const Mpfr eps = ScalarTraits<Mpfr>::epsilon();
    results.push_back(compare_at<Mpfr>(c, bits, [&](const char* t) { return to_scalar<Mpfr>(decimal(t)); }, eps));
  }
  int compared = 0;
  std::string report;
  for (const PrecisionResult& r : results) {
    compared += r.compared;
    report += r.worst + ": " + std::to_string(r.worst_ratio) + "; ";
  }
  RecordProperty("worst_ratio_per_precision", report);
  EXPECT_GT(compared, 0);
}

INSTANTIATE_TEST_SUITE_P(NearSeparatrix, SeparatrixCaseTest, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<SeparatrixCase>& info) { return std::string(info.param.name); });

/// The L = 60 case pinned: its roots are where the continuation put them, its conditioning is
/// what the report states (z(60) ~ 3, alpha(60) ~ 10^13.5, 1 - z(60) ~ 10^14), and in double
/// 1 - z2 carries the relative error of the conditioning (10^12.5 eps), not 10^20 eps (what an
/// expansion of the cubic about z0 would give).
TEST(Separatrix, PaperL60RootsAndConditioning) {
  const SeparatrixCase& c = kCases[0];
  MpfrPrecisionGuard guard(512);
  std::array<Mpfr, 8> x;
  for (int i = 0; i < 8; ++i) x[i] = Mpfr(c.inputs[i]);
  const ClosedFormRod<Mpfr> exact_rod(mpfr_parameters(x));
  EXPECT_NEAR(to_double(exact_rod.roots().m1), 2.6887e-14, 1e-17);
  EXPECT_NEAR(to_double(exact_rod.roots().one_minus_z2), 3.7613e-14, 1e-17);
  const RodState<Mpfr> at60 = exact_rod.state(Mpfr(60));
  EXPECT_NEAR(to_double(at60.one_minus_z), 3.8e-14, 0.1e-14);

  const std::vector<double> s{60};
  const std::vector<Mpfr> base = high_precision_outputs(x, s, 512);
  std::array<double, kOutputs> cond{};
  for (int i = 0; i < 8; ++i) {
    if (x[i] == 0) continue;
    std::array<Mpfr, 8> xp = x;
    xp[i] = x[i] * (1 + Mpfr("1e-60"));
    const std::vector<Mpfr> o = high_precision_outputs(xp, s, 512);
    for (int k = 0; k < kOutputs; ++k) {
      Mpfr d = abs(o[k] - base[k]) / Mpfr("1e-60");
      if (relative_output(k)) d /= abs(base[k]);
      cond[k] += to_double(d);
    }
  }
  EXPECT_GT(cond[0], 1.0);
  EXPECT_LT(cond[0], 10.0);
  EXPECT_GT(cond[3], 1e13);  // alpha
  EXPECT_LT(cond[3], 1e14);
  EXPECT_GT(cond[1], 1e13);  // 1 - z, relative
  EXPECT_LT(cond[1], 1e15);

  // Double: 1 - z2 and m1 against the exact roots of the inputs rounded to double.
  const RodParameters<double> pd = double_parameters(c);
  const std::array<Mpfr, 8> xd{Mpfr(pd.twist_ratio), Mpfr(pd.F), Mpfr(pd.Mz),     Mpfr(pd.M3),
                               Mpfr(pd.P),           Mpfr(pd.z0), Mpfr(pd.alpha0), Mpfr(pd.gamma0)};
  const ClosedFormRod<double> rod_d(pd);
  const ClosedFormRod<Mpfr> rounded(mpfr_parameters(xd));
  const double eps = std::numeric_limits<double>::epsilon();
  const double err_top = std::abs(rod_d.roots().one_minus_z2 / to_double(rounded.roots().one_minus_z2) - 1);
  const double err_m1 = std::abs(rod_d.roots().m1 / to_double(rounded.roots().m1) - 1);
  EXPECT_LT(err_top, 1e14 * eps);
  EXPECT_LT(err_m1, 1e14 * eps);
}

/// Where z is within 1e-6 of +-1 the state carries 1 -+ z as a sum of root differences (its
/// accuracy against the reference is the "1-z", "1+z" output of the test above); here: it is
/// consistent with z, and small at the top of the L = 60 rod and at the bottom of the loop.
TEST(Separatrix, CarriesOneMinusAndOnePlusZ) {
  struct Point {
    std::size_t index;
    double s;
    bool top;
    double bound;  ///< 1 -+ z is below this
  };
  const double eps = std::numeric_limits<double>::epsilon();
  for (const Point& pt : {Point{0, 60, true, 4e-14}, Point{5, -1, false, 1e-17}}) {
    const SeparatrixCase& c = kCases[pt.index];
    const ClosedFormRod<double> rod(double_parameters(c));
    // s < 0: the bottom, u = lambda s + u0 = 0, where z = z1.
    const double s = pt.s >= 0 ? pt.s : -rod.u0() / rod.lambda();
    const RodState<double> st = rod.state(s);
    const double small = pt.top ? st.one_minus_z : st.one_plus_z;
    EXPECT_GT(small, 0) << c.name << " s = " << s;
    EXPECT_LT(small, pt.bound) << c.name << " s = " << s;
    EXPECT_NEAR(st.one_minus_z, 1 - st.z, 8 * eps) << c.name << " s = " << s;
    EXPECT_NEAR(st.one_plus_z, 1 + st.z, 8 * eps) << c.name << " s = " << s;
  }
}

}  // namespace
}  // namespace kirchhoff
