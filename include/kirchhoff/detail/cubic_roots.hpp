#pragma once
/// \file
/// The root finders behind CubicRoots: a bracketed root of a cubic, and the pair of roots near
/// z = 1 (the separatrix) from the cubic expanded there.

#include <array>
#include <cmath>

#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// The root of Q(w) = ((c3 w + c2) w + c1) w + c0 in [lo, hi] where Q changes sign (rising:
/// Q(lo) <= 0 <= Q(hi), else the reverse, known from the analysis and not from rounded values), by
/// Newton's method from w = 0 safeguarded by bisection; one last Newton step (kept when it is a
/// refinement, not a jump) carries Jet derivatives.
template <class T>
T bracketed_cubic_root(const std::array<T, 4>& c, T lo, T hi, bool rising) {
  using std::abs;
  using std::sqrt;
  const auto q = [&](const T& w) { return ((c[3] * w + c[2]) * w + c[1]) * w + c[0]; };
  const auto dq = [&](const T& w) { return (3 * c[3] * w + 2 * c[2]) * w + c[1]; };
  const T eps = ScalarTraits<T>::epsilon();
  T w(0);
  // Bisection alone gains a bit per pass: the cap scales with the precision.
  const int max_iterations = 64 + 2 * ScalarTraits<T>::bits();
  for (int it = 0; it < max_iterations; ++it) {
    const T f = q(w);
    if (f == 0) break;  // the last step below still carries the Jet derivatives
    if ((f < 0) == rising) lo = w; else hi = w;
    const T d = dq(w);
    T next = (d != 0) ? T(w - f / d) : T((lo + hi) / 2);
    if (!(next > lo && next < hi)) next = (lo + hi) / 2;
    const T step = abs(next - w);
    w = next;
    if (step <= 2 * eps * abs(w) || hi - lo <= 2 * eps * (abs(lo) + abs(hi))) break;
  }
  // The last step refines by rounding errors only; at a (near-)double root dq ~ 0 and it could
  // jump by O(1), out of the root's neighbourhood: kept when below sqrt(eps) (1 + |w|).
  const T d = dq(w);
  if (d != 0) {
    const T step = q(w) / d;
    if (abs(step) <= sqrt(eps) * (1 + abs(w))) w -= step;
  }
  return w;
}

/// 1 - z2 and F (z3 - 1) near the separatrix, from Q about z = 1:
///   Q(1 - t) = -a^2 + g1 t + g2 t^2 - 2F t^3,  a = Mz - M3,  g1 = 4 F (h - 1) - 2 a M3,
/// whose roots are t = 1 - z1 (given, simple), x = 1 - z2 >= 0 and -y = 1 - z3 <= 0. Vieta:
///   x y = a^2 / (2 F t1),   x - y = (a^2 / t1 - g1) / (2 F t1),
/// every input formed without cancellation (a and F (h - 1) are differences of the inputs, the
/// only place where the problem itself cancels). F y is kept, not y (F > 0 is required).
template <class T>
struct TopPair {
  T one_minus_z2, F_z3_minus_one;  ///< x >= 0, F y >= 0
};

template <class T>
TopPair<T> separatrix_pair(const T& F, const T& a, const T& F_h_minus_one, const T& M3, const T& t1) {
  using std::sqrt;
  const T F_xy = a * a / (2 * t1);                                  // F x y
  const T F_diff = (a * a / t1 - 4 * F_h_minus_one + 2 * a * M3) / (2 * t1);  // F (x - y)
  const T root = sqrt(F_diff * F_diff + 4 * F * F_xy);             // F (x + y)
  TopPair<T> out;
  if (F_diff >= 0) {  // x >= y: x from the sum, y from the product
    const T F_x = (F_diff + root) / 2;
    out.one_minus_z2 = F_x / F;
    out.F_z3_minus_one = (F_x > 0) ? T(F * F_xy / F_x) : T(0);
  } else {
    out.F_z3_minus_one = (root - F_diff) / 2;
    out.one_minus_z2 = F_xy / out.F_z3_minus_one;
  }
  return out;
}

}  // namespace kirchhoff::detail
