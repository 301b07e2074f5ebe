// `kirchhoff solve FILE [--precision BITS] [--json] [--samples N] [--digits D] [--png FILE]`: one
// boundary-value problem; --png draws the solved rod in 3D.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <memory>
#include <string>

#include "cli_support.hpp"
#include "commands.hpp"
#include "ensembles/output_file.hpp"
#include "formats/plot_3d.hpp"
#include "formats/problem_io.hpp"
#include "formats/solve_json.hpp"
#include "kirchhoff/accuracy.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::cli {

namespace {

struct SolveCommandOptions {
  std::string file;
  std::optional<int> precision_bits;
  bool json = false;
  int samples = 0;
  std::optional<double> digits;  ///< raise the precision until the results hold this many digits
  std::string png;               ///< draw the solved rod into this file
};

/// --digits raises the precision at most to this (a 16384-bit state takes ~0.1 s).
constexpr int kMaxAutomaticBits = 16384;

/// One solve at one precision, its result document, text report and exit status.
struct SolveRun {
  nlohmann::ordered_json result;
  std::string text;
  int exit_status = kExitNotConverged;
  double fewest_digits = 0;  ///< over the unknowns and the ends
  std::map<std::string, Decimal> unknowns;  ///< every digit, to start a run at a higher precision
};

SolveRun solve_at(const ProblemSpec& spec, const SolveOptions& solve_options, int bits, int samples) {
  return with_scalar_for_bits(bits, [&]<class T>() {
    const BoundaryProblem<T> problem(spec);
    const BoundaryProblem<double> problem_double(spec);
    const SolveSummary<T> summary = solve<T>(problem, problem_double, problem.start(), solve_options);
    // The digits the results hold: against the same problem at reference_bits (accuracy.hpp).
    const SolveDigits digits = [&] {
      MpfrPrecisionGuard reference_precision(reference_bits(bits));
      const BoundaryProblem<Mpfr> reference(spec);
      return solve_digits(problem, summary.unknowns, reference, bits);
    }();
    SolveRun run;
    run.result = io::solve_result_json(problem, summary, digits, bits, samples);
    run.exit_status = summary.status == SolveStatus::Converged ? int{kExitSuccess} : int{kExitNotConverged};
    run.fewest_digits = digits.fewest();
    std::ostringstream text;
    text << to_string(summary.kind) << " at " << bits << " bits: " << summary.BriefReport() << '\n';
    for (std::size_t i = 0; i < summary.unknowns.size(); ++i) {
      text << "  " << summary.unknown_names[i] << " = " << to_decimal_string(summary.unknowns[i]) << "  ("
           << io::rounded_digits(digits.unknowns[i]) << " digits)\n";
      run.unknowns[summary.unknown_names[i]] = Decimal(to_decimal_string(summary.unknowns[i]), to_double(summary.unknowns[i]));
    }
    for (const StageSummary& s : summary.stages)
      text << "  stage " << to_string(s.stage) << ": " << s.evaluations << " evaluations, cost " << s.initial_cost
           << " -> " << s.final_cost << ", " << s.seconds << " s, " << to_string(s.termination) << " (" << s.message
           << ")\n";
    run.text = text.str();
    std::cerr << summary.BriefReport() << '\n';
    return run;
  });
}

std::string short_number(double x) {
  std::ostringstream out;
  out.precision(4);
  out << x;
  return out.str();
}

/// The solved rod in 3D (problem units): the centreline at 200 intervals, the clamp frame d1, d2,
/// d3 at the left end (arrows of L/5), the force and moment the right end carries (arrows of L/4
/// along them, their sizes in the legend). Throws where the unknowns cannot be evaluated.
void draw_solution(const ProblemSpec& spec, const SolveRun& run, const std::string& file) {
  const BoundaryProblem<double> problem(spec);
  std::vector<double> x;
  for (const std::string& name : problem.unknown_names()) x.push_back(run.unknowns.at(name).value);
  const std::vector<RodSample<double>> samples = problem.samples(x, 200);
  const double length = problem.problem().rod.length;
  plot::Curve3 rod;
  for (const RodSample<double>& p : samples)
    rod.x.push_back(p.position[0]), rod.y.push_back(p.position[1]), rod.z.push_back(p.position[2]);
  rod.colour = plot::kBlue, rod.width = 2.5;
  const auto arrow = [&](const Vec3<double>& from, const Vec3<double>& direction, double size, int colour,
                         const std::string& label) {
    const double n = std::hypot(direction[0], direction[1], direction[2]);
    plot::Arrow3 a{{from[0], from[1], from[2]}, {from[0], from[1], from[2]}, colour, label};
    if (n > 0)
      for (int k = 0; k < 3; ++k) a.to[static_cast<std::size_t>(k)] += size * direction[k] / n;
    return a;
  };
  const RodSample<double>& left = samples.front();
  const RodSample<double>& right = samples.back();
  std::vector<plot::Arrow3> arrows{arrow(left.position, left.d1, length / 5, plot::kGreen, "d1"),
                                   arrow(left.position, left.d2, length / 5, plot::kGreen, "d2"),
                                   arrow(left.position, left.d3, length / 5, plot::kGreen, "d3")};
  const double force = std::hypot(right.force[0], right.force[1], right.force[2]);
  const double moment = std::hypot(right.moment[0], right.moment[1], right.moment[2]);
  if (force > 0) arrows.push_back(arrow(right.position, right.force, length / 4, plot::kRed, "F"));
  if (moment > 0) arrows.push_back(arrow(right.position, right.moment, length / 4, plot::kMagenta, "M"));
  plot::View3dOptions view;
  view.title = to_string(spec.kind()) + ", L = " + short_number(length) + ": " + run.result.value("status", "");
  view.legend = {{"centreline", plot::kBlue},
                 {"clamp frame d1, d2, d3 (L/5)", plot::kGreen},
                 {"end force |F| = " + short_number(force) + " (arrow L/4)", plot::kRed},
                 {"end moment |M| = " + short_number(moment) + " (arrow L/4)", plot::kMagenta}};
  ensembles::write_file_atomically(file, [&](const std::string& part) { plot::plot_3d({rod}, arrows, view, part); });
}

int run_solve(const SolveCommandOptions& options) {
  if (options.samples < 0) throw InvalidInput("--samples", "must be >= 0");
  if (options.digits && !(*options.digits > 0 && *options.digits < 30000))
    throw InvalidInput("--digits", "must be in (0, 30000)");
  ProblemSpec spec = io::read_problem_file(options.file);
  int bits = working_precision(options.precision_bits, spec.solver.precision_bits);
  SolveOptions solve_options = spec.solver.options;
  solve_options.compute_rank = true;  // reported: jacobian_rank, family_dimension
  SolveRun run = solve_at(spec, solve_options, bits, options.samples);
  // --digits: from the solution, polish at a precision raised by the digits missing (+ 16 bits),
  // at least by half, until the unknowns and the ends hold the digits asked for.
  while (options.digits && run.fewest_digits < *options.digits && bits < kMaxAutomaticBits) {
    const double missing = *options.digits - run.fewest_digits;
    bits = std::min(kMaxAutomaticBits, std::max(bits + bits / 2, bits + static_cast<int>(missing / std::log10(2.0)) + 16));
    if (run.exit_status == kExitSuccess) spec.start = run.unknowns;
    if (std::find(solve_options.stages.begin(), solve_options.stages.end(), Stage::Polish) == solve_options.stages.end())
      solve_options.stages.push_back(Stage::Polish);
    run = solve_at(spec, solve_options, bits, options.samples);
  }
  if (options.digits && run.fewest_digits < *options.digits)
    run.result["warnings"].push_back("--digits " + Decimal(*options.digits).text + " not reached up to " +
                                     std::to_string(bits) + " bits");
  std::string figure;
  if (!options.png.empty()) {
    try {
      draw_solution(spec, run, options.png);
      figure = options.png;
    } catch (const std::exception& error) {
      run.result["warnings"].push_back(std::string("--png: the rod cannot be drawn: ") + error.what());
    }
  }
  if (options.json) {
    io::print_json(std::cout, run.result);
  } else {
    std::cout << run.text;
    for (const auto& warning : run.result["warnings"]) std::cout << "  warning: " << warning.get<std::string>() << '\n';
    if (!figure.empty()) std::cout << "figure: " << figure << '\n';
  }
  return run.exit_status;
}

}  // namespace

Command add_solve_command(CLI::App& app) {
  auto options = std::make_shared<SolveCommandOptions>();
  CLI::App* command = app.add_subcommand("solve", "solve one boundary-value problem");
  command->add_option("FILE", options->file, "problem file (JSON)")->required();
  add_precision_option(*command, options->precision_bits);
  add_json_flag(*command, options->json);
  command->add_option("--samples", options->samples, "add N+1 equally spaced centreline points");
  command->add_option("--digits", options->digits,
                      "raise the precision (adding the polish stage) until the unknowns and the ends hold D "
                      "estimated digits, up to 16384 bits");
  command->add_option("--png", options->png, "draw the solved rod in 3D (clamp frame, end force and moment) into FILE");
  return {command, [options] { return run_reporting_errors(options->json, [&] { return run_solve(*options); }); }};
}

}  // namespace kirchhoff::cli
