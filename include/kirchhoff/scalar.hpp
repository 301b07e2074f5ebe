#pragma once
/// Scalar types the library runs in, and the traits its algorithms take tolerances from.
///
/// Every algorithm is a template on the scalar T and works for
///   double, long double, Binary128, Mpfr (run-time precision) and ceres::Jet<double, N>.
/// Tolerances come from `ScalarTraits<T>` static functions (never constexpr members), so that an
/// MPFR number set to any precision at run time gets tolerances of that precision.
/// Call math unqualified after `using std::sqrt;` so that argument-dependent lookup finds the
/// overloads of Boost.Multiprecision and Ceres.

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <boost/math/constants/constants.hpp>
#include <boost/multiprecision/float128.hpp>
#include <boost/multiprecision/mpfr.hpp>
#include <boost/multiprecision/eigen.hpp>  // Eigen::NumTraits for Mpfr and Binary128
#include <ceres/jet.h>

namespace kirchhoff {

/// IEEE binary128 (113-bit significand), through libquadmath.
using Binary128 = boost::multiprecision::float128;
/// MPFR at a run-time precision, without expression templates (so `auto` is safe).
using Mpfr = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<0>,
                                           boost::multiprecision::et_off>;

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

template <class T>
struct IsJet : std::false_type {};
template <class T, int N>
struct IsJet<ceres::Jet<T, N>> : std::true_type {};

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

/// Traits of a scalar type: machine epsilon at the current precision, pi, and the conversion
/// of the leading (value) part to double. For ceres::Jet the value part is `.a`.
template <class T>
struct ScalarTraits {
  static T epsilon() { return std::numeric_limits<T>::epsilon(); }
  static T pi() { return boost::math::constants::pi<T>(); }
  static double to_double(const T& x) { return static_cast<double>(x); }
  /// Significand bits at the current precision.
  static int bits() { return std::numeric_limits<T>::digits; }
};

template <>
struct ScalarTraits<Mpfr> {
  static Mpfr epsilon() { return std::numeric_limits<Mpfr>::epsilon(); }
  static Mpfr pi() { return boost::math::constants::pi<Mpfr>(); }
  static double to_double(const Mpfr& x) { return x.convert_to<double>(); }
  /// Boost sets the precision of new numbers from decimal digits: this is the bit count it gives.
  static int bits() {
    return static_cast<int>(boost::multiprecision::detail::digits10_2_2(Mpfr::default_precision()));
  }
};

template <>
struct ScalarTraits<Binary128> {
  static Binary128 epsilon() { return std::numeric_limits<Binary128>::epsilon(); }
  static Binary128 pi() { return boost::math::constants::pi<Binary128>(); }
  static double to_double(const Binary128& x) { return x.convert_to<double>(); }
  static int bits() { return 113; }
};

template <int N>
struct ScalarTraits<ceres::Jet<double, N>> {
  using Jet = ceres::Jet<double, N>;
  static Jet epsilon() { return Jet(std::numeric_limits<double>::epsilon()); }
  static Jet pi() { return Jet(boost::math::constants::pi<double>()); }
  static double to_double(const Jet& x) { return x.a; }
  static int bits() { return 53; }
};

/// Value part as double: the number itself for plain types, `.a` for a Jet.
template <class T>
double to_double(const T& x) {
  return ScalarTraits<T>::to_double(x);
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

/// x rounded to the working precision: for Mpfr the current default precision (Boost 1.74 gives
/// the result of an operation the largest precision of its operands, so an input of another
/// precision would silently change the precision of everything computed from it); the
/// identity for every other scalar.
template <class T>
T at_working_precision(const T& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    return Mpfr(x, Mpfr::default_precision());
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

/// Sets the working precision of Mpfr (default for new numbers) for the life of this object.
/// Boost 1.74 keeps the default precision in one process-wide static: set it before threads start.
class MpfrPrecisionGuard {
 public:
  explicit MpfrPrecisionGuard(int bits) : saved_digits10_(Mpfr::default_precision()) {
    Mpfr::default_precision(digits10_for_bits(bits));
  }
  ~MpfrPrecisionGuard() { Mpfr::default_precision(saved_digits10_); }
  MpfrPrecisionGuard(const MpfrPrecisionGuard&) = delete;
  MpfrPrecisionGuard& operator=(const MpfrPrecisionGuard&) = delete;

  /// Boost stores precision in decimal digits; this is the smallest digits10 whose bit count
  /// (Boost's conversion) is at least `bits`.
  static unsigned digits10_for_bits(int bits) {
    unsigned d = 1;
    while (boost::multiprecision::detail::digits10_2_2(d) < static_cast<unsigned>(bits)) ++d;
    return d;
  }

 private:
  unsigned saved_digits10_;
};

}  // namespace kirchhoff
