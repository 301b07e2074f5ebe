#pragma once
/// Results as JSON (docs/results.md): numbers are JSON numbers (double,
/// printed to round-trip); runs above 53 bits add a "decimal" object that repeats every reported
/// quantity, in the same shape, as decimal strings with every digit the precision holds.
/// Nothing non-finite is ever written: encoding one throws NonFiniteResult naming the quantity.
/// Documents are ordered_json, so that members print in the order of docs/results.md.

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::io {

/// A computed output that is not finite (or does not fit a double): the command reports a
/// failure instead of printing it.
class NonFiniteResult : public std::runtime_error {
 public:
  explicit NonFiniteResult(const std::string& quantity)
      : std::runtime_error("the computed " + quantity + " is not finite"), quantity_(quantity) {}
  const std::string& quantity() const { return quantity_; }

 private:
  std::string quantity_;
};

/// How a quantity is written: a JSON number (its double rounding) or a decimal string.
enum class NumberForm { Json, Decimal };

/// Whether results of a run at `bits` carry the "decimal" object.
inline bool has_decimal_part(int bits) { return bits > 53; }

template <class T>
nlohmann::ordered_json encode_number(const T& x, NumberForm form, const std::string& quantity) {
  const double rounded = to_double(x);
  if (!is_finite(x) || !std::isfinite(rounded)) throw NonFiniteResult(quantity);
  if (form == NumberForm::Json) return rounded;
  return to_decimal_string(x);
}

template <class T>
nlohmann::ordered_json encode_vector(const Vec3<T>& v, NumberForm form, const std::string& quantity) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (int i = 0; i < 3; ++i) array.push_back(encode_number(v[i], form, quantity));
  return array;
}

/// {"s", "z", "alpha", "beta", "gamma", "kappa", "d1", "d2", "d3", "M", "R"}; `where` names the
/// point in a NonFiniteResult ("points[2]").
template <class T>
nlohmann::ordered_json state_json(const RodState<T>& state, NumberForm form, const std::string& where) {
  const auto name = [&](const char* key) { return where + "." + key; };
  return {{"s", encode_number(state.s, form, name("s"))},
          {"z", encode_number(state.z, form, name("z"))},
          {"alpha", encode_number(state.alpha, form, name("alpha"))},
          {"beta", encode_number(state.beta, form, name("beta"))},
          {"gamma", encode_number(state.gamma, form, name("gamma"))},
          {"kappa", encode_vector(state.kappa, form, name("kappa"))},
          {"d1", encode_vector(state.d1, form, name("d1"))},
          {"d2", encode_vector(state.d2, form, name("d2"))},
          {"d3", encode_vector(state.d3, form, name("d3"))},
          {"M", encode_vector(state.M, form, name("M"))},
          {"R", encode_vector(state.R, form, name("R"))}};
}

/// Adds `quantities(NumberForm::Json)`'s members to `result` and, above 53 bits,
/// "decimal": quantities(NumberForm::Decimal). Every result writer reports through this.
template <class Quantities>
void add_reported_quantities(nlohmann::ordered_json& result, int bits, Quantities&& quantities) {
  result.update(quantities(NumberForm::Json));
  if (has_decimal_part(bits)) result["decimal"] = quantities(NumberForm::Decimal);
}

/// Digits rounded to 0.1 for the result files.
inline double rounded_digits(double digits) { return std::round(digits * 10) / 10; }

/// "<quantity>: <d> estimated digits at <bits> bits (below 6)" for each quantity below kFewDigits.
void add_few_digits_warnings(nlohmann::ordered_json& warnings, const std::vector<std::pair<std::string, double>>& digits,
                             int bits);

/// The result of `kirchhoff eval`: {"status": "ok", "precision_bits", "points": [...], "warnings"}
/// (+ "decimal"); each point carries "estimated_digits" (accuracy.hpp), one per state quantity.
template <class T>
nlohmann::ordered_json eval_result_json(const std::vector<RodState<T>>& states, const std::vector<StateDigits>& digits,
                                        int bits) {
  nlohmann::ordered_json result{{"status", "ok"}, {"precision_bits", bits}};
  add_reported_quantities(result, bits, [&](NumberForm form) {
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < states.size(); ++i)
      points.push_back(state_json(states[i], form, "points[" + std::to_string(i) + "]"));
    return nlohmann::ordered_json{{"points", points}};
  });
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < states.size() && i < digits.size(); ++i) {
    nlohmann::ordered_json estimated = nlohmann::ordered_json::object();
    std::vector<std::pair<std::string, double>> named;
    for (const auto& [name, d] : digits[i].named()) {
      estimated[name] = rounded_digits(d);
      named.emplace_back("points[" + std::to_string(i) + "]." + name, d);
    }
    result["points"][i]["estimated_digits"] = estimated;
    add_few_digits_warnings(warnings, named, bits);
  }
  result["warnings"] = warnings;
  return result;
}

/// {"status": "failed", "error": message} plus "field" when the failure names an input field.
nlohmann::ordered_json failure_json(const std::string& message, const std::string& field = "");

/// One Google Benchmark result: the median over its repetitions.
struct BenchmarkMedian {
  std::string name;
  double median_ns = 0;
  int repetitions = 0;
};
/// {"benchmarks": [{"name", "median_ns", "repetitions"}, ...]}
nlohmann::ordered_json bench_result_json(const std::vector<BenchmarkMedian>& medians);

/// Writes one JSON document and a newline (invalid UTF-8 in strings is replaced, never thrown).
void print_json(std::ostream& out, const nlohmann::ordered_json& document);

}  // namespace kirchhoff::io
