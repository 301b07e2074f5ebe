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
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "ensembles/basin.hpp"
#include "formats/plot_rods.hpp"
#include "formats/solve_json.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/solver.hpp"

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

/// The 256-bit solve of a column (simplex, ceres, polish to 1e-70) as reported.
struct Mpfr256Solve {
  nlohmann::ordered_json json;          ///< summary_json, with "difference_from_double"
  std::vector<double> unknowns;         ///< rounded to double
  std::string m3, p;                    ///< 30 significant digits
  std::string status, residual_norm, evaluations;
  double seconds = 0;
};

Mpfr256Solve solve_at_256_bits(const ProblemSpec& spec, const BoundaryProblem<double>& problem,
                               const std::vector<double>& ours) {
  Mpfr256Solve out;
  MpfrPrecisionGuard precision(256);
  const BoundaryProblem<Mpfr> problem_mpfr(spec);
  SolveOptions mpfr_options;
  mpfr_options.stages = {Stage::Simplex, Stage::Ceres, Stage::Polish};
  mpfr_options.tolerance = 1e-70;
  const SolveSummary<Mpfr> s = solve<Mpfr>(problem_mpfr, problem, problem_mpfr.start(), mpfr_options);
  out.json = summary_json(problem_mpfr, s, problem_mpfr.start());
  for (const Mpfr& v : s.unknowns) out.unknowns.push_back(to_double(v));
  const auto digits = [](const Mpfr& v) { return v.str(30, std::ios_base::scientific); };
  out.m3 = digits(s.unknowns[0]);
  out.p = digits(s.unknowns[1]);
  out.status = to_string(s.status);
  out.residual_norm = fmt(to_double(s.residual_norm), "%.3e");
  out.evaluations = stage_evaluations(s.stages);
  out.seconds = s.seconds;
  out.json["difference_from_double"] = distance(out.unknowns, ours);
  return out;
}

/// Everything computed for one column of Table 1.
struct ColumnSolves {
  std::vector<double> start;        ///< the paper's start
  SolveSummary<double> ours;        ///< simplex, ceres to 1e-12 in double
  Mpfr256Solve mpfr;                ///< at 256 bits
  double printed_norm = 0;          ///< |r| at the paper's printed end value
  SolveSummary<double> nearest;     ///< the root nearest to it (ceres, polish from it)
  double nearest_distance = 0;      ///< |nearest - printed|
  SolveSummary<double> shoot;       ///< the shooting baseline from ours
  SolveSummary<double> shoot_mpfr;  ///< the shooting baseline from the 256-bit root
  double shoot_diff = 0, shoot_mpfr_diff = 0;  ///< |shooting - its start|
};

ColumnSolves solve_column(const PaperColumn& c, const ProblemSpec& spec, const BoundaryProblem<double>& problem) {
  ColumnSolves r;
  r.start = problem.start();
  SolveOptions double_options;
  double_options.stages = {Stage::Simplex, Stage::Ceres};
  double_options.tolerance = 1e-12;
  r.ours = solve(problem, r.start, double_options);
  r.mpfr = solve_at_256_bits(spec, problem, r.ours.unknowns);

  // The paper's printed end value: is it a root? And the root nearest to it.
  const std::vector<double> printed{std::stod(c.end_m3), std::stod(c.end_p)};
  r.printed_norm = std::sqrt(2 * problem.cost(printed));
  SolveOptions polish_options;
  polish_options.stages = {Stage::Ceres, Stage::Polish};
  polish_options.tolerance = 1e-12;
  r.nearest = solve(problem, printed, polish_options);
  r.nearest_distance = distance(r.nearest.unknowns, printed);

  // The shooting baseline from our solutions (Ceres only, rk8pd at 1e-12).
  SolveOptions shooting_options;
  shooting_options.stages = {Stage::Ceres};
  shooting_options.tolerance = 1e-12;
  Rk8pdOptions ivp;
  ivp.rel_tol = 1e-12;
  r.shoot = solve_by_shooting(problem, r.ours.unknowns, shooting_options, ivp);
  r.shoot_mpfr = solve_by_shooting(problem, r.mpfr.unknowns, shooting_options, ivp);
  r.shoot_diff = distance(r.shoot.unknowns, r.ours.unknowns);
  r.shoot_mpfr_diff = distance(r.shoot_mpfr.unknowns, r.mpfr.unknowns);
  return r;
}

/// A shooting solve beside the root it started from.
nlohmann::ordered_json shooting_json(const SolveSummary<double>& shoot, double difference) {
  return {{"status", to_string(shoot.status)},
          {"unknowns", {{"M3", shoot.unknowns[0]}, {"P", shoot.unknowns[1]}}},
          {"residual_norm", shoot.residual_norm},
          {"difference", difference}};
}

nlohmann::ordered_json column_json(const PaperColumn& c, const BoundaryProblem<double>& problem, const ColumnSolves& r) {
  return {{"L", c.length_value},
          {"start", {{"M3", r.start[0]}, {"P", r.start[1]}}},
          {"cost_at_start_with_P_negated", problem.cost({r.start[0], -r.start[1]})},
          {"paper", {{"cost_at_start", c.start_cost},
                     {"end", {{"M3", std::stod(c.end_m3)}, {"P", std::stod(c.end_p)}}},
                     {"evaluations", c.evaluations},
                     {"seconds", c.seconds}}},
          {"double", summary_json(problem, r.ours, r.start)},
          {"mpfr256", r.mpfr.json},
          {"paper_end", {{"residual_norm", r.printed_norm},
                         {"nearest_root", {{"status", to_string(r.nearest.status)},
                                           {"M3", r.nearest.unknowns[0]},
                                           {"P", r.nearest.unknowns[1]},
                                           {"residual_norm", r.nearest.residual_norm},
                                           {"distance", r.nearest_distance}}}}},
          {"shooting", {{"double", shooting_json(r.shoot, r.shoot_diff)},
                        {"mpfr256", shooting_json(r.shoot_mpfr, r.shoot_mpfr_diff)}}}};
}

/// The text table: one row per label (in order of first use), one cell per L.
class TextTable {
 public:
  /// The row of `label`, added at the end if new.
  std::vector<std::string>& row(const std::string& label) {
    for (auto& r : rows_)
      if (r[0] == label) return r;
    rows_.push_back({label});
    return rows_.back();
  }
  /// The heading, then the rows with each column padded to its widest cell.
  void print(std::ostream& out) const {
    std::vector<std::size_t> widths(4, 0);
    for (const auto& r : rows_)
      for (std::size_t i = 0; i < r.size(); ++i) widths[i] = std::max(widths[i], r[i].size());
    const std::size_t label_width = widths[0];
    out << "Shu & Weber Table 1 (human hair, clamped-loaded): the paper's printed values beside ours\n";
    for (const auto& r : rows_) {
      std::string line = r[0] + std::string(label_width - r[0].size(), ' ');
      for (std::size_t i = 1; i < r.size(); ++i) line += "  " + r[i] + std::string(widths[i] - r[i].size(), ' ');
      out << line << '\n';
    }
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

void add_column_rows(TextTable& table, const PaperColumn& c, const BoundaryProblem<double>& problem,
                     const ColumnSolves& r) {
  const SolveSummary<double>& ours = r.ours;
  table.row("L (cm)").push_back(c.length);
  table.row("start (M3, P)").push_back(std::string("(") + c.start_m3 + ", " + c.start_p + ")");
  table.row("f at start: paper").push_back(fmt(c.start_cost, "%.4g"));
  table.row("f at start: ours").push_back(fmt(problem.cost(r.start), "%.4g"));
  // The printed f at the starts of L = 20, 30 is ours at (M3, -P): a sign slip in the table.
  table.row("f at (M3, -P): ours").push_back(fmt(problem.cost({r.start[0], -r.start[1]}), "%.4g"));
  table.row("end (M3, P): paper").push_back(std::string("(") + c.end_m3 + ", " + c.end_p + ")");
  table.row("end (M3, P): double").push_back("(" + fmt(ours.unknowns[0], "%.8f") + ", " + fmt(ours.unknowns[1], "%.8f") + ")");
  table.row("f at end: double").push_back(fmt(to_double(ours.cost), "%.2e"));
  table.row("status: double").push_back(to_string(ours.status));
  table.row("evaluations: paper").push_back(std::to_string(c.evaluations));
  table.row("evaluations: double").push_back(stage_evaluations(ours.stages));
  table.row("seconds: paper").push_back(fmt(c.seconds, "%.1f"));
  table.row("seconds: double").push_back(fmt(ours.seconds, "%.4f"));
  table.row("M3: 256 bits").push_back(r.mpfr.m3);
  table.row("P: 256 bits").push_back(r.mpfr.p);
  table.row("|r|: 256 bits").push_back(r.mpfr.residual_norm);
  table.row("status: 256 bits").push_back(r.mpfr.status);
  table.row("evaluations: 256 bits").push_back(r.mpfr.evaluations);
  table.row("seconds: 256 bits").push_back(fmt(r.mpfr.seconds, "%.4f"));
  table.row("|x256 - xdouble|").push_back(fmt(distance(r.mpfr.unknowns, ours.unknowns), "%.2e"));
  table.row("|r| at paper's end").push_back(fmt(r.printed_norm, "%.3e"));
  table.row("root nearest paper's end").push_back("(" + fmt(r.nearest.unknowns[0], "%.8f") + ", " +
                                                  fmt(r.nearest.unknowns[1], "%.8f") + ")");
  table.row("  its distance, |r|").push_back(fmt(r.nearest_distance, "%.2e") + ", " + fmt(r.nearest.residual_norm, "%.1e"));
  table.row("shooting: |dx| from double").push_back(fmt(r.shoot_diff, "%.2e") + " (" + to_string(r.shoot.status) + ")");
  table.row("shooting: |dx| from 256 bits").push_back(fmt(r.shoot_mpfr_diff, "%.2e") + " (" +
                                                      to_string(r.shoot_mpfr.status) + ")");
}

/// The coordinate axes (x 0, y 1, z 2) of the figure: the two with the largest spread of all points.
std::pair<int, int> widest_axes(const std::vector<DrawnRod>& curves) {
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
  return {smallest == 0 ? 1 : 0, smallest == 2 ? 1 : 2};
}

/// Draws the equilibria into DIR/paper_rods.png (DIR created); returns its path.
std::string draw_figure(const std::vector<DrawnRod>& curves, const std::string& out) {
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  const auto [ax, ay] = widest_axes(curves);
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
  return png;
}

int run_paper(const PaperCommandOptions& options) {
  nlohmann::ordered_json columns = nlohmann::ordered_json::array();
  TextTable table;
  std::vector<DrawnRod> curves;
  bool all_converged = true;
  for (const PaperColumn& c : kTable1) {
    const int column_index = static_cast<int>(&c - kTable1);
    const ProblemSpec spec = paper_spec(c);
    const BoundaryProblem<double> problem(spec);
    const ColumnSolves r = solve_column(c, spec, problem);
    all_converged = all_converged && r.ours.status == SolveStatus::Converged;
    for (DrawnRod& rod : equilibria_of(spec, problem, {r.ours.unknowns, r.nearest.unknowns}, column_index))
      curves.push_back(std::move(rod));
    columns.push_back(column_json(c, problem, r));
    add_column_rows(table, c, problem, r);
  }
  const std::string png = draw_figure(curves, options.out);
  if (options.json) {
    nlohmann::ordered_json result{{"status", all_converged ? "ok" : "not-converged"},
                                  {"columns", columns},
                                  {"figure", png}};
    std::cout << result.dump(2) << '\n';
  } else {
    table.print(std::cout);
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
