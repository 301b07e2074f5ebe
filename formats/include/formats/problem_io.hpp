#pragma once
/// Reading problem files (docs/problem-format.md) into ProblemSpec and ClosedFormSpec.
///
/// Every number may be a JSON number or a decimal string; the text is kept exactly as written
/// (a JSON number keeps its literal text), so that an MPFR run receives every digit.
/// Every defect throws InvalidInput naming the field path ("rod.length", "left.d1",
/// "integrals.F", "solver.precision_bits", "s[3]"); text that is not JSON names "file".
/// Objects with keys the format does not know are rejected (a typo must not go unnoticed).
///
/// Extension (closed-form files): an optional `"solver": {"precision_bits": N}` sets the working
/// precision of `eval`, as it does for problem files; `--precision` overrides it.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/problem_spec.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::io {

/// Working precisions a run accepts: 53 double, 64 long double, 113 binary128, else MPFR.
inline constexpr int kMinPrecisionBits = 24;
inline constexpr int kMaxPrecisionBits = 100000;
/// Throws InvalidInput(field, ...) unless kMinPrecisionBits <= bits <= kMaxPrecisionBits.
void check_precision_bits(int bits, const std::string& field);

/// Parses JSON text; a number with a fraction or exponent is kept as its literal text (a binary
/// node, subtype kLiteralNumberSubtype) so that no digit is lost. Throws InvalidInput("file", ...)
/// for text that is not JSON, or InvalidInput(path, ...) for a number that overflows double.
nlohmann::json parse_json_keeping_number_text(const std::string& text);
inline constexpr std::uint8_t kLiteralNumberSubtype = 0x4e;

/// Contents of a file of at most 64 MiB; throws InvalidInput("file", ...) if it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

/// The "kind" of a problem file's text ("closed-form" or a ProblemKind name).
std::string read_kind(const nlohmann::json& document);

ProblemSpec parse_problem(const nlohmann::json& document);
ClosedFormSpec parse_closed_form(const nlohmann::json& document);
ProblemSpec parse_problem_text(const std::string& text);
ClosedFormSpec parse_closed_form_text(const std::string& text);
ProblemSpec read_problem_file(const std::filesystem::path& path);
ClosedFormSpec read_closed_form_file(const std::filesystem::path& path);

/// The closed form's parameters of an eval file (integrals already in scaled units).
template <class T>
RodParameters<T> rod_parameters(const ClosedFormSpec& spec) {
  return RodParameters<T>{to_rod<T>(spec.rod).twist_ratio, to_scalar<T>(spec.F),  to_scalar<T>(spec.Mz),
                          to_scalar<T>(spec.M3),    to_scalar<T>(spec.P),  to_scalar<T>(spec.z0),
                          to_scalar<T>(spec.alpha0), to_scalar<T>(spec.gamma0)};
}

/// The field of an eval file that a ClosedFormRod parameter ("F", "z0", "twist_ratio") came
/// from ("integrals.F", "initial.z0", "rod.twist_ratio" or "rod.poisson_ratio"); unknown names
/// are returned unchanged.
std::string closed_form_field(const std::string& parameter, const RodSpec& rod);

}  // namespace kirchhoff::io
