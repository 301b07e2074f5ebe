// Elementary functions of the fast MPFR path on Arb (include/kirchhoff/detail/mpfr_fast.hpp).
// At 256 bits arb_atan2 and arb_sin_cos take about a tenth of mpfr_atan2 and mpfr_sin_cos
// (which round correctly, through Ziv's loop); the midpoint at p + 32 bits rounded once to p bits
// is within 1/2 ulp + 2^-30 ulp.
#include "kirchhoff/detail/mpfr_fast.hpp"

#include <acb_elliptic.h>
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

namespace {

/// Complex balls of mpfr_arb_carlson, reused by a thread.
struct AcbScratch {
  acb_t x, y, z, p, r;
  AcbScratch() {
    for (acb_ptr v : {x, y, z, p, r}) acb_init(v);
  }
  ~AcbScratch() {
    for (acb_ptr v : {x, y, z, p, r}) acb_clear(v);
  }
  AcbScratch(const AcbScratch&) = delete;
  AcbScratch& operator=(const AcbScratch&) = delete;
};

void set_exact(acb_t out, mpfr_srcptr x) {
  set_exact(acb_realref(out), x);
  arb_zero(acb_imagref(out));
}

/// One Arb evaluation rounded to out (Ziv: the guard doubles while the ball is too wide).
template <class Evaluate>
bool rounded_from_arb(mpfr_ptr out, acb_t r, const Evaluate& evaluate) {
  const slong prec = static_cast<slong>(mpfr_get_prec(out));
  for (slong guard = kGuardBits; guard <= 8 * kGuardBits; guard *= 2) {
    evaluate(prec + guard);
    // Real arguments: the imaginary part is a ball about 0 (Arb computes in complex arithmetic).
    if (!acb_is_finite(r) || !arb_contains_zero(acb_imagref(r))) return false;
    if (arb_rel_accuracy_bits(acb_realref(r)) >= prec + 2) {
      arf_get_mpfr(out, arb_midref(acb_realref(r)), MPFR_RNDN);
      return true;
    }
  }
  return false;
}

}  // namespace

bool mpfr_arb_carlson(mpfr_srcptr x, mpfr_srcptr y, mpfr_srcptr z, const mpfr_srcptr* p, std::size_t n, mpfr_ptr rf,
                      mpfr_ptr const* rj) {
  thread_local AcbScratch scratch;
  AcbScratch& w = scratch;
  set_exact(w.x, x);
  set_exact(w.y, y);
  set_exact(w.z, z);
  if (!rounded_from_arb(rf, w.r, [&](slong prec) { acb_elliptic_rf(w.r, w.x, w.y, w.z, 0, prec); })) return false;
  for (std::size_t k = 0; k < n; ++k) {
    set_exact(w.p, p[k]);
    if (!rounded_from_arb(rj[k], w.r, [&](slong prec) { acb_elliptic_rj(w.r, w.x, w.y, w.z, w.p, 0, prec); }))
      return false;
  }
  return true;
}

void mpfr_nome(mpfr_ptr q, mpfr_srcptr m, mpfr_srcptr m1, long prec) {
  mpfr_t a, b, one;
  mpfr_inits2(prec, a, b, one, static_cast<mpfr_ptr>(nullptr));
  mpfr_set_ui(one, 1, MPFR_RNDN);
  mpfr_sqrt(a, m1, MPFR_RNDN);
  mpfr_agm(a, one, a, MPFR_RNDN);  // AGM(1, k') = pi / (2 K(m))
  mpfr_sqrt(b, m, MPFR_RNDN);
  mpfr_agm(b, one, b, MPFR_RNDN);  // AGM(1, k) = pi / (2 K(m1))
  mpfr_div(a, a, b, MPFR_RNDN);
  mpfr_const_pi(b, MPFR_RNDN);
  mpfr_mul(a, a, b, MPFR_RNDN);
  mpfr_neg(a, a, MPFR_RNDN);
  mpfr_exp(q, a, MPFR_RNDN);
  mpfr_clears(a, b, one, static_cast<mpfr_ptr>(nullptr));
}

namespace {

/// MPFR numbers of mpfr_theta_sums, reused by a thread at the precision last asked for.
struct ThetaScratch {
  enum { cos2, sin2, ck, sk, t1, t2, t3, theta4, dtheta4, re1, im1, re2, im2, arg, count };
  mpfr_t v[count];
  long prec = 0;
  ThetaScratch() {
    for (auto& x : v) mpfr_init2(x, MPFR_PREC_MIN);
  }
  ~ThetaScratch() {
    for (auto& x : v) mpfr_clear(x);
  }
  ThetaScratch(const ThetaScratch&) = delete;
  ThetaScratch& operator=(const ThetaScratch&) = delete;
  void precision(long p) {
    if (p == prec) return;
    for (auto& x : v) mpfr_set_prec(x, p);
    prec = p;
  }
};

mpfr_srcptr raw(const Mpfr& x) { return x.backend().data(); }

}  // namespace

void mpfr_theta_sums(long prec, const ThetaCoefficients& c, mpfr_srcptr r, mpfr_srcptr sin_v, mpfr_srcptr cos_v,
                     mpfr_ptr D, mpfr_ptr pix, mpfr_ptr pi) {
  thread_local ThetaScratch scratch;
  ThetaScratch& w = scratch;
  w.precision(prec);
  mpfr_t* v = w.v;
  using S = ThetaScratch;
  constexpr mpfr_rnd_t rn = MPFR_RNDN;
  // cos 2v = (cos v - sin v)(cos v + sin v), sin 2v = 2 sin v cos v; then cos 2kv, sin 2kv by rotation.
  mpfr_sub(v[S::t1], cos_v, sin_v, rn);
  mpfr_add(v[S::t2], cos_v, sin_v, rn);
  mpfr_mul(v[S::cos2], v[S::t1], v[S::t2], rn);
  mpfr_mul(v[S::sin2], sin_v, cos_v, rn);
  mpfr_mul_2ui(v[S::sin2], v[S::sin2], 1, rn);
  mpfr_set(v[S::ck], v[S::cos2], rn);
  mpfr_set(v[S::sk], v[S::sin2], rn);
  mpfr_set_ui(v[S::theta4], 1, rn);
  mpfr_set_ui(v[S::dtheta4], 0, rn);
  mpfr_set_ui(v[S::re1], 1, rn);
  mpfr_set_ui(v[S::im1], 0, rn);
  mpfr_set_ui(v[S::re2], 1, rn);
  mpfr_set_ui(v[S::im2], 0, rn);
  const auto add_product = [&](mpfr_ptr acc, const Mpfr& coefficient, mpfr_srcptr x, bool subtract) {
    mpfr_mul(v[S::t1], raw(coefficient), x, rn);
    if (subtract) {
      mpfr_sub(acc, acc, v[S::t1], rn);
    } else {
      mpfr_add(acc, acc, v[S::t1], rn);
    }
  };
  for (std::size_t k = 0; k < c.terms; ++k) {
    if (k > 0) {
      mpfr_mul(v[S::t1], v[S::ck], v[S::cos2], rn);
      mpfr_mul(v[S::t2], v[S::sk], v[S::sin2], rn);
      mpfr_sub(v[S::t3], v[S::t1], v[S::t2], rn);  // cos 2kv
      mpfr_mul(v[S::t1], v[S::sk], v[S::cos2], rn);
      mpfr_mul(v[S::t2], v[S::ck], v[S::sin2], rn);
      mpfr_add(v[S::sk], v[S::t1], v[S::t2], rn);  // sin 2kv
      mpfr_swap(v[S::ck], v[S::t3]);
    }
    add_product(v[S::theta4], c.t4[k], v[S::ck], false);
    add_product(v[S::dtheta4], c.z4[k], v[S::sk], false);
    if (k < c.terms1) {
      add_product(v[S::re1], c.c1[k], v[S::ck], false);
      add_product(v[S::im1], c.s1[k], v[S::sk], true);
    }
    if (k < c.terms2) {
      add_product(v[S::re2], c.c2[k], v[S::ck], false);
      add_product(v[S::im2], c.s2[k], v[S::sk], true);
    }
  }
  // D = r D/K - Z/m, Z/m = dtheta4 / theta4.
  mpfr_div(v[S::t1], v[S::dtheta4], v[S::theta4], rn);
  mpfr_mul(v[S::t2], r, raw(*c.lin_D), rn);
  mpfr_sub(D, v[S::t2], v[S::t1], rn);
  const auto linear_plus_argument = [&](mpfr_ptr out, const Mpfr& lin, const Mpfr* per, bool with_argument,
                                        mpfr_srcptr im, mpfr_srcptr re) {
    mpfr_mul(v[S::t2], r, raw(lin), rn);
    if (!with_argument) {
      mpfr_set(out, v[S::t2], rn);
      return;
    }
    mpfr_fast_atan2(v[S::arg], im, re);
    mpfr_mul(v[S::t1], raw(*per), v[S::arg], rn);
    mpfr_add(out, v[S::t2], v[S::t1], rn);
  };
  if (c.has1) linear_plus_argument(pix, *c.lin1, c.per1, true, v[S::im1], v[S::re1]);
  if (c.has2) linear_plus_argument(pi, *c.lin2, c.per2, c.terms2 > 0, v[S::im2], v[S::re2]);
}

}  // namespace kirchhoff::detail
