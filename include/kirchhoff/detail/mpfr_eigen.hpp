#pragma once
/// \file
/// Eigen::NumTraits of kirchhoff::Mpfr at the calling thread's working precision.

#include <limits>

#include <mpfr.h>

#include <Eigen/Core>
#include <boost/multiprecision/eigen.hpp>
#include <boost/multiprecision/number.hpp>

#include "kirchhoff/detail/mpfr_backend_type.hpp"
#include "kirchhoff/detail/mpfr_numeric_limits.hpp"
#include "kirchhoff/detail/mpfr_thread_state.hpp"

namespace Eigen {

/// Eigen's traits of the scalar, at the calling thread's working precision (Boost's generic
/// NumTraits would ask the backend for a default precision in decimal digits).
template <boost::multiprecision::expression_template_option ET>
struct NumTraits<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>> {
  using Real = boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>;
  using NonInteger = Real;
  using Literal = double;
  using Nested = Real;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    ReadCost = 1,
    AddCost = 4,
    MulCost = 8,
    IsSigned = 1,
    RequireInitialization = 1,
  };
  static Real epsilon() { return std::numeric_limits<Real>::epsilon(); }
  static Real dummy_precision() { return 1000 * epsilon(); }
  static Real highest() { return (std::numeric_limits<Real>::max)(); }
  static Real lowest() { return std::numeric_limits<Real>::lowest(); }
  static Real infinity() { return std::numeric_limits<Real>::infinity(); }
  static Real quiet_NaN() { return std::numeric_limits<Real>::quiet_NaN(); }
  static int digits() { return kirchhoff::mpfr_working_bits(); }
  static int digits10() { return static_cast<int>((kirchhoff::mpfr_working_bits() - 1) * 0.30102999566398120); }
  static int max_digits10() { return static_cast<int>(mpfr_get_str_ndigits(10, kirchhoff::mpfr_working_bits())); }
};

}  // namespace Eigen
