// Writes tests/data/reference_states.txt: states of random rods at several s, 40 significant
// digits, from the Taylor integration of d_i' = kappa x d_i, M' = F x d3, R' = d3 at 320 bits
// (an independent method: no elliptic function is involved; the start at s = 0 is the frame of
// the Euler angles alpha0, beta0 = acos z0, gamma0 and M(0) from eqn 2).
// Build and run: cmake --build build --target make_reference_states &&
//   build/tests/make_reference_states > tests/data/reference_states.txt
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "kirchhoff/ivp.hpp"

using namespace kirchhoff;

int main() {
  MpfrPrecisionGuard guard(320);
  std::mt19937 g(40);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  std::printf("# b F Mz M3 P z0 alpha0 gamma0 s | R[3] d1[3] d3[3] M[3]; inputs exact doubles, outputs 40 digits\n");
  for (int set = 0; set < 24; ++set) {
    const double b = 0.5 + pos(g), F = 2 * pos(g) * pos(g), Mz = u(g), M3 = u(g), P = u(g), z0 = 0.95 * u(g),
                 alpha0 = 3 * u(g), gamma0 = 3 * u(g);
    // The frame (alpha0, beta0, gamma0), z-y-z, and kappa(0) from eqn 2 (docs/closed-form.md, the frame).
    const Mpfr cz(z0), sz = sqrt((1 - cz) * (1 + cz)), ca = cos(Mpfr(alpha0)), sa = sin(Mpfr(alpha0)),
               cg = cos(Mpfr(gamma0)), sg = sin(Mpfr(gamma0));
    const Vec3<Mpfr> d1(ca * cz * cg - sa * sg, sa * cz * cg + ca * sg, -sz * cg);
    const Vec3<Mpfr> d2(-ca * cz * sg - sa * cg, -sa * cz * sg + ca * cg, sz * sg);
    const Vec3<Mpfr> d3(ca * sz, sa * sz, cz);
    const Mpfr alpha_sinb = (Mpfr(Mz) - Mpfr(M3) * cz) / sz;
    const Mpfr k1 = -alpha_sinb * cg + Mpfr(P) * sg, k2 = alpha_sinb * sg + Mpfr(P) * cg;
    const Vec3<Mpfr> M = k1 * d1 + k2 * d2 + Mpfr(M3) * d3;
    const std::vector<Mpfr> s{Mpfr(0.5), Mpfr(2), Mpfr(5 + 5 * pos(g))};
    const auto ys = integrate_taylor(RodIvpState<Mpfr>{Vec3<Mpfr>::Zero(), d1, d2, d3, M},
                                     Vec3<Mpfr>(Mpfr(0), Mpfr(0), Mpfr(F)), Mpfr(b), s);
    for (std::size_t k = 0; k < s.size(); ++k) {
      std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g", b, F, Mz, M3, P, z0, alpha0, gamma0,
                  to_double(s[k]));
      for (const Vec3<Mpfr>* v : {&ys[k].R, &ys[k].d1, &ys[k].d3, &ys[k].M})
        for (int i = 0; i < 3; ++i) std::printf(" %s", (*v)[i].str(40, std::ios_base::scientific).c_str());
      std::printf("\n");
    }
  }
}
