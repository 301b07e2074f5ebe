// Estimated digits of a solve (accuracy.hpp): the Newton correction to the nearest root at the
// reference precision, and the outputs compared at x and at the corrected root.
#include "kirchhoff/accuracy.hpp"

#include <Eigen/Dense>
#include <boost/multiprecision/eigen.hpp>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff {

template <class T>
SolveDigits solve_digits(const BoundaryProblem<T>& problem, const std::vector<T>& x,
                         const BoundaryProblem<Mpfr>& reference, int bits) {
  using std::sqrt;
  SolveDigits digits;
  digits.unknowns.assign(x.size(), 0.0);
  std::vector<Mpfr> xr;
  for (const T& v : x) xr.push_back(to_reference(v));
  std::vector<Mpfr> r;
  Eigen::Matrix<Mpfr, Eigen::Dynamic, Eigen::Dynamic> J;
  int evaluations = 0;
  if (!detail::try_residual(reference, xr, r) || !detail::jacobian(reference, xr, J, evaluations)) return digits;
  digits.evaluable = true;

  Eigen::Matrix<Mpfr, Eigen::Dynamic, 1> rv(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) rv[i] = r[i];
  const Eigen::Matrix<Mpfr, Eigen::Dynamic, 1> dx = J.completeOrthogonalDecomposition().solve(rv);
  std::vector<Mpfr> root = xr;
  for (std::size_t j = 0; j < x.size(); ++j) root[j] -= dx[j];

  // Scales (accuracy.hpp): the unknowns' moment- and force-like norms, scaled units (EI = 1).
  const double L = to_double(reference.length());
  const std::vector<UnknownDimension> dimensions = reference.unknown_dimensions();
  double moments = 0, forces = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double v = to_double(root[j]);
    if (dimensions[j] == UnknownDimension::Curvature) moments += v * v;
    if (dimensions[j] == UnknownDimension::Force) forces += v * v;
  }
  const auto moment_scale = [&](double m, double f, double EI) { return std::max({m, f * L, EI / L}); };
  const auto force_scale = [&](double m, double f, double EI) { return std::max({f, m / L, EI / (L * L)}); };
  moments = std::sqrt(moments);
  forces = std::sqrt(forces);
  for (std::size_t j = 0; j < x.size(); ++j) {
    double scale = 1;
    switch (dimensions[j]) {
      case UnknownDimension::Curvature: scale = moment_scale(moments, forces, 1.0); break;
      case UnknownDimension::Force: scale = force_scale(moments, forces, 1.0); break;
      case UnknownDimension::Angle: scale = std::max(1.0, std::abs(to_double(root[j]))); break;
    }
    digits.unknowns[j] = digits_against(x[j], root[j], scale, bits);
  }

  // Integrals (scaled) and ends (units of the problem) at x (p bits) against the corrected root.
  const auto value = problem.integrals(x);
  const auto exact = reference.integrals(root);
  const double F = std::abs(to_double(exact.F));
  const double M = std::max(std::abs(to_double(exact.Mz)), std::abs(to_double(exact.M3)));
  digits.F = digits_against(value.F, exact.F, force_scale(M, F, 1.0), bits);
  digits.Mz = digits_against(value.Mz, exact.Mz, moment_scale(M, F, 1.0), bits);
  digits.M3 = digits_against(value.M3, exact.M3, moment_scale(M, F, 1.0), bits);
  digits.H = digits_against(value.H, exact.H, std::max(std::abs(to_double(exact.H)), 1 / (L * L)), bits);
  const auto ends = problem.ends(x);
  const auto exact_ends = reference.ends(root);
  const double EI = to_double(reference.bending_stiffness());
  const auto end_digits = [&](const RodSample<T>& v, const RodSample<Mpfr>& e) {
    const double m = norm_of(e.moment), f = norm_of(e.force);
    return SolveDigits::End{digits_against(v.position, e.position, std::max(norm_of(e.position), L), bits),
                            digits_against(v.d1, e.d1, 1.0, bits), digits_against(v.d2, e.d2, 1.0, bits),
                            digits_against(v.force, e.force, force_scale(m, f, EI), bits),
                            digits_against(v.moment, e.moment, moment_scale(m, f, EI), bits)};
  };
  digits.left = end_digits(ends.first, exact_ends.first);
  digits.right = end_digits(ends.second, exact_ends.second);
  return digits;
}

#define KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(T)                                                          \
  template SolveDigits solve_digits<T>(const BoundaryProblem<T>&, const std::vector<T>&,               \
                                       const BoundaryProblem<Mpfr>&, int);
KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(double)
KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(long double)
KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(Binary128)
KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(Mpfr)
#undef KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS

}  // namespace kirchhoff
