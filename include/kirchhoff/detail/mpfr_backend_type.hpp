#pragma once
/// \file
/// MpfrBackend, the Boost.Multiprecision backend of kirchhoff::Mpfr, and the eval_ functions by
/// which Boost's number<> computes with it (the rules: mpfr_backend.hpp).

#include <cfloat>
#include <climits>
#include <cstdint>  // before mpfr.h: mpfr_get_sj / mpfr_set_sj
#include <ios>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <mpfr.h>

#include <boost/mpl/list.hpp>
#include <boost/multiprecision/number.hpp>

#include "kirchhoff/detail/mpfr_thread_state.hpp"

namespace kirchhoff::detail {

/// An MPFR number whose new values take the calling thread's working precision (file comment).
class MpfrBackend {
 public:
  using signed_types = boost::mpl::list<long, long long>;
  using unsigned_types = boost::mpl::list<unsigned long, unsigned long long>;
  using float_types = boost::mpl::list<double, long double>;
  using exponent_type = long;

  /// Zero at the working precision.
  MpfrBackend() {
    init(mpfr_thread_precision());
    mpfr_set_zero(m_data, 1);
  }
  /// Same value and precision as o.
  MpfrBackend(const MpfrBackend& o) {
    if (o.empty()) {
      init(mpfr_thread_precision());
      mpfr_set_zero(m_data, 1);
      return;
    }
    init(mpfr_get_prec(o.m_data));
    mpfr_set(m_data, o.m_data, MPFR_RNDN);
  }
  /// Takes o's value and precision; o is left empty (only destruction and assignment are valid).
  MpfrBackend(MpfrBackend&& o) noexcept {
    m_data[0] = o.m_data[0];
    o.m_data[0]._mpfr_d = nullptr;
  }
  // New numbers from values, at the working precision (implicit, as Boost's converting
  // constructors are: `Mpfr x = 2;`).
  MpfrBackend(long i) { init(mpfr_thread_precision()), mpfr_set_si(m_data, i, MPFR_RNDN); }
  MpfrBackend(unsigned long i) { init(mpfr_thread_precision()), mpfr_set_ui(m_data, i, MPFR_RNDN); }
  MpfrBackend(long long i) { init(mpfr_thread_precision()), set(i); }
  MpfrBackend(unsigned long long i) { init(mpfr_thread_precision()), set(i); }
  MpfrBackend(double d) { init(mpfr_thread_precision()), mpfr_set_d(m_data, d, MPFR_RNDN); }
  MpfrBackend(long double d) { init(mpfr_thread_precision()), mpfr_set_ld(m_data, d, MPFR_RNDN); }
  /// Decimal (or MPFR-syntax) text, correctly rounded; throws std::runtime_error if not a number.
  MpfrBackend(const char* s) { init(mpfr_thread_precision()), set(s); }

  ~MpfrBackend() {
    if (!empty() && !mpfr_cache_give(m_data)) mpfr_clear(m_data);
  }

  /// Takes o's value and precision.
  MpfrBackend& operator=(const MpfrBackend& o) {
    if (this == &o) return *this;
    const mpfr_prec_t p = o.empty() ? mpfr_thread_precision() : mpfr_get_prec(o.m_data);
    if (empty())
      init(p);
    else if (mpfr_get_prec(m_data) != p)
      mpfr_set_prec(m_data, p);  // reallocates only to grow
    if (o.empty())
      mpfr_set_zero(m_data, 1);
    else
      mpfr_set(m_data, o.m_data, MPFR_RNDN);
    return *this;
  }
  MpfrBackend& operator=(MpfrBackend&& o) noexcept {
    swap(o);
    return *this;
  }
  // Assignments of values give the working precision (a new value, as in construction).
  MpfrBackend& operator=(long i) { return reset(), mpfr_set_si(m_data, i, MPFR_RNDN), *this; }
  MpfrBackend& operator=(unsigned long i) { return reset(), mpfr_set_ui(m_data, i, MPFR_RNDN), *this; }
  MpfrBackend& operator=(long long i) { return reset(), set(i), *this; }
  MpfrBackend& operator=(unsigned long long i) { return reset(), set(i), *this; }
  MpfrBackend& operator=(double d) { return reset(), mpfr_set_d(m_data, d, MPFR_RNDN), *this; }
  MpfrBackend& operator=(long double d) { return reset(), mpfr_set_ld(m_data, d, MPFR_RNDN), *this; }
  MpfrBackend& operator=(const char* s) { return reset(), set(s), *this; }

  void swap(MpfrBackend& o) noexcept { std::swap(m_data[0], o.m_data[0]); }

  /// Boost's formatting: `digits` significant digits (0: as many as the precision needs), or
  /// digits after the point with std::ios_base::fixed or scientific.
  std::string str(std::streamsize digits, std::ios_base::fmtflags f) const;

  /// -x at the working precision (exact when x has it).
  void negate();

  int compare(const MpfrBackend& o) const noexcept { return mpfr_cmp(m_data, o.m_data); }
  int compare(long i) const noexcept { return mpfr_cmp_si(m_data, i); }
  int compare(unsigned long i) const noexcept { return mpfr_cmp_ui(m_data, i); }
  int compare(double d) const noexcept { return mpfr_cmp_d(m_data, d); }
  int compare(long double d) const noexcept { return mpfr_cmp_ld(m_data, d); }
  template <class V>
  int compare(const V& v) const {
    return compare(MpfrBackend::exact(v));
  }

  mpfr_t& data() noexcept { return m_data; }
  const mpfr_t& data() const noexcept { return m_data; }

  /// True after a move from this object (no limbs).
  bool empty() const noexcept { return m_data[0]._mpfr_d == nullptr; }

  /// A number of precision `bits` (value unspecified): the destination of a result.
  static MpfrBackend with_precision(mpfr_prec_t bits) { return MpfrBackend(bits, Uninitialised{}); }

  /// v exactly (a precision that holds it), for the operands of mixed arithmetic.
  template <class V>
  static MpfrBackend exact(const V& v) {
    if constexpr (std::is_floating_point_v<V>) {
      MpfrBackend r(std::numeric_limits<V>::digits, Uninitialised{});
      if constexpr (sizeof(V) <= sizeof(double))
        mpfr_set_d(r.m_data, static_cast<double>(v), MPFR_RNDN);
      else
        mpfr_set_ld(r.m_data, static_cast<long double>(v), MPFR_RNDN);
      return r;
    } else {
      static_assert(std::is_integral_v<V>, "MpfrBackend::exact: an arithmetic type");
      MpfrBackend r(std::numeric_limits<V>::digits + 1, Uninitialised{});
      r.set(v);
      return r;
    }
  }

 private:
  struct Uninitialised {};
  MpfrBackend(mpfr_prec_t bits, Uninitialised) { init(bits); }

  void init(mpfr_prec_t bits) {
    if (!mpfr_cache_take(m_data, bits)) mpfr_init2(m_data, bits);
  }
  /// Makes *this a number at the working precision (its value is overwritten next).
  void reset() {
    const mpfr_prec_t p = mpfr_thread_precision();
    if (empty())
      init(p);
    else if (mpfr_get_prec(m_data) != p)
      mpfr_set_prec(m_data, p);
  }
  template <class I>
  void set(I i) {
    if constexpr (std::is_signed_v<I>) {
#ifdef _MPFR_H_HAVE_INTMAX_T
      mpfr_set_sj(m_data, static_cast<intmax_t>(i), MPFR_RNDN);
#else
      static_assert(sizeof(I) <= sizeof(long), "long long wider than long needs mpfr_set_sj");
      mpfr_set_si(m_data, static_cast<long>(i), MPFR_RNDN);
#endif
    } else {
#ifdef _MPFR_H_HAVE_INTMAX_T
      mpfr_set_uj(m_data, static_cast<uintmax_t>(i), MPFR_RNDN);
#else
      static_assert(sizeof(I) <= sizeof(unsigned long), "long long wider than long needs mpfr_set_uj");
      mpfr_set_ui(m_data, static_cast<unsigned long>(i), MPFR_RNDN);
#endif
    }
  }
  void set(const char* s) {
    if (mpfr_set_str(m_data, s, 10, MPFR_RNDN) != 0)
      throw std::runtime_error(std::string("Mpfr: \"") + s + "\" is not a number");
  }

  mpfr_t m_data;
};

/// r = op(...) rounded to the working precision: op writes into r when r has it (MPFR allows the
/// destination to be an operand), else into a new number that then replaces r (so an operand
/// that is r itself is read before r changes).
template <class Op>
inline void assign_result(MpfrBackend& r, Op&& op) {
  const mpfr_prec_t p = mpfr_thread_precision();
  if (!r.empty() && mpfr_get_prec(r.data()) == p) {
    op(r.data());
    return;
  }
  MpfrBackend t = MpfrBackend::with_precision(p);
  op(t.data());
  r.swap(t);
}

inline void MpfrBackend::negate() {
  assign_result(*this, [&](mpfr_ptr out) { mpfr_neg(out, m_data, MPFR_RNDN); });
}

inline std::string MpfrBackend::str(std::streamsize digits, std::ios_base::fmtflags f) const {
  // Boost 1.74's mpfr_float_imp::str, on this mpfr_t.
  const bool scientific = (f & std::ios_base::scientific) == std::ios_base::scientific;
  const bool fixed = (f & std::ios_base::fixed) == std::ios_base::fixed;
  const std::streamsize org_digits = digits;
  if (scientific && digits) ++digits;
  std::string result;
  mpfr_exp_t e = 0;
  if (mpfr_inf_p(m_data)) {
    if (mpfr_sgn(m_data) < 0) return "-inf";
    return (f & std::ios_base::showpos) ? "+inf" : "inf";
  }
  if (mpfr_nan_p(m_data)) return "nan";
  if (mpfr_zero_p(m_data)) {
    e = 0;
    result = "0";
  } else {
    char* ps = mpfr_get_str(nullptr, &e, 10, static_cast<std::size_t>(digits), m_data, MPFR_RNDN);
    --e;  // the formatter's convention: one digit before the point
    if (fixed && e != -1) {
      // Fixed counts digits after the point: ask again for the right number of digits.
      mpfr_free_str(ps);
      digits += e + 1;
      if (digits == 0) {
        // Every digit, then round to "0" or "1" by hand.
        ps = mpfr_get_str(nullptr, &e, 10, 0, m_data, MPFR_RNDN);
        --e;
        const unsigned offset = *ps == '-' ? 1 : 0;
        bool round_up = ps[offset] > '5';
        if (ps[offset] == '5')
          for (unsigned i = offset + 1; ps[i] != 0; ++i)
            if (ps[i] != '0') {
              round_up = true;
              break;
            }
        if (round_up) ++e;
        ps[offset] = round_up ? '1' : '0';
        ps[offset + 1] = 0;
      } else if (digits > 0) {
        const mpfr_exp_t old_e = e;
        ps = mpfr_get_str(nullptr, &e, 10, static_cast<std::size_t>(digits), m_data, MPFR_RNDN);
        --e;
        if (old_e > e) {
          // More digits moved the point (99.98 -> 100.0): account for it.
          mpfr_free_str(ps);
          digits -= old_e - e;
          ps = mpfr_get_str(nullptr, &e, 10, static_cast<std::size_t>(digits), m_data, MPFR_RNDN);
          --e;
        }
      } else {
        ps = mpfr_get_str(nullptr, &e, 10, 1, m_data, MPFR_RNDN);
        --e;
        const unsigned offset = *ps == '-' ? 1 : 0;
        ps[offset] = '0';
        ps[offset + 1] = 0;
      }
    }
    result = ps ? ps : "0";
    if (ps) mpfr_free_str(ps);
  }
  boost::multiprecision::detail::format_float_string(result, e, org_digits, f, mpfr_zero_p(m_data) != 0);
  return result;
}

// ---- The backend's free functions (found by argument-dependent lookup from Boost's frontend).
// Every result is at the working precision (assign_result).

#define KIRCHHOFF_MPFR_R(expr) assign_result(r, [&](mpfr_ptr out) { expr; })

// Arithmetic, in place (r op= a) and three-operand (r = a op b), with exact int/double operands.
inline void eval_add(MpfrBackend& r, const MpfrBackend& a) { KIRCHHOFF_MPFR_R(mpfr_add(out, r.data(), a.data(), MPFR_RNDN)); }
inline void eval_subtract(MpfrBackend& r, const MpfrBackend& a) { KIRCHHOFF_MPFR_R(mpfr_sub(out, r.data(), a.data(), MPFR_RNDN)); }
inline void eval_multiply(MpfrBackend& r, const MpfrBackend& a) {
  if (&r == &a)
    KIRCHHOFF_MPFR_R(mpfr_sqr(out, a.data(), MPFR_RNDN));
  else
    KIRCHHOFF_MPFR_R(mpfr_mul(out, r.data(), a.data(), MPFR_RNDN));
}
inline void eval_divide(MpfrBackend& r, const MpfrBackend& a) { KIRCHHOFF_MPFR_R(mpfr_div(out, r.data(), a.data(), MPFR_RNDN)); }

inline void eval_add(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b) { KIRCHHOFF_MPFR_R(mpfr_add(out, a.data(), b.data(), MPFR_RNDN)); }
inline void eval_subtract(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b) { KIRCHHOFF_MPFR_R(mpfr_sub(out, a.data(), b.data(), MPFR_RNDN)); }
inline void eval_multiply(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b) {
  if (&a == &b)
    KIRCHHOFF_MPFR_R(mpfr_sqr(out, a.data(), MPFR_RNDN));
  else
    KIRCHHOFF_MPFR_R(mpfr_mul(out, a.data(), b.data(), MPFR_RNDN));
}
inline void eval_divide(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b) { KIRCHHOFF_MPFR_R(mpfr_div(out, a.data(), b.data(), MPFR_RNDN)); }

// Mixed arithmetic: r op= v, r = a op v and r = v op a, for v of type long, unsigned long and
// double by MPFR's own mixed functions (v enters exactly), for long long and long double by an
// exact copy of v (MpfrBackend::exact).
template <auto F, class V>
inline int commuted(mpfr_ptr out, V v, mpfr_srcptr a, mpfr_rnd_t rnd) {
  return F(out, a, v, rnd);
}
#define KIRCHHOFF_MPFR_MIXED_ONE(eval, V, right, left)                                                               \
  inline void eval(MpfrBackend& r, V v) { KIRCHHOFF_MPFR_R(right(out, r.data(), v, MPFR_RNDN)); }                    \
  inline void eval(MpfrBackend& r, const MpfrBackend& a, V v) { KIRCHHOFF_MPFR_R(right(out, a.data(), v, MPFR_RNDN)); } \
  inline void eval(MpfrBackend& r, V v, const MpfrBackend& a) { KIRCHHOFF_MPFR_R(left(out, v, a.data(), MPFR_RNDN)); }
#define KIRCHHOFF_MPFR_WIDE_ONE(eval, V)                                                                  \
  inline void eval(MpfrBackend& r, V v) { eval(r, MpfrBackend::exact(v)); }                               \
  inline void eval(MpfrBackend& r, const MpfrBackend& a, V v) { eval(r, a, MpfrBackend::exact(v)); }      \
  inline void eval(MpfrBackend& r, V v, const MpfrBackend& a) { eval(r, MpfrBackend::exact(v), a); }
#define KIRCHHOFF_MPFR_MIXED(eval, right_si, right_ui, right_d, left_si, left_ui, left_d) \
  KIRCHHOFF_MPFR_MIXED_ONE(eval, long, right_si, left_si)                                 \
  KIRCHHOFF_MPFR_MIXED_ONE(eval, unsigned long, right_ui, left_ui)                        \
  KIRCHHOFF_MPFR_MIXED_ONE(eval, double, right_d, left_d)                                 \
  KIRCHHOFF_MPFR_WIDE_ONE(eval, long long)                                                \
  KIRCHHOFF_MPFR_WIDE_ONE(eval, unsigned long long)                                       \
  KIRCHHOFF_MPFR_WIDE_ONE(eval, long double)
KIRCHHOFF_MPFR_MIXED(eval_add, mpfr_add_si, mpfr_add_ui, mpfr_add_d, commuted<mpfr_add_si>, commuted<mpfr_add_ui>, commuted<mpfr_add_d>)
KIRCHHOFF_MPFR_MIXED(eval_subtract, mpfr_sub_si, mpfr_sub_ui, mpfr_sub_d, mpfr_si_sub, mpfr_ui_sub, mpfr_d_sub)
KIRCHHOFF_MPFR_MIXED(eval_multiply, mpfr_mul_si, mpfr_mul_ui, mpfr_mul_d, commuted<mpfr_mul_si>, commuted<mpfr_mul_ui>, commuted<mpfr_mul_d>)
KIRCHHOFF_MPFR_MIXED(eval_divide, mpfr_div_si, mpfr_div_ui, mpfr_div_d, mpfr_si_div, mpfr_ui_div, mpfr_d_div)
#undef KIRCHHOFF_MPFR_MIXED
#undef KIRCHHOFF_MPFR_WIDE_ONE
#undef KIRCHHOFF_MPFR_MIXED_ONE

inline void eval_multiply_add(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b) {
  KIRCHHOFF_MPFR_R(mpfr_fma(out, a.data(), b.data(), r.data(), MPFR_RNDN));
}
inline void eval_multiply_add(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b, const MpfrBackend& c) {
  KIRCHHOFF_MPFR_R(mpfr_fma(out, a.data(), b.data(), c.data(), MPFR_RNDN));
}
inline void eval_multiply_subtract(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b, const MpfrBackend& c) {
  KIRCHHOFF_MPFR_R(mpfr_fms(out, a.data(), b.data(), c.data(), MPFR_RNDN));
}

// Comparisons (NaN compares false; Boost's frontend checks it first as well).
inline bool eval_eq(const MpfrBackend& a, const MpfrBackend& b) noexcept { return mpfr_equal_p(a.data(), b.data()) != 0; }
inline bool eval_lt(const MpfrBackend& a, const MpfrBackend& b) noexcept { return mpfr_less_p(a.data(), b.data()) != 0; }
inline bool eval_gt(const MpfrBackend& a, const MpfrBackend& b) noexcept { return mpfr_greater_p(a.data(), b.data()) != 0; }
template <class V, class = std::enable_if_t<std::is_arithmetic_v<V>>>
inline bool eval_eq(const MpfrBackend& a, const V& v) {
  return !mpfr_nan_p(a.data()) && a.compare(v) == 0;
}
template <class V, class = std::enable_if_t<std::is_arithmetic_v<V>>>
inline bool eval_lt(const MpfrBackend& a, const V& v) {
  return !mpfr_nan_p(a.data()) && a.compare(v) < 0;
}
template <class V, class = std::enable_if_t<std::is_arithmetic_v<V>>>
inline bool eval_gt(const MpfrBackend& a, const V& v) {
  return !mpfr_nan_p(a.data()) && a.compare(v) > 0;
}
inline bool eval_is_zero(const MpfrBackend& a) noexcept { return mpfr_zero_p(a.data()) != 0; }
inline int eval_get_sign(const MpfrBackend& a) noexcept { return mpfr_sgn(a.data()); }

// Conversions: to nearest for floating types, toward zero for integers (Boost's rule, and C's).
inline void eval_convert_to(double* out, const MpfrBackend& a) noexcept { *out = mpfr_get_d(a.data(), MPFR_RNDN); }
inline void eval_convert_to(float* out, const MpfrBackend& a) noexcept { *out = mpfr_get_flt(a.data(), MPFR_RNDN); }
inline void eval_convert_to(long double* out, const MpfrBackend& a) noexcept { *out = mpfr_get_ld(a.data(), MPFR_RNDN); }
inline void check_not_nan(const MpfrBackend& a) {
  if (mpfr_nan_p(a.data())) throw std::runtime_error("Mpfr: could not convert NaN to an integer");
}
inline void eval_convert_to(long* out, const MpfrBackend& a) { check_not_nan(a), *out = mpfr_get_si(a.data(), MPFR_RNDZ); }
inline void eval_convert_to(unsigned long* out, const MpfrBackend& a) { check_not_nan(a), *out = mpfr_get_ui(a.data(), MPFR_RNDZ); }
#ifdef _MPFR_H_HAVE_INTMAX_T
inline void eval_convert_to(long long* out, const MpfrBackend& a) { check_not_nan(a), *out = mpfr_get_sj(a.data(), MPFR_RNDZ); }
inline void eval_convert_to(unsigned long long* out, const MpfrBackend& a) { check_not_nan(a), *out = mpfr_get_uj(a.data(), MPFR_RNDZ); }
#endif

// Functions of one argument.
#define KIRCHHOFF_MPFR_UNARY(name, call) \
  inline void name(MpfrBackend& r, const MpfrBackend& a) { KIRCHHOFF_MPFR_R(call); }
KIRCHHOFF_MPFR_UNARY(eval_sqrt, mpfr_sqrt(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_abs, mpfr_abs(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_fabs, mpfr_abs(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_floor, mpfr_floor(out, a.data()))
KIRCHHOFF_MPFR_UNARY(eval_ceil, mpfr_ceil(out, a.data()))
KIRCHHOFF_MPFR_UNARY(eval_trunc, mpfr_trunc(out, a.data()))
KIRCHHOFF_MPFR_UNARY(eval_round, mpfr_round(out, a.data()))  // halfway cases away from zero, as C's round
KIRCHHOFF_MPFR_UNARY(eval_exp, mpfr_exp(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_exp2, mpfr_exp2(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_log, mpfr_log(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_log10, mpfr_log10(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_log2, mpfr_log2(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_sin, mpfr_sin(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_cos, mpfr_cos(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_tan, mpfr_tan(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_asin, mpfr_asin(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_acos, mpfr_acos(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_atan, mpfr_atan(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_sinh, mpfr_sinh(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_cosh, mpfr_cosh(out, a.data(), MPFR_RNDN))
KIRCHHOFF_MPFR_UNARY(eval_tanh, mpfr_tanh(out, a.data(), MPFR_RNDN))
#undef KIRCHHOFF_MPFR_UNARY

// Functions of two arguments.
inline void eval_atan2(MpfrBackend& r, const MpfrBackend& y, const MpfrBackend& x) { KIRCHHOFF_MPFR_R(mpfr_atan2(out, y.data(), x.data(), MPFR_RNDN)); }
inline void eval_fmod(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b) { KIRCHHOFF_MPFR_R(mpfr_fmod(out, a.data(), b.data(), MPFR_RNDN)); }
inline void eval_remainder(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b) { KIRCHHOFF_MPFR_R(mpfr_remainder(out, a.data(), b.data(), MPFR_RNDN)); }
inline void eval_remquo(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b, int* q) {
  long l = 0;
  KIRCHHOFF_MPFR_R(mpfr_remquo(out, &l, a.data(), b.data(), MPFR_RNDN));
  if (q) *q = static_cast<int>(l);
}
inline void eval_hypot(MpfrBackend& r, const MpfrBackend& a, const MpfrBackend& b) { KIRCHHOFF_MPFR_R(mpfr_hypot(out, a.data(), b.data(), MPFR_RNDN)); }
inline void eval_pow(MpfrBackend& r, const MpfrBackend& b, const MpfrBackend& e) { KIRCHHOFF_MPFR_R(mpfr_pow(out, b.data(), e.data(), MPFR_RNDN)); }
inline void eval_pow(MpfrBackend& r, const MpfrBackend& b, long e) { KIRCHHOFF_MPFR_R(mpfr_pow_si(out, b.data(), e, MPFR_RNDN)); }
inline void eval_pow(MpfrBackend& r, const MpfrBackend& b, unsigned long e) { KIRCHHOFF_MPFR_R(mpfr_pow_ui(out, b.data(), e, MPFR_RNDN)); }
inline void eval_pow(MpfrBackend& r, const MpfrBackend& b, int e) { eval_pow(r, b, static_cast<long>(e)); }
inline void eval_pow(MpfrBackend& r, const MpfrBackend& b, double e) { eval_pow(r, b, MpfrBackend::exact(e)); }
inline void eval_ldexp(MpfrBackend& r, const MpfrBackend& a, long e) { KIRCHHOFF_MPFR_R(mpfr_mul_2si(out, a.data(), e, MPFR_RNDN)); }
inline void eval_frexp(MpfrBackend& r, const MpfrBackend& a, long* e) {
  mpfr_exp_t x = 0;
  KIRCHHOFF_MPFR_R(mpfr_frexp(&x, out, a.data(), MPFR_RNDN));
  *e = static_cast<long>(x);
}
inline void eval_frexp(MpfrBackend& r, const MpfrBackend& a, int* e) {
  long x = 0;
  eval_frexp(r, a, &x);
  *e = static_cast<int>(x);
}
inline void eval_modf(MpfrBackend& r, const MpfrBackend& a, MpfrBackend* integer_part) {
  if (integer_part) {
    MpfrBackend ip;
    KIRCHHOFF_MPFR_R(mpfr_modf(ip.data(), out, a.data(), MPFR_RNDN));
    integer_part->swap(ip);
  } else {
    KIRCHHOFF_MPFR_R(mpfr_frac(out, a.data(), MPFR_RNDN));
  }
}

inline int eval_fpclassify(const MpfrBackend& a) noexcept {
  return mpfr_inf_p(a.data()) ? FP_INFINITE : mpfr_nan_p(a.data()) ? FP_NAN : mpfr_zero_p(a.data()) ? FP_ZERO : FP_NORMAL;
}
inline int eval_signbit(const MpfrBackend& a) noexcept { return mpfr_signbit(a.data()) ? 1 : 0; }

#undef KIRCHHOFF_MPFR_R

}  // namespace kirchhoff::detail

namespace boost::multiprecision {

template <>
struct number_category<kirchhoff::detail::MpfrBackend> : public mpl::int_<number_kind_floating_point> {};

}  // namespace boost::multiprecision
