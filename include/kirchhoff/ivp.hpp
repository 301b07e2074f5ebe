#pragma once
/// \file
/// The static Kirchhoff rod as an initial-value problem, and a Taylor-series integrator of it for
/// any scalar type: the independent oracle of the closed form and the shooting integrator at high
/// precision (integrate_rk8pd in shooting.hpp is the double-precision one).
///
/// Scaled units (EI = 1), all vectors in one global frame:
///   kappa = (M.d1) d1 + (M.d2) d2 + (M.d3)/b d3     (constitutive law M = k1 d1 + k2 d2 + b k3 d3)
///   d_i' = kappa x d_i,   M' = F x d3,   R' = d3,    F constant (the internal force).
/// Invariants: the Gram matrix of (d1, d2, d3); M + R x F; M3 = M.d3; H = M.kappa/2 + F.d3.

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// The state at one arc length: position, frame (d3 the tangent) and internal moment.
template <class T>
struct RodIvpState {
  Vec3<T> R, d1, d2, d3, M;
};

/// Number of scalars in a packed RodIvpState: R, d1, d2, d3, M, in this order.
inline constexpr int kRodIvpDimension = 15;

template <class T>
void pack_state(const RodIvpState<T>& y, T* out) {
  for (int c = 0; c < 3; ++c) {
    out[c] = y.R[c];
    out[3 + c] = y.d1[c];
    out[6 + c] = y.d2[c];
    out[9 + c] = y.d3[c];
    out[12 + c] = y.M[c];
  }
}

template <class T>
RodIvpState<T> unpack_state(const T* in) {
  RodIvpState<T> y;
  for (int c = 0; c < 3; ++c) {
    y.R[c] = in[c];
    y.d1[c] = in[3 + c];
    y.d2[c] = in[6 + c];
    y.d3[c] = in[9 + c];
    y.M[c] = in[12 + c];
  }
  return y;
}

template <class T>
std::array<T, kRodIvpDimension> pack_state(const RodIvpState<T>& y) {
  std::array<T, kRodIvpDimension> out;
  pack_state(y, out.data());
  return out;
}

template <class T>
RodIvpState<T> unpack_state(const std::array<T, kRodIvpDimension>& in) {
  return unpack_state(in.data());
}

/// Curvature vector in the global frame: kappa = (M.d1) d1 + (M.d2) d2 + (M.d3)/b d3.
template <class T>
Vec3<T> curvature(const RodIvpState<T>& y, const T& b) {
  return y.M.dot(y.d1) * y.d1 + y.M.dot(y.d2) * y.d2 + (y.M.dot(y.d3) / b) * y.d3;
}

/// dy/ds of the Kirchhoff system (see the file comment); F is the constant internal force, b > 0.
template <class T>
void kirchhoff_rhs(const RodIvpState<T>& y, const Vec3<T>& F, const T& b, RodIvpState<T>& dy) {
  const Vec3<T> kappa = curvature(y, b);
  dy.R = y.d3;
  dy.d1 = kappa.cross(y.d1);
  dy.d2 = kappa.cross(y.d2);
  dy.d3 = kappa.cross(y.d3);
  dy.M = F.cross(y.d3);
}

/// The quantities the exact flow keeps constant; a numerical solution drifts in them.
template <class T>
struct RodInvariants {
  Vec3<T> moment_about_origin;  ///< M + R x F
  T M3;                         ///< M . d3
  T H;                          ///< M.kappa/2 + F.d3 (the Hamiltonian of the Kirchhoff analogy)
  T frame_defect;               ///< max |d_i.d_j - delta_ij| and |d1 x d2 - d3| (0 for a rotation)
};

template <class T>
RodInvariants<T> rod_invariants(const RodIvpState<T>& y, const Vec3<T>& F, const T& b) {
  using std::abs;
  RodInvariants<T> inv;
  inv.moment_about_origin = y.M + y.R.cross(F);
  inv.M3 = y.M.dot(y.d3);
  inv.H = y.M.dot(curvature(y, b)) / 2 + F.dot(y.d3);
  const std::array<const Vec3<T>*, 3> d{&y.d1, &y.d2, &y.d3};
  T defect(0);
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) defect = std::max<T>(defect, abs(d[i]->dot(*d[j]) - T(i == j ? 1 : 0)));
  defect = std::max<T>(defect, (y.d1.cross(y.d2) - y.d3).cwiseAbs().maxCoeff());
  inv.frame_defect = defect;
  return inv;
}

namespace detail {

// Arithmetic that writes into its first argument at that argument's precision. For Mpfr, the
// operators (also +=) give results at the thread's working precision; the Taylor integrator
// works at the working precision plus guard bits without changing the working precision.

/// Sets x's precision to `bits` (Mpfr only; rounds the value), a no-op for other types.
template <class T>
inline void set_precision(T& x, int bits) {
  if constexpr (std::is_same_v<T, Mpfr>)
    mpfr_prec_round(x.backend().data(), static_cast<mpfr_prec_t>(bits), MPFR_RNDN);
  else
    (void)x, (void)bits;
}

/// x = 0 at x's precision (assigning an Mpfr would take the source's precision).
template <class T>
inline void set_zero(T& x) {
  if constexpr (std::is_same_v<T, Mpfr>)
    mpfr_set_zero(x.backend().data(), 1);
  else
    x = T(0);
}

/// dst = src rounded to dst's precision.
template <class T>
inline void assign_rounded(T& dst, const T& src) {
  if constexpr (std::is_same_v<T, Mpfr>)
    mpfr_set(dst.backend().data(), src.backend().data(), MPFR_RNDN);
  else
    dst = src;
}

/// acc += a * b (one rounding for Mpfr: mpfr_fma).
template <class T>
inline void add_product(T& acc, const T& a, const T& b) {
  if constexpr (std::is_same_v<T, Mpfr>)
    mpfr_fma(acc.backend().data(), a.backend().data(), b.backend().data(), acc.backend().data(),
             MPFR_RNDN);
  else
    acc += a * b;
}

/// acc = acc * x + c (one Horner step; one rounding for Mpfr).
template <class T>
inline void horner_step(T& acc, const T& x, const T& c) {
  if constexpr (std::is_same_v<T, Mpfr>)
    mpfr_fma(acc.backend().data(), acc.backend().data(), x.backend().data(), c.backend().data(),
             MPFR_RNDN);
  else
    acc = acc * x + c;
}

/// out = (a - b) / k.
template <class T>
inline void difference_over(T& out, const T& a, const T& b, int k) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    mpfr_sub(out.backend().data(), a.backend().data(), b.backend().data(), MPFR_RNDN);
    mpfr_div_si(out.backend().data(), out.backend().data(), k, MPFR_RNDN);
  } else {
    out = (a - b) / k;
  }
}

/// out = a / b.
template <class T>
inline void quotient(T& out, const T& a, const T& b) {
  if constexpr (std::is_same_v<T, Mpfr>)
    mpfr_div(out.backend().data(), a.backend().data(), b.backend().data(), MPFR_RNDN);
  else
    out = a / b;
}

/// x += d at x's precision.
template <class T>
inline void increase(T& x, const T& d) {
  if constexpr (std::is_same_v<T, Mpfr>)
    mpfr_add(x.backend().data(), x.backend().data(), d.backend().data(), MPFR_RNDN);
  else
    x += d;
}

/// out = a - b.
template <class T>
inline void difference(T& out, const T& a, const T& b) {
  if constexpr (std::is_same_v<T, Mpfr>)
    mpfr_sub(out.backend().data(), a.backend().data(), b.backend().data(), MPFR_RNDN);
  else
    out = a - b;
}

/// The five vectors of a state by index 0..4 (R, d1, d2, d3, M).
template <class T>
inline Vec3<T>& block(RodIvpState<T>& y, int i) {
  return i == 0 ? y.R : i == 1 ? y.d1 : i == 2 ? y.d2 : i == 3 ? y.d3 : y.M;
}
template <class T>
inline const Vec3<T>& block(const RodIvpState<T>& y, int i) {
  return i == 0 ? y.R : i == 1 ? y.d1 : i == 2 ? y.d2 : i == 3 ? y.d3 : y.M;
}

template <class T>
inline void set_precision(Vec3<T>& v, int bits) {
  for (int a = 0; a < 3; ++a) set_precision(v[a], bits);
}

template <class T>
inline void set_precision(RodIvpState<T>& y, int bits) {
  for (int i = 0; i < 5; ++i) set_precision(block(y, i), bits);
}

template <class T>
inline void set_precision(std::vector<RodIvpState<T>>& states, int bits) {
  for (RodIvpState<T>& y : states) set_precision(y, bits);
}

template <class T>
inline void assign_rounded(RodIvpState<T>& dst, const RodIvpState<T>& src) {
  for (int i = 0; i < 5; ++i)
    for (int a = 0; a < 3; ++a) assign_rounded(block(dst, i)[a], block(src, i)[a]);
}

}  // namespace detail

/// The default Taylor order at `working_bits` significand bits: N = ceil(-ln(eps_w)/2) + 2
/// (Jorba & Zou 2005), eps_w = 2^(1 - working_bits): 21 in double.
inline int default_taylor_order(int working_bits) {
  const double ln_eps = (1 - working_bits) * std::log(2.0);
  return static_cast<int>(std::ceil(-ln_eps / 2)) + 2;
}

struct TaylorOptions {
  /// Taylor order N; 0 chooses N = ceil(-ln(eps_w)/2) + 2 (Jorba & Zou 2005), eps_w the working
  /// epsilon: 21 for double, 97 at 256 bits (+16 guard bits). The step is h = rho eps_w^(1/N),
  /// rho the radius of convergence estimated from the last two coefficients, so that the
  /// truncation error per step is about eps_w |y|.
  int order = 0;
  /// Mpfr only: the integration runs at the working precision plus this many bits and rounds the
  /// results to the working precision, so that the error accumulated over many steps (~1000 eps
  /// at 0 guard bits, L = 100) stays below the final rounding. Ignored for other types.
  int guard_bits = 16;
  /// The integration throws std::runtime_error after this many steps.
  long max_steps = 1000000;
};

/// What the last integration did.
struct TaylorStats {
  long steps = 0;        ///< Taylor steps (one series of order N each)
  int order = 0;         ///< N used
  int working_bits = 0;  ///< significand bits of the arithmetic
};

/// Taylor-series integrator of the Kirchhoff system for any scalar T (double, long double,
/// Binary128, Mpfr at any precision). The right-hand side is a cubic polynomial, so the Taylor
/// coefficients follow exactly from Cauchy products, O(N^2) work per step. Outputs between steps
/// come from the series (dense output), so many output points cost no extra steps.
/// Accuracy (tests/test_ivp.cpp; relative per vector, R against max(1, |R|)): Mpfr with the
/// default guard bits about 1 eps (the final rounding) for |M|, |F| ~ 1 and L up to 100;
/// double (no guard bits) 10..50 eps at L = 10, up to ~2000 eps at L = 100.
/// Mpfr: results carry the working precision at the call of integrate(); inputs of another
/// precision are rounded to the working precision. Does not change the working precision.
template <class T>
class TaylorIvp {
 public:
  /// F: constant internal force, b > 0 the twist ratio. Throws std::invalid_argument.
  TaylorIvp(const Vec3<T>& F, const T& b, const TaylorOptions& options = {})
      : F_(F), b_(b), options_(options) {
    if (!(b > 0) || !is_finite(b)) throw std::invalid_argument("TaylorIvp: twist ratio b must be > 0");
    for (int c = 0; c < 3; ++c)
      if (!is_finite(F[c])) throw std::invalid_argument("TaylorIvp: F not finite");
    if (options.order < 0 || options.order == 1) throw std::invalid_argument("TaylorIvp: order must be 0 or >= 2");
    if (options.guard_bits < 0) throw std::invalid_argument("TaylorIvp: guard_bits must be >= 0");
    if (options.max_steps < 1) throw std::invalid_argument("TaylorIvp: max_steps must be >= 1");
  }

  /// Significand bits of the arithmetic at the current precision.
  int working_bits() const {
    return ScalarTraits<T>::bits() + (std::is_same_v<T, Mpfr> ? options_.guard_bits : 0);
  }

  /// Order the integrator uses at the current precision.
  int order() const {
    return options_.order > 0 ? options_.order : default_taylor_order(working_bits());
  }

  /// Taylor coefficients c[k] = y^(k)(0)/k!, k = 0..N, of the solution through y0, at the
  /// precision of c's elements (no guard bits); N = c.size() - 1.
  void coefficients(const RodIvpState<T>& y0, std::vector<RodIvpState<T>>& c) const {
    const int n = static_cast<int>(c.size()) - 1;
    Workspace w(n, ScalarTraits<T>::bits());
    detail::assign_rounded(c[0], y0);
    series(w, c);
  }

  /// States at the arc lengths s_out (0 <= s_out[0] <= s_out[1] <= ...), from y0 at s = 0.
  /// Throws std::invalid_argument for bad s_out, std::runtime_error after max_steps steps.
  std::vector<RodIvpState<T>> integrate(const RodIvpState<T>& y0, const std::vector<T>& s_out) {
    for (std::size_t i = 0; i < s_out.size(); ++i) {
      if (!is_finite(s_out[i]) || s_out[i] < 0 || (i > 0 && s_out[i] < s_out[i - 1]))
        throw std::invalid_argument("TaylorIvp::integrate: s_out must be finite, >= 0, non-decreasing");
    }
    const int n = order(), bits = working_bits();
    stats_ = TaylorStats{0, n, bits};
    std::vector<RodIvpState<T>> out(s_out.size());  // at the caller's precision
    if (s_out.empty()) return out;

    std::vector<RodIvpState<T>> c(n + 1);
    for (auto& ck : c) detail::set_precision(ck, bits);
    Workspace w(n, bits);
    detail::assign_rounded(c[0], y0);
    RodIvpState<T> y = c[0];  // scratch at the working precision

    // h needs no accuracy (the step is whatever number h is): the working precision will do.
    const T log_eps_over_n = T((1 - bits) * std::log(2.0)) / n;
    T s(0), delta(0), h;
    detail::set_precision(s, bits);
    detail::set_precision(delta, bits);
    std::size_t next = 0;
    while (true) {
      if (stats_.steps >= options_.max_steps)
        throw std::runtime_error("TaylorIvp::integrate: max_steps reached at s = " +
                                 std::to_string(to_double(s)));
      series(w, c);
      ++stats_.steps;
      h = step_size(c, log_eps_over_n);
      if constexpr (IsJet<T>::value) h = T(h.a);  // the step carries no derivative: the solution does not depend on it
      if (!(h > 0))
        throw std::runtime_error("TaylorIvp::integrate: no step size (non-finite coefficients) at s = " +
                                 std::to_string(to_double(s)));
      // Dense output inside [s, s + h]; h is infinite when the series terminates.
      while (next < s_out.size() && (!is_finite(h) || s_out[next] <= s + h)) {
        detail::difference(delta, s_out[next], s);
        evaluate(c, delta, y);
        detail::assign_rounded(out[next], y);
        ++next;
      }
      if (next == s_out.size()) break;
      evaluate(c, h, y);
      detail::assign_rounded(c[0], y);
      detail::increase(s, h);
    }
    return out;
  }

  const TaylorStats& stats() const { return stats_; }

 private:
  /// The constants and the scratch series of the Cauchy products, at the working precision.
  struct Workspace {
    Vec3<T> F;
    T b;
    std::vector<T> m1, m2, m3b;  ///< coefficients of M.d1, M.d2, (M.d3)/b
    std::vector<Vec3<T>> kappa;  ///< coefficients of kappa
    T m3, pos, neg;              ///< accumulators
    Workspace(int n, int bits) : m1(n), m2(n), m3b(n), kappa(n) {
      for (std::vector<T>* v : {&m1, &m2, &m3b})
        for (T& x : *v) detail::set_precision(x, bits);
      for (Vec3<T>& v : kappa)
        for (int a = 0; a < 3; ++a) detail::set_precision(v[a], bits);
      for (T* x : {&F[0], &F[1], &F[2], &b, &m3, &pos, &neg}) {
        detail::set_zero(*x);
        detail::set_precision(*x, bits);
      }
    }
  };

  /// Fills c[1..N] from c[0]: c[k+1] = (k-th coefficient of the right-hand side)/(k+1).
  void series(Workspace& w, std::vector<RodIvpState<T>>& c) const {
    for (int a = 0; a < 3; ++a) detail::assign_rounded(w.F[a], F_[a]);
    detail::assign_rounded(w.b, b_);
    const Vec3<T>& F = w.F;
    const int n = static_cast<int>(c.size()) - 1;
    for (int k = 0; k < n; ++k) {
      T& m1 = w.m1[k];
      T& m2 = w.m2[k];
      detail::set_zero(m1);
      detail::set_zero(m2);
      detail::set_zero(w.m3);
      for (int j = 0; j <= k; ++j) {
        const Vec3<T>& M = c[j].M;
        const RodIvpState<T>& d = c[k - j];
        for (int a = 0; a < 3; ++a) {
          detail::add_product(m1, M[a], d.d1[a]);
          detail::add_product(m2, M[a], d.d2[a]);
          detail::add_product(w.m3, M[a], d.d3[a]);
        }
      }
      detail::quotient(w.m3b[k], w.m3, w.b);
      Vec3<T>& kappa = w.kappa[k];
      for (int a = 0; a < 3; ++a) {
        detail::set_zero(kappa[a]);
        for (int j = 0; j <= k; ++j) {
          const RodIvpState<T>& d = c[k - j];
          detail::add_product(kappa[a], w.m1[j], d.d1[a]);
          detail::add_product(kappa[a], w.m2[j], d.d2[a]);
          detail::add_product(kappa[a], w.m3b[j], d.d3[a]);
        }
      }
      RodIvpState<T>& next = c[k + 1];
      const int k1 = k + 1;
      for (int i = 1; i <= 3; ++i) {  // d_i' = kappa x d_i
        Vec3<T>& out = detail::block(next, i);
        for (int a = 0; a < 3; ++a) {
          const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;
          detail::set_zero(w.pos);
          detail::set_zero(w.neg);
          for (int j = 0; j <= k; ++j) {
            const Vec3<T>& kj = w.kappa[j];
            const Vec3<T>& dj = detail::block(c[k - j], i);
            detail::add_product(w.pos, kj[a1], dj[a2]);
            detail::add_product(w.neg, kj[a2], dj[a1]);
          }
          detail::difference_over(out[a], w.pos, w.neg, k1);
        }
      }
      const Vec3<T>& d3 = c[k].d3;  // R' = d3, M' = F x d3
      for (int a = 0; a < 3; ++a) {
        const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;
        detail::set_zero(w.pos);
        detail::set_zero(w.neg);
        detail::add_product(w.pos, F[a1], d3[a2]);
        detail::add_product(w.neg, F[a2], d3[a1]);
        detail::difference_over(next.M[a], w.pos, w.neg, k1);
        detail::set_zero(w.neg);
        detail::difference_over(next.R[a], d3[a], w.neg, k1);
      }
    }
  }

  /// h = min(rho eps^(1/N), h_round). rho = min over k in {N-1, N} of (scale/|c_k|)^(1/k), the
  /// radius of convergence from the last coefficients (truncation error ~ eps scale);
  /// h_round = min over k >= 1 of (2 scale/|c_k|)^(1/k), so that no term |c_k| h^k of the sum
  /// exceeds 2 scale (rounding error ~ eps scale even where the series converges fast, F = 0).
  /// scale = max(1, |c_0|) over d_i and M (R's own size does not limit the step). Infinite when
  /// the series terminates. Computed at the working precision.
  static T step_size(const std::vector<RodIvpState<T>>& c, const T& log_eps_over_n) {
    using std::exp;
    using std::log;
    const int n = static_cast<int>(c.size()) - 1;
    auto norm = [](const RodIvpState<T>& y, int first) {
      T v(0);
      for (int i = first; i < 5; ++i) v = std::max<T>(v, detail::block(y, i).cwiseAbs().maxCoeff());
      return v;
    };
    const T log_scale = log(std::max<T>(T(1), norm(c[0], 1)));
    const T log_two = log(T(2));
    T log_rho = std::numeric_limits<T>::infinity(), log_h_round = log_rho, log_v;
    for (int k = 1; k <= n; ++k) {
      const T v = norm(c[k], 0);
      if (!(v > 0)) continue;
      log_v = log(v);
      log_h_round = std::min<T>(log_h_round, (log_two + log_scale - log_v) / k);
      if (k >= n - 1) log_rho = std::min<T>(log_rho, (log_scale - log_v) / k);
    }
    return exp(std::min<T>(log_rho + log_eps_over_n, log_h_round));
  }

  /// y = the series at s + delta by Horner's rule, at y's precision (y must not be an element of c).
  static void evaluate(const std::vector<RodIvpState<T>>& c, const T& delta, RodIvpState<T>& y) {
    const int n = static_cast<int>(c.size()) - 1;
    detail::assign_rounded(y, c[n]);
    for (int k = n - 1; k >= 0; --k)
      for (int i = 0; i < 5; ++i)
        for (int a = 0; a < 3; ++a)
          detail::horner_step(detail::block(y, i)[a], delta, detail::block(c[k], i)[a]);
  }

  Vec3<T> F_;
  T b_;
  TaylorOptions options_;
  TaylorStats stats_;
};

/// One-call form of TaylorIvp: states at s_out from y0 at s = 0; stats (optional) receives the
/// step count and order.
template <class T>
std::vector<RodIvpState<T>> integrate_taylor(const RodIvpState<T>& y0, const Vec3<T>& F, const T& b,
                                             const std::vector<T>& s_out,
                                             const TaylorOptions& options = {},
                                             TaylorStats* stats = nullptr) {
  TaylorIvp<T> ivp(F, b, options);
  std::vector<RodIvpState<T>> out = ivp.integrate(y0, s_out);
  if (stats) *stats = ivp.stats();
  return out;
}

}  // namespace kirchhoff
