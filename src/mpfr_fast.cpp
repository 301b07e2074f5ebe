// Elementary functions of the fast MPFR path on Arb (include/kirchhoff/detail/mpfr_fast.hpp).
// At 256 bits arb_atan2 and arb_sin_cos take about a tenth of mpfr_atan2 and mpfr_sin_cos
// (which round correctly, through Ziv's loop); the midpoint at p + 32 bits rounded once to p bits
// is within 1/2 ulp + 2^-30 ulp.
#include "kirchhoff/detail/mpfr_fast.hpp"

#include <arb.h>
#include <arf.h>

namespace kirchhoff::detail {

namespace {

constexpr slong kGuardBits = 32;

/// Arb numbers reused by a thread (their limbs grow to the largest precision met).
struct ArbScratch {
  arb_t a, b, r, s;
  ArbScratch() {
    arb_init(a);
    arb_init(b);
    arb_init(r);
    arb_init(s);
  }
  ~ArbScratch() {
    arb_clear(a);
    arb_clear(b);
    arb_clear(r);
    arb_clear(s);
  }
  ArbScratch(const ArbScratch&) = delete;
  ArbScratch& operator=(const ArbScratch&) = delete;
};

ArbScratch& scratch() {
  thread_local ArbScratch s;
  return s;
}

/// An exact Arb copy of an MPFR number (a point ball).
void set_exact(arb_t out, mpfr_srcptr x) {
  arf_set_mpfr(arb_midref(out), x);
  mag_zero(arb_radref(out));
}

}  // namespace

void mpfr_fast_atan2(mpfr_ptr out, mpfr_srcptr y, mpfr_srcptr x) {
  if (!mpfr_regular_p(y) || !mpfr_regular_p(x)) {  // zeros, infinities, NaN: MPFR's rules
    mpfr_atan2(out, y, x, MPFR_RNDN);
    return;
  }
  ArbScratch& w = scratch();
  set_exact(w.a, y);
  set_exact(w.b, x);
  arb_atan2(w.r, w.a, w.b, static_cast<slong>(mpfr_get_prec(out)) + kGuardBits);
  arf_get_mpfr(out, arb_midref(w.r), MPFR_RNDN);
}

void mpfr_fast_sin_cos(mpfr_ptr s, mpfr_ptr c, mpfr_srcptr x) {
  if (!mpfr_regular_p(x)) {
    mpfr_sin_cos(s, c, x, MPFR_RNDN);
    return;
  }
  ArbScratch& w = scratch();
  set_exact(w.a, x);
  const slong prec = static_cast<slong>(mpfr_get_prec(s) > mpfr_get_prec(c) ? mpfr_get_prec(s) : mpfr_get_prec(c));
  arb_sin_cos(w.r, w.s, w.a, prec + kGuardBits);
  arf_get_mpfr(s, arb_midref(w.r), MPFR_RNDN);
  arf_get_mpfr(c, arb_midref(w.s), MPFR_RNDN);
}

}  // namespace kirchhoff::detail
