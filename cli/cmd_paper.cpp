// `kirchhoff paper [--json] [--out DIR]`: the paper's example (Sec. 4, Table 1: a human hair,
// clamped at the origin, loaded at the right end) for L = 10, 20, 30 from the paper's starts,
// solved in double and at 256 bits, beside the values the paper prints; the printed end values
// checked as roots; every solution confirmed by the shooting baseline; DIR/paper_rods.png draws
// every equilibrium known for each L (ours, the root nearest the paper's, and those a 9x9 basin
// map over (M3, P) in [-2, 2]^2 reaches), labelled.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "ensembles/basin.hpp"
#include "formats/solve_json.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"
#include "formats/plot_rods.hpp"

namespace kirchhoff::cli {

namespace {

struct PaperCommandOptions {
  bool json = false;
  std::string out = "paper-out";
};

/// One column of Table 1 as printed.
struct PaperColumn {
  const char* length;
  double length_value;
  const char* start_m3;
  const char* start_p;
  double start_cost;            // f at the start
  const char* end_m3;
  const char* end_p;
  int evaluations;
  double seconds;
};

const PaperColumn kTable1[] = {
    {"10", 10, "-2", "-2", 5.091, "-0.2583", "-0.3740", 219, 0.5},
    {"20", 20, "-0.260", "0.375", 0.03337, "-0.26183", "0.37538", 179, 0.5},
    {"30", 30, "-0.262", "0.375", 0.2223, "-0.2618", "0.3753", 220, 0.5},
};

ProblemSpec paper_spec(const PaperColumn& c) { return paper_example(c.length, c.start_m3, c.start_p); }

template <class T>
double distance(const std::vector<T>& a, const std::vector<T>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double d = to_double(T(a[i] - b[i]));
    sum += d * d;
  }
  return std::sqrt(sum);
}

std::string fmt(double x, const char* format = "%.6g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

template <class T>
nlohmann::ordered_json summary_json(const BoundaryProblem<T>& problem, const SolveSummary<T>& s,
                                    const std::vector<T>& start) {
  nlohmann::ordered_json unknowns = nlohmann::ordered_json::object(), decimal = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < s.unknowns.size(); ++i) {
    unknowns[s.unknown_names[i]] = to_double(s.unknowns[i]);
    decimal[s.unknown_names[i]] = to_decimal_string(s.unknowns[i]);
  }
  nlohmann::ordered_json j{{"status", to_string(s.status)},
                           {"precision_bits", s.precision_bits},
                           {"cost_at_start", to_double(problem.cost(start))},
                           {"unknowns", unknowns},
                           {"cost", to_double(s.cost)},
                           {"residual_norm", to_double(s.residual_norm)},
                           {"stages", io::stages_json(s.stages)},
                           {"seconds", s.seconds}};
  if (s.precision_bits > 53) j["decimal"] = {{"unknowns", decimal}, {"residual_norm", to_decimal_string(s.residual_norm)}};
  return j;
}

int total_evaluations(const std::vector<StageSummary>& stages) {
  int n = 0;
  for (const StageSummary& s : stages) n += s.evaluations;
  return n;
}

std::string stage_evaluations(const std::vector<StageSummary>& stages) {
  std::string text;
  for (const StageSummary& s : stages) text += (text.empty() ? "" : "+") + std::to_string(s.evaluations);
  return text + " = " + std::to_string(total_evaluations(stages));
}

/// The centreline of a solution: `n` + 1 points in the global frame (BoundaryProblem::samples).
std::vector<Vec3<double>> centreline(const BoundaryProblem<double>& problem, const std::vector<double>& x, int n) {
  std::vector<Vec3<double>> points;
  for (const RodSample<double>& sample : problem.samples(x, n)) points.push_back(sample.position);
  return points;
}

/// An equilibrium drawn in the figure.
struct DrawnRod {
  std::vector<Vec3<double>> points;
  std::string label;
  int column = 0;  ///< the L it belongs to (index in Table 1)
};

/// Every equilibrium known for a column: the basin map's (a 9x9 grid of starts over
/// (M3, P) in [-2, 2]^2, simplex then ceres to 1e-12, in double) and the `known` roots (ours, the
/// one nearest the paper's), one each (the same unknowns to 1e-6 (1 + |x|)), in order of M3.
std::vector<DrawnRod> equilibria_of(const ProblemSpec& spec, const BoundaryProblem<double>& problem,
                                    std::vector<std::vector<double>> known, int column) {
  ensembles::BasinOptions basin;
  basin.axes = {ensembles::BasinAxis{"M3", -2, 2, 9}, ensembles::BasinAxis{"P", -2, 2, 9}};
  basin.solve.stages = {Stage::Simplex, Stage::Ceres};
  basin.solve.tolerance = 1e-12;
  basin.runner.progress = false;
  for (const ensembles::Equilibrium& e : ensembles::map_basin(spec, basin).equilibria) known.push_back(e.unknowns_double);
  std::vector<std::vector<double>> distinct;
  for (const std::vector<double>& x : known) {
    if (!(std::sqrt(2 * problem.cost(x)) <= 1e-8)) continue;  // not a root (a failed solve)
    const bool seen = std::any_of(distinct.begin(), distinct.end(), [&](const std::vector<double>& y) {
      return std::abs(x[0] - y[0]) <= 1e-6 * (1 + std::abs(y[0])) && std::abs(x[1] - y[1]) <= 1e-6 * (1 + std::abs(y[1]));
    });
    if (!seen) distinct.push_back(x);
  }
  std::sort(distinct.begin(), distinct.end());
  std::vector<DrawnRod> drawn;
  for (const std::vector<double>& x : distinct)
    drawn.push_back({centreline(problem, x, 200),
                     std::string("L = ") + kTable1[column].length + ": (M3, P) = (" + fmt(x[0], "%.4f") + ", " +
                         fmt(x[1], "%.4f") + ")",
                     column});
  return drawn;
}

int run_paper(const PaperCommandOptions& options) {
  nlohmann::ordered_json columns = nlohmann::ordered_json::array();
  std::vector<std::vector<std::string>> rows;  // text table: label, then one cell per L
  const auto row = [&](const std::string& label) -> std::vector<std::string>& {
    for (auto& r : rows)
      if (r[0] == label) return r;
    rows.push_back({label});
    return rows.back();
  };
  std::vector<DrawnRod> curves;
  bool all_converged = true;

  for (const PaperColumn& c : kTable1) {
    const int column_index = static_cast<int>(&c - kTable1);
    const ProblemSpec spec = paper_spec(c);
    const BoundaryProblem<double> problem(spec);
    const std::vector<double> start = problem.start();

    SolveOptions double_options;
    double_options.stages = {Stage::Simplex, Stage::Ceres};
    double_options.tolerance = 1e-12;
    const SolveSummary<double> ours = solve<double>(problem, problem, start, double_options);
    all_converged = all_converged && ours.status == SolveStatus::Converged;

    // 256 bits: simplex, ceres, polish to 1e-70.
    nlohmann::ordered_json mpfr_json;
    std::vector<double> mpfr_unknowns;
    std::string mpfr_m3, mpfr_p, mpfr_status, mpfr_norm, mpfr_evals;
    double mpfr_seconds = 0;
    {
      MpfrPrecisionGuard precision(256);
      const BoundaryProblem<Mpfr> problem_mpfr(spec);
      SolveOptions mpfr_options;
      mpfr_options.stages = {Stage::Simplex, Stage::Ceres, Stage::Polish};
      mpfr_options.tolerance = 1e-70;
      const SolveSummary<Mpfr> s = solve<Mpfr>(problem_mpfr, problem, problem_mpfr.start(), mpfr_options);
      mpfr_json = summary_json(problem_mpfr, s, problem_mpfr.start());
      for (const Mpfr& v : s.unknowns) mpfr_unknowns.push_back(to_double(v));
      const auto digits = [](const Mpfr& v) { return v.str(30, std::ios_base::scientific); };
      mpfr_m3 = digits(s.unknowns[0]);
      mpfr_p = digits(s.unknowns[1]);
      mpfr_status = to_string(s.status);
      mpfr_norm = fmt(to_double(s.residual_norm), "%.3e");
      mpfr_evals = stage_evaluations(s.stages);
      mpfr_seconds = s.seconds;
      mpfr_json["difference_from_double"] = distance(mpfr_unknowns, ours.unknowns);
    }

    // The paper's printed end value: is it a root? And the root nearest to it.
    const std::vector<double> printed{std::stod(c.end_m3), std::stod(c.end_p)};
    const double printed_norm = std::sqrt(2 * problem.cost(printed));
    SolveOptions polish_options;
    polish_options.stages = {Stage::Ceres, Stage::Polish};
    polish_options.tolerance = 1e-12;
    const SolveSummary<double> nearest = solve<double>(problem, problem, printed, polish_options);
    const double nearest_distance = distance(nearest.unknowns, printed);

    // The shooting baseline from our solutions (Ceres only, rk8pd at 1e-12).
    SolveOptions shooting_options;
    shooting_options.stages = {Stage::Ceres};
    shooting_options.tolerance = 1e-12;
    Rk8pdOptions ivp;
    ivp.rel_tol = 1e-12;
    const SolveSummary<double> shoot = solve_by_shooting(problem, ours.unknowns, shooting_options, ivp);
    const SolveSummary<double> shoot_mpfr = solve_by_shooting(problem, mpfr_unknowns, shooting_options, ivp);
    const double shoot_diff = distance(shoot.unknowns, ours.unknowns);
    const double shoot_mpfr_diff = distance(shoot_mpfr.unknowns, mpfr_unknowns);

    for (DrawnRod& rod : equilibria_of(spec, problem, {ours.unknowns, nearest.unknowns}, column_index))
      curves.push_back(std::move(rod));

    nlohmann::ordered_json column{
        {"L", c.length_value},
        {"start", {{"M3", start[0]}, {"P", start[1]}}},
        {"cost_at_start_with_P_negated", problem.cost({start[0], -start[1]})},
        {"paper", {{"cost_at_start", c.start_cost},
                   {"end", {{"M3", std::stod(c.end_m3)}, {"P", std::stod(c.end_p)}}},
                   {"evaluations", c.evaluations},
                   {"seconds", c.seconds}}},
        {"double", summary_json(problem, ours, start)},
        {"mpfr256", mpfr_json},
        {"paper_end", {{"residual_norm", printed_norm},
                       {"nearest_root", {{"status", to_string(nearest.status)},
                                         {"M3", nearest.unknowns[0]},
                                         {"P", nearest.unknowns[1]},
                                         {"residual_norm", nearest.residual_norm},
                                         {"distance", nearest_distance}}}}},
        {"shooting", {{"double", {{"status", to_string(shoot.status)},
                                  {"unknowns", {{"M3", shoot.unknowns[0]}, {"P", shoot.unknowns[1]}}},
                                  {"residual_norm", shoot.residual_norm},
                                  {"difference", shoot_diff}}},
                      {"mpfr256", {{"status", to_string(shoot_mpfr.status)},
                                   {"unknowns", {{"M3", shoot_mpfr.unknowns[0]}, {"P", shoot_mpfr.unknowns[1]}}},
                                   {"residual_norm", shoot_mpfr.residual_norm},
                                   {"difference", shoot_mpfr_diff}}}}}};
    columns.push_back(column);

    row("L (cm)").push_back(c.length);
    row("start (M3, P)").push_back(std::string("(") + c.start_m3 + ", " + c.start_p + ")");
    row("f at start: paper").push_back(fmt(c.start_cost, "%.4g"));
    row("f at start: ours").push_back(fmt(problem.cost(start), "%.4g"));
    // The printed f at the starts of L = 20, 30 is ours at (M3, -P): a sign slip in the table.
    row("f at (M3, -P): ours").push_back(fmt(problem.cost({start[0], -start[1]}), "%.4g"));
    row("end (M3, P): paper").push_back(std::string("(") + c.end_m3 + ", " + c.end_p + ")");
    row("end (M3, P): double").push_back("(" + fmt(ours.unknowns[0], "%.8f") + ", " + fmt(ours.unknowns[1], "%.8f") + ")");
    row("f at end: double").push_back(fmt(to_double(ours.cost), "%.2e"));
    row("status: double").push_back(to_string(ours.status));
    row("evaluations: paper").push_back(std::to_string(c.evaluations));
    row("evaluations: double").push_back(stage_evaluations(ours.stages));
    row("seconds: paper").push_back(fmt(c.seconds, "%.1f"));
    row("seconds: double").push_back(fmt(ours.seconds, "%.4f"));
    row("M3: 256 bits").push_back(mpfr_m3);
    row("P: 256 bits").push_back(mpfr_p);
    row("|r|: 256 bits").push_back(mpfr_norm);
    row("status: 256 bits").push_back(mpfr_status);
    row("evaluations: 256 bits").push_back(mpfr_evals);
    row("seconds: 256 bits").push_back(fmt(mpfr_seconds, "%.4f"));
    row("|x256 - xdouble|").push_back(fmt(distance(mpfr_unknowns, ours.unknowns), "%.2e"));
    row("|r| at paper's end").push_back(fmt(printed_norm, "%.3e"));
    row("root nearest paper's end").push_back("(" + fmt(nearest.unknowns[0], "%.8f") + ", " +
                                              fmt(nearest.unknowns[1], "%.8f") + ")");
    row("  its distance, |r|").push_back(fmt(nearest_distance, "%.2e") + ", " + fmt(nearest.residual_norm, "%.1e"));
    row("shooting: |dx| from double").push_back(fmt(shoot_diff, "%.2e") + " (" + to_string(shoot.status) + ")");
    row("shooting: |dx| from 256 bits").push_back(fmt(shoot_mpfr_diff, "%.2e") + " (" + to_string(shoot_mpfr.status) + ")");
  }

  // The figure: the two coordinate axes with the largest spread of all points.
  const std::filesystem::path dir(options.out);
  std::filesystem::create_directories(dir);
  double mean[3] = {0, 0, 0}, var[3] = {0, 0, 0};
  std::size_t count = 0;
  for (const auto& c : curves)
    for (const auto& p : c.points) {
      for (int k = 0; k < 3; ++k) mean[k] += p[k];
      ++count;
    }
  for (double& m : mean) m /= std::max<std::size_t>(count, 1);
  for (const auto& c : curves)
    for (const auto& p : c.points)
      for (int k = 0; k < 3; ++k) var[k] += (p[k] - mean[k]) * (p[k] - mean[k]);
  int smallest = 0;
  for (int k = 1; k < 3; ++k)
    if (var[k] < var[smallest]) smallest = k;
  const int ax = smallest == 0 ? 1 : 0, ay = smallest == 2 ? 1 : 2;
  const char* names[3] = {"x", "y", "z"};
  std::vector<plot::Curve> plotted;
  // One colour per L (red, green, blue), one line style per equilibrium of that L.
  static const int kColumnColours[] = {1, 3, 9};
  std::vector<int> per_column(std::size(kTable1), 0);
  for (const DrawnRod& rod : curves) {
    plot::Curve curve;
    for (const auto& p : rod.points) {
      curve.x.push_back(p[ax]);
      curve.y.push_back(p[ay]);
    }
    curve.label = rod.label;
    curve.colour = kColumnColours[rod.column];
    curve.style = 1 + per_column[static_cast<std::size_t>(rod.column)]++ % 8;
    plotted.push_back(curve);
  }
  plot::PlotOptions plot_options;
  plot_options.title = "Shu & Weber Fig. 2: every equilibrium found for each L";
  plot_options.legend_outside = true;
  plot_options.width = 1100, plot_options.height = 700;
  plot_options.x_label = std::string(names[ax]) + " (cm)";
  plot_options.y_label = std::string(names[ay]) + " (cm)";
  const std::string png = (dir / "paper_rods.png").string();
  plot::plot_curves(plotted, plot_options, png);

  if (options.json) {
    nlohmann::ordered_json result{{"status", all_converged ? "ok" : "not-converged"},
                                  {"columns", columns},
                                  {"figure", png}};
    std::cout << result.dump(2) << '\n';
  } else {
    std::size_t label_width = 0;
    std::vector<std::size_t> widths(4, 0);
    for (const auto& r : rows)
      for (std::size_t i = 0; i < r.size(); ++i) widths[i] = std::max(widths[i], r[i].size());
    label_width = widths[0];
    std::cout << "Shu & Weber Table 1 (human hair, clamped-loaded): the paper's printed values beside ours\n";
    for (const auto& r : rows) {
      std::string line = r[0] + std::string(label_width - r[0].size(), ' ');
      for (std::size_t i = 1; i < r.size(); ++i) line += "  " + r[i] + std::string(widths[i] - r[i].size(), ' ');
      std::cout << line << '\n';
    }
    std::cout << "figure: " << png << '\n';
  }
  return all_converged ? int{kExitSuccess} : int{kExitNotConverged};
}

}  // namespace

Command add_paper_command(CLI::App& app) {
  auto options = std::make_shared<PaperCommandOptions>();
  CLI::App* command = app.add_subcommand("paper", "the paper's example (Table 1) beside the paper's printed values");
  add_json_flag(*command, options->json);
  command->add_option("--out", options->out, "directory for paper_rods.png")->capture_default_str();
  return {command, [options] { return run_reporting_errors(options->json, [&] { return run_paper(*options); }); }};
}

}  // namespace kirchhoff::cli
