// Boundary problems through force = 0: rods bent by end moments alone (arcs, helices) and the
// straight rod, whose solutions have an internal force of exactly zero. The closed form's axis
// Z = force / |force| is not differentiable there; in the weak-force regime the state at L is
// integrated from the left end instead (BoundaryProblem::end_state), which is. Tested: the
// Jacobian at force = 0 in ceres::Jet against central differences at twice the precision, and
// solves from the exact solution and from nearby starts with force exactly 0, in double and at
// 256 bits.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/ivp.hpp"
#include "kirchhoff/solver.hpp"
#include "support/problems.hpp"

namespace kirchhoff {
namespace {


using test::scaled_problem;

Decimal3 decimal3(const Vec3<Mpfr>& v) {
  Decimal3 out;
  for (int i = 0; i < 3; ++i) out[i] = Decimal(to_decimal_string(v[i]), to_double(v[i]));
  return out;
}

/// The clamped-clamped problem whose right end is that of the rod with left-end force 0 and
/// moment m (a helix about m; an arc when m is normal to d3), generated at 512 bits.
ProblemSpec pure_moment_problem(double length, const Vec3<double>& m) {
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedClamped, length);
  spec.right = ClampedEnd<Decimal>{{0.0, 0.0, 0.0}, spec.left.d1, spec.left.d2};  // until the end is known
  MpfrPrecisionGuard guard(512);
  const BoundaryProblem<Mpfr> generator(spec);
  const std::vector<Mpfr> truth{Mpfr(0), Mpfr(0), Mpfr(0), Mpfr(m[0]), Mpfr(m[1]), Mpfr(m[2])};
  const RodIvpState<Mpfr> end = generator.end_state<Mpfr>(truth.data());
  spec.right = ClampedEnd<Decimal>{decimal3(end.R), decimal3(end.d1), decimal3(end.d2)};
  return spec;
}

/// d r / d x at force 0 in ceres::Jet (as the ceres stage sees it) against central differences at
/// 106 bits with step 1e-15 (truncation ~1e-30, rounding ~1e-17): equal to 1e-10 (measured: 2e-12,
/// the double Taylor integration's own error carried into the derivative parts).
TEST(WeakForce, JetJacobianAtZeroForceMatchesFiniteDifferences) {
  const ProblemSpec spec = pure_moment_problem(4.0, Vec3<double>(0.2, 0.6, 0.8));
  const BoundaryProblem<double> problem(spec);
  using Jet = ceres::Jet<double, 6>;
  const std::vector<double> x{0, 0, 0, 0.2, 0.6, 0.8};
  std::vector<Jet> xj(6), rj(9);
  for (int j = 0; j < 6; ++j) xj[j] = Jet(x[j], j);
  problem.residual<Jet>(xj.data(), rj.data());

  MpfrPrecisionGuard guard(106);
  const BoundaryProblem<Mpfr> precise(spec);
  const Mpfr h("1e-15");
  for (int j = 0; j < 6; ++j) {
    std::vector<Mpfr> xp, xm, rp(9), rm(9);
    for (double v : x) xp.push_back(Mpfr(v));
    xm = xp;
    xp[j] += h;
    xm[j] -= h;
    precise.residual<Mpfr>(xp.data(), rp.data());
    precise.residual<Mpfr>(xm.data(), rm.data());
    for (int i = 0; i < 9; ++i) {
      const double fd = to_double(Mpfr((rp[i] - rm[i]) / (2 * h)));
      ASSERT_TRUE(std::isfinite(rj[i].v[j])) << "dr" << i << "/d" << test::kForceMomentNames[j];
      EXPECT_NEAR(rj[i].v[j], fd, 1e-10) << "dr" << i << "/d" << test::kForceMomentNames[j];
    }
  }
}

struct PureMomentCase {
  const char* name;
  ProblemKind kind;
  double length;
  Vec3<double> moment;  // left-end moment of the solution (force 0)
  /// The straight clamped-pinned rod is one of a family (any axial force keeps it straight):
  /// Levenberg-Marquardt drifts along it to the buckling load, so it is polished alone (minimum-
  /// norm Newton steps stay next to the start).
  std::vector<Stage> stages{Stage::Ceres, Stage::Polish};
};

void PrintTo(const PureMomentCase& c, std::ostream* out) { *out << c.name; }

class PureMoment : public ::testing::TestWithParam<PureMomentCase> {
 protected:
  ProblemSpec problem(const std::vector<double>& start) const {
    const PureMomentCase& c = GetParam();
    ProblemSpec spec;
    if (c.kind == ProblemKind::ClampedClamped) {
      spec = pure_moment_problem(c.length, c.moment);
    } else {  // clamped-pinned: M(L) = 0 with force 0 leaves only the straight rod
      spec = scaled_problem(ProblemKind::ClampedPinned, c.length);
      spec.right = PinnedEnd<Decimal>{{0.0, 0.0, c.length}};
    }
    for (int i = 0; i < 6; ++i) spec.start[test::kForceMomentNames[i]] = Decimal(start[i]);
    spec.solver.options.stages = c.stages;
    return spec;
  }
  std::vector<double> truth() const {
    const Vec3<double>& m = GetParam().moment;
    return {0, 0, 0, m[0], m[1], m[2]};
  }
  /// The truth with the moment moved by 1e-2 and the force exactly 0.
  std::vector<double> nearby() const {
    std::vector<double> x = truth();
    x[3] += 0.01;
    x[4] -= 0.01;
    x[5] += 0.005;
    return x;
  }
};

template <class T>
SolveSummary<T> solve_from(const ProblemSpec& spec, double tolerance) {
  SolveOptions o;
  o.stages = spec.solver.options.stages;
  o.tolerance = tolerance;
  return solve<T>(spec, o);
}

TEST_P(PureMoment, SolvesInDoubleFromTheSolutionAndFromNearbyStarts) {
  for (const std::vector<double>& start : {truth(), nearby()}) {
    const SolveSummary<double> s = solve_from<double>(problem(start), 1e-12);
    ASSERT_EQ(s.status, SolveStatus::Converged) << s.BriefReport();
    // The straight clamped-pinned rod is one of a family (any axial force): only the moment is
    // fixed, to the conditioning of the family's members (1e-12 x ~1e4: 1.9e-8 measured from the
    // nearby start since the Jacobian at P = 0, the straight rod's, is right; 1e-8 before; 3.2e-8
    // since sin(beta0) is passed to the closed form beside z0: another rounding, which member is
    // reached moves with it).
    const bool family = GetParam().kind == ProblemKind::ClampedPinned;
    for (int i = family ? 3 : 0; i < 6; ++i) EXPECT_NEAR(s.unknowns[i], truth()[i], family ? 5e-8 : 1e-9) << test::kForceMomentNames[i];
  }
}

TEST_P(PureMoment, SolvesAt256BitsFromTheSolutionAndFromNearbyStarts) {
  // The straight pinned rod from the nearby start: its bent neighbours make the family direction
  // only nearly null, and the minimum-norm Newton step runs along it to a buckling load (measured:
  // force_z = -6.63, |r| stalled at 1.4e-25); only the start at the solution is tested there.
  const bool family = GetParam().kind == ProblemKind::ClampedPinned;
  for (const std::vector<double>& start : family ? std::vector<std::vector<double>>{truth()}
                                                 : std::vector<std::vector<double>>{truth(), nearby()}) {
    MpfrPrecisionGuard guard(256);
    const SolveSummary<Mpfr> s = solve_from<Mpfr>(problem(start), 1e-70);
    ASSERT_EQ(s.status, SolveStatus::Converged) << s.BriefReport();
    EXPECT_LE(s.residual_norm, Mpfr("1e-70"));
    for (int i = family ? 3 : 0; i < 6; ++i)
      EXPECT_LE(to_double(Mpfr(abs(s.unknowns[i] - Mpfr(truth()[i])))), family ? 1e-60 : 1e-65) << test::kForceMomentNames[i];
  }
}

/// An iterate coiled far beyond the solution (|M| L = 5e7, force 0) is refused as not evaluable
/// after kWeakForceSteps Taylor steps (once 40 s per evaluation), and one within |M| L ~ 10^3 is
/// evaluated.
TEST(WeakForce, AnIterateCoiledTooFarIsRefused) {
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedPinned, 1.0);
  test::right<PinnedEnd>(spec).position = Decimal3{0.0, 0.0, 1.0};
  const BoundaryProblem<double> problem(spec);
  std::vector<double> r;
  EXPECT_FALSE(detail::try_residual(problem, {0, 0, 0, 0, 5e7, 0}, r));
  EXPECT_TRUE(detail::try_residual(problem, {0, 0, 0, 0, 1e3, 0}, r));
  // Refused before the integration starts (expected_taylor_steps), not after kWeakForceSteps
  // steps of it: the solve of tests/fuzz/regressions/solve/huge-length-tiny-force-slow (L = 8e165,
  // F = 2e-308) spent seconds per evaluation that way.
  const std::vector<double> coiled{0, 0, 0, 0, 5e7, 0};
  r.assign(static_cast<std::size_t>(problem.num_residuals()), 0);
  try {
    problem.residual<double>(coiled.data(), r.data());
    ADD_FAILURE() << "a rod coiled 5e7 rad was integrated";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("would take about"), std::string::npos) << error.what();
  }
}

// The up-front step estimate sees a force or moment whose squared norm underflows: the fuzz
// finding above (L = 8.5e165, force 2.25e-308) computed |force| = 0 and integrated 50000 steps.
TEST(WeakForce, StepEstimateDoesNotUnderflow) {
  const double length = 8.4694469245765283e165, force = 2.2508144829637178e-308, moment = 1.7957041373733899e-307;
  const double expected = length * (5 * (moment + std::sqrt(force)) + 0.5);
  EXPECT_NEAR(expected_taylor_steps(Vec3<double>(0, force, 0), Vec3<double>(0, 0, moment), 1.0, length), expected,
              1e-14 * expected);
  EXPECT_NEAR(norm_without_underflow(Vec3<double>(3e-300, 4e-300, 0)), 5e-300, 1e-314);
  EXPECT_EQ(norm_without_underflow(Vec3<double>(0, 0, 0)), 0.0);
  // The twist: b = 1e-3 multiplies the moment's share by 1000.
  EXPECT_NEAR(expected_taylor_steps(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 2), 1e-3, -3.0), 3 * (5 * 2000 + 0.5),
              1e-9);
}

/// The estimate bounds the steps TaylorIvp takes, down to the straight rod: a step is at most 2
/// long (the rounding bound on R's first coefficient d3), which the estimate of 5 steps a radian
/// turned alone missed (0 steps expected for a straight rod that took L / 2: the input of
/// tests/fuzz/regressions/solve/restarts-budget-slow ran every Jacobian to the 50000-step cap).
TEST(WeakForce, StepEstimateBoundsTheStepsTaken) {
  struct Case {
    double moment, force, twist_ratio, length;
  };
  for (const Case& c : {Case{0, 0, 1, 1000}, Case{0, 1e-6, 1, 1000}, Case{1e-3, 0, 1, 1000}, Case{0.1, 1e-6, 1, 1000},
                        Case{1, 0, 1e3, 1000}, Case{1, 1e-6, 0.3, 100}, Case{0, 0, 1, 1e5}}) {
    const Vec3<double> force(0, 0, c.force), moment = c.moment * Vec3<double>(0.6, 0.3, 0.5) / std::sqrt(0.7);
    const RodIvpState<double> start{Vec3<double>::Zero(), Vec3<double>(1, 0, 0), Vec3<double>(0, 1, 0),
                                    Vec3<double>(0, 0, 1), moment};
    TaylorOptions options;
    options.max_steps = 10 * kWeakForceSteps;
    TaylorIvp<double> ivp(force, c.twist_ratio, options);
    ivp.integrate(start, {c.length});
    const double estimate = expected_taylor_steps(force, moment, c.twist_ratio, c.length);
    EXPECT_LE(static_cast<double>(ivp.stats().steps), estimate)
        << "|M| " << c.moment << " F " << c.force << " b " << c.twist_ratio << " L " << c.length;
    if (c.moment == 0 && c.force == 0) {
      EXPECT_EQ(static_cast<double>(ivp.stats().steps), c.length / 2);
    }
  }
}

/// The step cap by type and precision (weak_force_step_limit): 50000 in double, long double and
/// Jets; the work of 64 x 50000 double steps in Binary128 (a step ~300 double steps) and in Mpfr
/// (by the cost model 150 (N / 21)^2 max(1, p / 256)). At 4096 bits (a Taylor step ~50 s) a
/// residual that must be integrated (the force exactly along d3, where the closed form's axes are
/// undefined) is refused at once, not integrated for minutes; with the force 1e-2 rad off d3 it
/// is the closed form's, and finite.
TEST(WeakForce, StepLimitBoundsTheWork) {
  EXPECT_EQ(weak_force_step_limit<double>(), kWeakForceSteps);
  EXPECT_EQ((weak_force_step_limit<ceres::Jet<double, 6>>()), kWeakForceSteps);
  EXPECT_EQ(weak_force_step_limit<long double>(), kWeakForceSteps);
  EXPECT_EQ(weak_force_step_limit<Binary128>(), 10666);
  const auto limit_at = [](int bits) {
    const MpfrPrecisionGuard guard(bits);
    return weak_force_step_limit<Mpfr>();
  };
  EXPECT_EQ(limit_at(80), 7680);
  EXPECT_EQ(limit_at(256), 1020);
  EXPECT_EQ(limit_at(512), 137);
  EXPECT_EQ(limit_at(1024), 17);
  EXPECT_EQ(limit_at(4096), 1);

  const MpfrPrecisionGuard guard(4096);
  ProblemSpec spec = scaled_problem(ProblemKind::ClampedPinned, 1.0);  // d3 = e_z at the clamp
  test::right<PinnedEnd>(spec).position = Decimal3{0.0, 0.0, 1.0};
  const BoundaryProblem<Mpfr> problem(spec);
  std::vector<Mpfr> r(static_cast<std::size_t>(problem.num_residuals()));
  const std::vector<Mpfr> axial{Mpfr(0), Mpfr(0), Mpfr("0.5"), Mpfr("0.3"), Mpfr("0.4"), Mpfr("0.5")};
  try {
    problem.residual<Mpfr>(axial.data(), r.data());
    ADD_FAILURE() << "a rod with the force along d3 was integrated at 4096 bits";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("allowed at this precision"), std::string::npos) << error.what();
  }
  const std::vector<Mpfr> off_axis{Mpfr("5e-3"), Mpfr(0), Mpfr("0.5"), Mpfr("0.3"), Mpfr("0.4"), Mpfr("0.5")};
  problem.residual<Mpfr>(off_axis.data(), r.data());
  for (const Mpfr& ri : r) EXPECT_TRUE(is_finite(ri));
}

INSTANTIATE_TEST_SUITE_P(
    Rods, PureMoment,
    ::testing::Values(PureMomentCase{"half_circle", ProblemKind::ClampedClamped, M_PI, Vec3<double>(0, 1, 0)},
                      PureMomentCase{"helix", ProblemKind::ClampedClamped, 6.0, Vec3<double>(0, 0.6, 0.8)},
                      PureMomentCase{"twisted_arc", ProblemKind::ClampedClamped, 2.0, Vec3<double>(0.3, -0.5, 0.2)},
                      PureMomentCase{"straight_pinned", ProblemKind::ClampedPinned, 3.0, Vec3<double>(0, 0, 0), {Stage::Polish}}),
    [](const ::testing::TestParamInfo<PureMomentCase>& info) { return std::string(info.param.name); });

/// The weak-force rod of force F at the working precision (b = 0.8; M(0) does not depend on F).
RodParameters<Mpfr> weak_force_rod(const Mpfr& F) {
  return RodParameters<Mpfr>{Mpfr("0.8"), F, Mpfr("0.3"), Mpfr("0.2"), Mpfr("0.4"), Mpfr("0.1"), Mpfr("0.2"), Mpfr("0.3")};
}

/// log2 of the largest |a - b| over the components, relative to max(1, |b|).
double log2_error(const Vec3<Mpfr>& a, const Vec3<Mpfr>& b) {
  using std::abs;
  const Mpfr scale = std::max(Mpfr(1), Mpfr(b.norm()));
  double worst = -1e9;
  for (int i = 0; i < 3; ++i)
    if (a[i] != b[i]) worst = std::max(worst, to_double(Mpfr(log2(Mpfr(abs(a[i] - b[i]) / scale)))));
  return worst;
}

/// In Mpfr the weak-force position is the closed form's (M(0) - M(s)) / F at the working precision
/// plus the bits it loses (ClosedFormRod::position_at_raised_precision), O(1) in s; before, a
/// Taylor integration at the working precision, whose step costs 400 (80 bits) to 10^5 (1024
/// bits) double steps (fuzz/regressions/closed_form/mpfr-weak-force-near-cap-slow: 10.9 s).
/// Reference: the Taylor integration at 2p bits from the rod's state at s = 0 at 2p bits. Bound:
/// 2^-(p - 8) relative to max(1, |R|), times |M| / (F max(1, s)) outside the regime, where the
/// formula runs at p bits and loses up to 10 bits by design (weak_force_regime). The lost bits
/// range from 4 to 990 (F = 1e-300); the last two forces lie 1e-9 either side of the regime's
/// switch at s = 5 (F max(1, s) 1000 = |M(0)|).
TEST(WeakForceMpfr, PositionAtRaisedPrecisionMatchesTaylorAtTwiceTheBits) {
  for (const int bits : {80, 256}) {
    std::vector<Mpfr> forces;
    {
      const MpfrPrecisionGuard guard(2 * bits);
      for (const char* F : {"1e-5", "1e-12", "1e-40", "1e-300"}) forces.emplace_back(F);
      const Mpfr moment = ClosedFormRod<Mpfr>(weak_force_rod(Mpfr("1e-5"))).state(Mpfr(0)).M.norm();
      for (const char* side : {"0.999999999", "1.000000001"}) forces.push_back(Mpfr(moment * Mpfr(side) / 5000));
    }
    const std::vector<double> arcs{0.7, 5, 40};
    for (const Mpfr& F : forces) {
      std::vector<Vec3<Mpfr>> reference;
      {
        const MpfrPrecisionGuard guard(2 * bits);
        const RodState<Mpfr> at0 = ClosedFormRod<Mpfr>(weak_force_rod(F)).state(Mpfr(0));
        TaylorIvp<Mpfr> ivp(Vec3<Mpfr>(Mpfr(0), Mpfr(0), F), Mpfr("0.8"));
        std::vector<Mpfr> s_out;
        for (double s : arcs) s_out.emplace_back(s);
        for (const RodIvpState<Mpfr>& y : ivp.integrate({at0.R, at0.d1, at0.d2, at0.d3, at0.M}, s_out))
          reference.push_back(y.R);
      }
      const MpfrPrecisionGuard guard(bits);
      const ClosedFormRod<Mpfr> rod(weak_force_rod(Mpfr(F)));
      const double moment = to_double(rod.state(Mpfr(0)).M.norm());
      for (std::size_t i = 0; i < arcs.size(); ++i) {
        const double error = log2_error(rod.state(Mpfr(arcs[i])).R, reference[i]);
        // Outside the regime the formula at p bits loses log2 of this ratio (< 10 bits).
        const double ratio = moment / (to_double(F) * std::max(1.0, arcs[i]));
        const bool weak = weak_force_regime(to_double(F), moment, arcs[i]);
        const double bound = -(bits - 8) + (weak ? 0.0 : std::log2(std::max(1.0, ratio)));
        std::printf("[ accuracy ] %d bits, F %.9g, s %g (%s): log2 |R - Taylor at 2p| = %.1f, bound %.1f\n", bits,
                    to_double(F), arcs[i], weak ? "raised" : "at p bits", error, bound);
        EXPECT_LT(error, bound) << bits << " bits F " << to_double(F) << " s " << arcs[i];
      }
    }
  }
}

/// A weak-force rod given sin(beta0) beside z0 (as the boundary kinds give it; z0 = -0.737 takes
/// the complement 1 + z0 from it): R at s = 1, 256 bits, equal to the rod from z0 alone at 512
/// bits within 2^-(p - 8), F = 1e-30, 1e-10, 1e-5. weak_force_position rebuilt the rod at more
/// bits with the sin, consistent with z0 only to 2^-p, and R was off by 2^-165 at F = 1e-30.
TEST(WeakForceMpfr, PositionWithSinBeta0GivenMatchesZ0Alone) {
  const int bits = 256;
  const MpfrPrecisionGuard guard(bits);
  for (const char* force : {"1e-30", "1e-10", "1e-5"}) {
    const RodParameters<Mpfr> p{Mpfr("0.8"), Mpfr(force), Mpfr("0.3"), Mpfr("-0.4"), Mpfr("0.25"), Mpfr("-0.737"),
                                Mpfr("0.2"), Mpfr("0.1")};
    RodParameters<Mpfr> with_sin = p;
    with_sin.sin_beta0 = sqrt(Mpfr(1 - p.z0 * p.z0));
    const Vec3<Mpfr> R = ClosedFormRod<Mpfr>(with_sin).state(Mpfr(1)).R;
    const MpfrPrecisionGuard twice(2 * bits);
    const Vec3<Mpfr> reference = ClosedFormRod<Mpfr>(p).state(Mpfr(1)).R;
    double worst = -1e9;
    for (int i = 0; i < 3; ++i) worst = std::max(worst, to_double(Mpfr(log2(abs(Mpfr(R[i] - reference[i]))))));
    std::printf("[ accuracy ] F = %s, sin(beta0) given: log2 |R - R(512 bits)| = %.1f\n", force, worst);
    EXPECT_LT(worst, -(bits - 8)) << "F = " << force;
  }
}

/// 4096 bits, F = 1e-10 (33 bits lost): the raised closed form in well under a second (the Taylor
/// integration took 61 s for s = 1). Checked by dR/ds = d3 from a central difference of step
/// h = 2^-1400, which holds to h^2 |R^(3)| + eps / h ~ 2^-2690: bound 2^-2600.
TEST(WeakForceMpfr, FourThousandBitsByTheDerivative) {
  const MpfrPrecisionGuard guard(4096);
  const ClosedFormRod<Mpfr> rod(weak_force_rod(Mpfr("1e-10")));
  const Mpfr s(1), h = ldexp(Mpfr(1), -1400);
  const Vec3<Mpfr> ahead = rod.state(Mpfr(s + h)).R, behind = rod.state(Mpfr(s - h)).R;
  const Vec3<Mpfr> d3 = rod.state(s).d3;
  double worst = -1e9;
  for (int i = 0; i < 3; ++i) {
    using std::abs;
    worst = std::max(worst, to_double(Mpfr(log2(Mpfr(abs((ahead[i] - behind[i]) / (2 * h) - d3[i]))))));
  }
  std::printf("[ accuracy ] 4096 bits, F = 1e-10: log2 |dR/ds - d3| = %.0f\n", worst);
  EXPECT_LT(worst, -2600);
}

/// The left-load kinds' states in Mpfr (states_from_left_end) are the closed form's in the
/// weak-force regime and at force 0 (the helix about the moment), not the Taylor integration (a
/// step ~3700 double steps at 256 bits, capped by weak_force_step_limit), wherever the axis Z
/// (force, or moment at force 0) is not along d3: at 1e-2 to 1e-60 rad from it (the axis at
/// 2 log2(1 / angle) + 32 more bits, the frame orthonormal there), and along d3 to rounding.
/// Against the Taylor integration at 2p bits from the same left state: every vector within
/// 2^-(p - 8) (1 + |M| s) relative to max(1, |v|). The unloaded rod is straight, exactly. Before
/// the frame was made orthonormal at the added bits and sin(beta0) passed beside z0, the closed
/// form's M(0) was off by 2^-p / angle (2^-226 at 1e-10 rad) and MPFR integrated within 1e-3 rad.
TEST(WeakForceMpfr, LeftEndStatesByTheClosedFormMatchTaylorAtTwiceTheBits) {
  const int bits = 256;
  const MpfrPrecisionGuard guard(bits);
  // A left frame away from the axes: d1, d2, d3 from rotations by 0.3 and 0.7 rad.
  const Mpfr c1 = cos(Mpfr("0.3")), s1 = sin(Mpfr("0.3")), c2 = cos(Mpfr("0.7")), s2 = sin(Mpfr("0.7"));
  const Vec3<Mpfr> d1(c1, s1, Mpfr(0)), d2(-s1 * c2, c1 * c2, s2), d3(s1 * s2, -c1 * s2, c2);
  const Vec3<Mpfr> moment(Mpfr("0.3"), Mpfr("-0.4"), Mpfr("0.5"));
  const Vec3<Mpfr> across_d3 = d3.cross(Vec3<Mpfr>(Mpfr(1), Mpfr(0), Mpfr(0))).normalized();
  struct Case {
    const char* name;
    Vec3<Mpfr> force, moment;
  };
  const std::vector<Case> cases{
      {"force 0", Vec3<Mpfr>::Zero(), moment},
      {"force 1e-30 (weak)", Vec3<Mpfr>(Mpfr("1e-30"), Mpfr("2e-30"), Mpfr("-1e-30")), moment},
      {"force 1e-5 (weak)", Vec3<Mpfr>(Mpfr("1e-5"), Mpfr(0), Mpfr("1e-5")), moment},
      {"force 0.3, 1e-2 rad from d3", Vec3<Mpfr>(Mpfr("0.3") * (d3 + Mpfr("1e-2") * across_d3)), moment},
      {"force 0.3, 1e-3 rad from d3", Vec3<Mpfr>(Mpfr("0.3") * (d3 + Mpfr("1e-3") * across_d3)), moment},
      {"force 0.3, 1e-10 rad from d3", Vec3<Mpfr>(Mpfr("0.3") * (d3 + Mpfr("1e-10") * across_d3)), moment},
      {"force 0.3, 1e-30 rad from d3", Vec3<Mpfr>(Mpfr("0.3") * (d3 + Mpfr("1e-30") * across_d3)), moment},
      {"force 0.3, 1e-60 rad from d3", Vec3<Mpfr>(Mpfr("0.3") * (d3 + Mpfr("1e-60") * across_d3)), moment},
      {"force 0.3 d3 (along d3 to rounding)", Vec3<Mpfr>(Mpfr("0.3") * d3), moment},
      {"force 0, moment 1e-3 rad from d3", Vec3<Mpfr>::Zero(), Vec3<Mpfr>(Mpfr("0.6") * (d3 + Mpfr("1e-3") * across_d3))},
      {"force 0, moment 1e-12 rad from d3", Vec3<Mpfr>::Zero(),
       Vec3<Mpfr>(Mpfr("0.6") * (d3 + Mpfr("1e-12") * across_d3))},
  };
  const Mpfr b("0.8"), length(5);
  const std::vector<Mpfr> arcs{Mpfr(0), Mpfr(1), Mpfr(5)};
  for (const Case& c : cases) {
    const RodIvpState<Mpfr> left{Vec3<Mpfr>(Mpfr("0.1"), Mpfr(0), Mpfr("-0.2")), d1, d2, d3, c.moment};
    const std::vector<RodIvpState<Mpfr>> states = states_from_left_end(left, c.force, b, length, arcs);
    std::vector<RodIvpState<Mpfr>> reference;
    {
      const MpfrPrecisionGuard twice(2 * bits);
      reference = TaylorIvp<Mpfr>(c.force, b).integrate(left, arcs);
    }
    const double moment_norm = to_double(Mpfr(c.moment.norm()));
    for (std::size_t i = 0; i < arcs.size(); ++i) {
      double worst = -1e9;
      for (int v = 0; v < 5; ++v)
        worst = std::max(worst, log2_error(detail::block(states[i], v), detail::block(reference[i], v)));
      const double bound = -(bits - 8) + std::log2(1 + moment_norm * to_double(arcs[i]));
      std::printf("[ accuracy ] 256 bits, %s, s %g: log2 |state - Taylor at 512| = %.1f, bound %.1f\n", c.name,
                  to_double(arcs[i]), worst, bound);
      EXPECT_LT(worst, bound) << c.name << " s " << to_double(arcs[i]);
    }
  }
  const RodIvpState<Mpfr> unloaded{Vec3<Mpfr>::Zero(), d1, d2, d3, Vec3<Mpfr>::Zero()};
  const RodIvpState<Mpfr> end =
      states_from_left_end<Mpfr>(unloaded, Vec3<Mpfr>::Zero(), b, Mpfr(1e6), std::vector<Mpfr>{Mpfr(1e6)})[0];
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(end.R[k], Mpfr(Mpfr(1e6) * d3[k]));
    EXPECT_EQ(end.d1[k], d1[k]);
  }
}

}  // namespace
}  // namespace kirchhoff
