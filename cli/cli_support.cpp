// Exit statuses, error reporting and the options every subcommand shares.
#include "cli_support.hpp"

#include <cmath>
#include <iostream>
#include <new>
#include <sstream>

#include "formats/problem_io.hpp"
#include "formats/result_json.hpp"
#include "kirchhoff/errors.hpp"

namespace kirchhoff::cli {

std::string one_line(const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return line;
}

void report_error(const std::string& message) { std::cerr << "kirchhoff: " << one_line(message) << '\n'; }

namespace {

int fail(bool json, int status, const std::string& message, const std::string& field = "") {
  report_error(message);
  if (json) {
    try {
      io::print_json(std::cout, io::failure_json(one_line(message), field));
    } catch (...) {
      // Standard output is gone or memory is: the message on standard error must do.
    }
  }
  return status;
}

}  // namespace

int run_reporting_errors(bool json, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InvalidInput& error) {
    return fail(json, kExitBadInput, error.what(), error.field());
  } catch (const io::NonFiniteResult& error) {
    return fail(json, kExitNotConverged, error.what());
  } catch (const std::bad_alloc&) {
    return fail(json, kExitNotConverged, "out of memory");
  } catch (const std::exception& error) {
    return fail(json, kExitNotConverged, std::string("failed: ") + error.what());
  } catch (...) {
    return fail(json, kExitNotConverged, "failed with an unknown error");
  }
}

CLI::Option* add_precision_option(CLI::App& command, std::optional<int>& bits) {
  return command.add_option("--precision", bits,
                            "working precision in bits: 53 double, 64 long double, 113 binary128, "
                            "any other value from 24 to 100000 MPFR (overrides the file)");
}

CLI::Option* add_json_flag(CLI::App& command, bool& json) {
  return command.add_flag("--json", json, "print exactly one JSON document on standard output");
}

int working_precision(const std::optional<int>& option_bits, int file_bits) {
  if (option_bits) {
    io::check_precision_bits(*option_bits, "--precision");
    return *option_bits;
  }
  io::check_precision_bits(file_bits, "solver.precision_bits");
  return file_bits;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, separator);) parts.push_back(part);
  return parts;
}

Decimal parse_decimal(const std::string& text, const std::string& option) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return Decimal(text, value);
  } catch (const std::exception&) {
  }
  throw InvalidInput(option, "'" + text + "' is not a finite number");
}

std::vector<Stage> parse_stages(const std::string& list, const std::string& option) {
  std::vector<Stage> stages;
  for (const std::string& name : split(list, ',')) stages.push_back(stage_from_string(name, option));
  if (stages.empty()) throw InvalidInput(option, "give at least one stage, as simplex,ceres");
  return stages;
}

}  // namespace kirchhoff::cli
