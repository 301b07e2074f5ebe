#pragma once
/// The result of `kirchhoff solve` (docs/results.md): status, kind, precision,
/// unknowns, integrals (F, Mz, M3, H, scaled), residual norm and cost, the stages, both ends
/// in the global frame and the units of the file, optional centreline samples, and the rank of
/// the Jacobian with the dimension of the solution family, the frame adjustment (frame.hpp) and the
/// warnings; "decimal" above 53 bits.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/result_json.hpp"
#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::io {

/// A frame adjustment above this is more than a double input's rounding: a warning.
inline constexpr double kFrameAdjustmentWarning = 1e-15;

/// A rod end in the global frame: position, directors d1, d2, internal force and moment.
template <class T>
nlohmann::ordered_json end_json(const RodSample<T>& end, NumberForm form, const std::string& where) {
  return {{"position", encode_vector(end.position, form, where + ".position")},
          {"d1", encode_vector(end.d1, form, where + ".d1")},
          {"d2", encode_vector(end.d2, form, where + ".d2")},
          {"force", encode_vector(end.force, form, where + ".force")},
          {"moment", encode_vector(end.moment, form, where + ".moment")}};
}

/// x as a JSON number, or null where it is not finite (not computed, or infinite).
inline nlohmann::ordered_json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json();
}

/// The stages of a solve: name, evaluations, final cost, seconds, termination, gradient norm, message.
inline nlohmann::ordered_json stages_json(const std::vector<StageSummary>& stages) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const StageSummary& s : stages)
    out.push_back({{"name", to_string(s.stage)},
                   {"evaluations", s.evaluations},
                   {"cost", finite_or_null(s.final_cost)},
                   {"seconds", s.seconds},
                   {"termination", to_string(s.termination)},
                   {"gradient_norm", finite_or_null(s.gradient_norm)},
                   {"message", s.message}});
  return out;
}

/// What a solve reports about its rod in T, computed where the residual is (status not Failed)
/// by the routes the residual takes, so that they exist wherever it does.
template <class T>
struct SolvedRod {
  std::optional<typename BoundaryProblem<T>::Integrals> integrals;  ///< F, Mz, M3, H, scaled
  std::optional<std::pair<RodSample<T>, RodSample<T>>> ends;        ///< left, right
  std::vector<RodSample<T>> centreline;  ///< samples + 1 equally spaced points when samples > 0
};

/// The rod at the unknowns of `summary`; empty when the solve failed.
template <class T>
SolvedRod<T> solved_rod(const BoundaryProblem<T>& problem, const SolveSummary<T>& summary, int samples) {
  SolvedRod<T> rod;
  if (summary.status != SolveStatus::Failed) {
    rod.integrals = problem.integrals(summary.unknowns);
    rod.ends = problem.ends(summary.unknowns);
    if (samples > 0) rod.centreline = problem.samples(summary.unknowns, samples);
  }
  return rod;
}

/// The reported numbers in one form: the unknowns by name and, for a solved rod, its integrals,
/// residual norm and cost, ends and (samples > 0) centreline.
template <class T>
nlohmann::ordered_json solve_quantities_json(const SolveSummary<T>& summary, const SolvedRod<T>& rod, int samples,
                                             NumberForm form) {
  nlohmann::ordered_json q;
  nlohmann::ordered_json unknowns = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < summary.unknowns.size(); ++i)
    unknowns[summary.unknown_names[i]] = encode_number(summary.unknowns[i], form, "unknowns." + summary.unknown_names[i]);
  q["unknowns"] = unknowns;
  if (!rod.integrals) return q;
  q["integrals"] = {{"F", encode_number(rod.integrals->F, form, "integrals.F")},
                    {"Mz", encode_number(rod.integrals->Mz, form, "integrals.Mz")},
                    {"M3", encode_number(rod.integrals->M3, form, "integrals.M3")},
                    {"H", encode_number(rod.integrals->H, form, "integrals.H")}};
  q["residual_norm"] = encode_number(summary.residual_norm, form, "residual_norm");
  q["cost"] = encode_number(summary.cost, form, "cost");
  q["ends"] = {{"left", end_json(rod.ends->first, form, "ends.left")},
               {"right", end_json(rod.ends->second, form, "ends.right")}};
  if (samples > 0) {
    nlohmann::ordered_json s = nlohmann::ordered_json::array(), position = nlohmann::ordered_json::array();
    for (const RodSample<T>& sample : rod.centreline) {
      s.push_back(encode_number(sample.s, form, "samples.s"));
      position.push_back(encode_vector(sample.position, form, "samples.position"));
    }
    q["samples"] = {{"s", s}, {"position", position}};
  }
  return q;
}

/// Estimated digits (accuracy.hpp): each unknown by name, the integrals, the ends. `named` gets
/// each of them under its path, for add_few_digits_warnings.
inline nlohmann::ordered_json estimated_digits_json(const std::vector<std::string>& unknown_names,
                                                    const SolveDigits& digits,
                                                    std::vector<std::pair<std::string, double>>& named) {
  nlohmann::ordered_json estimated = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < unknown_names.size() && i < digits.unknowns.size(); ++i) {
    estimated[unknown_names[i]] = rounded_digits(digits.unknowns[i]);
    named.emplace_back("unknowns." + unknown_names[i], digits.unknowns[i]);
  }
  estimated["integrals"] = {{"F", rounded_digits(digits.F)},
                            {"Mz", rounded_digits(digits.Mz)},
                            {"M3", rounded_digits(digits.M3)},
                            {"H", rounded_digits(digits.H)}};
  nlohmann::ordered_json ends_digits = nlohmann::ordered_json::object();
  for (const auto& [side, end] : {std::pair{"left", digits.left}, std::pair{"right", digits.right}}) {
    const std::vector<std::pair<std::string, double>> quantities{
        {"position", end.position}, {"d1", end.d1}, {"d2", end.d2}, {"force", end.force}, {"moment", end.moment}};
    for (const auto& [name, d] : quantities) {
      ends_digits[side][name] = rounded_digits(d);
      named.emplace_back(std::string("ends.") + side + "." + name, d);
    }
  }
  estimated["ends"] = ends_digits;
  return estimated;
}

/// The warnings of a solve: frames made orthonormal by more than the rounding of a double input,
/// then no digit estimate (not evaluable, not near a root) or the quantities with few digits.
inline nlohmann::ordered_json solve_warnings_json(double frame_adjustment, const SolveDigits& digits,
                                                  const std::vector<std::pair<std::string, double>>& named, int bits) {
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  if (frame_adjustment > kFrameAdjustmentWarning)
    warnings.push_back("frames adjusted to the nearest rotation by " + Decimal(frame_adjustment).text + " (above 1e-15)");
  if (!digits.evaluable)
    warnings.push_back("no digit estimate: the residual cannot be evaluated at the result at " +
                       std::to_string(reference_bits(bits)) + " bits");
  else if (!digits.near_root)
    warnings.push_back("no digit estimate: the result is not near a root (the Newton step from it exceeds " +
                       Decimal(kNearRootStep).text + " of the unknowns)");
  else
    add_few_digits_warnings(warnings, named, bits);
  return warnings;
}

/// `samples` > 0 adds samples + 1 equally spaced centreline points in the global frame.
template <class T>
nlohmann::ordered_json solve_result_json(const BoundaryProblem<T>& problem, const SolveSummary<T>& summary,
                                         const SolveDigits& digits, int bits, int samples) {
  nlohmann::ordered_json result{{"status", to_string(summary.status)},
                                {"kind", to_string(summary.kind)},
                                {"precision_bits", bits}};
  // Computed once in T, encoded in both forms (the "decimal" part repeats them).
  const SolvedRod<T> rod = solved_rod(problem, summary, samples);
  add_reported_quantities(result, bits,
                          [&](NumberForm form) { return solve_quantities_json(summary, rod, samples, form); });
  result["stages"] = stages_json(summary.stages);
  result["seconds"] = summary.seconds;
  result["termination"] = to_string(summary.termination);
  result["gradient_norm"] = finite_or_null(summary.gradient_norm);
  result["jacobian_rank"] = summary.jacobian_rank;
  result["family_dimension"] = summary.family_dimension;
  result["message"] = summary.message;
  // Frames made orthonormal at the working precision (BoundaryProblem): by how much.
  result["frame_adjustment"] = problem.frame_adjustment();
  std::vector<std::pair<std::string, double>> named;
  result["estimated_digits"] = estimated_digits_json(summary.unknown_names, digits, named);
  result["warnings"] = solve_warnings_json(problem.frame_adjustment(), digits, named, bits);
  return result;
}

}  // namespace kirchhoff::io
