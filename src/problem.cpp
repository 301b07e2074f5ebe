// Problem kinds: names and unknowns. Everything about a kind comes from its
// type in problem.hpp, reached through right_end_of_kind.
#include "kirchhoff/problem.hpp"

#include <algorithm>
#include <array>
#include <utility>

#include "kirchhoff/errors.hpp"

namespace kirchhoff {

std::array<ProblemKind, kNumProblemKinds> all_problem_kinds() {
  std::array<ProblemKind, kNumProblemKinds> kinds{};
  for (std::size_t i = 0; i < kinds.size(); ++i) kinds[i] = static_cast<ProblemKind>(i);
  return kinds;
}

const std::vector<std::string>& unknown_names(ProblemKind kind, bool degenerate) {
  return std::visit([&](const auto& end) -> const std::vector<std::string>& { return end.unknown_names(degenerate); },
                    right_end_of_kind(kind));
}

std::vector<std::string> start_names(ProblemKind kind) {
  std::vector<std::string> names = unknown_names(kind);
  for (const std::string& name : unknown_names(kind, true))
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  return names;
}

std::string to_string(ProblemKind kind) {
  return std::visit([](const auto& end) { return std::string(end.name); }, right_end_of_kind(kind));
}

ProblemKind problem_kind_from_string(const std::string& name) {
  std::string list;
  for (ProblemKind kind : all_problem_kinds()) {
    if (name == to_string(kind)) return kind;
    list += (list.empty() ? "" : ", ") + to_string(kind);
  }
  throw InvalidInput("kind", "unknown kind '" + name + "' (expected one of " + list + ")");
}

}  // namespace kirchhoff
