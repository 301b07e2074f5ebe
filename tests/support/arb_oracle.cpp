#include "support/arb_oracle.hpp"

#include <acb.h>
#include <acb_elliptic.h>
#include <acb_modular.h>
#include <arb.h>

#include <cstddef>
#include <stdexcept>

namespace kirchhoff::test {
namespace {

/// A vector of n acb balls, cleared on scope exit.
class AcbVec {
 public:
  explicit AcbVec(slong n) : n_(n), v_(_acb_vec_init(n)) {}
  ~AcbVec() { _acb_vec_clear(v_, n_); }
  AcbVec(const AcbVec&) = delete;
  AcbVec& operator=(const AcbVec&) = delete;
  acb_ptr operator[](slong i) { return v_ + i; }

 private:
  slong n_;
  acb_ptr v_;
};

/// x exactly (real, zero radius).
void set_exact(acb_t out, const Mpfr& x) {
  acb_zero(out);
  arf_set_mpfr(arb_midref(acb_realref(out)), x.backend().data());
}

/// The parameter m exactly: m itself when m <= 1/2, else 1 - m1 (exact arf subtraction).
void set_parameter(acb_t out, const Mpfr& m, const Mpfr& m1) {
  if (m <= Mpfr(0.5)) {
    set_exact(out, m);
    return;
  }
  acb_zero(out);
  arf_t one, am1;
  arf_init(one);
  arf_init(am1);
  arf_one(one);
  arf_set_mpfr(am1, m1.backend().data());
  arf_sub(arb_midref(acb_realref(out)), one, am1, ARF_PREC_EXACT, ARF_RND_DOWN);
  arf_clear(one);
  arf_clear(am1);
}

/// 1 - m exactly, for the parameter pair as set_parameter reads it.
void set_complement(acb_t out, const Mpfr& m, const Mpfr& m1) {
  if (m > Mpfr(0.5)) {
    set_exact(out, m1);
    return;
  }
  set_parameter(out, m1, m);
}

/// Real, with relative radius below 2^-bits (an exact zero counts).
bool accurate(const acb_t x, int bits) {
  const arb_srcptr re = acb_realref(x), im = acb_imagref(x);
  if (!arb_is_finite(re) || !arb_is_finite(im)) return false;
  if (arb_is_exact(re) && arb_is_zero(im)) return true;
  if (arb_rel_accuracy_bits(re) < bits) return false;
  // |Im| (midpoint plus radius) below 2^-bits |Re|.
  arb_t bound, lhs;
  arb_init(bound);
  arb_init(lhs);
  arb_abs(bound, re);
  arb_mul_2exp_si(bound, bound, -bits);
  arb_abs(lhs, im);
  arb_add_error(lhs, im);
  arb_get_ubound_arf(arb_midref(lhs), lhs, 64);
  mag_zero(arb_radref(lhs));
  arb_get_lbound_arf(arb_midref(bound), bound, 64);
  mag_zero(arb_radref(bound));
  const bool ok = arf_cmp(arb_midref(lhs), arb_midref(bound)) <= 0;
  arb_clear(bound);
  arb_clear(lhs);
  return ok;
}

Mpfr to_mpfr(const acb_t x, int bits) {
  MpfrPrecisionGuard guard(bits);
  Mpfr r;
  arf_get_mpfr(r.backend().data(), arb_midref(acb_realref(x)), MPFR_RNDN);
  return r;
}

/// Runs eval(out, prec) filling n results at rising working precision until all are accurate to
/// `bits`; precision 2^6 times the first try at most.
template <class Eval>
void adaptive(AcbVec& out, slong n, int bits, Eval eval) {
  slong prec = bits + 32;
  for (int attempt = 0; attempt < 7; ++attempt, prec *= 2) {
    eval(out, prec);
    bool ok = true;
    for (slong i = 0; i < n && ok; ++i) ok = accurate(out[i], bits + 4);
    if (ok) return;
  }
  throw std::runtime_error("arb oracle: could not reach the requested accuracy");
}

template <class Eval>
Mpfr adaptive1(int bits, Eval eval) {
  AcbVec out(1);
  adaptive(out, 1, bits, [&](AcbVec& o, slong prec) { eval(o[0], prec); });
  return to_mpfr(out[0], bits + 16);
}

}  // namespace

Mpfr arb_rf(const Mpfr& x, const Mpfr& y, const Mpfr& z, int bits) {
  AcbVec a(3);
  set_exact(a[0], x);
  set_exact(a[1], y);
  set_exact(a[2], z);
  return adaptive1(bits, [&](acb_t r, slong prec) { acb_elliptic_rf(r, a[0], a[1], a[2], 0, prec); });
}

Mpfr arb_rd(const Mpfr& x, const Mpfr& y, const Mpfr& z, int bits) {
  AcbVec a(3);
  set_exact(a[0], x);
  set_exact(a[1], y);
  set_exact(a[2], z);
  // RD(x, y, z) = RJ(x, y, z, z).
  return adaptive1(bits, [&](acb_t r, slong prec) { acb_elliptic_rj(r, a[0], a[1], a[2], a[2], 0, prec); });
}

Mpfr arb_rj(const Mpfr& x, const Mpfr& y, const Mpfr& z, const Mpfr& p, int bits) {
  AcbVec a(4);
  set_exact(a[0], x);
  set_exact(a[1], y);
  set_exact(a[2], z);
  set_exact(a[3], p);
  return adaptive1(bits, [&](acb_t r, slong prec) { acb_elliptic_rj(r, a[0], a[1], a[2], a[3], 0, prec); });
}

Mpfr arb_ellint_F(const Mpfr& phi, const Mpfr& m, const Mpfr& m1, int bits) {
  AcbVec a(2);
  set_exact(a[0], phi);
  set_parameter(a[1], m, m1);
  return adaptive1(bits, [&](acb_t r, slong prec) { acb_elliptic_f(r, a[0], a[1], 0, prec); });
}

Mpfr arb_ellint_E(const Mpfr& phi, const Mpfr& m, const Mpfr& m1, int bits) {
  AcbVec a(2);
  set_exact(a[0], phi);
  set_parameter(a[1], m, m1);
  return adaptive1(bits, [&](acb_t r, slong prec) { acb_elliptic_e_inc(r, a[0], a[1], 0, prec); });
}

Mpfr arb_ellint_D(const Mpfr& phi, const Mpfr& m, const Mpfr& m1, int bits) {
  AcbVec a(3);
  set_exact(a[0], phi);
  set_parameter(a[1], m, m1);
  const bool zero = acb_is_zero(a[1]);
  return adaptive1(bits, [&](acb_t r, slong prec) {
    if (zero) {  // phi/2 - sin(2 phi)/4
      acb_mul_2exp_si(a[2], a[0], 1);
      acb_sin(a[2], a[2], prec);
      acb_mul_2exp_si(a[2], a[2], -1);
      acb_sub(r, a[0], a[2], prec);
      acb_mul_2exp_si(r, r, -1);
      return;
    }
    acb_elliptic_f(r, a[0], a[1], 0, prec);
    acb_elliptic_e_inc(a[2], a[0], a[1], 0, prec);
    acb_sub(r, r, a[2], prec);
    acb_div(r, r, a[1], prec);
  });
}

Mpfr arb_ellint_Pi(const Mpfr& n, const Mpfr& phi, const Mpfr& m, const Mpfr& m1, int bits) {
  if (!(n < 1)) throw std::domain_error("arb_ellint_Pi: need n < 1");
  AcbVec a(3);
  set_exact(a[0], n);
  set_exact(a[1], phi);
  set_parameter(a[2], m, m1);
  return adaptive1(bits, [&](acb_t r, slong prec) { acb_elliptic_pi_inc(r, a[0], a[1], a[2], 0, prec); });
}

Mpfr arb_K(const Mpfr& m, const Mpfr& m1, int bits) {
  AcbVec a(1);
  set_parameter(a[0], m, m1);
  return adaptive1(bits, [&](acb_t r, slong prec) { acb_elliptic_k(r, a[0], prec); });
}

Mpfr arb_complete_E(const Mpfr& m, const Mpfr& m1, int bits) {
  AcbVec a(1);
  set_parameter(a[0], m, m1);
  return adaptive1(bits, [&](acb_t r, slong prec) { acb_elliptic_e(r, a[0], prec); });
}

Mpfr arb_complete_D(const Mpfr& m, const Mpfr& m1, int bits) {
  AcbVec a(2);
  set_parameter(a[0], m, m1);
  const bool zero = acb_is_zero(a[0]);
  return adaptive1(bits, [&](acb_t r, slong prec) {
    if (zero) {  // pi/4
      arb_const_pi(acb_realref(r), prec);
      arb_zero(acb_imagref(r));
      acb_mul_2exp_si(r, r, -2);
      return;
    }
    acb_elliptic_k(r, a[0], prec);
    acb_elliptic_e(a[1], a[0], prec);
    acb_sub(r, r, a[1], prec);
    acb_div(r, r, a[0], prec);
  });
}

ArbJacobi arb_jacobi(const Mpfr& u, const Mpfr& m, const Mpfr& m1, int bits) {
  // a: u, m, 1 - m; t: theta_1..4 at z and at 0; w: K, K', tau, z, scratch.
  AcbVec a(3), t(8), w(5);
  set_exact(a[0], u);
  set_parameter(a[1], m, m1);
  set_complement(a[2], m, m1);
  const bool circular = acb_is_zero(a[1]), separatrix = acb_is_zero(a[2]);
  AcbVec out(4);  // sn, cn, dn, am
  adaptive(out, 4, bits, [&](AcbVec& o, slong prec) {
    arb_srcptr x = acb_realref(a[0]);
    for (int i = 0; i < 4; ++i) acb_zero(o[i]);
    if (circular) {
      arb_sin_cos(acb_realref(o[0]), acb_realref(o[1]), x, prec);
      acb_one(o[2]);
      acb_set(o[3], a[0]);
      return;
    }
    if (separatrix) {
      arb_tanh(acb_realref(o[0]), x, prec);
      arb_sech(acb_realref(o[1]), x, prec);
      acb_set(o[2], o[1]);
      arb_atan2(acb_realref(o[3]), acb_realref(o[0]), acb_realref(o[1]), prec);
      return;
    }
    acb_elliptic_k(w[0], a[1], prec);
    acb_elliptic_k(w[1], a[2], prec);
    acb_div(w[2], w[1], w[0], prec);
    acb_mul_onei(w[2], w[2]);  // tau = i K'/K
    acb_div(w[3], a[0], w[0], prec);
    acb_mul_2exp_si(w[3], w[3], -1);  // z = u/(2K), Arb's theta take pi z
    acb_modular_theta(t[0], t[1], t[2], t[3], w[3], w[2], prec);
    acb_zero(w[4]);
    acb_modular_theta(t[4], t[5], t[6], t[7], w[4], w[2], prec);
    // sn = th3(0)/th2(0) th1/th4, cn = th4(0)/th2(0) th2/th4, dn = th4(0)/th3(0) th3/th4.
    acb_mul(o[0], t[6], t[0], prec);
    acb_mul(w[4], t[5], t[3], prec);
    acb_div(o[0], o[0], w[4], prec);
    acb_mul(o[1], t[7], t[1], prec);
    acb_div(o[1], o[1], w[4], prec);
    acb_mul(o[2], t[7], t[2], prec);
    acb_mul(w[4], t[6], t[3], prec);
    acb_div(o[2], o[2], w[4], prec);
    // am = atan2(sn, cn) + 2 pi j, j nearest to (pi z - atan2(sn, cn)) / (2 pi).
    arb_ptr am = acb_realref(o[3]);
    arb_atan2(am, acb_realref(o[0]), acb_realref(o[1]), prec);
    arb_t pi, turns;
    arb_init(pi);
    arb_init(turns);
    arb_const_pi(pi, prec);
    arb_mul(turns, acb_realref(w[3]), pi, prec);
    arb_sub(turns, turns, am, prec);
    arb_div(turns, turns, pi, prec);
    arb_mul_2exp_si(turns, turns, -1);
    const slong j = arf_get_si(arb_midref(turns), ARF_RND_NEAR);
    arb_mul_si(pi, pi, 2 * j, prec);
    arb_add(am, am, pi, prec);
    arb_clear(pi);
    arb_clear(turns);
  });
  return {to_mpfr(out[0], bits + 16), to_mpfr(out[1], bits + 16), to_mpfr(out[2], bits + 16),
          to_mpfr(out[3], bits + 16)};
}

Mpfr mpfr_from_decimal(const std::string& s, int bits) {
  MpfrPrecisionGuard guard(bits);
  return Mpfr(s);
}

std::string to_decimal(const Mpfr& x, int digits) {
  // mpfr's own printf: Boost's str() trips GCC 12's -Wrestrict false positive.
  char* buf = nullptr;
  if (mpfr_asprintf(&buf, "%.*Re", digits - 1, x.backend().data()) < 0) return "?";
  std::string out(buf);
  mpfr_free_str(buf);
  return out;
}

}  // namespace kirchhoff::test
