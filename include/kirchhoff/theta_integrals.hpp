#pragma once
/// \file
/// ThetaIntegrals: the incomplete D and Pi at reduced arguments by theta series, the fast MPFR
/// path of the closed form (the Carlson loop elsewhere).

#include <array>
#include <cmath>
#include <optional>
#include <type_traits>
#include <vector>

#include "kirchhoff/detail/carlson.hpp"
#include "kirchhoff/detail/mpfr_fast.hpp"
#include "kirchhoff/elliptic_modulus.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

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
/// MPFR (mpfr_theta_sums: no allocation, no change of the working precision); with the complete integrals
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

  /// The nome q = exp(-pi K'/K), AGM(1, k') and K = pi / (2 AGM(1, k')) of the modulus.
  struct Nome {
    T q, agm, K;
  };

  /// The coefficients of the series, or inactive where they would cancel (class comment).
  void build(const EllipticModulus<T>& mod, const Circular* circular_in, const Negative* negative_in) {
    if (!mod.periodic() || !(mod.m() > 0)) return;
    // Everything below at the working precision + guard bits (inputs raised exactly): the
    // hyperbolic recurrences lose ~log2(terms) bits. MpfrPrecisionGuard sets the calling thread's
    // precision only (detail/mpfr_backend.hpp), and a rod is built on one thread.
    work_bits_ = ScalarTraits<T>::bits() + guard_bits();
    const MpfrPrecisionGuard guard(work_bits_);
    const T eps = ScalarTraits<T>::epsilon();
    const T m = at_working_precision(mod.m()), m1 = at_working_precision(mod.m1());
    const Nome nome = nome_of(m, m1);
    const std::optional<Circular> circular = widened(circular_in);
    const std::optional<Negative> negative = widened(negative_in);
    if (!(nome.q <= T(0.5))) return;
    if (circular && !(circular->one_minus_n >= T(1) / 1024 && circular->n_minus_m > 0)) return;
    if (negative && !(negative->nu > 0 && negative->nu <= T(1024))) return;
    lin_D_ = at_working_precision(mod.D()) / nome.K;
    std::array<T, 2> h1{T(1), T(0)}, h2{T(1), T(0)};
    if (circular) h1 = circular_shift(*circular, m, m1, nome);
    if (negative) h2 = negative_shift(*negative, m, nome);
    series_terms(nome, m, h1, h2, eps);
    active_ = true;
  }

  /// The nome q = exp(-pi K'/K) = exp(-pi AGM(1, k') / AGM(1, k)), both AGMs anew at the current
  /// precision (m, m1 at it): q's relative error is the exponent's times ln(1/q), ~40 ulps at
  /// m ~ 1e-12 else.
  Nome nome_of(const T& m, const T& m1) const {
    Nome out;
    detail::mpfr_nome(out.q.backend().data(), m.backend().data(), m1.backend().data(), work_bits_);
    mpfr_sqrt(out.agm.backend().data(), m1.backend().data(), MPFR_RNDN);
    mpfr_agm(out.agm.backend().data(), T(1).backend().data(), out.agm.backend().data(), MPFR_RNDN);
    out.K = ScalarTraits<T>::pi() / (2 * out.agm);
    return out;
  }

  /// The characteristic at the current precision (raised exactly); none when not given.
  static std::optional<Circular> widened(const Circular* c) {
    if (!c) return std::nullopt;
    return Circular{at_working_precision(c->n), at_working_precision(c->one_minus_n),
                    at_working_precision(c->n_minus_m), at_working_precision(c->complete_pix)};
  }
  /// The same for a negative characteristic.
  static std::optional<Negative> widened(const Negative* c) {
    if (!c) return std::nullopt;
    return Negative{at_working_precision(c->nu), at_working_precision(c->complete_pi)};
  }

  /// cosh(2b), sinh(2b) of the shift b = agm B with B = F(asin s | m1) = s RF(cn^2, dn^2, 1),
  /// from sn^2, cn^2, dn^2 of parameter m1 at B written without cancellation.
  static std::array<T, 2> hyperbolic_shift(const T& agm, const T& sn2, const T& cn2, const T& dn2) {
    using std::cosh;
    using std::sinh;
    using std::sqrt;
    const T two_b = 2 * agm * sqrt(sn2) * detail::carlson_rf<T>(cn2, dn2, T(1));
    return std::array<T, 2>{cosh(two_b), sinh(two_b)};
  }

  /// The circular characteristic's shift b1 (hyperbolic_shift), and its linear and periodic
  /// coefficients.
  std::array<T, 2> circular_shift(const Circular& circular, const T& m, const T& m1, const Nome& nome) {
    using std::sqrt;
    const T &n = circular.n, &n1 = circular.one_minus_n, &nm = circular.n_minus_m;
    // sn^2 = (n - m)/(n m1), cn^2 = m (1 - n)/(n m1), dn^2 = m/n.
    std::array<T, 2> h = hyperbolic_shift(nome.agm, nm / (n * m1), m * n1 / (n * m1), m / n);
    per1_ = 1 / sqrt(n * nm * n1);
    lin1_ = circular.complete_pix / nome.K;
    has1_ = true;
    return h;
  }

  /// The negative characteristic's shift b2 (hyperbolic_shift), and its linear and periodic
  /// coefficients.
  std::array<T, 2> negative_shift(const Negative& negative, const T& m, const Nome& nome) {
    using std::sqrt;
    const T& nu = negative.nu;
    // sn^2 = nu/(m + nu), cn^2 = m/(m + nu), dn^2 = m (1 + nu)/(m + nu).
    std::array<T, 2> h = hyperbolic_shift(nome.agm, nu / (m + nu), m / (m + nu), m * (1 + nu) / (m + nu));
    per2_ = sqrt(nu / ((m + nu) * (1 + nu)));
    lin2_ = negative.complete_pi / nome.K;
    has2_ = true;
    return h;
  }

  /// The series' terms k = 1, 2, ...: q^(k^2), cosh(2kb), sinh(2kb) by recurrence (sums of
  /// positive terms), each series stopped once its terms are below eps / 64 of its first.
  void series_terms(const Nome& nome, const T& m, const std::array<T, 2>& h1, const std::array<T, 2>& h2,
                    const T& eps) {
    using std::abs;
    const T& q = nome.q;
    const T& agm = nome.agm;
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
  }

  bool active_ = false, has1_ = false, has2_ = false;
  int work_bits_ = 0;               ///< precision of everything below
  T lin_D_{0}, lin1_{0}, lin2_{0};  ///< D/K, (Pi(n) - K)/(n K), Pi(-nu)/K
  T per1_{0}, per2_{0};             ///< coefficients of the arguments
  std::vector<T> t4_, z4_;          ///< theta4(v) = 1 + sum t4_k cos 2kv; Z/m = sum z4_k sin 2kv / theta4
  std::vector<T> c1_, s1_, c2_, s2_;  ///< theta3(v + i b1) = 1 + sum c1_k cos 2kv - i s1_k sin 2kv; theta4(v + i b2) alike
};

}  // namespace kirchhoff
