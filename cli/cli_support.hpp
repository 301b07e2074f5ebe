#pragma once
/// What every subcommand shares: exit statuses, error reporting, options, precision dispatch.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "kirchhoff/decimal.hpp"
#include "kirchhoff/scalar_dispatch.hpp"
#include "kirchhoff/solve_options.hpp"

namespace kirchhoff::cli {

/// Exit statuses of docs/results.md.
enum ExitStatus : int {
  kExitSuccess = 0,       ///< converged / success
  kExitNotConverged = 1,  ///< ran but did not converge, or failed while running
  kExitBadInput = 2,      ///< bad input or bad usage
};

/// `message` on one line: control characters (newlines included) become spaces.
std::string one_line(const std::string& message);

/// Prints "kirchhoff: <message>" as one line on standard error.
void report_error(const std::string& message);

/// Runs a command body and turns every exception into a message and an exit status:
/// InvalidInput -> 2; NonFiniteResult, std::bad_alloc and everything else -> 1. With `json`,
/// a failure also prints {"status": "failed", "error": ..., "field": ...} on standard output, so
/// that standard output always holds exactly one JSON document.
int run_reporting_errors(bool json, const std::function<int()>& body);

/// Adds `--precision BITS` (24..100000; overrides the file).
CLI::Option* add_precision_option(CLI::App& command, std::optional<int>& bits);
/// Adds `--json` (one JSON document on standard output).
CLI::Option* add_json_flag(CLI::App& command, bool& json);

/// The working precision: `--precision` if given, else the file's; checked against the range.
int working_precision(const std::optional<int>& option_bits, int file_bits);

/// `text` cut at each `separator` (empty parts kept).
std::vector<std::string> split(const std::string& text, char separator);

/// An option's number, with its text kept (an MPFR run receives every digit); throws
/// InvalidInput(option, ...) unless the whole text is a finite number.
Decimal parse_decimal(const std::string& text, const std::string& option);

/// "simplex,ceres" -> the stages; throws InvalidInput(option, ...) for an unknown name.
std::vector<Stage> parse_stages(const std::string& list, const std::string& option);

using kirchhoff::with_scalar_for_bits;

}  // namespace kirchhoff::cli
