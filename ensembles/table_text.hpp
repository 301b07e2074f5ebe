#pragma once
/// Cells of the drivers' CSV files and numbers of their JSON documents, written one way.

#include <cmath>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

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

}  // namespace kirchhoff::ensembles
