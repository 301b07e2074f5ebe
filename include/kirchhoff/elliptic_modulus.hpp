#pragma once
/// \file
/// Jacobi elliptic functions sn, cn, dn, am of one modulus, and the complete integrals that every
/// evaluation at it shares (K, D, RJ), for every scalar of scalar.hpp.
///
/// The parameter m = k^2 in [0, 1] and the complementary m1 = 1 - m are both passed by the
/// caller: near the separatrix m1 is known to full relative precision only from root
/// differences, never as 1 - m. Jacobi functions reduce u = 2 j K + r, |r| <= K, so
/// am(u) = j pi + am(r) is continuous and increasing with the branch fixed exactly (no
/// nearest-multiple guess). Algorithm: AGM/descending Landen (Bulirsch 1965), one sin and one cos
/// per call, the AGM sequence precomputed per modulus. m1 = 0 exactly (the separatrix k = 1) is
/// exact: sn = tanh, cn = dn = sech, K infinite.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <boost/container/small_vector.hpp>

#include "kirchhoff/detail/carlson.hpp"
#include "kirchhoff/detail/mpfr_fast.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// sn, cn, dn at one argument.
template <class T>
struct JacobiValues {
  T sn, cn, dn;
};

/// Jacobi functions at u = 2 period K + r with |r| <= K: the values at r (cn >= 0 there) and the
/// period index. sn(u) = (-1)^period sn(r), cn(u) = (-1)^period cn(r), dn(u) = dn(r),
/// am(u) = period pi + atan2(sn(r), cn(r)).
template <class T>
struct ReducedJacobi {
  long period = 0;
  T r;
  JacobiValues<T> at_r;
  /// sin and cos of v = pi r / (2K) (the argument of the theta functions); 0 and 1 when not
  /// periodic.
  T sin_v{0}, cos_v{1};
  /// The values at u itself.
  JacobiValues<T> at_u() const {
    const T sign = (period % 2 == 0) ? T(1) : T(-1);
    return {sign * at_r.sn, sign * at_r.cn, at_r.dn};
  }
};

/// An elliptic modulus with what every evaluation at it shares: K, the AGM sequence of sn, and
/// the complete D(m) = (K - E)/m.
template <class T>
class EllipticModulus {
 public:
  /// m = 0 in closed form (K = pi/2, D = pi/4, AGM(1, 1) = 1): what a ClosedFormRod holds before
  /// its own modulus, without the AGM and Carlson loop of the general constructor.
  EllipticModulus() : m_(0), m1_(1), kprime_(1), K_(ScalarTraits<T>::pi() / 2), D_(ScalarTraits<T>::pi() / 4) {
    agm_a_.push_back(T(1));
    agm_b_.push_back(T(1));
  }
  /// m, m1 >= 0 with m + m1 = 1 to rounding; throws std::domain_error otherwise. Without
  /// `with_D`, D() is left 0 (a Carlson loop saved where only the frame is wanted).
  EllipticModulus(const T& m, const T& m1, bool with_D = true) : m_(m), m1_(m1) {
    using std::abs;
    using std::sqrt;
    if (!(m >= 0) || !(m1 >= 0) || !is_finite(m) || !is_finite(m1) ||
        abs(m + m1 - 1) > 64 * ScalarTraits<T>::epsilon())
      throw std::domain_error("EllipticModulus: need m, m1 >= 0 and m + m1 = 1");
    if (m1_ == 0) return;  // separatrix: K infinite, no AGM
    kprime_ = sqrt(m1_);
    // AGM(1, k'): a_i and sqrt(b_i) of Bulirsch's sncndn; stops when |a - b| <= sqrt(eps) a,
    // after which one more arithmetic mean is exact to eps (quadratic convergence).
    const T tol = sqrt(ScalarTraits<T>::epsilon());
    T a(1), mc = m1_;
    for (int i = 0; i < 64; ++i) {
      agm_a_.push_back(a);
      mc = sqrt(mc);
      agm_b_.push_back(mc);
      const T c = (a + mc) / 2;
      if (abs(a - mc) <= tol * a) {
        agm_ = c;
        break;
      }
      mc *= a;
      a = c;
    }
    K_ = ScalarTraits<T>::pi() / (2 * agm_);
    if (with_D)
      D_ = detail::use_fast_mpfr<T>() ? complete_D_by_agm() : T(detail::carlson_rd<T>(T(0), m1_, T(1)) / 3);
  }

  const T& m() const { return m_; }
  const T& m1() const { return m1_; }
  /// False at the separatrix m1 = 0, where K is infinite and nothing is periodic.
  bool periodic() const { return m1_ != 0; }
  /// K(m); only when periodic().
  const T& K() const { return K_; }
  /// sqrt(m1); only when periodic().
  const T& kprime() const { return kprime_; }
  /// Complete D(m) = (K - E)/m; only when periodic() (0 when built without it).
  const T& D() const { return D_; }
  /// AGM(1, k') = pi / (2K); only when periodic().
  const T& agm() const { return agm_; }

  /// The complete RJ(0, m1, 1, p_k) = 3 (Pi(n) - K) / n with n = 1 - p_k, for p_k > 0; only when
  /// periodic(). On the fast MPFR path, for 2^-10 <= p_k <= 1, by the AGM of Pi (DLMF 19.8.6):
  /// RJ = 3 K S / (2p), S = sum_j Q_j, Q_0 = 1, Q_(j+1) = Q_j e_j / 2,
  /// e_j = (p_j^2 - a_j g_j) / (p_j^2 + a_j g_j), p_0^2 = p, p_(j+1) = (p_j^2 + a_j g_j) / (2 p_j),
  /// (a_j, g_j) the AGM of (1, k'): quadratically convergent, where Carlson's loop takes bits / 16
  /// passes. S ~ sqrt(p) cancels ~log2(1/p)/2 bits (5 at p = 2^-10): the sums run at the working
  /// precision + 24 bits and are rounded once. Elsewhere (and for every other scalar): one Carlson
  /// loop for all p_k.
  template <std::size_t N>
  std::array<T, N> complete_rj(const std::array<T, N>& p) const {
    if constexpr (std::is_same_v<T, Mpfr>) {
      const bool by_agm = detail::use_fast_mpfr<T>() &&
                          std::all_of(p.begin(), p.end(), [](const T& pk) { return pk >= T(1) / 1024 && pk <= 1; });
      if (by_agm) return complete_rj_by_agm(p);
    }
    return detail::carlson_rf_rj<T, N>(T(0), m1_, T(1), p).rj;
  }

  /// sn, cn, dn at u, reduced to |r| <= K.
  ReducedJacobi<T> reduce(const T& u) const {
    ReducedJacobi<T> out;
    if (!periodic()) {
      out.period = 0;
      out.r = u;
      out.at_r = separatrix(u);
      return out;
    }
    // The period from the double rounding of u / 2K, then corrected at the working precision:
    // within double's epsilon of u = (2j + 1) K the rounding may pick the neighbouring period,
    // and |r| > K would put am(r) past +-pi/2, where the integrals built on cn^2 mirror it.
    // Past 2^52 periods the index is no longer an exact double and r = u - 2 j K keeps no digit
    // at 53 bits (at more bits, few): refused, never a wrapped-around index.
    const double periods = to_double(u / (2 * K_));
    if (!(std::abs(periods) < 0x1p52))
    {
      char text[160];
      std::snprintf(text, sizeof text, "lambda s + u0 spans %.3g periods of z, more than 2^52: beyond the reduction to one period",
                    periods);
      throw InvalidInput("s", text);
    }
    out.period = std::lround(periods);
    out.r = u - 2 * T(static_cast<double>(out.period)) * K_;
    if (out.r > K_) {
      ++out.period;
      out.r -= 2 * K_;
    } else if (out.r < -K_) {
      --out.period;
      out.r += 2 * K_;
    }
    out.at_r = sncndn_near(out.r, &out.sin_v, &out.cos_v);
    return out;
  }

  JacobiValues<T> sncndn(const T& u) const { return reduce(u).at_u(); }

  /// am(u|m), continuous and increasing in u.
  T am(const T& u) const {
    using std::atan2;
    const ReducedJacobi<T> j = reduce(u);
    return T(static_cast<double>(j.period)) * ScalarTraits<T>::pi() + detail::fast_atan2(j.at_r.sn, j.at_r.cn);
  }

 private:
  /// D = (K - E)/m = K sum_n 2^(n-1) c_n^2 / m over the AGM(1, k') (a_n, c_n), c_0^2 = m,
  /// c_(n+1) = c_n^2 / (4 a_(n+1)): terms of one sign, quadratically convergent (the fast MPFR
  /// path; the Carlson RD takes ~40 duplication steps at 256 bits).
  T complete_D_by_agm() const {
    using std::sqrt;
    const T eps = ScalarTraits<T>::epsilon();
    T a(1), b = kprime_, t(1), weight = T(1) / 2, sum = weight;  // t_n = c_n^2 / m
    for (int i = 0; i < 64 + ScalarTraits<T>::bits(); ++i) {
      const T next = (a + b) / 2;
      b = sqrt(a * b);
      a = next;
      t = m_ * t * t / (16 * a * a);
      weight *= 2;
      const T term = weight * t;
      sum += term;
      if (term <= eps * sum) break;
    }
    return K_ * sum;
  }

  /// complete_rj's AGM of Pi for every p_k at once: one AGM of (1, k') carries the p_j, Q_j, S
  /// recurrences of each p_k, each frozen once its Q_j is below eps S.
  template <std::size_t N>
  std::array<T, N> complete_rj_by_agm(const std::array<T, N>& p_in) const {
    using std::abs;
    using std::sqrt;
    std::array<T, N> value;
    {
      const MpfrPrecisionGuard guard(ScalarTraits<T>::bits() + 24);
      const T eps = ScalarTraits<T>::epsilon();
      std::array<T, N> p, pj, Q, S;
      std::array<bool, N> done{};
      for (std::size_t k = 0; k < N; ++k) {
        p[k] = at_working_precision(p_in[k]);
        pj[k] = sqrt(p[k]);
        Q[k] = T(1);
        S[k] = T(0);
      }
      T a(1), g = sqrt(at_working_precision(m1_));
      for (int j = 0; j < 64 + ScalarTraits<T>::bits(); ++j) {
        const T ag = a * g;
        bool all_done = true;
        for (std::size_t k = 0; k < N; ++k) {
          if (done[k]) continue;
          const T pj2 = pj[k] * pj[k];
          S[k] += Q[k];
          Q[k] *= (pj2 - ag) / (2 * (pj2 + ag));
          pj[k] = (pj2 + ag) / (2 * pj[k]);
          all_done = all_done && abs(Q[k]) <= eps * S[k];
        }
        const T next = (a + g) / 2;
        g = sqrt(ag);
        a = next;
        if (abs(a - g) > eps * a) continue;
        for (std::size_t k = 0; k < N; ++k) done[k] = done[k] || abs(Q[k]) <= eps * S[k];
        if (all_done) break;
      }
      // 3 K S / (2p), K = pi / (2 AGM), AGM = (a + g) / 2
      for (std::size_t k = 0; k < N; ++k) value[k] = 3 * ScalarTraits<T>::pi() * S[k] / (2 * (a + g) * p[k]);
    }
    for (T& v : value) v = at_working_precision(v);
    return value;
  }

  static JacobiValues<T> separatrix(const T& u) {
    using std::cosh;
    using std::tanh;
    const T sech = 1 / cosh(u);
    return {tanh(u), sech, sech};
  }

  /// Bulirsch's sncndn for |u| <= K: descending Landen back-recursion on cot(agm u).
  JacobiValues<T> sncndn_near(const T& u, T* sin_v = nullptr, T* cos_v = nullptr) const {
    using std::cos;
    using std::sin;
    using std::sqrt;
    auto [sn, cn] = detail::fast_sincos(T(u * agm_));
    if (sin_v) *sin_v = sn;
    if (cos_v) *cos_v = cn;
    // u^2 < eps: sn = u, cn = 1 - u^2/2, dn = 1 - m u^2/2 to rounding (the first terms left out
    // are (1 + m) u^3 / 6, relative u^2 / 6, and O(u^4)). The recursion below divides by
    // sin(agm u): at u = 0 it would give a Jet derivative of sn of agm instead of 1, and for
    // |u| < ~1e-154 in double its cot overflows (NaN) (a rod starting at a turning point, P = 0).
    if (u * u < ScalarTraits<T>::epsilon()) {
      const T half_u2 = u * u / 2;
      return {u, T(1 - half_u2), T(1 - m_ * half_u2)};
    }
    T dn(1);
    T a = cn / sn;
    T c = agm_ * a;
    for (std::size_t i = agm_a_.size(); i-- > 0;) {
      const T b = agm_a_[i];
      a *= c;
      c *= dn;
      dn = (agm_b_[i] + a) / (b + a);
      a = c / b;
    }
    const T s = 1 / sqrt(c * c + 1);
    sn = (sn >= 0) ? s : T(-s);
    cn = c * sn;
    // cn >= 0 on |u| <= K; at u = +-K rounding can leave it at -eps, a sign that ceres::Jet
    // derivatives carry into sqrt(cn^2) (ClosedFormRod::phase's Carlson arguments): 0 instead, a
    // Jet keeping its derivative (phase() then adds the derivative a zero argument drops).
    if (cn < 0) {
      if constexpr (IsJet<T>::value) cn.a = 0;
      else cn = T(0);
    }
    return {sn, cn, dn};
  }

  T m_, m1_;
  T kprime_{0}, K_{0}, D_{0}, agm_{1};
  /// The AGM sequence, inline up to 12 steps (double: 4 at m1 = 1/2, 7 at 1e-10, 12 at 1e-300;
  /// more on the heap): a modulus per residual evaluation then allocates nothing.
  boost::container::small_vector<T, 12> agm_a_, agm_b_;
};

}  // namespace kirchhoff
