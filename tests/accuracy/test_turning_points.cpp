// The closed form within 1e-k of its turning points (u = j K, z at z1 or z2) and of s = 0, at
// 113 (binary128), 256 and 1024 bits, against an independent reference: the Taylor integration
// of d_i' = kappa x d_i, M' = F x d3, R' = d3 at twice the precision, started from the same
// (exactly representable) parameters. A fixed-precision switch on the approach to a turning point
// (the period of u / 2K or of phi / pi taken from its double rounding) would make the error
// ~140 x |offset| between 1e-16 and the working epsilon before it; these tests see that.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff {
namespace {

/// x exactly as an Mpfr of the working precision (>= 2 x 113 bits for Binary128).
Mpfr exact_mpfr(const Mpfr& x) { return Mpfr(x); }
Mpfr exact_mpfr(const Binary128& x) {
  const double hi = x.convert_to<double>();
  const Binary128 rest = x - Binary128(hi);
  const double mid = rest.convert_to<double>();
  const double lo = Binary128(rest - Binary128(mid)).convert_to<double>();  // 113 - 106 bits: exact
  return Mpfr(hi) + Mpfr(mid) + Mpfr(lo);
}

template <class T>
T from_mpfr(const Mpfr& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    return at_working_precision(x);
  } else {
    return T(x.str(60, std::ios_base::scientific).c_str());
  }
}

/// The largest error over z, alpha, gamma (via d1, d2), R, the frame and M, in absolute terms on
/// these order-one quantities (R relative to max(1, |R|)), between the state at precision p and
/// the reference state (both at arc length s).
template <class T>
Mpfr state_error(const RodState<T>& st, const RodIvpState<Mpfr>& ref) {
  Mpfr e(0);
  const auto upd = [&](const Vec3<T>& a, const Vec3<Mpfr>& b, const Mpfr& scale) {
    for (int i = 0; i < 3; ++i) e = std::max<Mpfr>(e, Mpfr(abs(exact_mpfr(a[i]) - b[i]) / scale));
  };
  upd(st.d1, ref.d1, Mpfr(1));
  upd(st.d2, ref.d2, Mpfr(1));
  upd(st.d3, ref.d3, Mpfr(1));
  upd(st.M, ref.M, Mpfr(1));
  upd(st.R, ref.R, std::max<Mpfr>(Mpfr(1), Mpfr(ref.R.norm())));
  e = std::max<Mpfr>(e, Mpfr(abs(exact_mpfr(st.z) - ref.d3[2])));
  return e;
}

/// Random parameters; every third set has Mz = M3 (then z2 = 1: the turning point is at z = +1)
/// and every third Mz = -M3 (z1 = -1), the removable poles of alpha and gamma.
RodParameters<double> random_parameters(std::mt19937& g, int set) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  RodParameters<double> p;
  p.twist_ratio = 0.5 + pos(g);
  p.F = 0.05 + pos(g);
  p.Mz = u(g);
  p.M3 = u(g);
  p.P = u(g);
  p.z0 = 0.95 * u(g);
  p.alpha0 = 3 * u(g);
  p.gamma0 = 3 * u(g);
  if (set % 3 == 1) p.Mz = p.M3;
  if (set % 3 == 2) p.Mz = -p.M3;
  return p;
}

template <class T>
RodParameters<T> convert_parameters(const RodParameters<double>& p) {
  return {T(p.twist_ratio), T(p.F), T(p.Mz), T(p.M3), T(p.P), T(p.z0), T(p.alpha0), T(p.gamma0)};
}

/// Arc lengths near the first turning points in (0, reach] and near s = 0: s* + offset with
/// offset = +-10^-k, k = 3, 6, ..., max_k, each rounded to the working precision p by the
/// caller; s* at reference precision.
std::vector<Mpfr> probe_points(const RodParameters<double>& p, double reach, int turning_points, int max_k) {
  const ClosedFormRod<Mpfr> rod(convert_parameters<Mpfr>(p));
  const Mpfr K = rod.modulus().K();
  std::vector<Mpfr> centres{Mpfr(0)};
  for (long j = static_cast<long>(std::floor(to_double(rod.u0() / K))) + 1;
       static_cast<int>(centres.size()) <= turning_points; ++j) {
    const Mpfr s_star = (Mpfr(static_cast<double>(j)) * K - rod.u0()) / rod.lambda();
    if (s_star > reach) break;
    if (s_star > 0) centres.push_back(s_star);
  }
  std::vector<Mpfr> out;
  for (const Mpfr& c : centres) {
    for (int k = 3; k <= max_k; k += 3) {
      const Mpfr offset = pow(Mpfr(10), -k);
      if (c - offset >= 0) out.push_back(c - offset);
      out.push_back(c + offset);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// At precision `bits` (T = Binary128 for 113) against the Taylor integration at 2 x bits: every
/// output within `ulps` (1 + s lambda) units of 2^-bits at `sets` random parameter sets.
template <class T>
void expect_right_near_turning_points(int bits, int sets, double reach, int max_k, double ulps, unsigned seed) {
  std::mt19937 g(seed);
  int probes = 0;
  double worst = 0;  // largest error / (1 + s lambda) in units of 2^-bits
  for (int set = 0; set < sets; ++set) {
    const RodParameters<double> p = random_parameters(g, set);
    // Reference precision: the probes s* +- 10^-k, the rod and the integration.
    MpfrPrecisionGuard high(2 * bits);
    std::vector<Mpfr> s_high = probe_points(p, reach, 2, max_k);
    std::vector<T> s_low;
    {
      MpfrPrecisionGuard low(std::is_same_v<T, Mpfr> ? bits : 2 * bits);
      for (const Mpfr& s : s_high) s_low.push_back(from_mpfr<T>(s));
    }
    for (std::size_t i = 0; i < s_high.size(); ++i) s_high[i] = exact_mpfr(s_low[i]);  // the same s
    const ClosedFormRod<Mpfr> reference(convert_parameters<Mpfr>(p));
    const RodState<Mpfr> s0 = reference.state(Mpfr(0));
    TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), Mpfr(p.F)), Mpfr(p.twist_ratio));
    const std::vector<RodIvpState<Mpfr>> ys =
        ivp.integrate(RodIvpState<Mpfr>{Vec3<Mpfr>::Zero(), s0.d1, s0.d2, s0.d3, s0.M}, s_high);
    const double lambda = to_double(reference.lambda());

    std::vector<RodState<T>> states;
    {
      std::optional<MpfrPrecisionGuard> low;
      if constexpr (std::is_same_v<T, Mpfr>) low.emplace(bits);
      const ClosedFormRod<T> rod(convert_parameters<T>(p));
      for (const T& s : s_low) states.push_back(rod.state(s));
    }
    for (std::size_t i = 0; i < s_high.size(); ++i) {
      const double s = to_double(s_high[i]);
      const double allowed = ulps * (1 + lambda * s) * std::ldexp(1.0, -bits);
      const Mpfr e = state_error(states[i], ys[i]);
      EXPECT_LE(to_double(e), allowed) << bits << " bits, set " << set << " (F=" << p.F << " Mz=" << p.Mz
                                       << " M3=" << p.M3 << " P=" << p.P << " z0=" << p.z0 << "), s = "
                                       << s_high[i].str(40, std::ios_base::scientific);
      worst = std::max(worst, to_double(e) / (allowed / ulps));
      ++probes;
    }
  }
  EXPECT_GT(probes, sets * 10);
  std::printf("%d bits: %d probes, worst error %.1f (1 + s lambda) units of 2^-%d\n", bits, probes, worst, bits);
  ::testing::Test::RecordProperty("worst_units", std::to_string(worst));
}

TEST(TurningPoints, Binary128WithinTheConditioning) {
  expect_right_near_turning_points<Binary128>(113, 12, 3.0, 60, 4096, 113);
}

TEST(TurningPoints, Mpfr256WithinTheConditioning) {
  expect_right_near_turning_points<Mpfr>(256, 8, 3.0, 60, 4096, 256);
}

TEST(TurningPoints, Mpfr1024WithinTheConditioning) {
  expect_right_near_turning_points<Mpfr>(1024, 2, 1.0, 60, 4096, 1024);
}

/// The case of the report: a turning point (z2) at s* = 0.018036..., probed 1e-12 ... 1e-50 before
/// and after it at 113 and 256 bits; every digit the precision holds is right: within 256 units of
/// 2^-p (measured worst 132 at 113 bits, 167 at 256; at 114 and 257 bits the same code measures
/// 110 and 94 units of their own 2^-p).
TEST(TurningPoints, TheReportedCase) {
  for (int bits : {113, 256}) {
    MpfrPrecisionGuard high(2 * bits);
    const char* text[] = {"0.8441868491869366497581950", "0.3208359921169937623020019",
                          "-0.9151283505575915633301065", "0.7355580678554447526806825",
                          "-0.3723389601678166460629882", "0.8714529101760644103080722"};
    RodParameters<Mpfr> p;
    {
      MpfrPrecisionGuard low(bits);  // the inputs rounded to the working precision
      p = {Mpfr(text[0]), Mpfr(text[1]), Mpfr(text[2]), Mpfr(text[3]), Mpfr(text[4]), Mpfr(text[5]), Mpfr(0), Mpfr(0)};
    }
    // Construction (not assignment, which keeps the target's precision) at the reference precision.
    const auto at_current_precision = [](const RodParameters<Mpfr>& q) {
      const auto w = [](const Mpfr& x) { return at_working_precision(x); };
      return RodParameters<Mpfr>{w(q.twist_ratio), w(q.F), w(q.Mz), w(q.M3), w(q.P), w(q.z0), w(q.alpha0), w(q.gamma0)};
    };
    p = at_current_precision(p);
    const ClosedFormRod<Mpfr> reference(p);
    const Mpfr s_star = (reference.modulus().K() - reference.u0()) / reference.lambda();
    ASSERT_NEAR(to_double(s_star), 0.018036735821751489937, 1e-15);
    std::vector<Mpfr> s_low;  // s* -+ 10^-k rounded to the working precision, increasing
    for (int k : {12, 15, 20, 30, 50}) {
      MpfrPrecisionGuard low(bits);
      s_low.push_back(at_working_precision(Mpfr(s_star - pow(Mpfr(10), -k))));
      s_low.push_back(at_working_precision(Mpfr(s_star + pow(Mpfr(10), -k))));
    }
    std::sort(s_low.begin(), s_low.end());
    std::vector<Mpfr> sorted;
    for (const Mpfr& s : s_low) sorted.push_back(at_working_precision(s));  // exactly, at the reference precision
    const RodState<Mpfr> s0 = reference.state(Mpfr(0));
    TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), p.F), p.twist_ratio);
    const auto ys = ivp.integrate(RodIvpState<Mpfr>{Vec3<Mpfr>::Zero(), s0.d1, s0.d2, s0.d3, s0.M}, sorted);
    MpfrPrecisionGuard low(bits);
    const ClosedFormRod<Mpfr> rod(at_current_precision(p));  // the same values, exactly
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      const RodState<Mpfr> st = rod.state(s_low[i]);
      MpfrPrecisionGuard compare(2 * bits);
      EXPECT_LE(to_double(state_error(st, ys[i])), 256 * std::ldexp(1.0, -bits))
          << bits << " bits, s = " << sorted[i].str(45, std::ios_base::scientific);
    }
  }
}

/// The paper's L = 10 root A, whose loaded end (moment parallel to the force) puts a turning
/// point within ~1e-30 of s = L: at 256 bits every output at s = 10 within 1e-70 of the Taylor
/// integration at 512 bits from the same inputs, and alpha(10) equal to the 34 digits of an
/// independent 40-digit integration (-1.9136285208805111447181942895437966; the 256-bit closed form
/// once gave ...428992843..., wrong from the 28th digit).
TEST(TurningPoints, PaperRootAAtTheLoadedEnd) {
  const char* text[] = {"0.8", "0.10473949982397225181705461034283721511779349436904",
                        "-0.2618487495599306295426365258570930377944837359226",
                        "-0.258331853603794953922106858597", "-0.374072367726705276371726245284"};
  MpfrPrecisionGuard high(512);
  RodParameters<Mpfr> p;
  {
    MpfrPrecisionGuard low(256);
    p = {Mpfr(text[0]), Mpfr(text[1]), Mpfr(text[2]), Mpfr(text[3]), Mpfr(text[4]), Mpfr(0), Mpfr(0), Mpfr(0)};
  }
  const auto w = [](const Mpfr& x) { return at_working_precision(x); };
  const RodParameters<Mpfr> p_high{w(p.twist_ratio), w(p.F), w(p.Mz), w(p.M3), w(p.P), w(p.z0), w(p.alpha0), w(p.gamma0)};
  const ClosedFormRod<Mpfr> reference(p_high);
  const RodState<Mpfr> s0 = reference.state(Mpfr(0));
  TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), p_high.F), p_high.twist_ratio);
  const RodIvpState<Mpfr> ref =
      ivp.integrate(RodIvpState<Mpfr>{Vec3<Mpfr>::Zero(), s0.d1, s0.d2, s0.d3, s0.M}, {Mpfr(10)})[0];
  RodState<Mpfr> st;
  {
    MpfrPrecisionGuard low(256);
    const RodParameters<Mpfr> p_low{w(p.twist_ratio), w(p.F), w(p.Mz), w(p.M3), w(p.P), w(p.z0), w(p.alpha0), w(p.gamma0)};
    st = ClosedFormRod<Mpfr>(p_low).state(Mpfr(10));
  }
  EXPECT_LE(to_double(state_error(st, ref)), 1e-70);
  // alpha itself (not only the frame it gives) against the published digits.
  EXPECT_LE(to_double(Mpfr(abs(exact_mpfr(st.alpha) - Mpfr("-1.9136285208805111447181942895437966")))), 1e-33);
}

// --- clamped-pinned problems: their solutions have a turning point at the pin ---

/// A clamped-pinned problem with a known solution. M(L) = 0 at the pin makes Mz = M3 = 0 along the
/// whole rod (both are constants), so it is a planar elastica with an inflection (z' = 0) at the
/// pin. Generated backwards from the pin at 2 x bits: the rod in XYZ with the pin at s = 0
/// (P = 0, z0 = z_pin) and the clamp at s = -L; data written as decimals with every digit.
struct PinnedCase {
  ProblemSpec spec;
  std::vector<std::string> truth;  // force (3), moment (3) at the clamp, global = XYZ
};

PinnedCase pinned_case(std::mt19937& g, int bits) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  const double b = 0.6 + 0.4 * pos(g), F = 0.2 + 1.8 * pos(g), z_pin = 0.9 * u(g), L = 1 + 3 * pos(g);
  MpfrPrecisionGuard high(2 * bits);
  const ClosedFormRod<Mpfr> rod(
      RodParameters<Mpfr>{Mpfr(b), Mpfr(F), Mpfr(0), Mpfr(0), Mpfr(0), Mpfr(z_pin), Mpfr(3 * u(g)), Mpfr(3 * u(g))});
  const RodState<Mpfr> clamp = rod.state(Mpfr(-L)), pin = rod.state(Mpfr(0));
  const auto text = [](const Mpfr& x) { return Decimal(to_decimal_string(x), to_double(x)); };
  const auto text3 = [&](const Vec3<Mpfr>& v) { return Decimal3{text(v[0]), text(v[1]), text(v[2])}; };
  PinnedCase c;
  c.spec.rod.length = text(Mpfr(L));  // the double's exact value (its shortest text is another number)
  c.spec.rod.twist_ratio = text(Mpfr(b));
  c.spec.left = {text3(clamp.R), text3(clamp.d1), text3(clamp.d2)};
  c.spec.right = PinnedEnd<Decimal>{text3(pin.R)};
  const Vec3<Mpfr> force(Mpfr(0), Mpfr(0), Mpfr(F));
  for (int i = 0; i < 3; ++i) c.truth.push_back(to_decimal_string(force[i]));
  for (int i = 0; i < 3; ++i) c.truth.push_back(to_decimal_string(clamp.M[i]));
  const char* names[] = {"force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z"};
  for (int i = 0; i < 6; ++i) {  // a start near the solution: 1e-3 relative, plus 1e-4
    const double t = std::strtod(c.truth[i].c_str(), nullptr);  // 0 for components below double's range
    c.spec.start[names[i]] = Decimal(t * (1 + 1e-3 * u(g)) + 1e-4 * u(g));
  }
  return c;
}

/// Ceres (double) then the Newton polish at the working precision reach the tolerance, and the
/// unknowns are the generating rod's to within 1e6 x the tolerance.
void expect_pinned_problems_solve(int bits, int problems, const std::string& tolerance, unsigned seed) {
  std::mt19937 g(seed);
  for (int i = 0; i < problems; ++i) {
    const PinnedCase c = pinned_case(g, bits);
    MpfrPrecisionGuard guard(bits);
    SolveOptions o;
    o.stages = {Stage::Ceres, Stage::Polish};
    o.tolerance = std::stod(tolerance);
    const SolveSummary<Mpfr> s = solve<Mpfr>(c.spec, o);
    EXPECT_EQ(s.status, SolveStatus::Converged) << bits << " bits, problem " << i << ": " << s.BriefReport();
    EXPECT_LE(s.residual_norm, Mpfr(tolerance.c_str())) << bits << " bits, problem " << i;
    for (int k = 0; k < 6; ++k)
      EXPECT_LE(abs(s.unknowns[k] - Mpfr(c.truth[k].c_str())), Mpfr(tolerance.c_str()) * 1000000)
          << bits << " bits, problem " << i << ", unknown " << k << ": " << s.BriefReport() << ", rank "
          << s.jacobian_rank;
  }
}

// P = beta'(0) = 0 puts a turning point at s = 0 (z0 = z1 or z2). The state is analytic in P
// there, but the phase's sqrt(sin^2 phi0) and RF's x-derivative at cos^2 phi0 = 0 are not: the
// ceres::Jet derivative in P was NaN (z0 at z1) or 0 (z0 at z2), and ceres stalled on every start
// with P = 0 (the P = 0 row of the basin grids). The derivative of the state at s in P is checked
// against central differences (h = 1e-6) of an independent state: the Taylor integration at 128
// bits from the closed form's state at s = 0 for P = +-h. Tolerance 1e-7 (quantities of order 1;
// the difference's own error is ~ h^2 = 1e-12), and continuity: the Jet at P = +-1e-9 within 1e-6.
TEST(TurningPoints, DerivativeInPThroughAStartAtATurningPoint) {
  using Jet = ceres::Jet<double, 1>;
  struct Set {
    double b, F, Mz, M3, z0;
  };
  const std::vector<Set> sets{{1.0, 1.0, 0.3, 0.2, 0.5},     {1.0, 0.01, 0.3, 0.2, -0.5},
                              {0.8, 2.0, -0.5, 0.7, 0.1},    {1.3, 0.2, 0.9, -0.4, -0.8},
                              {1.0, 0.5, 0.05, 0.02, 0.95},  {0.7, 3.0, 1.1, 0.6, -0.3}};
  int at_z1 = 0, at_z2 = 0;
  const double h = 1e-6;
  for (const Set& set : sets) {
    // Which root z0 is at P = 0: z1 when Q'(0) = c1 > 0 (the constructor's near_is_lower).
    const double sin2 = (1 - set.z0) * (1 + set.z0), q0 = set.Mz - set.M3 * set.z0;
    const double E0 = q0 * q0 / (2 * sin2);
    ((-4 * E0 * set.z0 - 2 * set.F * sin2 + 2 * q0 * set.M3 > 0) ? at_z1 : at_z2)++;
    const auto parameters = [&](auto P) {
      using S = decltype(P);
      return RodParameters<S>{S(set.b), S(set.F), S(set.Mz), S(set.M3), P, S(set.z0), S(0.3), S(0.4)};
    };
    const std::vector<double> arc{0.5, 2.0, 5.0};
    // The reference: d(state)/dP by central differences of the 128-bit Taylor integration.
    std::vector<RodIvpState<double>> reference(arc.size());
    {
      MpfrPrecisionGuard guard(128);
      std::vector<Mpfr> s_high;
      for (double s : arc) s_high.push_back(Mpfr(s));
      std::vector<std::vector<RodIvpState<Mpfr>>> sides;
      for (double P : {h, -h}) {
        const RodState<Mpfr> s0 = ClosedFormRod<Mpfr>(parameters(Mpfr(P))).state(Mpfr(0));
        TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), Mpfr(set.F)), Mpfr(set.b));
        sides.push_back(ivp.integrate(RodIvpState<Mpfr>{Vec3<Mpfr>::Zero(), s0.d1, s0.d2, s0.d3, s0.M}, s_high));
      }
      for (std::size_t i = 0; i < arc.size(); ++i) {
        const auto diff = [&](const Vec3<Mpfr>& plus, const Vec3<Mpfr>& minus) {
          return Vec3<double>(to_double(Mpfr((plus[0] - minus[0]) / (2 * h))),
                              to_double(Mpfr((plus[1] - minus[1]) / (2 * h))),
                              to_double(Mpfr((plus[2] - minus[2]) / (2 * h))));
        };
        const RodIvpState<Mpfr>&a = sides[0][i], &c = sides[1][i];
        reference[i] = {diff(a.R, c.R), diff(a.d1, c.d1), diff(a.d2, c.d2), diff(a.d3, c.d3), diff(a.M, c.M)};
      }
    }
    const auto derivatives = [&](double P) {
      const ClosedFormRod<Jet> rod(parameters(Jet(P, 0)));
      std::vector<RodIvpState<double>> out;
      for (double s : arc) {
        const RodState<Jet> st = rod.state(Jet(s));
        const auto d = [](const Vec3<Jet>& v) { return Vec3<double>(v[0].v[0], v[1].v[0], v[2].v[0]); };
        out.push_back({d(st.R), d(st.d1), d(st.d2), d(st.d3), d(st.M)});
      }
      return out;
    };
    const std::vector<RodIvpState<double>> at_zero = derivatives(0.0);
    const std::vector<std::vector<RodIvpState<double>>> nearby{derivatives(1e-9), derivatives(-1e-9)};
    for (std::size_t i = 0; i < arc.size(); ++i) {
      const auto expect_near = [&](const RodIvpState<double>& got, const RodIvpState<double>& want, double tol,
                                   const char* what) {
        const Vec3<double> g[5] = {got.R, got.d1, got.d2, got.d3, got.M}, w[5] = {want.R, want.d1, want.d2, want.d3, want.M};
        for (int v = 0; v < 5; ++v)
          for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(g[v][c], w[v][c], tol) << what << ": set F=" << set.F << " Mz=" << set.Mz << " M3=" << set.M3
                                               << " z0=" << set.z0 << ", s = " << arc[i] << ", vector " << v
                                               << " (R d1 d2 d3 M), component " << c;
      };
      expect_near(at_zero[i], reference[i], 1e-7, "Jet d/dP at P = 0 against the Taylor reference");
      for (const auto& near : nearby) expect_near(near[i], at_zero[i], 1e-6, "Jet d/dP at P = +-1e-9 against P = 0");
    }
  }
  EXPECT_GE(at_z1, 2);
  EXPECT_GE(at_z2, 2);
}

// |P| of 1e-160 to 1e-300 puts u0 below the square root of the smallest double: the same rod as
// at P = 0 (to 1e-14 in double, 1e-70 at 256 bits), not a refusal (it was InvalidInput
// "integrals": sn at |u| < ~1e-154 was NaN).
TEST(TurningPoints, AStartWithinATinyPOfATurningPoint) {
  const auto parameters = [](double P, double z0) { return RodParameters<double>{1.0, 0.01, 0.3, 0.2, P, z0, 0.3, 0.4}; };
  for (double z0 : {-0.5, 0.5}) {
    const ClosedFormRod<double> at_zero(parameters(0.0, z0));
    for (double P : {1e-160, -1e-200, 1e-300}) {
      const ClosedFormRod<double> rod(parameters(P, z0));
      for (double s : {0.0, 0.5, 5.0}) {
        const RodState<double> a = rod.state(s), b = at_zero.state(s);
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(a.d1[i], b.d1[i], 1e-14) << "P = " << P << ", z0 = " << z0 << ", s = " << s;
          EXPECT_NEAR(a.d3[i], b.d3[i], 1e-14) << "P = " << P << ", z0 = " << z0 << ", s = " << s;
          EXPECT_NEAR(a.R[i], b.R[i], 1e-14) << "P = " << P << ", z0 = " << z0 << ", s = " << s;
        }
      }
    }
  }
  MpfrPrecisionGuard guard(256);
  const auto mp = [](const RodParameters<double>& p) { return convert_parameters<Mpfr>(p); };
  const ClosedFormRod<Mpfr> at_zero(mp(parameters(0.0, -0.5))), rod(mp(parameters(1e-300, -0.5)));
  const RodState<Mpfr> a = rod.state(Mpfr(5)), b = at_zero.state(Mpfr(5));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(to_double(Mpfr(abs(a.d1[i] - b.d1[i]))), 1e-70);
    EXPECT_LT(to_double(Mpfr(abs(a.R[i] - b.R[i]))), 1e-70);
  }
}

TEST(ClampedPinnedAtTurningPoint, Solves113Bits) { expect_pinned_problems_solve(113, 8, "1e-30", 11); }
TEST(ClampedPinnedAtTurningPoint, Solves256Bits) { expect_pinned_problems_solve(256, 8, "1e-70", 22); }
TEST(ClampedPinnedAtTurningPoint, Solves1024Bits) { expect_pinned_problems_solve(1024, 2, "1e-290", 33); }

}  // namespace
}  // namespace kirchhoff
