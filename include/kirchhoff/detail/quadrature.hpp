#pragma once
/// Adaptive Gauss-Legendre quadrature for any scalar of scalar.hpp (the cross-checks of the
/// closed form integrate at the working precision, MPFR included).
///
/// Nodes are computed by Newton's method on the Legendre polynomial at the current precision of
/// T (so an Mpfr run at 1024 bits gets 1024-bit nodes); the rule of order n is exact for
/// polynomials of degree 2n - 1.

#include <utility>
#include <vector>

#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

template <class T>
class GaussLegendre {
 public:
  explicit GaussLegendre(int order) {
    using std::abs;
    using std::cos;
    const T pi = ScalarTraits<T>::pi();
    const T eps = ScalarTraits<T>::epsilon();
    nodes_.resize(order);
    weights_.resize(order);
    for (int i = 0; i < order; ++i) {
      T x = cos(pi * (T(i) + T(0.75)) / (T(order) + T(0.5)));  // Tricomi's first guess
      T dp(0);
      for (int it = 0; it < 100; ++it) {
        T p0(1), p1 = x;
        for (int k = 2; k <= order; ++k) {
          const T p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = order * (x * p1 - p0) / (x * x - 1);
        const T dx = p1 / dp;
        x -= dx;
        if (abs(dx) <= eps) break;
      }
      nodes_[i] = x;
      weights_[i] = 2 / ((1 - x * x) * dp * dp);
    }
  }

  /// The rule on [a, b]: the integral of f and of |f| (the scale that rounding errors have).
  template <class F>
  std::pair<T, T> apply(const F& f, const T& a, const T& b) const {
    using std::abs;
    const T mid = (a + b) / 2, half = (b - a) / 2;
    T sum(0), sum_abs(0);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const T term = weights_[i] * f(mid + half * nodes_[i]);
      sum += term;
      sum_abs += abs(term);
    }
    return {sum * half, sum_abs * abs(half)};
  }

  /// Adaptive integral of f over [a, b]: the interval with the largest error estimate (rule
  /// against the sum over its halves) is split until the total estimate is below `tolerance`
  /// times the integral of |f|, or `max_intervals` is reached (then the best value is returned:
  /// an integrand whose own rounding noise exceeds the tolerance cannot do better).
  template <class F>
  T integrate(const F& f, const T& a, const T& b, const T& tolerance, int max_intervals = 4000) const {
    using std::abs;
    struct Piece {
      T a, b, value, value_abs, error;
    };
    const auto split = [&](const T& lo, const T& hi, const T& whole, std::vector<Piece>& out) {
      const T mid = (lo + hi) / 2;
      const auto [left, left_abs] = apply(f, lo, mid);
      const auto [right, right_abs] = apply(f, mid, hi);
      const T error = abs(left + right - whole) / 2;
      out.push_back({lo, mid, left, left_abs, error});
      out.push_back({mid, hi, right, right_abs, error});
    };
    std::vector<Piece> pieces;
    split(a, b, apply(f, a, b).first, pieces);
    while (static_cast<int>(pieces.size()) < max_intervals) {
      T total_error(0), total_abs(0);
      std::size_t worst = 0;
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        total_error += pieces[i].error;
        total_abs += pieces[i].value_abs;
        if (pieces[i].error > pieces[worst].error) worst = i;
      }
      if (total_error <= tolerance * total_abs) break;
      const Piece p = pieces[worst];
      pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(worst));
      split(p.a, p.b, p.value, pieces);
    }
    T sum(0);
    for (const Piece& p : pieces) sum += p.value;
    return sum;
  }

 private:
  std::vector<T> nodes_, weights_;
};

}  // namespace kirchhoff::detail
