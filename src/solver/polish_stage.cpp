// The polish stage: Newton at the working precision (polish.hpp) on the closed form's residual.

#include "kirchhoff/binary128.hpp"
#include "polish.hpp"
#include "stage.hpp"

namespace kirchhoff::solver_detail {

template <class T>
std::vector<T> polish_stage(const StageInput<T>& in, const std::vector<T>& x, StageSummary& stage) {
  return newton_polish(
      [&](const std::vector<T>& y, std::vector<T>& r) { return detail::try_residual(in.problem, y, r); },
      in.problem.num_residuals(), x, in.options, stage);
}

#define KIRCHHOFF_INSTANTIATE(T) \
  template std::vector<T> polish_stage<T>(const StageInput<T>&, const std::vector<T>&, StageSummary&);
KIRCHHOFF_FOR_EACH_SCALAR(KIRCHHOFF_INSTANTIATE)
#undef KIRCHHOFF_INSTANTIATE

}  // namespace kirchhoff::solver_detail
