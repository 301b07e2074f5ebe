#pragma once
/// \file
/// The checks of a problem's numbers before it is solved: each finite, the rod's length, twist
/// ratio and EI > 0, each failure an InvalidInput naming the field of the problem file.

#include <string>

#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/problem.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

namespace detail {

/// Throws InvalidInput(path, "must be finite") for the first non-finite component.
template <class T>
void require_finite(const T& x, const std::string& path) {
  if (!is_finite(x)) throw InvalidInput(path, "must be finite");
}
template <class T>
void require_finite(const Vec3<T>& v, const std::string& path) {
  for (int i = 0; i < 3; ++i) require_finite(v[i], path + "[" + std::to_string(i) + "]");
}

}  // namespace detail

/// Throws InvalidInput naming "rod.length", "rod.twist_ratio" or "rod.bending_stiffness" unless
/// each is finite and > 0.
template <class T>
void validate_rod(const Rod<T>& rod) {
  const auto positive = [](const T& x, const char* field) {
    if (!(is_finite(x) && x > 0)) throw InvalidInput(field, "must be finite and > 0, got " + Decimal(to_double(x)).text);
  };
  positive(rod.length, "rod.length");
  positive(rod.twist_ratio, "rod.twist_ratio");
  positive(rod.bending_stiffness, "rod.bending_stiffness");
}

}  // namespace kirchhoff
