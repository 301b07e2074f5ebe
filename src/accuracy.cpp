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
  using std::abs;
  using std::sqrt;
  SolveDigits digits;
  digits.unknowns.assign(x.size(), 0.0);
  std::vector<Mpfr> xr;
  for (const T& v : x) xr.push_back(to_reference(v));
  std::vector<Mpfr> r;
  Eigen::Matrix<Mpfr, Eigen::Dynamic, Eigen::Dynamic> J;
  int evaluations = 0;
  // The correction needs J to a few digits only, but near the separatrix r turns on a scale of
  // 1/|J| (5e-10 in M3 at the paper's branch at L = 80, 1.4e-12 at L = 100), below the usual step
  // eps^(1/3) at the reference precision of double (3e-9 at 85 bits), where that J is wrong by a
  // factor 10 and the "corrected" root worse than x: the step eps^(2/3) (1e-17 at 85 bits).
  if (!detail::try_residual(reference, xr, r) ||
      !detail::jacobian(reference, xr, J, evaluations, detail::DifferenceStep::TwoThirdsPowerEpsilon))
    return digits;
  digits.evaluable = true;

  Eigen::Matrix<Mpfr, Eigen::Dynamic, 1> rv(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) rv[i] = r[i];
  const Eigen::Matrix<Mpfr, Eigen::Dynamic, 1> dx = J.completeOrthogonalDecomposition().solve(rv);
  // Far from a root (a stalled solve's local minimum, J near singular) the step lands anywhere,
  // possibly on a rod coiled so often that its state takes minutes at the reference precision.
  for (std::size_t j = 0; j < x.size(); ++j)
    if (!(abs(dx[j]) <= kNearRootStep * std::max<Mpfr>(Mpfr(1), Mpfr(abs(xr[j]))))) {
      digits.near_root = false;
      return digits;
    }
  std::vector<Mpfr> root = xr;
  for (std::size_t j = 0; j < x.size(); ++j) root[j] -= dx[j];
  return solve_digits_against(problem, x, reference, root, bits);
}

namespace {
double moment_scale(double m, double f, double EI, double L) { return std::max({m, f * L, EI / L}); }
double force_scale(double m, double f, double EI, double L) { return std::max({f, m / L, EI / (L * L)}); }
}  // namespace

template <class T>
SolveDigits::End sample_digits(const RodSample<T>& value, const RodSample<Mpfr>& reference, double L, double EI,
                               int bits) {
  const double m = norm_of(reference.moment), f = norm_of(reference.force);
  return SolveDigits::End{
      digits_against(value.position, reference.position, std::max(norm_of(reference.position), L), bits),
      digits_against(value.d1, reference.d1, 1.0, bits), digits_against(value.d2, reference.d2, 1.0, bits),
      digits_against(value.force, reference.force, force_scale(m, f, EI, L), bits),
      digits_against(value.moment, reference.moment, moment_scale(m, f, EI, L), bits)};
}

template <class T>
SolveDigits solve_digits_against(const BoundaryProblem<T>& problem, const std::vector<T>& x,
                                 const BoundaryProblem<Mpfr>& reference, const std::vector<Mpfr>& root, int bits) {
  SolveDigits digits;
  digits.unknowns.assign(x.size(), 0.0);
  digits.evaluable = true;
  // Scales (accuracy.hpp): the unknowns' moment- and force-like norms, scaled units (EI = 1).
  const double L = to_double(reference.length());
  const std::vector<UnknownDimension> dimensions = reference.unknown_dimensions();
  double moments = 0, forces = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double v = to_double(root[j]);
    if (dimensions[j] == UnknownDimension::Curvature) moments += v * v;
    if (dimensions[j] == UnknownDimension::Force) forces += v * v;
  }
  moments = std::sqrt(moments);
  forces = std::sqrt(forces);
  for (std::size_t j = 0; j < x.size(); ++j) {
    double scale = 1;
    switch (dimensions[j]) {
      case UnknownDimension::Curvature: scale = moment_scale(moments, forces, 1.0, L); break;
      case UnknownDimension::Force: scale = force_scale(moments, forces, 1.0, L); break;
      case UnknownDimension::Angle: scale = std::max(1.0, std::abs(to_double(root[j]))); break;
    }
    digits.unknowns[j] = digits_against(x[j], root[j], scale, bits);
  }

  // Integrals (scaled) and ends (units of the problem) at x (p bits) against the corrected root.
  const auto value = problem.integrals(x);
  const auto exact = reference.integrals(root);
  const double F = std::abs(to_double(exact.F));
  const double M = std::max(std::abs(to_double(exact.Mz)), std::abs(to_double(exact.M3)));
  digits.F = digits_against(value.F, exact.F, force_scale(M, F, 1.0, L), bits);
  digits.Mz = digits_against(value.Mz, exact.Mz, moment_scale(M, F, 1.0, L), bits);
  digits.M3 = digits_against(value.M3, exact.M3, moment_scale(M, F, 1.0, L), bits);
  digits.H = digits_against(value.H, exact.H, std::max(std::abs(to_double(exact.H)), 1 / (L * L)), bits);
  const auto ends = problem.ends(x);
  const auto exact_ends = reference.ends(root);
  const double EI = to_double(reference.bending_stiffness());
  digits.left = sample_digits(ends.first, exact_ends.first, L, EI, bits);
  digits.right = sample_digits(ends.second, exact_ends.second, L, EI, bits);
  return digits;
}

#define KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(T)                                                          \
  template SolveDigits solve_digits<T>(const BoundaryProblem<T>&, const std::vector<T>&,               \
                                       const BoundaryProblem<Mpfr>&, int);                            \
  template SolveDigits solve_digits_against<T>(const BoundaryProblem<T>&, const std::vector<T>&,       \
                                               const BoundaryProblem<Mpfr>&, const std::vector<Mpfr>&, int); \
  template SolveDigits::End sample_digits<T>(const RodSample<T>&, const RodSample<Mpfr>&, double, double, int);
KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(double)
KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(long double)
KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(Binary128)
KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS(Mpfr)
#undef KIRCHHOFF_INSTANTIATE_SOLVE_DIGITS

}  // namespace kirchhoff
