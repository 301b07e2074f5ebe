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
