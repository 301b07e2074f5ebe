#pragma once
// The ceres stage's cost function: the problem's residual (deflated where roots are given) with
// its exact Jacobian through ceres::Jet, each point evaluated once where it can be.

#include <array>
#include <cstring>

#include <ceres/ceres.h>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/solve_options.hpp"
#include "kirchhoff/solver.hpp"
#include "deflation.hpp"

namespace kirchhoff::solver_detail {

/// The residual m(x) r(x) (deflation.hpp) of a kind with kResiduals residuals and kUnknowns
/// unknowns, for J = double or a ceres::Jet; false where it cannot be evaluated.
template <int kResiduals, int kUnknowns>
struct CeresResidual {
  const BoundaryProblem<double>* problem;
  const SolveOptions* options;  ///< its deflated roots, if any
  template <class J>
  bool operator()(const J* x, J* r) const {
    // residual() may write as many entries as any kind has (the kind is a run-time value there):
    // a buffer of that size keeps the compiler's bounds analysis of r exact.
    std::array<J, kMaxResiduals> buffer;
    if (!detail::evaluates([&](J* out) { problem->residual<J>(x, out); }, buffer.data(), kResiduals)) return false;
    const J m = options->deflated_roots.empty() ? J(1) : deflation_factor(x, *options);
    for (int i = 0; i < kResiduals; ++i) r[i] = m * buffer[static_cast<std::size_t>(i)];
    return true;
  }
};

/// CeresResidual with its Jacobian by Jets, each point evaluated once where it can be. Levenberg-
/// Marquardt asks for the residual alone at a candidate and, when it takes the step, for the
/// residual and the Jacobian at that same point. A candidate is evaluated in Jets (the value parts
/// are the residual: the same operations but Jet division's x * (1 / y), within an ulp of x / y)
/// and the second request answered from them; but a candidate that follows a rejected one, in
/// double: rejections come in runs (at the rounding floor every step is), and a rejected point
/// needs no derivatives. Taken after all, its Jacobian request evaluates it in Jets (their values
/// are then the residual). Ceres' counts of evaluations are unchanged.
template <int kResiduals, int kUnknowns>
class CeresJetCost final : public ceres::SizedCostFunction<kResiduals, kUnknowns> {
 public:
  CeresJetCost(const BoundaryProblem<double>& problem, const SolveOptions& options) : residual_{&problem, &options} {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const bool wants_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    if (!has_point_ || std::memcmp(x, x_.data(), sizeof x_) != 0) {
      // A new point; the previous one was rejected if its Jacobian was never asked for.
      const bool after_rejection = has_point_ && !jacobian_asked_;
      std::memcpy(x_.data(), x, sizeof x_);
      has_point_ = true;
      jacobian_asked_ = jets_ = in_double_ = false;
      if (!wants_jacobian && after_rejection) {
        evaluable_ = residual_(x, r_double_.data());
        in_double_ = true;
      }
    }
    jacobian_asked_ = jacobian_asked_ || wants_jacobian;
    if (!jets_ && (wants_jacobian || !in_double_)) {
      std::array<Jet, kUnknowns> xj;
      for (int i = 0; i < kUnknowns; ++i) xj[static_cast<std::size_t>(i)] = Jet(x[i], i);
      evaluable_ = residual_(xj.data(), r_.data());
      jets_ = true;
    }
    if (!evaluable_) return false;
    for (int i = 0; i < kResiduals; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      residuals[i] = jets_ ? r_[k].a : r_double_[k];
      if (wants_jacobian)
        for (int j = 0; j < kUnknowns; ++j) jacobians[0][i * kUnknowns + j] = r_[k].v[j];  // row-major
    }
    return true;
  }

 private:
  using Jet = ceres::Jet<double, kUnknowns>;
  CeresResidual<kResiduals, kUnknowns> residual_;
  // The last point asked for (one solve, one thread: num_threads = 1): evaluated in Jets (jets_;
  // their values answer) and/or in double (in_double_), whether it could be, whether its Jacobian
  // was asked for.
  mutable bool has_point_ = false, jets_ = false, in_double_ = false, evaluable_ = false, jacobian_asked_ = false;
  mutable std::array<double, kUnknowns> x_{};
  mutable std::array<Jet, kResiduals> r_;
  mutable std::array<double, kResiduals> r_double_{};
};

}  // namespace kirchhoff::solver_detail
