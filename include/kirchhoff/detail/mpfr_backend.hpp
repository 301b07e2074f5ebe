#pragma once
/// A Boost.Multiprecision backend over MPFR whose precision is a property of the calling thread,
/// in bits (kirchhoff::Mpfr is `number<detail::MpfrBackend, et_off>`, see scalar.hpp).
///
/// Boost 1.74's mpfr_float_backend<0> keeps its default precision in one process-wide static in
/// decimal digits and gives a result the largest precision of its operands. Here:
///   - Each thread has a working precision in bits (exactly; any value from MPFR_PREC_MIN to
///     MPFR_PREC_MAX), `kMpfrDefaultBits` = 53 in a thread that never set one. It is set for the
///     calling thread only by kirchhoff::MpfrPrecisionGuard (scalar.hpp) and read by
///     kirchhoff::mpfr_working_bits().
///   - Every new number is at the calling thread's working precision: default (zero), from an
///     integer, double, long double or decimal text (mpfr_set_str, correctly rounded), and every
///     result of arithmetic, of a function (sqrt, sin, pow, floor, ...) and of a compound
///     assignment (x += y rounds x + y to the working precision), whatever the precision
///     of the operands: no result takes the larger precision of its operands.
///   - Copies and moves keep the source's precision (construction and assignment alike), so a
///     number made at another precision stays what it is until it is computed with;
///     kirchhoff::at_working_precision rounds it to the working precision.
///   - Operands of an int, long or double type enter the MPFR operation exactly (mpfr_add_si,
///     mpfr_mul_d, ...), so `x * 0.1` is the correctly rounded product with the double 0.1.
///   - x.backend().data() is the mpfr_t: MPFR functions may be called on it directly (they write
///     at the destination's own precision, MPFR's rule).
///   - New numbers reuse the limbs of numbers destroyed in the same thread (MpfrLimbCache), so a
///     temporary costs no malloc/free.
/// MPFR's own state (exponent range, flags, the caches of mpfr_const_pi and friends) is per
/// thread in Debian's build (mpfr_buildopt_tls_p()), so threads at different precisions do not
/// share anything mutable.
///
/// With it, in the parts: std::numeric_limits (Boost's shape for variable precision: is_specialized false,
/// digits INT_MAX; epsilon() at the working precision), Eigen::NumTraits, Boost.Math's
/// tools::digits / epsilon / max_value / min_value and constants pi, ln_two at the working
/// precision, and the C99 functions (cbrt, log1p, expm1, asinh, acosh, atanh, erf, erfc, tgamma,
/// lgamma, copysign, hypot) by MPFR instead of Boost's generic series.
///
/// The parts: mpfr_thread_state.hpp (the working precision, the limb cache),
/// mpfr_backend_type.hpp (MpfrBackend and its eval_ functions), mpfr_functions.hpp (the C99
/// functions), mpfr_numeric_limits.hpp, mpfr_eigen.hpp (Eigen::NumTraits), mpfr_boost_math.hpp
/// (Boost.Math's tools and constants). Include this header, not the parts.

#include <cfloat>
#include <climits>
#include <cstdint>  // before mpfr.h: mpfr_get_sj / mpfr_set_sj
#include <ios>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <mpfr.h>

#include <Eigen/Core>
#include <boost/math/constants/constants.hpp>
#include <boost/math/tools/precision.hpp>
#include <boost/mpl/list.hpp>
#include <boost/multiprecision/eigen.hpp>
#include <boost/multiprecision/number.hpp>

#include "kirchhoff/detail/mpfr_thread_state.hpp"
#include "kirchhoff/detail/mpfr_backend_type.hpp"
#include "kirchhoff/detail/mpfr_functions.hpp"
#include "kirchhoff/detail/mpfr_numeric_limits.hpp"
#include "kirchhoff/detail/mpfr_eigen.hpp"
#include "kirchhoff/detail/mpfr_boost_math.hpp"
