#pragma once
/// \file
/// Boost.Math's traits of kirchhoff::Mpfr at the calling thread's working precision:
/// tools::digits, epsilon, max_value, min_value, and the constants pi and ln 2 by MPFR.

#include <limits>

#include <mpfr.h>

#include <boost/math/constants/constants.hpp>
#include <boost/math/tools/precision.hpp>
#include <boost/multiprecision/number.hpp>

#include "kirchhoff/detail/mpfr_backend_type.hpp"
#include "kirchhoff/detail/mpfr_numeric_limits.hpp"
#include "kirchhoff/detail/mpfr_thread_state.hpp"

namespace boost::math {

namespace tools {

#define KIRCHHOFF_MPFR_MATH_TOOLS(ET)                                                                      \
  template <>                                                                                              \
  inline int digits<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>>() noexcept {        \
    return kirchhoff::mpfr_working_bits();                                                                 \
  }                                                                                                        \
  template <>                                                                                              \
  inline boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>                                 \
  max_value<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>>() {                         \
    return (std::numeric_limits<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>>::max)(); \
  }                                                                                                        \
  template <>                                                                                              \
  inline boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>                                 \
  min_value<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>>() {                         \
    return (std::numeric_limits<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>>::min)(); \
  }                                                                                                        \
  template <>                                                                                              \
  inline boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>                                 \
  epsilon<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>>() {                           \
    return std::numeric_limits<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>>::epsilon(); \
  }
KIRCHHOFF_MPFR_MATH_TOOLS(boost::multiprecision::et_off)
KIRCHHOFF_MPFR_MATH_TOOLS(boost::multiprecision::et_on)
#undef KIRCHHOFF_MPFR_MATH_TOOLS

}  // namespace tools

namespace constants::detail {

/// pi and ln 2 by MPFR at the working precision, computed per call (MPFR caches them per thread).
#define KIRCHHOFF_MPFR_CONSTANT(name, mpfr_function)                                             \
  template <boost::multiprecision::expression_template_option ET>                                \
  struct name<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>> {               \
    using result_type = boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>;      \
    template <int N>                                                                             \
    static result_type get(const boost::integral_constant<int, N>&) {                            \
      result_type r;                                                                             \
      mpfr_function(r.backend().data(), MPFR_RNDN);                                              \
      return r;                                                                                  \
    }                                                                                            \
  };
KIRCHHOFF_MPFR_CONSTANT(constant_pi, mpfr_const_pi)
KIRCHHOFF_MPFR_CONSTANT(constant_ln_two, mpfr_const_log2)
#undef KIRCHHOFF_MPFR_CONSTANT

}  // namespace constants::detail

}  // namespace boost::math
