// Solves the paper's example (L = 10) through the installed library and prints the result.
#include <cstdio>

#include <kirchhoff/paper_example.hpp>
#include <kirchhoff/solver.hpp>

int main() {
  const kirchhoff::SolveSummary<double> s =
      kirchhoff::solve<double>(kirchhoff::paper_example("10", "-2", "-2"), kirchhoff::SolveOptions{});
  std::printf("%s\n", s.BriefReport().c_str());
  return s.IsSolutionUsable() ? 0 : 1;
}
