#pragma once
/// \file
/// Jacobi elliptic functions and incomplete elliptic integrals for every scalar of scalar.hpp.
///
/// Conventions (DLMF ch. 19, 22; Boost.Math's sign of n):
///   parameter m = k^2 in [0, 1] and complementary parameter m1 = 1 - m, both passed by the
///   caller, because near the separatrix m1 is known to full relative precision only from root
///   differences, never as 1 - m;
///   F(phi|m) = int_0^phi dt / sqrt(1 - m sin^2 t),   E(phi|m) = int_0^phi sqrt(1 - m sin^2 t) dt,
///   D(phi|m) = int_0^phi sin^2 t / sqrt(1 - m sin^2 t) dt = (F - E) / m,
///   Pi(n; phi|m) = int_0^phi dt / ((1 - n sin^2 t) sqrt(1 - m sin^2 t)), n < 1.
/// Any real amplitude: phi = j pi + phi_r, |phi_r| <= pi/2, and each integral adds 2 j times its
/// complete value. Jacobi functions reduce u = 2 j K + r, |r| <= K, so am(u) = j pi + am(r) is
/// continuous and increasing with the branch fixed exactly (no nearest-multiple guess).
/// Algorithms: AGM/descending Landen for sn, cn, dn (Bulirsch 1965, one sin and one cos per call,
/// the AGM sequence precomputed per modulus), Carlson's RF, RD, RJ for the integrals.
/// m1 = 0 exactly (the separatrix k = 1) is exact: sn = tanh, cn = dn = sech, K infinite.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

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

/// D, Pi of a circular characteristic n in (m, 1) and Pi of a negative one n = -nu at reduced
/// arguments |r| <= K by theta series (the fast MPFR path of the closed form; DLMF 22.16, 19.7,
/// Byrd & Friedman 410-414). Each is a multiple of r, from the complete integral, plus a periodic
/// part in v = pi r / (2K):
///   D(am r) = r D/K - Z(r)/m,          Z(r) = (pi/2K) theta4'(v) / theta4(v),
///   Pi(n; am r) = r Pi(n)/K + sqrt(n / ((n - m)(1 - n))) arg theta3(v + i b1),   m < n < 1,
///   Pi(-nu; am r) = r Pi(-nu)/K + sqrt(nu / ((m + nu)(1 + nu))) arg theta4(v + i b2),
/// from Jacobi's Pi(u, a) = u Z(a) + ln(Theta(u - a)/Theta(u + a))/2 with n = m sn^2(K + i B1),
/// -nu = m sn^2(i B2), b = pi B/(2K); both arguments are continuous and 0 at v = 0 and +-pi/2.
/// The series converge like q^(n^2 - n), q the nome. Used only where no sum cancels by more than
/// ~10 bits: q <= 1/2 (m1 >~ 1e-5), m > 0, 1 - n >= 2^-10, n - m > 0, nu <= 2^10; active() is
/// false otherwise (and for every scalar but Mpfr), and the caller takes the Carlson loop.
/// Everything runs at the working precision + guard_bits() (24 + 2 log2(bits): the rotations and
/// the hyperbolic recurrences lose ~log2(terms) bits, the sums at most the ~10 bits that the
/// thresholds allow) and is rounded once to the working precision, the sums of each call in raw
/// MPFR (mpfr_theta_sums: no allocation, no change of the default precision); with the complete integrals
/// given to 1/2 ulp the error is about 1 ulp of max(|value|, |r complete / K|) (the linear and
/// periodic parts cancel where the integral is much smaller than r times its mean rate: near
/// r = 0 for D, n -> 1 for Pi).
template <class T>
class ThetaIntegrals {
 public:
  /// n, 1 - n, n - m > 0 (each without cancellation) and the complete (Pi(n) - K)/n.
  struct Circular {
    T n, one_minus_n, n_minus_m, complete_pix;
  };
  /// nu > 0 and the complete Pi(-nu).
  struct Negative {
    T nu, complete_pi;
  };
  /// D(am r), (Pi(n; am r) - r)/n and Pi(-nu; am r) (0 for a characteristic not given).
  struct Values {
    T D, pix, pi;
  };

  ThetaIntegrals() = default;
  /// Inactive unless T is Mpfr, the modulus periodic and every condition above holds.
  ThetaIntegrals(const EllipticModulus<T>& mod, const Circular* circular, const Negative* negative) {
    if constexpr (std::is_same_v<T, Mpfr>) build(mod, circular, negative);
  }
  bool active() const { return active_; }

  /// Guard bits of the series at the current precision.
  static int guard_bits() { return 24 + 2 * static_cast<int>(std::ceil(std::log2(ScalarTraits<T>::bits()))); }

  /// At j.r (|r| <= K), with j.sin_v, j.cos_v.
  Values at(const ReducedJacobi<T>& j) const {
    if constexpr (std::is_same_v<T, Mpfr>) {
      detail::ThetaCoefficients c;
      c.terms = t4_.size();
      c.terms1 = c1_.size();
      c.terms2 = c2_.size();
      c.t4 = t4_.data();
      c.z4 = z4_.data();
      c.c1 = c1_.data();
      c.s1 = s1_.data();
      c.c2 = c2_.data();
      c.s2 = s2_.data();
      c.lin_D = &lin_D_;
      c.lin1 = &lin1_;
      c.per1 = &per1_;
      c.lin2 = &lin2_;
      c.per2 = &per2_;
      c.has1 = has1_;
      c.has2 = has2_;
      Values out{T(0), T(0), T(0)};  // at the working precision: the results are rounded to it once
      detail::mpfr_theta_sums(work_bits_, c, j.r.backend().data(), j.sin_v.backend().data(), j.cos_v.backend().data(),
                              out.D.backend().data(), out.pix.backend().data(), out.pi.backend().data());
      return out;
    } else {
      return sums(j.r, j.sin_v, j.cos_v);
    }
  }

 private:
  Values sums(const T& r, const T& sin_v, const T& cos_v) const {
    // cos 2kv, sin 2kv by rotation (the error grows like k ulps; k <= t4_.size()).
    const T cos2 = (cos_v - sin_v) * (cos_v + sin_v), sin2 = 2 * sin_v * cos_v;
    T ck = cos2, sk = sin2;
    T theta4(1), dtheta4(0), re1(1), im1(0), re2(1), im2(0);
    for (std::size_t k = 0; k < t4_.size(); ++k) {
      if (k > 0) {
        const T next = ck * cos2 - sk * sin2;
        sk = sk * cos2 + ck * sin2;
        ck = next;
      }
      theta4 += t4_[k] * ck;
      dtheta4 += z4_[k] * sk;
      if (k < c1_.size()) {
        re1 += c1_[k] * ck;
        im1 -= s1_[k] * sk;
      }
      if (k < c2_.size()) {
        re2 += c2_[k] * ck;
        im2 -= s2_[k] * sk;
      }
    }
    Values out{T(r * lin_D_ - dtheta4 / theta4), T(0), T(0)};
    if (has1_) out.pix = r * lin1_ + per1_ * detail::fast_atan2(im1, re1);
    if (has2_) out.pi = r * lin2_ + (c2_.empty() ? T(0) : T(per2_ * detail::fast_atan2(im2, re2)));
    return out;
  }

  void build(const EllipticModulus<T>& mod, const Circular* circular_in, const Negative* negative_in) {
    using std::abs;
    using std::cosh;
    using std::exp;
    using std::sinh;
    using std::sqrt;
    if (!mod.periodic() || !(mod.m() > 0)) return;
    // Everything below at the working precision + guard bits (inputs raised exactly): the
    // hyperbolic recurrences lose ~log2(terms) bits. MpfrPrecisionGuard is process-wide in
    // Boost 1.74 (per thread once #6 section 2 lands): a rod is built on one thread at a time.
    work_bits_ = ScalarTraits<T>::bits() + guard_bits();
    const MpfrPrecisionGuard guard(work_bits_);
    const auto wide = [](const T& x) { return at_working_precision(x); };
    const T eps = ScalarTraits<T>::epsilon();
    const T m = wide(mod.m()), m1 = wide(mod.m1());
    // The nome q = exp(-pi K'/K) = exp(-pi AGM(1, k') / AGM(1, k)), both AGMs anew at this
    // precision: q's relative error is the exponent's times ln(1/q), ~40 ulps at m ~ 1e-12 else.
    T q;
    detail::mpfr_nome(q.backend().data(), m.backend().data(), m1.backend().data(), work_bits_);
    T agm;
    mpfr_sqrt(agm.backend().data(), m1.backend().data(), MPFR_RNDN);
    mpfr_agm(agm.backend().data(), T(1).backend().data(), agm.backend().data(), MPFR_RNDN);
    const T K = ScalarTraits<T>::pi() / (2 * agm);
    Circular circular_wide;
    Negative negative_wide;
    const Circular* circular = nullptr;
    const Negative* negative = nullptr;
    if (circular_in) {
      circular_wide = {wide(circular_in->n), wide(circular_in->one_minus_n), wide(circular_in->n_minus_m),
                       wide(circular_in->complete_pix)};
      circular = &circular_wide;
    }
    if (negative_in) {
      negative_wide = {wide(negative_in->nu), wide(negative_in->complete_pi)};
      negative = &negative_wide;
    }
    if (!(q <= T(0.5))) return;
    if (circular && !(circular->one_minus_n >= T(1) / 1024 && circular->n_minus_m > 0)) return;
    if (negative && !(negative->nu > 0 && negative->nu <= T(1024))) return;
    lin_D_ = wide(mod.D()) / K;
    // b = agm B with B = F(asin s | m1) = s RF(cn^2, dn^2, 1), sn, cn, dn of parameter m1 at B
    // written without cancellation.
    const auto shifts = [&](const T& sn2, const T& cn2, const T& dn2) {
      const T two_b = 2 * agm * sqrt(sn2) * detail::carlson_rf<T>(cn2, dn2, T(1));
      return std::array<T, 2>{cosh(two_b), sinh(two_b)};
    };
    std::array<T, 2> h1{T(1), T(0)}, h2{T(1), T(0)};
    if (circular) {
      const T &n = circular->n, &n1 = circular->one_minus_n, &nm = circular->n_minus_m;
      // sn^2 = (n - m)/(n m1), cn^2 = m (1 - n)/(n m1), dn^2 = m/n.
      h1 = shifts(nm / (n * m1), m * n1 / (n * m1), m / n);
      per1_ = 1 / sqrt(n * nm * n1);
      lin1_ = circular->complete_pix / K;
      has1_ = true;
    }
    if (negative) {
      const T& nu = negative->nu;
      // sn^2 = nu/(m + nu), cn^2 = m/(m + nu), dn^2 = m (1 + nu)/(m + nu).
      h2 = shifts(nu / (m + nu), m / (m + nu), m * (1 + nu) / (m + nu));
      per2_ = sqrt(nu / ((m + nu) * (1 + nu)));
      lin2_ = negative->complete_pi / K;
      has2_ = true;
    }
    // Terms k = 1, 2, ...: q^(k^2), cosh(2kb), sinh(2kb) by recurrence (sums of positive terms).
    T qk2 = q, q_step = q * q * q;  // q^(k^2), q^(2k + 1)
    const T q2 = q * q;
    std::array<T, 2> hk1 = h1, hk2 = h2;
    const T stop = eps / 64;
    bool more1 = has1_, more2 = has2_;
    for (int k = 1; k <= 100000; ++k) {
      const T sign = (k % 2 == 0) ? T(1) : T(-1);
      t4_.push_back(2 * sign * qk2);
      z4_.push_back(-4 * sign * T(k) * qk2 * agm / m);
      if (more1) {
        c1_.push_back(2 * qk2 * hk1[0]);
        s1_.push_back(2 * qk2 * hk1[1]);
        more1 = c1_.back() > stop * c1_.front() || s1_.back() > stop * s1_.front();
      }
      if (more2) {
        c2_.push_back(2 * sign * qk2 * hk2[0]);
        s2_.push_back(2 * sign * qk2 * hk2[1]);
        more2 = abs(c2_.back()) > stop * abs(c2_.front()) || abs(s2_.back()) > stop * abs(s2_.front());
      }
      if (!more1 && !more2 && abs(t4_.back()) <= stop * abs(t4_.front()) &&
          abs(z4_.back()) <= stop * abs(z4_.front()))
        break;
      qk2 *= q_step;
      q_step *= q2;
      hk1 = {T(hk1[0] * h1[0] + hk1[1] * h1[1]), T(hk1[1] * h1[0] + hk1[0] * h1[1])};
      hk2 = {T(hk2[0] * h2[0] + hk2[1] * h2[1]), T(hk2[1] * h2[0] + hk2[0] * h2[1])};
    }
    active_ = true;
  }

  bool active_ = false, has1_ = false, has2_ = false;
  int work_bits_ = 0;               ///< precision of everything below
  T lin_D_{0}, lin1_{0}, lin2_{0};  ///< D/K, (Pi(n) - K)/(n K), Pi(-nu)/K
  T per1_{0}, per2_{0};             ///< coefficients of the arguments
  std::vector<T> t4_, z4_;          ///< theta4(v) = 1 + sum t4_k cos 2kv; Z/m = sum z4_k sin 2kv / theta4
  std::vector<T> c1_, s1_, c2_, s2_;  ///< theta3(v + i b1) = 1 + sum c1_k cos 2kv - i s1_k sin 2kv; theta4(v + i b2) alike
};

/// Amplitude reduction phi = j pi + phi_r with |phi_r| <= pi/2, and the Carlson arguments there.
template <class T>
struct ReducedAmplitude {
  long period;
  T sin_r, cos_r;  ///< sin and cos of phi_r; cos_r >= 0
};

template <class T>
ReducedAmplitude<T> reduce_amplitude(const T& phi) {
  using std::cos;
  using std::sin;
  using std::abs;
  const T pi = ScalarTraits<T>::pi();
  // No reduction for |phi| <= pi/2: phi = fl(pi/2) would round to j = 1 and lose r's accuracy.
  // Otherwise j from the double rounding of phi / pi, corrected at the working precision so that
  // |r| <= pi/2 (within double's epsilon of a half-integer the rounding may miss by one).
  const T half_pi = pi / 2;
  long j = (abs(phi) <= half_pi) ? 0 : std::lround(to_double(phi / pi));
  T r = phi - T(static_cast<double>(j)) * pi;
  if (r > half_pi) {
    ++j;
    r -= pi;
  } else if (r < -half_pi) {
    --j;
    r += pi;
  }
  const auto [sin_r, cos_r] = detail::fast_sincos(r);
  return {j, sin_r, cos_r};
}

/// F(phi|m) with m1 = 1 - m given.
template <class T>
T ellint_F(const T& phi, const T& m, const T& m1) {
  const ReducedAmplitude<T> a = reduce_amplitude(phi);
  const T s = a.sin_r, c = a.cos_r;
  T value = s * detail::carlson_rf<T>(c * c, m1 + m * c * c, T(1));
  if (a.period != 0) {
    if (m1 == 0) throw std::domain_error("ellint_F: |phi| > pi/2 at m = 1 diverges");
    value += 2 * T(static_cast<double>(a.period)) * detail::carlson_rf<T>(T(0), m1, T(1));
  }
  return value;
}

/// D(phi|m) = (F - E)/m, finite as m -> 0.
template <class T>
T ellint_D(const T& phi, const T& m, const T& m1) {
  const ReducedAmplitude<T> a = reduce_amplitude(phi);
  const T s = a.sin_r, c = a.cos_r;
  T value = s * s * s * detail::carlson_rd<T>(c * c, m1 + m * c * c, T(1)) / 3;
  if (a.period != 0) {
    if (m1 == 0) throw std::domain_error("ellint_D: |phi| > pi/2 at m = 1 diverges");
    value += 2 * T(static_cast<double>(a.period)) * detail::carlson_rd<T>(T(0), m1, T(1)) / 3;
  }
  return value;
}

/// E(phi|m) = m1 F + (m m1/3) sin^3 RD(c^2, 1, Delta^2) + m sin cos / Delta (DLMF 19.25.10 form;
/// every term has the sign of phi, so nothing cancels as m -> 1, unlike F - m D).
template <class T>
T ellint_E(const T& phi, const T& m, const T& m1) {
  using std::sqrt;
  const ReducedAmplitude<T> a = reduce_amplitude(phi);
  const T s = a.sin_r, c = a.cos_r;
  const T d2 = m1 + m * c * c;
  if (m1 == 0) {  // E(phi|1) = sin phi_r + 2 j
    return s + 2 * T(static_cast<double>(a.period));
  }
  // RJ(c^2, d2, 1, d2) = RD(c^2, 1, d2).
  const auto v = detail::carlson_rf_rj<T, 1>(c * c, d2, T(1), {d2});
  T value = m1 * s * v.rf + m * m1 * s * s * s * v.rj[0] / 3 + m * s * c / sqrt(d2);
  if (a.period != 0) {
    // Complete E = m1 RF(0, m1, 1) + (m m1/3) RD(0, 1, m1).
    const auto w = detail::carlson_rf_rj<T, 1>(T(0), m1, T(1), {m1});
    value += 2 * T(static_cast<double>(a.period)) * (m1 * w.rf + m * m1 * w.rj[0] / 3);
  }
  return value;
}

/// Pi(n; phi|m) for n < 1 (Boost's sign: the integrand has 1 - n sin^2).
/// For n < 0, F + n (...) would cancel (by a factor ~ sqrt(-n)); A&S 17.7.15 maps it to
/// N = (m - n)/(1 - n) in [m, 1), 1 - N = m1/(1 - n), with terms of one sign:
///   Pi(n) = -n m1/((1 - n)(m - n)) Pi(N) + m/(m - n) F
///           + sqrt(-n/((m - n)(1 - n))) atan(sqrt(-n N) sin cos / Delta).
template <class T>
T ellint_Pi(const T& n, const T& phi, const T& m, const T& m1) {
  using std::atan;
  using std::sqrt;
  if (!(n < 1)) throw std::domain_error("ellint_Pi: need n < 1 (n >= 1 is a principal value)");
  const ReducedAmplitude<T> a = reduce_amplitude(phi);
  const T s = a.sin_r, c = a.cos_r;
  const T d2 = m1 + m * c * c;
  const bool negative = n < 0;
  const T nu = -n;  // > 0 when negative
  const T N = negative ? T((m + nu) / (1 + nu)) : n;
  const T N1 = negative ? T(m1 / (1 + nu)) : T(1 - n);
  const T p = N1 + N * c * c;  // 1 - N sin^2, a sum of non-negative terms for 0 <= N < 1
  const auto v = detail::carlson_rf_rj<T, 1>(c * c, d2, T(1), {p});
  T value = s * v.rf + N * s * s * s * v.rj[0] / 3;  // Pi(N; phi_r)
  T complete_pi(0), complete_k(0);
  if (a.period != 0) {
    if (m1 == 0) throw std::domain_error("ellint_Pi: |phi| > pi/2 at m = 1 diverges");
    const auto w = detail::carlson_rf_rj<T, 1>(T(0), m1, T(1), {N1});
    complete_pi = w.rf + N * w.rj[0] / 3;
    complete_k = w.rf;
  }
  if (negative) {
    const T mn = m + nu, n1 = 1 + nu;
    const T cpi = nu * m1 / (n1 * mn), cf = m / mn;
    value = cpi * value + cf * s * v.rf + sqrt(nu / (mn * n1)) * atan(sqrt(nu * N) * s * c / sqrt(d2));
    complete_pi = cpi * complete_pi + cf * complete_k;  // the atan term vanishes at pi/2
  }
  return value + 2 * T(static_cast<double>(a.period)) * complete_pi;
}

}  // namespace kirchhoff
