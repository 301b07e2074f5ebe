#pragma once
/// \file
/// std::numeric_limits of kirchhoff::Mpfr: Boost's shape for a variable-precision type, with
/// epsilon() and round_error() at the calling thread's working precision.

#include <climits>
#include <limits>

#include <mpfr.h>

#include <boost/multiprecision/number.hpp>

#include "kirchhoff/detail/mpfr_backend_type.hpp"
#include "kirchhoff/detail/mpfr_thread_state.hpp"

namespace std {

/// Boost's limits for a variable-precision type (mpfr_float_backend<0>): not `is_specialized`,
/// digits INT_MAX; epsilon() and round_error() at the calling thread's working precision.
template <boost::multiprecision::expression_template_option ET>
class numeric_limits<boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>> {
  using number_type = boost::multiprecision::number<kirchhoff::detail::MpfrBackend, ET>;

 public:
  static constexpr bool is_specialized = false;
  static constexpr int digits = INT_MAX, digits10 = INT_MAX, max_digits10 = INT_MAX, radix = 2;
  static constexpr bool is_signed = true, is_integer = false, is_exact = false, is_iec559 = false,
                        is_bounded = true, is_modulo = false, traps = false, tinyness_before = false;
  static constexpr bool has_infinity = true, has_quiet_NaN = true, has_signaling_NaN = false,
                        has_denorm_loss = false;
  static constexpr float_denorm_style has_denorm = denorm_absent;
  static constexpr float_round_style round_style = round_to_nearest;
  static constexpr long min_exponent = MPFR_EMIN_DEFAULT, max_exponent = MPFR_EMAX_DEFAULT;
  static constexpr long min_exponent10 = (MPFR_EMIN_DEFAULT / 1000) * 301L;
  static constexpr long max_exponent10 = (MPFR_EMAX_DEFAULT / 1000) * 301L;

  /// 2^(1 - working bits), exactly.
  static number_type epsilon() { return power_of_two(1 - kirchhoff::mpfr_working_bits()); }
  static number_type round_error() { return power_of_two(-1); }
  /// The smallest positive number in the current exponent range (MPFR has no subnormals).
  static number_type(min)() { return power_of_two(mpfr_get_emin() - 1); }
  static number_type denorm_min() { return (min)(); }
  static number_type(max)() {
    number_type v = infinity();
    mpfr_nextbelow(v.backend().data());
    return v;
  }
  static number_type lowest() { return -(max)(); }
  static number_type infinity() {
    number_type v;
    mpfr_set_inf(v.backend().data(), 1);
    return v;
  }
  static number_type quiet_NaN() {
    number_type v;
    mpfr_set_nan(v.backend().data());
    return v;
  }
  static number_type signaling_NaN() { return quiet_NaN(); }

 private:
  static number_type power_of_two(long e) {
    number_type v(1);
    mpfr_mul_2si(v.backend().data(), v.backend().data(), e, MPFR_RNDN);
    return v;
  }
};

}  // namespace std
