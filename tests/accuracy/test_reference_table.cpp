// ClosedFormRod in every scalar type against tests/data/reference_states.txt (Boost.Math style: a
// table of 40-digit states made by an independent method, the Taylor integration at 320 bits; see
// tests/data/make_reference_states.cpp), and its ceres::Jet derivatives against central
// differences at twice double's precision.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/closed_form.hpp"

namespace kirchhoff {
namespace {

struct ReferenceRow {
  RodParameters<double> p;
  double s;
  std::vector<std::string> outputs;  // R[3] d1[3] d3[3] M[3], 40 digits
};

std::vector<ReferenceRow> reference_rows() {
  std::ifstream in(KIRCHHOFF_TEST_DATA "/reference_states.txt");
  std::vector<ReferenceRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    ReferenceRow row;
    fields >> row.p.twist_ratio >> row.p.F >> row.p.Mz >> row.p.M3 >> row.p.P >> row.p.z0 >> row.p.alpha0 >>
        row.p.gamma0 >> row.s;
    std::string value;
    while (fields >> value) row.outputs.push_back(value);
    if (row.outputs.size() == 12) rows.push_back(row);
  }
  return rows;
}

/// x at the comparison precision: exactly, or (Binary128) to 60 digits, far below its eps.
template <class T>
Mpfr to_reference(const T& x) {
  if constexpr (std::is_same_v<T, Binary128>) {
    return Mpfr(x.str(60, std::ios_base::scientific).c_str());
  } else {
    return Mpfr(x);
  }
}

/// Largest difference between the closed form in T and the table, in units of eps of T, over all
/// rows (R relative to max(1, |R|); the frame and M absolute), divided by 1 + lambda s.
template <class T>
double worst_units(int bits) {
  std::optional<MpfrPrecisionGuard> guard;
  if constexpr (std::is_same_v<T, Mpfr>) guard.emplace(bits);
  const double eps = to_double(ScalarTraits<T>::epsilon());  // of T, before the comparison's precision
  const std::vector<ReferenceRow> rows = reference_rows();
  EXPECT_EQ(rows.size(), 72u);
  double worst = 0;
  for (const ReferenceRow& row : rows) {
    const RodParameters<double>& q = row.p;
    const ClosedFormRod<T> rod(RodParameters<T>{T(q.twist_ratio), T(q.F), T(q.Mz), T(q.M3), T(q.P), T(q.z0),
                                                T(q.alpha0), T(q.gamma0)});
    const RodState<T> st = rod.state(T(row.s));
    MpfrPrecisionGuard compare(256);
    std::vector<Mpfr> ref;
    for (const std::string& v : row.outputs) ref.push_back(Mpfr(v.c_str()));
    const Mpfr R_scale = std::max<Mpfr>(Mpfr(1), Mpfr(sqrt(ref[0] * ref[0] + ref[1] * ref[1] + ref[2] * ref[2])));
    const Vec3<T>* got[] = {&st.R, &st.d1, &st.d3, &st.M};
    const double growth = 1 + to_double(rod.lambda()) * row.s;
    for (int v = 0; v < 4; ++v) {
      for (int i = 0; i < 3; ++i) {
        const Mpfr value = to_reference((*got[v])[i]);
        const Mpfr error = abs(value - ref[3 * v + i]) / (v == 0 ? R_scale : Mpfr(1));
        worst = std::max(worst, to_double(error) / eps / growth);
      }
    }
  }
  std::printf("%d bits: worst %.1f eps (1 + lambda s)\n", bits, worst);
  return worst;
}

std::string text_of(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

// Every type within 1024 eps (1 + lambda s) of the 40-digit table (measured: 209 double, 293 long
// double, 251 binary128, 116 at MPFR 120 bits; 72 states, s up to 10, |F| <= 2, |M| ~ 1).
TEST(ReferenceTable, Double) { EXPECT_LE(worst_units<double>(53), 1024); }
TEST(ReferenceTable, LongDouble) { EXPECT_LE(worst_units<long double>(64), 1024); }
TEST(ReferenceTable, Binary128) { EXPECT_LE(worst_units<Binary128>(113), 1024); }
TEST(ReferenceTable, Mpfr120) { EXPECT_LE(worst_units<Mpfr>(120), 1024); }

/// d(state)/d(F, Mz, M3, P, z0, alpha0, gamma0) in ceres::Jet against central differences at
/// 106 bits, step 1e-15 (truncation ~1e-30 x third derivative, rounding ~1e-17): to
/// 1e-9 (1 + |derivative|) over the table's parameter sets at s = 2.
TEST(ClosedFormJet, DerivativesMatchCentralDifferencesAtTwicePrecision) {
  using Jet = ceres::Jet<double, 7>;
  int compared = 0;
  for (const ReferenceRow& row : reference_rows()) {
    if (row.s != 2) continue;
    const RodParameters<double>& q = row.p;
    const std::vector<double> x{q.F, q.Mz, q.M3, q.P, q.z0, q.alpha0, q.gamma0};
    const auto parameters = [&](const auto& v, auto zero) {
      using S = decltype(zero);
      return RodParameters<S>{S(q.twist_ratio), v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
    };
    std::vector<Jet> xj;
    for (int j = 0; j < 7; ++j) xj.push_back(Jet(x[j], j));
    const RodState<Jet> sj = ClosedFormRod<Jet>(parameters(xj, Jet(0))).state(Jet(2.0));
    const Vec3<Jet>* jet_outputs[] = {&sj.R, &sj.d1, &sj.d2, &sj.d3, &sj.M};

    MpfrPrecisionGuard guard(106);
    const Mpfr h("1e-15");
    for (int j = 0; j < 7; ++j) {
      std::vector<Mpfr> xp, xm;
      for (double v : x) xp.push_back(Mpfr(v));
      xm = xp;
      xp[j] += h;
      xm[j] -= h;
      const RodState<Mpfr> sp = ClosedFormRod<Mpfr>(parameters(xp, Mpfr(0))).state(Mpfr(2));
      const RodState<Mpfr> sm = ClosedFormRod<Mpfr>(parameters(xm, Mpfr(0))).state(Mpfr(2));
      const Vec3<Mpfr>* plus[] = {&sp.R, &sp.d1, &sp.d2, &sp.d3, &sp.M};
      const Vec3<Mpfr>* minus[] = {&sm.R, &sm.d1, &sm.d2, &sm.d3, &sm.M};
      for (int v = 0; v < 5; ++v) {
        for (int i = 0; i < 3; ++i) {
          const double fd = to_double(Mpfr(((*plus[v])[i] - (*minus[v])[i]) / (2 * h)));
          const double jet = (*jet_outputs[v])[i].v[j];
          EXPECT_NEAR(jet, fd, 1e-9 * (1 + std::abs(fd))) << "output " << v << "[" << i << "], parameter " << j
                                                          << ", set F = " << text_of(q.F);
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 24 * 7 * 15);
}

}  // namespace
}  // namespace kirchhoff
