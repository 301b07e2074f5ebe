#pragma once
/// \file
/// Scalar types the library runs in, and the traits its algorithms take tolerances from.
///
/// Every algorithm is a template on the scalar T and works for
///   double, long double, Binary128 (<kirchhoff/binary128.hpp>), Mpfr (run-time precision) and
///   ceres::Jet<double, N> (include <ceres/jet.h> to use it; this header only declares it).
/// Tolerances come from `ScalarTraits<T>` static functions (never constexpr members), so that an
/// MPFR number set to any precision at run time gets tolerances of that precision.
/// Mpfr's precision is per thread, in bits: MpfrPrecisionGuard sets it for the calling thread,
/// every new number and every result is at it, copies keep theirs (detail/mpfr_backend.hpp).
/// Call math unqualified after `using std::sqrt;` so that argument-dependent lookup finds the
/// overloads of Boost.Multiprecision and Ceres.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <boost/math/constants/constants.hpp>

#include "kirchhoff/detail/mpfr_backend.hpp"

namespace ceres {
// Declared only, so that this header needs no Ceres: the library's templates accept a Jet where
// the including file has <ceres/jet.h>.
template <typename T, int N>
struct Jet;
}  // namespace ceres

namespace kirchhoff {

/// MPFR at the calling thread's working precision in bits (MpfrPrecisionGuard), without
/// expression templates (so `auto` is safe). See detail/mpfr_backend.hpp for the rules.
using Mpfr = boost::multiprecision::number<detail::MpfrBackend, boost::multiprecision::et_off>;

/// A 3-vector of T (positions, directors, forces, moments).
template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
/// A 3x3 matrix of T.
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

/// True for ceres::Jet<T, N> (usable where the including file has <ceres/jet.h>).
template <class T>
struct IsJet : std::false_type {};
template <class T, int N>
struct IsJet<ceres::Jet<T, N>> : std::true_type {};

/// \cond KIRCHHOFF_JET_GLUE
/// ceres::Jet mixes only with its own scalar (double); generic code writes integer literals
/// (`2 * x`, `1 - z`, `x > 0`), so these forward int operands as double. Declared here, before
/// any template of the library, so that unqualified operator lookup inside namespace kirchhoff
/// finds them.
#define KIRCHHOFF_JET_INT_ARITHMETIC(op)                                                  \
  template <int N>                                                                        \
  ceres::Jet<double, N> operator op(int a, const ceres::Jet<double, N>& x) {              \
    return static_cast<double>(a) op x;                                                   \
  }                                                                                       \
  template <int N>                                                                        \
  ceres::Jet<double, N> operator op(const ceres::Jet<double, N>& x, int a) {              \
    return x op static_cast<double>(a);                                                   \
  }
#define KIRCHHOFF_JET_INT_COMPARISON(op)                                                  \
  template <int N>                                                                        \
  bool operator op(int a, const ceres::Jet<double, N>& x) {                               \
    return static_cast<double>(a) op x.a;                                                 \
  }                                                                                       \
  template <int N>                                                                        \
  bool operator op(const ceres::Jet<double, N>& x, int a) {                               \
    return x.a op static_cast<double>(a);                                                 \
  }
KIRCHHOFF_JET_INT_ARITHMETIC(+)
KIRCHHOFF_JET_INT_ARITHMETIC(-)
KIRCHHOFF_JET_INT_ARITHMETIC(*)
KIRCHHOFF_JET_INT_ARITHMETIC(/)
KIRCHHOFF_JET_INT_COMPARISON(<)
KIRCHHOFF_JET_INT_COMPARISON(>)
KIRCHHOFF_JET_INT_COMPARISON(<=)
KIRCHHOFF_JET_INT_COMPARISON(>=)
KIRCHHOFF_JET_INT_COMPARISON(==)
KIRCHHOFF_JET_INT_COMPARISON(!=)
#undef KIRCHHOFF_JET_INT_ARITHMETIC
#undef KIRCHHOFF_JET_INT_COMPARISON
/// \endcond

/// Traits of a scalar type: machine epsilon at the current precision, pi, and the conversion
/// of the leading (value) part to double. For ceres::Jet the value part is `.a`.
template <class T>
struct ScalarTraits {
  /// Machine epsilon, 2^(1 - bits()).
  static T epsilon() { return std::numeric_limits<T>::epsilon(); }
  /// pi at the precision of T.
  static T pi() { return boost::math::constants::pi<T>(); }
  /// x rounded to double.
  static double to_double(const T& x) { return static_cast<double>(x); }
  /// Significand bits at the current precision.
  static int bits() { return std::numeric_limits<T>::digits; }
};

/// Mpfr: everything at the calling thread's working precision.
template <>
struct ScalarTraits<Mpfr> {
  /// 2^(1 - bits()), exactly.
  static Mpfr epsilon() { return std::numeric_limits<Mpfr>::epsilon(); }
  /// mpfr_const_pi (cached by MPFR per thread and precision).
  static Mpfr pi() {
    Mpfr r;
    mpfr_const_pi(r.backend().data(), MPFR_RNDN);
    return r;
  }
  /// x rounded to nearest double.
  static double to_double(const Mpfr& x) { return mpfr_get_d(x.backend().data(), MPFR_RNDN); }
  /// The working precision, exactly as set by MpfrPrecisionGuard.
  static int bits() { return mpfr_working_bits(); }
};

/// ceres::Jet<double, N>: double's, with zero derivative parts.
template <int N>
struct ScalarTraits<ceres::Jet<double, N>> {
  using Jet = ceres::Jet<double, N>;  ///< the scalar
  static Jet epsilon() { return Jet(std::numeric_limits<double>::epsilon()); }  ///< double's
  static Jet pi() { return Jet(boost::math::constants::pi<double>()); }         ///< double's
  static double to_double(const Jet& x) { return x.a; }                         ///< the value part
  static int bits() { return 53; }                                              ///< double's
};

/// Value part as double: the number itself for plain types, `.a` for a Jet.
template <class T>
double to_double(const T& x) {
  return ScalarTraits<T>::to_double(x);
}

/// Every value of `x` as double (to_double).
template <class T>
std::vector<double> to_doubles(const std::vector<T>& x) {
  std::vector<double> out;
  out.reserve(x.size());
  for (const T& v : x) out.push_back(to_double(v));
  return out;
}

/// True when x is exactly zero with all its derivative parts: a term skipped because its
/// coefficient "is zero" must not drop a derivative that a Jet carries through a zero value.
template <class T>
bool is_zero(const T& x) {
  if constexpr (IsJet<T>::value) {
    return x.a == 0 && x.v.isZero();
  } else {
    return x == 0;
  }
}

/// True when the value part is finite (Jets: the value part only).
template <class T>
bool is_finite(const T& x) {
  return std::isfinite(to_double(x)) ;
}

/// x rounded to the working precision: for Mpfr the calling thread's (a copy keeps the source's
/// precision, and a number kept at another precision stays so until it is computed with); the
/// identity for every other scalar.
template <class T>
T at_working_precision(const T& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    Mpfr r;
    mpfr_set(r.backend().data(), x.backend().data(), MPFR_RNDN);
    return r;
  } else {
    return x;
  }
}

/// sin(x) and cos(x) together (one MPFR call for Mpfr, where each costs as much as ~40 products).
template <class T>
std::pair<T, T> sincos(const T& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    Mpfr s, c;
    mpfr_sin_cos(s.backend().data(), c.backend().data(), x.backend().data(), MPFR_RNDN);
    return {s, c};
  } else {
    using std::cos;
    using std::sin;
    return {sin(x), cos(x)};
  }
}

/// Sets the calling thread's Mpfr working precision to exactly `bits` for the life of this
/// object (other threads keep theirs; a new thread starts at kMpfrDefaultBits = 53), and
/// restores the previous one. Throws std::invalid_argument outside [MPFR_PREC_MIN, MPFR_PREC_MAX].
/// Create and destroy it in the same thread (a local variable).
class MpfrPrecisionGuard {
 public:
  /// Sets the calling thread's precision to `bits` (see the class).
  explicit MpfrPrecisionGuard(int bits) : saved_bits_(detail::mpfr_thread_precision()) {
    if (bits < MPFR_PREC_MIN || static_cast<long long>(bits) > static_cast<long long>(MPFR_PREC_MAX))
      throw std::invalid_argument("MpfrPrecisionGuard: precision " + std::to_string(bits) + " bits is out of range");
    detail::mpfr_thread_precision() = bits;
  }
  ~MpfrPrecisionGuard() { detail::mpfr_thread_precision() = saved_bits_; }
  MpfrPrecisionGuard(const MpfrPrecisionGuard&) = delete;
  MpfrPrecisionGuard& operator=(const MpfrPrecisionGuard&) = delete;

 private:
  mpfr_prec_t saved_bits_;
};

}  // namespace kirchhoff
