#pragma once
/// The fast MPFR path: which engine a thread uses, and elementary functions for Mpfr that cost a
/// tenth of MPFR's own (compiled in src/mpfr_fast.cpp on Arb's arb_atan2 / arb_sin_cos).
///
/// MpfrEngine::fast (the default): the closed form takes its incomplete integrals from theta
/// series (closed_form.hpp, ThetaSeries) where they apply, and atan2 / sin-cos from Arb.
/// MpfrEngine::carlson: the generic path for every scalar (Carlson duplication, MPFR's atan,
/// sin_cos), kept for comparison (bench case eval_at_L/mpfr256_carlson) and as the reference of
/// the tests. The choice is per thread and read when a ClosedFormRod is built and at each call of
/// the functions below.
///
/// Accuracy: Arb evaluates at the working precision + 32 bits and the midpoint is rounded once to
/// the working precision of the result (the precision of the Mpfr it is written to), so the error
/// is at most 1/2 ulp + 2^-30 ulp.

#include <cstddef>
#include <type_traits>
#include <utility>

#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

enum class MpfrEngine { fast, carlson };

namespace detail {
inline MpfrEngine& mpfr_engine_ref() {
  thread_local MpfrEngine engine = MpfrEngine::fast;
  return engine;
}
/// atan2(y, x) into out, at the precision of out.
void mpfr_fast_atan2(mpfr_ptr out, mpfr_srcptr y, mpfr_srcptr x);
/// sin(x), cos(x) into s, c, at the precision of s and c.
void mpfr_fast_sin_cos(mpfr_ptr s, mpfr_ptr c, mpfr_srcptr x);

/// From this precision on (bits) the Carlson integrals of Mpfr on the fast engine are Arb's
/// (acb_elliptic_rf, acb_elliptic_rj): its duplication ends in a series of a degree that grows
/// with the precision, where carlson.hpp's stays at 7 (bits / 16 passes). Per RF + RJ pair
/// (CPU medians of bench cases carlson_rf_rj/mpfrN against _loop, the loop with MPFR's atan) the
/// loop takes 1.2 times Arb's time at 512 bits, 1.7 at 1024, 2.9 at 4096 (at 256 bits, with Arb's
/// atan in its RC, the loop is Arb's equal); Arb's RJ alone takes 3.8 s at 100000 bits.
inline constexpr int kArbCarlsonBits = 512;

/// RF(x, y, z) into rf and RJ(x, y, z, p_k) into rj[k], k < n, by Arb at the precision of each
/// output + 32 bits (more when Arb's ball is wider than 2^-2 ulp), each midpoint rounded once:
/// error <= 1/2 ulp + 2^-2 ulp. x, y, z >= 0, p_k > 0 (the caller checks). False where Arb gives
/// no finite ball (two arguments zero) or no such accuracy within 4 tries.
bool mpfr_arb_carlson(mpfr_srcptr x, mpfr_srcptr y, mpfr_srcptr z, const mpfr_srcptr* p, std::size_t n, mpfr_ptr rf,
                      mpfr_ptr const* rj);

/// The nome exp(-pi AGM(1, sqrt(m1)) / AGM(1, sqrt(m))) = exp(-pi K(m1)/K(m)), computed at
/// precision `prec` and rounded to the precision of q; m, m1 > 0.
void mpfr_nome(mpfr_ptr q, mpfr_srcptr m, mpfr_srcptr m1, long prec);

/// The coefficients of ThetaIntegrals<Mpfr> (elliptic.hpp), all at one precision.
struct ThetaCoefficients {
  std::size_t terms = 0, terms1 = 0, terms2 = 0;  ///< lengths of t4/z4, c1/s1, c2/s2
  const Mpfr *t4 = nullptr, *z4 = nullptr, *c1 = nullptr, *s1 = nullptr, *c2 = nullptr, *s2 = nullptr;
  const Mpfr *lin_D = nullptr, *lin1 = nullptr, *per1 = nullptr, *lin2 = nullptr, *per2 = nullptr;
  bool has1 = false, has2 = false;
};
/// ThetaIntegrals<Mpfr>::at in raw MPFR at precision `prec` (thread-local scratch: no allocation
/// and no change of the default precision per call): D, pix, pi rounded once to their precision.
void mpfr_theta_sums(long prec, const ThetaCoefficients& c, mpfr_srcptr r, mpfr_srcptr sin_v, mpfr_srcptr cos_v,
                     mpfr_ptr D, mpfr_ptr pix, mpfr_ptr pi);
}  // namespace detail

/// The engine of this thread.
inline MpfrEngine mpfr_engine() { return detail::mpfr_engine_ref(); }

/// Sets the engine of this thread for the life of this object.
class MpfrEngineGuard {
 public:
  explicit MpfrEngineGuard(MpfrEngine engine) : saved_(detail::mpfr_engine_ref()) {
    detail::mpfr_engine_ref() = engine;
  }
  ~MpfrEngineGuard() { detail::mpfr_engine_ref() = saved_; }
  MpfrEngineGuard(const MpfrEngineGuard&) = delete;
  MpfrEngineGuard& operator=(const MpfrEngineGuard&) = delete;

 private:
  MpfrEngine saved_;
};

namespace detail {

/// True for Mpfr on the fast engine.
template <class T>
bool use_fast_mpfr() {
  if constexpr (std::is_same_v<T, Mpfr>) {
    return mpfr_engine() == MpfrEngine::fast;
  } else {
    return false;
  }
}

/// atan2(y, x): Arb for Mpfr on the fast engine, else the scalar's own.
template <class T>
T fast_atan2(const T& y, const T& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    if (use_fast_mpfr<T>()) {
      Mpfr out;
      mpfr_fast_atan2(out.backend().data(), y.backend().data(), x.backend().data());
      return out;
    }
  }
  using std::atan2;
  return atan2(y, x);
}

/// sin(x), cos(x): Arb for Mpfr on the fast engine, else sincos() of scalar.hpp.
template <class T>
std::pair<T, T> fast_sincos(const T& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    if (use_fast_mpfr<T>()) {
      Mpfr s, c;
      mpfr_fast_sin_cos(s.backend().data(), c.backend().data(), x.backend().data());
      return {s, c};
    }
  }
  return sincos(x);
}

/// atan(x) = atan2(x, 1).
template <class T>
T fast_atan(const T& x) {
  if constexpr (std::is_same_v<T, Mpfr>) {
    if (use_fast_mpfr<T>()) return fast_atan2(x, T(1));
  }
  using std::atan;
  return atan(x);
}

}  // namespace detail
}  // namespace kirchhoff
