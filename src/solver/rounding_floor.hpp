#pragma once
// The ceres stage's stop at the rounding floor: Levenberg-Marquardt ended once the cost is below
// the stage's target and steps keep being rejected.

#include <ceres/iteration_callback.h>

namespace kirchhoff::solver_detail {

/// Rejected steps in a row, with the cost already at or below the stage's target (|r| <=
/// tolerance), after which the cost is taken to be at its rounding floor: together they shrink
/// Ceres' trust region 1024-fold (by 2, 4, 8, 16). Without the stop Levenberg-Marquardt shrinks
/// the region until the step rounds to nothing (parameter tolerance), spending evaluations on
/// steps of rounding noise that move the unknowns by a few ulps and leave |r| where it is.
constexpr int kRejectionsAtTheFloor = 4;

/// Stops Levenberg-Marquardt after kRejectionsAtTheFloor rejected steps in a row at a cost <= target.
class StopAtTheRoundingFloor final : public ceres::IterationCallback {
 public:
  /// `target_cost`: |r|^2 / 2 at the tolerance (SolveOptions::target_cost).
  explicit StopAtTheRoundingFloor(double target_cost) : target_cost_(target_cost) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration == 0 || summary.step_is_successful) {
      rejections_ = 0;
      return ceres::SOLVER_CONTINUE;
    }
    return ++rejections_ >= kRejectionsAtTheFloor && summary.cost <= target_cost_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                                                : ceres::SOLVER_CONTINUE;
  }

 private:
  double target_cost_;
  int rejections_ = 0;
};

}  // namespace kirchhoff::solver_detail
