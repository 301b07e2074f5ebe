#pragma once
/// \file
/// A number as written in a problem file (`Decimal`: its decimal text and its double rounding) and
/// its conversions to and from the scalar types of scalar.hpp, so that a run at any precision
/// receives and reports every digit.
///
/// to_scalar<T>: double and long double are read from the text with std::from_chars (correctly
/// rounded, independent of the locale); Binary128 through quadmath's strtoflt128; Mpfr through
/// mpfr_set_str at the thread's working precision (set it first, e.g. with MpfrPrecisionGuard);
/// ceres::Jet gets the double value with a zero derivative part. A Decimal without text (built
/// from a double) converts from its double value.
///
/// to_decimal_string<T>: double, long double: the shortest text that reads back exactly;
/// Binary128: 36 significant digits (max_digits10); Mpfr: 1 + ceil(p log10 2) significant digits
/// for the number's precision p (mpfr_get_str_ndigits: enough to read back exactly).

#include <array>
#include <charconv>
#include <ios>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// A number as written in the input: decimal text and its double rounding.
struct Decimal {
  std::string text;  ///< as written (empty when built from a double)
  double value = 0;  ///< the double nearest to text
  Decimal() = default;
  /// From a double: its shortest decimal text that reads back exactly.
  Decimal(double v);  // NOLINT: implicit from double is the common case in code and tests
  /// Text and its double rounding, as the reader makes them.
  Decimal(std::string t, double v) : text(std::move(t)), value(v) {}
};
/// A vector as written in the input.
using Decimal3 = std::array<Decimal, 3>;

namespace detail {

/// The text without a leading '+', which std::from_chars does not accept.
inline const char* skip_plus_sign(const std::string& text) {
  return (!text.empty() && text.front() == '+') ? text.c_str() + 1 : text.c_str();
}

template <class T>
T from_chars_or_value(const Decimal& d) {
  if (d.text.empty()) return static_cast<T>(d.value);
  T result{};
  const char* first = skip_plus_sign(d.text);
  const auto [ptr, ec] = std::from_chars(first, d.text.c_str() + d.text.size(), result);
  // Out of range or unparsable text: the double value is the best the Decimal knows.
  if (ec != std::errc() || ptr != d.text.c_str() + d.text.size()) return static_cast<T>(d.value);
  return result;
}

template <class T>
std::string shortest_to_chars(const T& x) {
  std::array<char, 128> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace detail

inline Decimal::Decimal(double v) : text(detail::shortest_to_chars(v)), value(v) {}

/// The number `d` in the scalar type T, from its decimal text (see the file comment).
template <class T>
T to_scalar(const Decimal& d) {
  if constexpr (std::is_floating_point_v<T>) {
    return detail::from_chars_or_value<T>(d);
  } else if constexpr (IsJet<T>::value) {
    return T(detail::from_chars_or_value<double>(d));
  } else if constexpr (std::is_constructible_v<T, const char*>) {
    if (d.text.empty()) return T(d.value);
    return T(detail::skip_plus_sign(d.text));
  } else {
    return T(d.value);
  }
}

/// Decimal text of `x` with every digit its precision holds (see the file comment).
template <class T>
std::string to_decimal_string(const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    return detail::shortest_to_chars(x);
  } else if constexpr (IsJet<T>::value) {
    return detail::shortest_to_chars(x.a);
  } else if constexpr (std::is_same_v<T, Mpfr>) {
    const auto digits = mpfr_get_str_ndigits(10, mpfr_get_prec(x.backend().data()));
    return x.str(static_cast<std::streamsize>(digits) - 1, std::ios_base::scientific);
  } else {  // a fixed-precision Boost.Multiprecision number (Binary128)
    // In scientific format Boost counts the digits after the point.
    return x.str(std::numeric_limits<T>::max_digits10 - 1, std::ios_base::scientific);
  }
}

/// The vector `v` in the scalar type T, component by component (to_scalar).
template <class T>
Vec3<T> to_vec3(const Decimal3& v) {
  return Vec3<T>(to_scalar<T>(v[0]), to_scalar<T>(v[1]), to_scalar<T>(v[2]));
}

}  // namespace kirchhoff
