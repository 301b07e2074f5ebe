// integrate_rk8pd: the Kirchhoff IVP through gsl_odeiv2_driver with the rk8pd stepper.
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "kirchhoff/shooting.hpp"

namespace kirchhoff {
namespace {

struct RhsContext {
  Vec3<double> F;
  double b;
  unsigned long evaluations = 0;
};

int rhs(double /*s*/, const double y[], double dyds[], void* params) {
  auto* ctx = static_cast<RhsContext*>(params);
  ++ctx->evaluations;
  RodIvpState<double> dy;
  kirchhoff_rhs(unpack_state(y), ctx->F, ctx->b, dy);
  pack_state(dy, dyds);
  for (int i = 0; i < kRodIvpDimension; ++i)
    if (!std::isfinite(dyds[i])) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}

}  // namespace

std::vector<RodIvpState<double>> integrate_rk8pd(const RodIvpState<double>& y0, const Vec3<double>& F,
                                                 double b, const std::vector<double>& s_out,
                                                 const Rk8pdOptions& options, Rk8pdStats* stats) {
  if (!(b > 0) || !std::isfinite(b)) throw std::invalid_argument("integrate_rk8pd: twist ratio b must be > 0");
  if (!F.allFinite()) throw std::invalid_argument("integrate_rk8pd: F not finite");
  if (!(options.rel_tol >= 0) || !(options.abs_tol >= 0) || !(options.rel_tol + options.abs_tol > 0))
    throw std::invalid_argument("integrate_rk8pd: tolerances must be >= 0, not both 0");
  if (!(options.initial_step > 0)) throw std::invalid_argument("integrate_rk8pd: initial_step must be > 0");
  for (std::size_t i = 0; i < s_out.size(); ++i)
    if (!std::isfinite(s_out[i]) || s_out[i] < 0 || (i > 0 && s_out[i] < s_out[i - 1]))
      throw std::invalid_argument("integrate_rk8pd: s_out must be finite, >= 0, non-decreasing");

  RhsContext ctx{F, b};
  gsl_odeiv2_system system{rhs, nullptr, kRodIvpDimension, &ctx};
  std::unique_ptr<gsl_odeiv2_driver, decltype(&gsl_odeiv2_driver_free)> driver(
      gsl_odeiv2_driver_alloc_y_new(&system, gsl_odeiv2_step_rk8pd, options.initial_step,
                                    options.abs_tol, options.rel_tol),
      &gsl_odeiv2_driver_free);
  if (!driver) throw std::runtime_error("integrate_rk8pd: gsl_odeiv2_driver_alloc_y_new failed");
  if (options.max_steps > 0) gsl_odeiv2_driver_set_nmax(driver.get(), options.max_steps);

  std::array<double, kRodIvpDimension> y = pack_state(y0);
  double s = 0;
  std::vector<RodIvpState<double>> out;
  out.reserve(s_out.size());
  for (double target : s_out) {
    if (target > s) {
      const int status = gsl_odeiv2_driver_apply(driver.get(), &s, target, y.data());
      if (status != GSL_SUCCESS)
        throw std::runtime_error("integrate_rk8pd: GSL failed at s = " + std::to_string(s) + " (target " +
                                 std::to_string(target) + "): " + gsl_strerror(status));
    }
    out.push_back(unpack_state(y));
  }
  if (stats) {
    stats->rhs_evaluations = ctx.evaluations;
    stats->steps = driver->e->count;
    stats->failed_steps = driver->e->failed_steps;
  }
  return out;
}

}  // namespace kirchhoff
