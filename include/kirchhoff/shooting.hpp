#pragma once
/// \file
/// The shooting baseline's integrator: the Kirchhoff initial-value problem (ivp.hpp) in double
/// precision with GSL's embedded Runge-Kutta Prince-Dormand (8, 9) stepper, gsl_odeiv2_step_rk8pd.

#include <vector>

#include "kirchhoff/ivp.hpp"

namespace kirchhoff {

struct Rk8pdOptions {
  /// Local error control of gsl_odeiv2_control_y_new: per component, |err_i| <= abs_tol + rel_tol |y_i|.
  double rel_tol = 1e-12;
  double abs_tol = 1e-14;
  /// First trial step (arc length); GSL adapts it.
  double initial_step = 1e-3;
  /// Maximum steps between two consecutive output points; 0 = no limit.
  unsigned long max_steps = 0;
};

/// Work done by one integration (for benchmarks: cost at matched accuracy).
struct Rk8pdStats {
  unsigned long rhs_evaluations = 0;  ///< calls of kirchhoff_rhs: 13 per step attempt, 1 at the start
  unsigned long steps = 0;            ///< step attempts, accepted and rejected (GSL evolve count)
  unsigned long failed_steps = 0;     ///< rejected steps
};

/// States at the arc lengths s_out (0 <= s_out[0] <= s_out[1] <= ...) of the rod starting with y0
/// at s = 0 under the constant internal force F, twist ratio b > 0. One GSL driver steps through
/// the whole sequence. Throws std::invalid_argument for bad arguments and std::runtime_error when
/// GSL fails (maximum steps, step size underflow, non-finite right-hand side).
std::vector<RodIvpState<double>> integrate_rk8pd(const RodIvpState<double>& y0, const Vec3<double>& F,
                                                 double b, const std::vector<double>& s_out,
                                                 const Rk8pdOptions& options = {},
                                                 Rk8pdStats* stats = nullptr);

}  // namespace kirchhoff
