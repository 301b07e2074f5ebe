// Result documents that do not depend on the scalar type, and printing.
#include "formats/result_json.hpp"

#include <cstdio>
#include <ostream>

namespace kirchhoff::io {

nlohmann::ordered_json failure_json(const std::string& message, const std::string& field) {
  nlohmann::ordered_json result{{"status", "failed"}, {"error", message}};
  if (!field.empty()) result["field"] = field;
  return result;
}

nlohmann::ordered_json bench_result_json(const std::vector<BenchmarkMedian>& medians) {
  nlohmann::ordered_json benchmarks = nlohmann::ordered_json::array();
  for (const BenchmarkMedian& median : medians) {
    if (!std::isfinite(median.median_ns)) throw NonFiniteResult("median of " + median.name);
    benchmarks.push_back(
        {{"name", median.name}, {"median_ns", median.median_ns}, {"repetitions", median.repetitions}});
  }
  return {{"benchmarks", benchmarks}};
}

void add_few_digits_warnings(nlohmann::ordered_json& warnings, const std::vector<std::pair<std::string, double>>& digits,
                             int bits) {
  for (const auto& [quantity, d] : digits) {
    if (d >= kFewDigits) continue;
    char line[160];
    std::snprintf(line, sizeof line, "%s: %.1f estimated digits at %d bits (below %.0f)", quantity.c_str(), d, bits,
                  kFewDigits);
    warnings.push_back(line);
  }
}

void print_json(std::ostream& out, const nlohmann::ordered_json& document) {
  out << document.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << '\n';
}

}  // namespace kirchhoff::io
