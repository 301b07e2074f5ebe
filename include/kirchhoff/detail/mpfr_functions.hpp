#pragma once
/// \file
/// The C99 functions of kirchhoff::Mpfr (cbrt, log1p, expm1, asinh, acosh, atanh, erf, erfc,
/// tgamma, lgamma, copysign) by MPFR at the working precision.

#include <mpfr.h>

#include <boost/multiprecision/number.hpp>

#include "kirchhoff/detail/mpfr_backend_type.hpp"

namespace boost::multiprecision {

// The C99 functions that Boost's frontend would compute by Boost.Math's generic code: MPFR's,
// at the working precision. (More specialised than Boost's templates on any backend.)
#define KIRCHHOFF_MPFR_C99(name, call)                                                           \
  template <expression_template_option ET>                                                       \
  number<kirchhoff::detail::MpfrBackend, ET> name(const number<kirchhoff::detail::MpfrBackend, ET>& x) { \
    number<kirchhoff::detail::MpfrBackend, ET> r;                                                \
    call(r.backend().data(), x.backend().data(), MPFR_RNDN);                                     \
    return r;                                                                                    \
  }
KIRCHHOFF_MPFR_C99(cbrt, mpfr_cbrt)
KIRCHHOFF_MPFR_C99(log1p, mpfr_log1p)
KIRCHHOFF_MPFR_C99(expm1, mpfr_expm1)
KIRCHHOFF_MPFR_C99(asinh, mpfr_asinh)
KIRCHHOFF_MPFR_C99(acosh, mpfr_acosh)
KIRCHHOFF_MPFR_C99(atanh, mpfr_atanh)
KIRCHHOFF_MPFR_C99(erf, mpfr_erf)
KIRCHHOFF_MPFR_C99(erfc, mpfr_erfc)
KIRCHHOFF_MPFR_C99(tgamma, mpfr_gamma)
#undef KIRCHHOFF_MPFR_C99

template <expression_template_option ET>
number<kirchhoff::detail::MpfrBackend, ET> lgamma(const number<kirchhoff::detail::MpfrBackend, ET>& x) {
  number<kirchhoff::detail::MpfrBackend, ET> r;
  int sign = 0;
  mpfr_lgamma(r.backend().data(), &sign, x.backend().data(), MPFR_RNDN);
  return r;
}

template <expression_template_option ET>
number<kirchhoff::detail::MpfrBackend, ET> copysign(const number<kirchhoff::detail::MpfrBackend, ET>& x,
                                                    const number<kirchhoff::detail::MpfrBackend, ET>& y) {
  number<kirchhoff::detail::MpfrBackend, ET> r;
  mpfr_copysign(r.backend().data(), x.backend().data(), y.backend().data(), MPFR_RNDN);
  return r;
}

}  // namespace boost::multiprecision
