// Problem descriptions: Decimal from a double, problem kind names.
#include "kirchhoff/problem.hpp"

#include <array>
#include <charconv>
#include <utility>

#include "kirchhoff/errors.hpp"

namespace kirchhoff {

namespace {

/// Every kind with its name in problem files (PROBLEM_FORMAT.md).
constexpr std::array<std::pair<ProblemKind, const char*>, 4> kKindNames{{
    {ProblemKind::ClampedLoaded, "clamped-loaded"},
    {ProblemKind::ClampedPosition, "clamped-position"},
    {ProblemKind::ClampedPinned, "clamped-pinned"},
    {ProblemKind::ClampedClamped, "clamped-clamped"},
}};

/// Shortest decimal text that reads back as exactly `v`.
std::string shortest_round_trip(double v) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace

Decimal::Decimal(double v) : text(shortest_round_trip(v)), value(v) {}

const std::vector<std::string>& unknown_names(ProblemKind kind, bool degenerate) {
  static const std::vector<std::string> loaded{"M3", "P"}, loaded_degenerate{"kappa1", "kappa2"},
      position{"Mz", "M3", "beta0", "P"},
      loads{"force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z"};
  switch (kind) {
    case ProblemKind::ClampedLoaded: return degenerate ? loaded_degenerate : loaded;
    case ProblemKind::ClampedPosition: return position;
    case ProblemKind::ClampedPinned:
    case ProblemKind::ClampedClamped: return loads;
  }
  return loads;
}

std::vector<std::string> start_names(ProblemKind kind) {
  std::vector<std::string> names = unknown_names(kind);
  if (kind == ProblemKind::ClampedLoaded) {
    const std::vector<std::string>& degenerate = unknown_names(kind, true);
    names.insert(names.end(), degenerate.begin(), degenerate.end());
  }
  return names;
}

std::string to_string(ProblemKind kind) {
  for (const auto& [k, name] : kKindNames)
    if (k == kind) return name;
  return "unknown";
}

ProblemKind problem_kind_from_string(const std::string& name) {
  for (const auto& [k, known] : kKindNames)
    if (name == known) return k;
  std::string list;
  for (const auto& [k, known] : kKindNames) list += (list.empty() ? "" : ", ") + std::string(known);
  throw InvalidInput("kind", "unknown kind '" + name + "' (expected one of " + list + ")");
}

}  // namespace kirchhoff
