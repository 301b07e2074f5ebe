// A user of the installed library, and the README's example (README.md shows this file as is):
// pose a clamped-pinned rod in code, solve it in double, read the Summary, sample the shape, then
// refine the same rod at 128 bits (MPFR). Exit status 0 exactly when both solves converge.
#include <cstdio>
#include <vector>

#include <kirchhoff/kirchhoff.hpp>

using namespace kirchhoff;

// The rod in any scalar T: scaled units (forces and moments over EI), the kind is the type.
template <class T>
Problem<T> pinned_rod() {
  using V = Vec3<T>;
  Problem<T> p;
  p.rod = {/*length*/ T(2), /*twist ratio b*/ T(0.8), /*EI*/ T(1)};
  p.left = {/*position*/ V(0, 0, 0), /*d1*/ V(1, 0, 0), /*d2*/ V(0, 1, 0)};
  p.right = PinnedEnd<T>{/*position*/ V(T(0.4), T(0.1), T(1.8))};
  return p;
}

int main() {
  SolveOptions options;
  options.stages = {Stage::Ceres, Stage::Polish};
  const BoundaryProblem<double> problem(pinned_rod<double>());  // throws InvalidInput naming a field
  const SolveSummary<double> s = solve(problem, problem.start(), options);
  std::printf("%s\n", s.BriefReport().c_str());
  if (!s.IsSolutionUsable()) return 1;
  for (std::size_t j = 0; j < s.unknowns.size(); ++j)
    std::printf("  %-8s %+.12f\n", s.unknown_names[j].c_str(), s.unknowns[j]);
  for (const RodSample<double>& q : problem.samples(s.unknowns, 4))
    std::printf("  s = %.1f  position (%+.6f, %+.6f, %+.6f)  |moment| %.6f\n", q.s, q.position.x(),
                q.position.y(), q.position.z(), q.moment.norm());

  // The same rod at 128 bits, from the double solution: Newton at the working precision.
  const MpfrPrecisionGuard bits(128);
  const BoundaryProblem<Mpfr> precise(pinned_rod<Mpfr>());
  options.stages = {Stage::Polish};
  options.tolerance = 1e-30;
  const SolveSummary<Mpfr> m =
      solve(precise, std::vector<Mpfr>(s.unknowns.begin(), s.unknowns.end()), options);
  std::printf("%s\n", m.BriefReport().c_str());
  std::printf("  %s = %s\n", m.unknown_names[0].c_str(), to_decimal_string(m.unknowns[0]).c_str());
  return m.IsSolutionUsable() ? 0 : 1;
}
