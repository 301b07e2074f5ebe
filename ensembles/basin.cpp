// Basins of convergence (basin.hpp).
#include "ensembles/basin.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ensembles/continuation.hpp"
#include "ensembles/output_file.hpp"
#include "formats/plot_map.hpp"
#include "formats/plot_rods.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/scalar_dispatch.hpp"
#include "table_text.hpp"

namespace kirchhoff::ensembles {

namespace {

using Json = nlohmann::ordered_json;

int unknown_index(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

double finite_or_nan(double x) { return std::isfinite(x) ? x : std::numeric_limits<double>::quiet_NaN(); }

/// Decimal texts read back as doubles.
std::vector<double> parse_doubles(const std::vector<std::string>& decimals) {
  std::vector<double> out;
  for (const std::string& d : decimals) out.push_back(std::stod(d));
  return out;
}

/// One start solved at the working precision: the task of the runner. Its record is one JSON line.
std::string solve_start(const ProblemSpec& spec, const BasinOptions& options, std::size_t index) {
  const std::size_t columns = static_cast<std::size_t>(options.axes[1].points);
  const double first = options.axes[0].value(static_cast<int>(index / columns));
  const double second = options.axes[1].value(static_cast<int>(index % columns));
  return with_scalar_for_bits(options.precision_bits, [&]<class T>() {
    const BoundaryProblem<T> problem(spec);
    // In double the solver's double problem is this one (built once per start, not twice).
    std::optional<BoundaryProblem<double>> in_double;
    if constexpr (!std::is_same_v<T, double>) in_double.emplace(spec);
    const BoundaryProblem<double>& problem_double = [&]() -> const BoundaryProblem<double>& {
      if constexpr (std::is_same_v<T, double>) return problem;
      else return *in_double;
    }();
    std::vector<T> start = problem.start();
    start[static_cast<std::size_t>(unknown_index(problem.unknown_names(), options.axes[0].unknown))] = T(first);
    start[static_cast<std::size_t>(unknown_index(problem.unknown_names(), options.axes[1].unknown))] = T(second);
    const SolveSummary<T> summary = solve<T>(problem, problem_double, start, options.solve);
    int evaluations = 0;
    for (const StageSummary& stage : summary.stages) evaluations += stage.evaluations;
    const auto decimals = [](const std::vector<T>& x) {
      Json out = Json::array();
      for (const T& v : x) out.push_back(to_decimal_string(v));
      return out;
    };
    // Deflation: more roots from the same start, each found pushed away from those known.
    Json deflated = Json::array();
    SolveOptions deflation = options.solve;
    deflation.stages.clear();
    for (Stage stage : options.solve.stages)
      if (stage == Stage::Simplex || stage == Stage::Ceres) deflation.stages.push_back(stage);
    if (summary.status == SolveStatus::Converged) deflation.deflated_roots.push_back(to_doubles(summary.unknowns));
    for (int k = 0; k < options.deflations && !deflation.stages.empty(); ++k) {
      const SolveSummary<T> more = solve<T>(problem, problem_double, start, deflation);
      if (more.status != SolveStatus::Converged) break;
      deflated.push_back(decimals(more.unknowns));
      deflation.deflated_roots.push_back(to_doubles(more.unknowns));
    }
    return Json{{"status", to_string(summary.status)},
                {"termination", to_string(summary.termination)},
                {"evaluations", evaluations},
                {"residual_norm", number_or_null(to_double(summary.residual_norm))},
                {"unknowns", decimals(summary.unknowns)},
                {"deflated", deflated}}
        .dump();
  });
}

BasinStart start_from_record(const TaskRecord& record, const BasinOptions& options) {
  BasinStart start;
  const std::size_t columns = static_cast<std::size_t>(options.axes[1].points);
  start.start = {options.axes[0].value(static_cast<int>(record.index / columns)),
                 options.axes[1].value(static_cast<int>(record.index % columns))};
  start.state = record.state;
  start.seconds = record.seconds;
  start.residual_norm = std::numeric_limits<double>::quiet_NaN();
  if (record.state == TaskState::Failed) start.error = record.text;
  if (record.state != TaskState::Done) return start;
  const Json line = Json::parse(record.text);
  start.status = status_from_string(line.at("status").get<std::string>());
  start.termination = termination_from_string(line.at("termination").get<std::string>());
  start.evaluations = line.at("evaluations").get<int>();
  if (!line.at("residual_norm").is_null()) start.residual_norm = line.at("residual_norm").get<double>();
  for (const Json& x : line.at("unknowns")) start.unknowns.push_back(x.get<std::string>());
  for (const Json& root : line.at("deflated")) start.deflated_roots.push_back(root.get<std::vector<std::string>>());
  return start;
}

bool same_unknowns(const std::vector<double>& a, const std::vector<double>& b, double tolerance) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= tolerance * (1 + std::abs(b[i])))) return false;
  return true;
}

double largest_distance(const std::vector<std::array<double, 3>>& a, const std::vector<std::array<double, 3>>& b) {
  double largest = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    largest = std::max(largest, std::hypot(a[i][0] - b[i][0], a[i][1] - b[i][1], a[i][2] - b[i][2]));
  return largest;
}

/// Converged results with the same unknowns, before they become an Equilibrium.
struct Group {
  std::vector<std::size_t> members;     ///< starts whose solve reached it, increasing
  std::vector<std::string> unknowns;    ///< the representative: the smallest residual
  double residual_norm = std::numeric_limits<double>::infinity();
  int deflation_finds = 0;
  int branch_finds = 0;
  Equilibrium equilibrium;
};

/// The group of `unknowns` (added when new).
Group& group_of(std::vector<Group>& groups, const std::vector<std::string>& unknowns, double tolerance) {
  const std::vector<double> x = parse_doubles(unknowns);
  auto it = std::find_if(groups.begin(), groups.end(),
                         [&](const Group& g) { return same_unknowns(x, parse_doubles(g.unknowns), tolerance); });
  if (it != groups.end()) return *it;
  Group& added = groups.emplace_back();
  added.unknowns = unknowns;
  return added;
}

/// At most this many equilibria have their branch traced (BasinOptions::branches): crossings
/// found on a branch are traced in turn, and a problem with a root on every branch must end.
constexpr std::size_t kMostTracedBranches = 64;

/// BasinOptions::branches: each group's branch in the length, from L to L / 4; every converged
/// row at exactly L past the start (the requested value, met again after a fold) joins its group
/// or makes one, traced in turn. A branch that cannot be traced is skipped (the map goes on).
/// False when SIGINT stopped it (the branch being traced ends there, and no other is begun).
bool add_branch_crossings(const ProblemSpec& spec, const BasinOptions& options,
                          const std::vector<std::string>& names, std::vector<Group>& groups) {
  const InterruptScope interrupt;  // inside map_basin's: a SIGINT since the grid or in a branch ends it
  BranchOptions branch;
  branch.parameter = parse_branch_parameter("length");
  branch.to = Decimal(spec.rod.length.value / 4);
  branch.at = {spec.rod.length};
  branch.precision_bits = options.precision_bits;
  branch.solve = options.solve;
  branch.solve.stages = {Stage::Polish};  // the start is a root already
  for (std::size_t i = 0; i < groups.size() && i < kMostTracedBranches; ++i) {
    if (interrupt.requested()) return false;
    ProblemSpec from = spec;
    from.start.clear();
    for (std::size_t k = 0; k < names.size(); ++k)
      from.start[names[k]] = Decimal(groups[i].unknowns[k], std::stod(groups[i].unknowns[k]));
    std::vector<std::vector<std::string>> crossings;
    try {
      for (const BranchPoint& p : trace_branch(from, branch).points)
        if (p.kind == BranchPointKind::At && p.status == SolveStatus::Converged) crossings.push_back(p.unknowns);
    } catch (const std::exception&) {
      continue;
    }
    if (interrupt.requested()) return false;  // the branch was cut short: its crossings are not all there
    for (const std::vector<std::string>& x : crossings) ++group_of(groups, x, options.same_unknowns).branch_finds;
  }
  return true;
}

}  // namespace

Equilibrium describe_equilibrium(const ProblemSpec& spec, const BasinOptions& options,
                                 const std::vector<std::string>& start) {
  Equilibrium e;
  SolveOptions polish = options.solve;
  polish.stages = {Stage::Polish};
  with_scalar_for_bits(options.precision_bits, [&]<class T>() {
    const BoundaryProblem<T> problem(spec);
    const BoundaryProblem<double> problem_double(spec);
    std::vector<T> x;
    for (const std::string& d : start) x.push_back(to_scalar<T>(Decimal(d, std::stod(d))));
    const SolveSummary<T> polished = solve<T>(problem, problem_double, x, polish);
    // The polish never makes it worse: keep the start when it could not improve on it.
    const bool improved = polished.status != SolveStatus::Failed;
    e.unknowns.clear();
    for (const T& u : improved ? polished.unknowns : x) e.unknowns.push_back(to_decimal_string(u));
    e.residual_norm = improved ? finite_or_nan(to_double(polished.residual_norm)) : std::nan("");
  });
  e.unknowns_double = parse_doubles(e.unknowns);
  const BoundaryProblem<double> problem(spec);
  const auto integrals = problem.integrals(e.unknowns_double);
  e.F = integrals.F, e.Mz = integrals.Mz, e.M3 = integrals.M3, e.H = integrals.H;
  // Energy by Simpson's rule on 512 steps; curvature and centreline from the same samples.
  constexpr int kSteps = 512;
  const std::vector<RodSample<double>> samples = problem.samples(e.unknowns_double, kSteps);
  const double b = problem.twist_ratio();
  const double h = problem.problem().rod.length / kSteps;
  double energy = 0;
  for (int i = 0; i <= kSteps; ++i) {
    const Vec3<double>& k = samples[static_cast<std::size_t>(i)].kappa;
    const double density = 0.5 * (k[0] * k[0] + k[1] * k[1] + b * k[2] * k[2]);
    energy += density * (i == 0 || i == kSteps ? 1 : i % 2 == 1 ? 4 : 2);
    e.max_curvature = std::max(e.max_curvature, std::hypot(k[0], k[1]));
    if (i % 8 == 0) {
      const Vec3<double>& p = samples[static_cast<std::size_t>(i)].position;
      e.centreline.push_back({p[0], p[1], p[2]});
    }
  }
  e.energy = energy * h / 3;
  try {
    const std::vector<double> r = shooting_residual(problem, e.unknowns_double);
    e.shooting_residual_norm = std::sqrt(std::inner_product(r.begin(), r.end(), r.begin(), 0.0));
  } catch (const std::exception&) {
    e.shooting_residual_norm = std::numeric_limits<double>::infinity();
  }
  e.checked_by_shooting = e.shooting_residual_norm < options.shooting_tolerance;
  return e;
}

namespace {

/// Groups the converged starts into equilibria with ids in lexicographic order of the unknowns;
/// branches_complete false when SIGINT stopped the branches (BasinOptions::branches).
std::vector<Equilibrium> find_equilibria(const ProblemSpec& spec, const BasinOptions& options,
                                         std::vector<BasinStart>& starts, bool& branches_complete) {
  std::vector<Group> groups;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const BasinStart& s = starts[i];
    if (s.state != TaskState::Done || s.status != SolveStatus::Converged) continue;
    Group& g = group_of(groups, s.unknowns, options.same_unknowns);
    g.members.push_back(i);
    if (s.residual_norm < g.residual_norm) g.unknowns = s.unknowns, g.residual_norm = s.residual_norm;
  }
  for (const BasinStart& s : starts)
    for (const std::vector<std::string>& root : s.deflated_roots) ++group_of(groups, root, options.same_unknowns).deflation_finds;
  if (options.branches) {  // not after an interrupted grid: Ctrl-C there means stop now
    const bool grid_complete =
        std::none_of(starts.begin(), starts.end(), [](const BasinStart& s) { return s.state == TaskState::NotRun; });
    branches_complete =
        grid_complete && add_branch_crossings(spec, options, BoundaryProblem<double>(spec).unknown_names(), groups);
  }
  for (Group& g : groups) g.equilibrium = describe_equilibrium(spec, options, g.unknowns);
  // The same shape reached with other unknowns (a family, a symmetry): one equilibrium.
  const double length = spec.rod.length.value;
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = groups.size(); b-- > a + 1;)
      if (largest_distance(groups[a].equilibrium.centreline, groups[b].equilibrium.centreline) <=
          options.same_shape * length) {
        groups[a].members.insert(groups[a].members.end(), groups[b].members.begin(), groups[b].members.end());
        groups[a].deflation_finds += groups[b].deflation_finds;
        groups[a].branch_finds += groups[b].branch_finds;
        groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(b));
      }
  std::sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
    return a.equilibrium.unknowns_double < b.equilibrium.unknowns_double;
  });
  std::vector<Equilibrium> equilibria;
  for (std::size_t id = 0; id < groups.size(); ++id) {
    Equilibrium e = std::move(groups[id].equilibrium);
    e.id = static_cast<int>(id);
    e.starts = static_cast<int>(groups[id].members.size());
    double evaluations = 0;
    for (std::size_t i : groups[id].members) {
      starts[i].equilibrium = e.id;
      evaluations += starts[i].evaluations;
    }
    e.deflation_finds = groups[id].deflation_finds;
    e.branch_finds = groups[id].branch_finds;
    e.share = static_cast<double>(e.starts) / static_cast<double>(starts.size());
    e.mean_evaluations = e.starts > 0 ? evaluations / e.starts : 0.0;
    equilibria.push_back(std::move(e));
  }
  return equilibria;
}

}  // namespace

void validate_basin(const ProblemSpec& spec, const BasinOptions& options) {
  const BoundaryProblem<double> problem(spec);
  const std::vector<std::string>& names = problem.unknown_names();
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  for (const BasinAxis& axis : options.axes) {
    if (unknown_index(names, axis.unknown) < 0)
      throw InvalidInput("--vary", "'" + axis.unknown + "' is not an unknown of this problem (" + known + ")");
    if (!std::isfinite(axis.from) || !std::isfinite(axis.to))
      throw InvalidInput("--vary", "the range of " + axis.unknown + " must be finite");
    if (axis.points < 1 || axis.points > 4096)
      throw InvalidInput("--grid", "each side must have 1 to 4096 points, got " + std::to_string(axis.points));
  }
  if (options.axes[0].unknown == options.axes[1].unknown)
    throw InvalidInput("--vary", "the two varied unknowns must differ, got " + options.axes[0].unknown + " twice");
  options.solve.validate();
}

BasinMap map_basin(const ProblemSpec& spec, const BasinOptions& options) {
  validate_basin(spec, options);
  // One scope over the grid and the branches: a SIGINT between them (or in either) stops the map
  // at the next start or branch, never kills it.
  const InterruptScope interrupt;
  const auto t0 = std::chrono::steady_clock::now();
  BasinMap map;
  map.axes = options.axes;
  map.precision_bits = options.precision_bits;
  map.unknown_names = BoundaryProblem<double>(spec).unknown_names();
  const std::size_t n = static_cast<std::size_t>(options.axes[0].points) * options.axes[1].points;
  const std::vector<TaskRecord> records =
      run(n, [&](std::size_t index) { return solve_start(spec, options, index); }, options.runner);
  if (!is_root_rank()) return map;
  for (const TaskRecord& record : records) {
    map.starts.push_back(start_from_record(record, options));
    if (record.state == TaskState::Failed) ++map.failed_tasks;
    if (record.state == TaskState::NotRun) ++map.not_run;
  }
  map.equilibria = find_equilibria(spec, options, map.starts, map.branches_complete);
  for (const BasinStart& s : map.starts) map.converged += s.equilibrium >= 0 ? 1 : 0;
  map.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

namespace {

void write_starts_csv(const BasinMap& map, const std::string& path) {
  std::ostringstream csv;
  csv << "index," << map.axes[0].unknown << ',' << map.axes[1].unknown
      << ",status,termination,equilibrium,evaluations,residual_norm,seconds";
  for (const std::string& name : map.unknown_names) csv << ',' << name << "_result";
  csv << ",error\n";
  for (std::size_t i = 0; i < map.starts.size(); ++i) {
    const BasinStart& s = map.starts[i];
    const bool done = s.state == TaskState::Done;
    csv << i << ',' << csv_number(s.start[0]) << ',' << csv_number(s.start[1]) << ','
        << (done ? to_string(s.status) : to_string(s.state)) << ',' << (done ? to_string(s.termination) : "") << ','
        << (s.equilibrium >= 0 ? std::to_string(s.equilibrium) : "") << ',' << s.evaluations << ','
        << csv_number(s.residual_norm) << ',' << csv_number(s.seconds);
    for (std::size_t k = 0; k < map.unknown_names.size(); ++k) csv << ',' << (k < s.unknowns.size() ? s.unknowns[k] : "");
    csv << ',' << (s.error.empty() ? "" : csv_quoted(s.error)) << '\n';
  }
  write_file_atomically(path, csv.str());
}

void write_equilibria_json(const BasinMap& map, const std::string& path) {
  Json vary = Json::array();
  for (const BasinAxis& a : map.axes)
    vary.push_back({{"unknown", a.unknown}, {"from", a.from}, {"to", a.to}, {"points", a.points}});
  Json equilibria = Json::array();
  for (const Equilibrium& e : map.equilibria) {
    Json unknowns = Json::object(), decimal = Json::object();
    for (std::size_t k = 0; k < map.unknown_names.size(); ++k) {
      unknowns[map.unknown_names[k]] = e.unknowns_double[k];
      decimal[map.unknown_names[k]] = e.unknowns[k];
    }
    Json item{{"id", e.id},
              {"unknowns", unknowns},
              {"share", e.share},
              {"starts", e.starts},
              {"deflation_finds", e.deflation_finds},
              {"branch_finds", e.branch_finds},
              {"mean_evaluations", e.mean_evaluations},
              {"residual_norm", number_or_null(e.residual_norm)},
              {"shooting_residual_norm", number_or_null(e.shooting_residual_norm)},
              {"checked_by_shooting", e.checked_by_shooting},
              {"integrals", {{"F", e.F}, {"Mz", e.Mz}, {"M3", e.M3}, {"H", e.H}}},
              {"energy", e.energy},
              {"max_curvature", e.max_curvature}};
    if (map.precision_bits > 53) item["decimal"] = {{"unknowns", decimal}};
    equilibria.push_back(item);
  }
  const Json document{{"precision_bits", map.precision_bits},
                      {"vary", vary},
                      {"starts", map.starts.size()},
                      {"converged", map.converged},
                      {"converged_share", map.starts.empty() ? 0.0 : double(map.converged) / double(map.starts.size())},
                      {"failed_tasks", map.failed_tasks},
                      {"not_run", map.not_run},
                      {"seconds", map.seconds},
                      {"equilibria", equilibria}};
  write_file_atomically(path, document.dump(2) + "\n");
}

void write_basin_png(const BasinMap& map, const std::string& path) {
  plot::CellMap cells;
  cells.columns = map.axes[0].points, cells.rows = map.axes[1].points;
  cells.x_range = {map.axes[0].from, map.axes[0].to};
  cells.y_range = {map.axes[1].from, map.axes[1].to};
  cells.x_label = map.axes[0].unknown, cells.y_label = map.axes[1].unknown;
  std::ostringstream title;
  title << "basins: " << map.converged << " of " << map.starts.size() << " starts converged, "
        << map.equilibria.size() << " equilibria";
  cells.title = title.str();
  // Shade: brighter for fewer evaluations (log scale over the converged starts).
  double fewest = std::numeric_limits<double>::infinity(), most = 0;
  for (const BasinStart& s : map.starts)
    if (s.equilibrium >= 0) fewest = std::min(fewest, double(s.evaluations)), most = std::max(most, double(s.evaluations));
  const double span = std::log(std::max(most, 1.0)) - std::log(std::max(fewest, 1.0));
  for (int i = 0; i < cells.columns; ++i)
    for (int j = 0; j < cells.rows; ++j) {
      const BasinStart& s = map.starts[static_cast<std::size_t>(i) * cells.rows + j];
      cells.category.push_back(s.equilibrium);
      const double t = span > 0 ? (std::log(std::max(double(s.evaluations), 1.0)) - std::log(fewest)) / span : 0;
      cells.shade.push_back(1 - 0.6 * std::clamp(t, 0.0, 1.0));
    }
  for (const Equilibrium& e : map.equilibria) {
    std::ostringstream label;
    label.precision(5);
    label << '#' << e.id << " (";
    for (std::size_t k = 0; k < e.unknowns_double.size(); ++k) label << (k ? ", " : "") << e.unknowns_double[k];
    label << ") " << static_cast<int>(std::lround(100 * e.share)) << "%";
    cells.legend.push_back(label.str());
  }
  write_file_atomically(path, [&](const std::string& file) { plot::plot_cell_map(cells, file); });
}

void write_gallery_png(const BasinMap& map, const std::string& path) {
  // The projection on the two coordinates in which the equilibria spread most.
  std::array<double, 3> low{}, high{};
  low.fill(std::numeric_limits<double>::infinity());
  high.fill(-std::numeric_limits<double>::infinity());
  for (const Equilibrium& e : map.equilibria)
    for (const auto& p : e.centreline)
      for (int c = 0; c < 3; ++c) low[c] = std::min(low[c], p[c]), high[c] = std::max(high[c], p[c]);
  std::array<int, 3> axes{0, 1, 2};
  std::sort(axes.begin(), axes.end(), [&](int a, int b) { return high[a] - low[a] > high[b] - low[b]; });
  const int u = std::min(axes[0], axes[1]), v = std::max(axes[0], axes[1]);
  const char* names[] = {"X", "Y", "Z"};
  std::vector<plot::Curve> curves;
  for (const Equilibrium& e : map.equilibria) {
    plot::Curve curve;
    for (const auto& p : e.centreline) curve.x.push_back(p[u]), curve.y.push_back(p[v]);
    std::ostringstream label;
    label.precision(3);
    label << '#' << e.id << " energy " << e.energy;
    curve.label = label.str();
    curves.push_back(std::move(curve));
  }
  plot::PlotOptions options;
  options.title = "equilibria found (centrelines)";
  options.x_label = names[u], options.y_label = names[v];
  // Beside the plot: rods drawn to scale are often narrow, and a legend inside hid their tops.
  options.legend_outside = true;
  if (curves.empty()) {
    plot::Curve none;
    none.x = {0}, none.y = {0}, none.label = "no equilibrium found";
    curves.push_back(none);
  }
  write_file_atomically(path, [&](const std::string& file) { plot::plot_curves(curves, options, file); });
}

}  // namespace

void write_basin(const BasinMap& map, const std::string& folder) {
  const std::filesystem::path dir(folder);
  write_starts_csv(map, (dir / "starts.csv").string());
  write_equilibria_json(map, (dir / "equilibria.json").string());
  write_basin_png(map, (dir / "basin.png").string());
  write_gallery_png(map, (dir / "gallery.png").string());
}

}  // namespace kirchhoff::ensembles
