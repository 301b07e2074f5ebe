// `kirchhoff eval FILE [--precision BITS] [--json]`: the closed form at every s of the file.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "commands.hpp"
#include "formats/problem_io.hpp"
#include "formats/result_json.hpp"
#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/closed_form.hpp"

namespace kirchhoff::cli {

namespace {

struct EvalOptions {
  std::string file;
  std::optional<int> precision_bits;
  bool json = false;
};

/// The rod of the file; an error of a parameter names the file's field.
template <class T>
ClosedFormRod<T> make_rod(const ClosedFormSpec& spec) {
  try {
    return ClosedFormRod<T>(io::rod_parameters<T>(spec));
  } catch (const InvalidInput& error) {
    const std::string field = io::closed_form_field(error.field(), spec.rod);
    std::string reason = error.what();
    if (reason.rfind(error.field() + ": ", 0) == 0) reason.erase(0, error.field().size() + 2);
    throw InvalidInput(field, reason);
  }
}

std::string format_number(const nlohmann::ordered_json& x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "% .15e", x.get<double>());
  return buffer;
}

std::string format_vector(const nlohmann::ordered_json& v) {
  return format_number(v[0]) + "  " + format_number(v[1]) + "  " + format_number(v[2]);
}

/// A readable rendering of an eval result (its JSON numbers; --json gives every digit).
void print_eval_table(std::ostream& out, const nlohmann::ordered_json& result) {
  out << "closed-form rod at " << result["precision_bits"].get<int>() << " bits ("
      << result["points"].size() << " points; in XYZ, Z along the force)\n";
  for (const nlohmann::ordered_json& point : result["points"]) {
    out << "\ns     " << format_number(point["s"]) << '\n';
    for (const char* key : {"z", "alpha", "beta", "gamma"})
      out << "  " << key << std::string(6 - std::string(key).size(), ' ') << format_number(point[key]) << "   ("
          << point["estimated_digits"][key].get<double>() << " digits)\n";
    for (const char* key : {"kappa", "d1", "d2", "d3", "M", "R"})
      out << "  " << key << std::string(6 - std::string(key).size(), ' ') << format_vector(point[key]) << "   ("
          << point["estimated_digits"][key].get<double>() << " digits)\n";
  }
}

int run_eval(const EvalOptions& options) {
  const ClosedFormSpec spec = io::read_closed_form_file(options.file);
  const int bits = working_precision(options.precision_bits, spec.precision_bits);
  return with_scalar_for_bits(bits, [&]<class T>() {
    const ClosedFormRod<T> rod = make_rod<T>(spec);
    std::vector<T> s;
    s.reserve(spec.s.size());
    for (const Decimal& value : spec.s) s.push_back(to_scalar<T>(value));
    const std::vector<RodState<T>> states = rod.states(s);
    // The digits each output holds: against the closed form at reference_bits from the file's
    // decimal inputs (accuracy.hpp).
    std::vector<StateDigits> digits;
    {
      MpfrPrecisionGuard reference_precision(reference_bits(bits));
      const ClosedFormRod<Mpfr> reference = make_rod<Mpfr>(spec);
      std::vector<Mpfr> s_reference;
      for (const Decimal& value : spec.s) s_reference.push_back(to_scalar<Mpfr>(value));
      const std::vector<RodState<Mpfr>> exact = reference.states(s_reference);
      for (std::size_t i = 0; i < states.size(); ++i) digits.push_back(state_digits(states[i], exact[i], bits));
    }
    const nlohmann::ordered_json result = io::eval_result_json(states, digits, bits);
    if (options.json) {
      io::print_json(std::cout, result);
    } else {
      print_eval_table(std::cout, result);
      for (const auto& warning : result["warnings"]) std::cout << "warning: " << warning.get<std::string>() << '\n';
    }
    return int{kExitSuccess};
  });
}

}  // namespace

Command add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* command = app.add_subcommand("eval", "evaluate the closed form at every s of a closed-form file");
  command->add_option("FILE", options->file, "closed-form evaluation file (JSON)")->required();
  add_precision_option(*command, options->precision_bits);
  add_json_flag(*command, options->json);
  return {command, [options] { return run_reporting_errors(options->json, [&] { return run_eval(*options); }); }};
}

}  // namespace kirchhoff::cli
