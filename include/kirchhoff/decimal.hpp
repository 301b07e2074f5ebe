#pragma once
/// \file
/// Conversions between a `Decimal` (a number as written in a problem file) and the scalar types
/// of scalar.hpp, so that a run at any precision receives and reports every digit.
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
///
/// to_problem<T>, to_rod<T>: a problem or rod as written in a file, in T (the file's units kept).

#include <array>
#include <charconv>
#include <ios>
#include <limits>
#include <string>
#include <type_traits>

#include "kirchhoff/errors.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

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

template <class T>
Vec3<T> to_vec3(const Decimal3& v) {
  return Vec3<T>(to_scalar<T>(v[0]), to_scalar<T>(v[1]), to_scalar<T>(v[2]));
}

/// The rod in T. A physical rod: EI = E pi r^4 / 4 (the second moment of area of a circular
/// section; pi r^4 / 2 as printed in the paper does not reproduce Table 1: f1 at the start is 5.115
/// with it, 5.091 with pi r^4 / 4) and b = 1 / (1 + nu). Throws InvalidInput naming the material
/// field outside its range (E > 0, -1 < nu <= 1/2, r > 0).
template <class T>
Rod<T> to_rod(const RodSpec& rod) {
  Rod<T> out{to_scalar<T>(rod.length), T(1), T(1)};
  if (!rod.physical()) {
    out.twist_ratio = to_scalar<T>(*rod.twist_ratio);
    return out;
  }
  if (!rod.young_modulus || !rod.poisson_ratio || !rod.radius)
    throw InvalidInput("rod", "needs twist_ratio (scaled rod) or young_modulus, poisson_ratio and radius");
  const T E = to_scalar<T>(*rod.young_modulus), nu = to_scalar<T>(*rod.poisson_ratio), r = to_scalar<T>(*rod.radius);
  if (!(E > 0)) throw InvalidInput("rod.young_modulus", "must be > 0, got " + rod.young_modulus->text);
  if (!(nu > -1 && nu <= T(0.5)))
    throw InvalidInput("rod.poisson_ratio", "must be in (-1, 0.5], got " + rod.poisson_ratio->text);
  if (!(r > 0)) throw InvalidInput("rod.radius", "must be > 0, got " + rod.radius->text);
  out.twist_ratio = 1 / (1 + nu);
  out.bending_stiffness = E * ScalarTraits<T>::pi() * r * r * r * r / 4;
  return out;
}

namespace detail {
template <class T>
T convert_number(const Decimal& d) {
  return to_scalar<T>(d);
}
template <class T>
Vec3<T> convert_number(const Decimal3& v) {
  return to_vec3<T>(v);
}
/// The same right end with every field converted to T.
template <class T, template <class> class End>
End<T> convert_end(const End<Decimal>& end) {
  End<T> out;
  std::apply([&](auto&... to) { std::apply([&](const auto&... from) { ((to = convert_number<T>(from)), ...); }, end.tie()); },
             out.tie());
  return out;
}
}  // namespace detail

/// The problem in T: every number from its decimal text at the precision of T.
template <class T>
Problem<T> to_problem(const Problem<Decimal>& spec) {
  Problem<T> out;
  out.rod = to_rod<T>(spec.rod);
  out.left = {to_vec3<T>(spec.left.position), to_vec3<T>(spec.left.d1), to_vec3<T>(spec.left.d2)};
  out.right = std::visit([](const auto& end) { return RightEnd<T>(detail::convert_end<T>(end)); }, spec.right);
  for (const auto& [name, value] : spec.start) out.start[name] = to_scalar<T>(value);
  return out;
}

}  // namespace kirchhoff
