// SolveOptions::validate: every option of the pipeline checked up front, an error naming the
// field as a problem file writes it ("solver.<field>").

#include <algorithm>
#include <cmath>
#include <string>

#include "kirchhoff/errors.hpp"
#include "kirchhoff/solve_options.hpp"

namespace kirchhoff {

void SolveOptions::validate() const {
  const auto require = [](bool ok, const std::string& field, const char* what) {
    if (!ok) throw InvalidInput("solver." + field, what);
  };
  const auto non_negative = [&](double x, const std::string& field) {
    require(std::isfinite(x) && x >= 0, field, "must be finite and >= 0");
  };
  const auto positive = [&](double x, const std::string& field) {
    require(std::isfinite(x) && x > 0, field, "must be finite and > 0");
  };
  require(!stages.empty(), "stages", "must name at least one stage");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const std::string field = "stages[" + std::to_string(i) + "]";
    require(std::find(all_stages().begin(), all_stages().end(), stages[i]) != all_stages().end(), field,
            "is not a stage");
    for (std::size_t j = 0; j < i; ++j) require(stages[i] != stages[j], field, "stage given twice");
  }
  positive(tolerance, "tolerance");
  require(max_evaluations >= 1, "max_evaluations", "must be >= 1");
  non_negative(simplex.step_fraction, "simplex.step_fraction");
  positive(simplex.min_step, "simplex.min_step");
  non_negative(simplex.size_tolerance, "simplex.size_tolerance");
  non_negative(ceres.function_tolerance, "ceres.function_tolerance");
  non_negative(ceres.gradient_tolerance, "ceres.gradient_tolerance");
  non_negative(ceres.parameter_tolerance, "ceres.parameter_tolerance");
  require(polish.max_iterations >= 1, "polish.max_iterations", "must be >= 1");
  require(polish.max_halvings >= 0, "polish.max_halvings", "must be >= 0");
  non_negative(polish.step_floor_ulps, "polish.step_floor_ulps");
  const ContinuationOptions& c = continuation;
  require(c.initial_fraction > 0 && c.initial_fraction < 1, "continuation.initial_fraction", "must be in (0, 1)");
  require(c.min_step > 0 && c.min_step <= c.initial_step && c.initial_step <= c.max_step && c.max_step <= 1,
          "continuation.initial_step", "needs 0 < min_step <= initial_step <= max_step <= 1");
  require(c.max_steps >= 1, "continuation.max_steps", "must be >= 1");
  require(c.max_evaluations >= 1, "continuation.max_evaluations", "must be >= 1");
  positive(deflation_shift, "deflation_shift");
  for (std::size_t i = 0; i < deflated_roots.size(); ++i)
    for (double v : deflated_roots[i])
      require(std::isfinite(v), "deflated_roots[" + std::to_string(i) + "]", "must be finite");
  positive(c.corrector_tolerance, "continuation.corrector_tolerance");
  positive(c.max_jump, "continuation.max_jump");
  const MultipleShootingOptions& ms = multiple_shooting;
  require(ms.segments >= 1 && ms.segments <= MultipleShootingOptions::kMaxSegments, "multiple_shooting.segments",
          "must be from 1 to 64");
  positive(ms.at_root_tolerance, "multiple_shooting.at_root_tolerance");
  require(restarts.starts >= 1 && restarts.starts <= 1000, "restarts.starts", "must be from 1 to 1000");
  require(restarts.max_evaluations >= 1, "restarts.max_evaluations", "must be >= 1");
  positive(restarts.at_root_tolerance, "restarts.at_root_tolerance");
  positive(divergence_bound, "divergence_bound");
  require(std::isfinite(rank_threshold) && rank_threshold > 0 && rank_threshold < 1, "rank_threshold",
          "must be in (0, 1)");
}

}  // namespace kirchhoff
