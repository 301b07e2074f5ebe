#pragma once
/// Cells of the drivers' CSV files and numbers of their JSON documents, written one way; the
/// solver's status and termination names read back from records.

#include <cmath>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "kirchhoff/solver.hpp"

namespace kirchhoff::ensembles {

/// A CSV cell in double quotes, inner quotes doubled.
inline std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// A number with every digit of its double (17 significant); empty when not finite.
inline std::string csv_number(double x) {
  if (!std::isfinite(x)) return "";
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

/// A JSON number, or null when not finite (JSON has no NaN).
inline nlohmann::ordered_json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

/// The inverses of to_string(SolveStatus) and to_string(Termination), for records read back from
/// a journal or another rank; an unknown name reads as Failed / NotEvaluable.
inline SolveStatus status_from_string(const std::string& name) {
  for (SolveStatus s : {SolveStatus::Converged, SolveStatus::NotConverged, SolveStatus::Failed})
    if (to_string(s) == name) return s;
  return SolveStatus::Failed;
}
inline Termination termination_from_string(const std::string& name) {
  for (Termination t : {Termination::Converged, Termination::MaxEvaluations, Termination::Stalled,
                        Termination::NotEvaluable, Termination::Diverged})
    if (to_string(t) == name) return t;
  return Termination::NotEvaluable;
}

}  // namespace kirchhoff::ensembles
