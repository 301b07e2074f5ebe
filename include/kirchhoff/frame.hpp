#pragma once
/// \file
/// Clamp frames (d1, d2): the check of docs/problem-format.md (unit and orthogonal to within 1e-12)
/// and the nearest orthonormal pair at the working precision of T. A frame written with finitely
/// many digits is orthonormal only to its last digit; a rod end, a rotation, matches it only once
/// it has been replaced by the nearest rotation's columns at the working precision.

#include <algorithm>
#include <bit>
#include <string>

#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// The file format's bound on |d_i| - 1 and d1 . d2.
inline constexpr double kFrameTolerance = 1e-12;

/// Throws InvalidInput naming d1_field or d2_field unless | |d1| - 1 |, | |d2| - 1 | and
/// |d1 . d2| are all <= kFrameTolerance (computed in T).
template <class T>
void check_frame(const Vec3<T>& d1, const Vec3<T>& d2, const std::string& d1_field, const std::string& d2_field) {
  using std::abs;
  const auto check_unit = [](const Vec3<T>& d, const std::string& field) {
    using std::abs;
    using std::sqrt;
    const T norm = sqrt(d.squaredNorm());
    if (!(to_double(T(abs(norm - 1))) <= kFrameTolerance))
      throw InvalidInput(field, "not a unit vector to within 1e-12 (norm " + Decimal(to_double(norm)).text + ")");
  };
  check_unit(d1, d1_field);
  check_unit(d2, d2_field);
  const T dot = d1.dot(d2);
  if (!(to_double(T(abs(dot))) <= kFrameTolerance))
    throw InvalidInput(d2_field, "not orthogonal to " + d1_field + " to within 1e-12 (dot product " +
                                     Decimal(to_double(dot)).text + ")");
}

/// An orthonormal pair and how far it moved from the given one.
template <class T>
struct OrthonormalPair {
  Vec3<T> d1, d2;
  double adjustment = 0;  ///< max over the six components of |d' - d|
};

/// The nearest orthonormal pair to (d1, d2) in the Frobenius norm: the orthogonal polar factor
/// Q of A = [d1 d2], by Newton-Schulz Q <- Q (3I - Q^T Q) / 2 (quadratic while
/// ||Q^T Q - I|| < 1; a frame that passed check_frame starts near 1e-12). Iterates until
/// max|Q^T Q - I| <= eps of T or stops decreasing; an exactly orthonormal pair is returned as is.
template <class T>
OrthonormalPair<T> nearest_orthonormal(const Vec3<T>& d1, const Vec3<T>& d2) {
  using std::abs;
  const T eps = ScalarTraits<T>::epsilon();
  const auto defect = [](const Vec3<T>& q1, const Vec3<T>& q2) {
    using std::abs;
    return std::max<T>(std::max<T>(abs(q1.squaredNorm() - 1), abs(q2.squaredNorm() - 1)), abs(q1.dot(q2)));
  };
  Vec3<T> q1 = d1, q2 = d2;
  T error = defect(q1, q2);
  // Digits double per step: from 1 correct bit, log2(bits) steps, plus a margin.
  const int cap = 8 + 2 * static_cast<int>(std::bit_width(static_cast<unsigned>(ScalarTraits<T>::bits())));
  for (int it = 0; it < cap && error > eps; ++it) {
    // Q (3I - G) / 2 with G = Q^T Q = [[a, c], [c, b]].
    const T a = q1.squaredNorm(), b = q2.squaredNorm(), c = q1.dot(q2);
    const Vec3<T> n1 = (q1 * T(3 - a) - q2 * c) / T(2);
    const Vec3<T> n2 = (q2 * T(3 - b) - q1 * c) / T(2);
    const T next = defect(n1, n2);
    if (!(next < error)) break;
    q1 = n1;
    q2 = n2;
    error = next;
  }
  double adjustment = 0;
  for (int i = 0; i < 3; ++i)
    adjustment = std::max({adjustment, to_double(T(abs(q1[i] - d1[i]))), to_double(T(abs(q2[i] - d2[i])))});
  return {q1, q2, adjustment};
}

}  // namespace kirchhoff
