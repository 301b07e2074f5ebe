// A solve's report: the names of its verdicts and terminations, and its one-line summary.

#include <cstdio>
#include <string>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff {

std::string to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Converged: return "converged";
    case SolveStatus::NotConverged: return "not-converged";
    case SolveStatus::Failed: return "failed";
  }
  return "failed";
}

std::string to_string(Termination termination) {
  switch (termination) {
    case Termination::Converged: return "converged";
    case Termination::MaxEvaluations: return "maximum-evaluations";
    case Termination::Stalled: return "stalled";
    case Termination::NotEvaluable: return "not-evaluable";
    case Termination::Diverged: return "diverged";
  }
  return "unknown";
}

template <class T>
std::string SolveSummary<T>::BriefReport() const {
  char line[256];
  int evaluations = 0;
  for (const StageSummary& s : stages) evaluations += s.evaluations;
  std::snprintf(line, sizeof line, "%s: cost %.3e -> %.3e, |r| = %.3e (tolerance %.1e), %d evaluations, %.3g s",
                to_string(status).c_str(), to_double(initial_cost), to_double(cost), to_double(residual_norm),
                tolerance, evaluations, seconds);
  return line;
}

template struct SolveSummary<double>;
template struct SolveSummary<long double>;
template struct SolveSummary<Binary128>;
template struct SolveSummary<Mpfr>;

}  // namespace kirchhoff
