#pragma once
/// \file
/// ClosedFormRod<T>'s quadrature cross-checks: alpha and gamma by adaptive Gauss-Legendre
/// quadrature of their rates (eqns 13, 14), R by quadrature of d3; checks of the closed forms of
/// the integrals through Pi and of the position.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "kirchhoff/closed_form/phase_and_frame.hpp"
#include "kirchhoff/closed_form/position.hpp"
#include "kirchhoff/closed_form/rod.hpp"
#include "kirchhoff/detail/quadrature.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

// Quadrature cross-checks: the same integrands integrated numerically, piecewise between the
// turning points of z (u = lambda s + u0 a multiple of K), where the peaks near z = +-1 sit.

template <class T>
std::vector<T> ClosedFormRod<T>::quadrature_breaks(const T& s) const {
  using std::ceil;
  using std::floor;
  std::vector<T> breaks{T(0)};
  if (!straight() && modulus_.periodic()) {
    const T K = modulus_.K();
    const T u_end = lambda_ * s + u0_;
    const double lo = to_double((s >= 0 ? u0_ : u_end) / K), hi = to_double((s >= 0 ? u_end : u0_) / K);
    for (long j = static_cast<long>(std::floor(lo)) + 1; j <= static_cast<long>(std::ceil(hi)) - 1; ++j) {
      const T sigma = (T(static_cast<double>(j)) * K - u0_) / lambda_;
      if ((s >= 0 && sigma > 0 && sigma < s) || (s < 0 && sigma < 0 && sigma > s)) breaks.push_back(sigma);
    }
    if (s < 0) std::reverse(breaks.begin() + 1, breaks.end());
  }
  breaks.push_back(s);
  return breaks;
}

template <class T>
template <class Integrand>
T ClosedFormRod<T>::integrate_piecewise(const Integrand& f, const T& s) const {
  const detail::GaussLegendre<T> rule(24);
  const T tolerance = 64 * ScalarTraits<T>::epsilon();
  const std::vector<T> breaks = quadrature_breaks(s);
  T sum(0);
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) sum += rule.integrate(f, breaks[i], breaks[i + 1], tolerance);
  return sum;
}

template <class T>
typename ClosedFormRod<T>::Height ClosedFormRod<T>::height_at(const T& sigma) const {
  if (straight()) {
    using std::sqrt;
    return Height{p_.z0, sqrt(roots_.one_minus_z1), sqrt(roots_.one_plus_z1)};
  }
  return height(modulus_.sncndn(lambda_ * sigma + u0_));
}

template <class T>
T ClosedFormRod<T>::alpha_by_quadrature(const T& s) const {
  return p_.alpha0 + integrate_piecewise([&](const T& sigma) { return alpha_rate(height_at(sigma)); }, T(s * scale_));
}

template <class T>
T ClosedFormRod<T>::gamma_by_quadrature(const T& s) const {
  return p_.gamma0 + integrate_piecewise([&](const T& sigma) { return gamma_rate(height_at(sigma)); }, T(s * scale_));
}

template <class T>
Vec3<T> ClosedFormRod<T>::position_by_quadrature(const T& s) const {
  Vec3<T> R;
  for (int i = 0; i < 3; ++i)
    R[i] = integrate_piecewise([&](const T& sigma) { return scaled_state(sigma).d3[i]; }, T(s * scale_));
  return R / scale_;
}

}  // namespace kirchhoff
