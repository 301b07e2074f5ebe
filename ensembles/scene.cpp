// Scenes of many rods (scene.hpp).
#include "ensembles/scene.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <sstream>
#include <type_traits>

#include "ensembles/output_file.hpp"
#include "formats/plot_3d.hpp"
#include "formats/problem_io.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/scalar_dispatch.hpp"
#include "table_text.hpp"

namespace kirchhoff::ensembles {

using Json = nlohmann::json;

nlohmann::json merge_defaults(const nlohmann::json& defaults, const nlohmann::json& rod) {
  if (!defaults.is_object() || !rod.is_object()) return rod;
  Json merged = rod;
  for (const auto& [key, value] : defaults.items()) {
    const auto it = merged.find(key);
    if (it == merged.end()) {
      merged[key] = value;
    } else if (it->is_object() && value.is_object()) {
      *it = merge_defaults(value, *it);
    }
  }
  return merged;
}

namespace {

/// Whether `path` ("rod.length", "left.d1[2]", "start.M3") names a value inside `node`.
bool holds_path(const Json& node, const std::string& path) {
  const Json* at = &node;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') ++i;
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || !at->is_array()) return false;
      const std::size_t index = std::stoul(path.substr(i + 1, close - i - 1));
      if (index >= at->size()) return false;
      at = &(*at)[index];
      i = close + 1;
    } else {
      const std::size_t end = std::min(path.find('.', i), path.find('[', i));
      const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
      if (!at->is_object() || !at->contains(key)) return false;
      at = &(*at)[key];
      i = end == std::string::npos ? path.size() : end;
    }
  }
  return true;
}

/// The rod's defect under "rods[i]", saying so when the value came from the defaults.
InvalidInput rod_error(const InvalidInput& error, std::size_t index, const Json& rod, const Json& defaults) {
  const std::string prefix = "rods[" + std::to_string(index) + "]";
  const std::string& field = error.field();
  std::string reason = error.what();
  reason.erase(0, field.size() + 2);
  if (field == "file") return InvalidInput(prefix, reason);
  if (!holds_path(rod, field) && holds_path(defaults, field)) reason += " (from defaults)";
  return InvalidInput(prefix + "." + field, reason);
}

SceneOutput read_output(const Json& node) {
  SceneOutput output;
  if (!node.is_object()) throw InvalidInput("output", std::string("expected a JSON object, got ") + node.type_name());
  for (const auto& [key, value] : node.items()) {
    if (key == "samples") {
      if (!value.is_number_integer() || value.get<long long>() < 1 || value.get<long long>() > kMaxSceneSamples)
        throw InvalidInput("output.samples",
                           "expected a whole number from 1 to " + std::to_string(kMaxSceneSamples) + " (intervals per rod)");
      output.samples = value.get<int>();
    } else if (key == "frames") {
      if (!value.is_boolean()) throw InvalidInput("output.frames", "expected true or false");
      output.frames = value.get<bool>();
    } else {
      throw InvalidInput("output." + key, "unknown field");
    }
  }
  return output;
}

}  // namespace

Scene parse_scene(const nlohmann::json& document) {
  if (!document.is_object()) throw InvalidInput("file", "expected a JSON object");
  if (!document.contains("kind")) throw InvalidInput("kind", "missing");
  if (document.at("kind") != "scene") throw InvalidInput("kind", "a scene file has \"kind\": \"scene\"");
  for (const auto& [key, value] : document.items())
    if (key != "kind" && key != "defaults" && key != "rods" && key != "output") throw InvalidInput(key, "unknown field");
  Scene scene;
  const Json defaults = document.value("defaults", Json::object());
  if (!defaults.is_object()) throw InvalidInput("defaults", "expected a JSON object");
  if (document.contains("output")) scene.output = read_output(document.at("output"));
  if (!document.contains("rods")) throw InvalidInput("rods", "missing");
  const Json& rods = document.at("rods");
  if (!rods.is_array() || rods.empty()) throw InvalidInput("rods", "expected a non-empty array of rods");
  const double points = static_cast<double>(rods.size()) * (scene.output.samples + 1);
  if (points > kMaxScenePoints)
    throw InvalidInput("output.samples", "(samples + 1) x " + std::to_string(rods.size()) + " rods = " +
                                             Decimal(points).text + " points, more than a scene holds (" +
                                             Decimal(kMaxScenePoints).text + ")");
  scene.rods.reserve(rods.size());
  for (std::size_t i = 0; i < rods.size(); ++i) {
    const Json& rod = rods[i];
    if (rod.is_object() && rod.contains("solver"))
      throw InvalidInput("rods[" + std::to_string(i) + "].solver",
                         "a rod has no solver of its own: give the scene's in defaults.solver");
    try {
      scene.rods.push_back(io::parse_problem(merge_defaults(defaults, rod)));
    } catch (const InvalidInput& error) {
      throw rod_error(error, i, rod, defaults);
    }
  }
  return scene;
}

Scene read_scene_file(const std::filesystem::path& path) {
  const std::string text = io::read_text_file(path);
  try {
    return parse_scene(io::parse_json_keeping_number_text(text));
  } catch (const InvalidInput& error) {
    if (error.field() != "file") throw;
    std::string reason = error.what();
    reason.erase(0, error.field().size() + 2);
    throw InvalidInput("file", "'" + path.string() + "': " + reason);
  }
}

std::string SceneRod::status_name() const {
  if (state == TaskState::Done) return to_string(status);
  return state == TaskState::Failed ? "failed" : "not-run";
}

namespace {

// --- a rod's record: "status termination evaluations residual_norm points frames x y z ..." ---
// (space separated; numbers in the shortest text that reads back to the same double, so that a
// resumed run writes the same files).

void append_number(std::string& out, double x) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
  out.push_back(' ');
  out.append(buffer, end);
}

/// The record of rod `spec`: solved in its working precision, sampled in double.
std::string solve_rod(const ProblemSpec& spec, const SceneOutput& output) {
  return with_scalar_for_bits(spec.solver.precision_bits, [&]<class T>() {
    const BoundaryProblem<double> problem_double(spec);
    const auto solved = [&](const BoundaryProblem<T>& problem) {
      return solve<T>(problem, problem_double, problem.start(), spec.solver.options);
    };
    SolveSummary<T> summary;
    if constexpr (std::is_same_v<T, double>) {
      summary = solved(problem_double);
    } else {
      summary = solved(BoundaryProblem<T>(spec));
    }
    int evaluations = 0;
    for (const StageSummary& stage : summary.stages) evaluations += stage.evaluations;
    const double residual = to_double(summary.residual_norm);
    std::string record = to_string(summary.status) + " " + to_string(summary.termination) + " " +
                         std::to_string(evaluations);
    append_number(record, std::isfinite(residual) ? residual : std::numeric_limits<double>::quiet_NaN());
    std::vector<RodSample<double>> samples;
    if (summary.status != SolveStatus::Failed) {
      std::vector<double> x;
      for (const T& u : summary.unknowns) x.push_back(to_double(u));
      try {
        samples = problem_double.samples(x, output.samples);
      } catch (const std::exception&) {
        samples.clear();  // no shape: the rod is drawn as its clamp point
      }
    }
    record += " " + std::to_string(samples.size()) + (output.frames ? " 1" : " 0");
    for (const RodSample<double>& p : samples) {
      for (int k = 0; k < 3; ++k) append_number(record, p.position[k]);
      if (output.frames)
        for (const Vec3<double>* d : {&p.d1, &p.d2, &p.d3})
          for (int k = 0; k < 3; ++k) append_number(record, (*d)[k]);
    }
    return record;
  });
}

/// Reads a record back (from this run, another rank or the journal).
SceneRod rod_from_record(const TaskRecord& record, const ProblemSpec& spec) {
  SceneRod rod;
  for (int k = 0; k < 3; ++k) rod.clamp[static_cast<std::size_t>(k)] = spec.left.position[static_cast<std::size_t>(k)].value;
  const double length = spec.rod.length.value;
  rod.state = record.state;
  rod.seconds = record.seconds;
  rod.length = length;
  rod.residual_norm = std::numeric_limits<double>::quiet_NaN();
  if (record.state == TaskState::Failed) rod.error = record.text;
  if (record.state != TaskState::Done) return rod;
  const char* at = record.text.data();
  const char* const end = at + record.text.size();
  const auto word = [&] {
    while (at < end && *at == ' ') ++at;
    const char* begin = at;
    while (at < end && *at != ' ') ++at;
    return std::string(begin, at);
  };
  const auto number = [&] {
    while (at < end && *at == ' ') ++at;
    double x = 0;
    const auto parsed = std::from_chars(at, end, x);
    if (parsed.ec != std::errc()) throw std::runtime_error("scene: a damaged record of rod " + std::to_string(record.index));
    at = parsed.ptr;
    return x;
  };
  rod.status = status_from_string(word());
  rod.termination = termination_from_string(word());
  rod.evaluations = static_cast<int>(number());
  rod.residual_norm = number();
  const auto points = static_cast<std::size_t>(number());
  const bool frames = number() != 0;
  rod.positions.reserve(3 * points);
  for (std::size_t i = 0; i < points; ++i) {
    for (int k = 0; k < 3; ++k) rod.positions.push_back(number());
    if (frames)
      for (int k = 0; k < 9; ++k) rod.frames.push_back(number());
  }
  if (rod.status != SolveStatus::Failed && points == 0) rod.error = "the solved rod cannot be sampled";
  return rod;
}

}  // namespace

SceneResult solve_scene(const Scene& scene, const RunnerOptions& runner) {
  const auto t0 = std::chrono::steady_clock::now();
  SceneResult result;
  result.output = scene.output;
  const std::vector<TaskRecord> records = run(
      scene.rods.size(), [&](std::size_t i) { return solve_rod(scene.rods[i], scene.output); }, runner);
  if (!is_root_rank()) return result;
  for (const TaskRecord& record : records) {
    result.rods.push_back(rod_from_record(record, scene.rods[record.index]));
    const SceneRod& rod = result.rods.back();
    if (rod.state == TaskState::Failed) ++result.failed_tasks;
    if (rod.state == TaskState::NotRun) ++result.not_run;
    if (rod.state == TaskState::Done && rod.status == SolveStatus::Converged) ++result.converged;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

namespace {

/// The status as a number for VTK cell data: 0 converged, 1 not converged, 2 failed, 3 not run.
int status_code(const SceneRod& rod) {
  if (rod.state == TaskState::NotRun) return 3;
  if (rod.state == TaskState::Failed) return 2;
  return rod.status == SolveStatus::Converged ? 0 : rod.status == SolveStatus::NotConverged ? 1 : 2;
}

/// The points written for a rod: its samples, or its clamp point twice when it has no shape (so
/// that every rod is one polyline of at least two points, in the VTK file and the OBJ file).
std::size_t written_points(const SceneRod& rod) { return rod.has_shape() ? rod.positions.size() / 3 : 2; }

/// Coordinate k of point i of a rod as written (clamp point for a rod without a shape).
double written_coordinate(const SceneRod& rod, std::size_t i, int k) {
  return rod.has_shape() ? rod.positions[3 * i + static_cast<std::size_t>(k)] : rod.clamp[static_cast<std::size_t>(k)];
}

void write_rods_csv(const SceneResult& result, const std::string& path) {
  std::ostringstream csv;
  csv << "rod,status,residual_norm,seconds,termination,evaluations,error\n";
  for (std::size_t i = 0; i < result.rods.size(); ++i) {
    const SceneRod& r = result.rods[i];
    const bool done = r.state == TaskState::Done;
    csv << i << ',' << r.status_name() << ',' << csv_number(r.residual_norm) << ',' << csv_number(r.seconds) << ','
        << (done ? to_string(r.termination) : "") << ',' << r.evaluations << ','
        << (r.error.empty() ? "" : csv_quoted(r.error)) << '\n';
  }
  write_file_atomically(path, csv.str());
}

void write_report_json(const SceneResult& result, const std::string& path) {
  nlohmann::ordered_json rods = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < result.rods.size(); ++i) {
    const SceneRod& r = result.rods[i];
    nlohmann::ordered_json item{{"index", i},
                                {"status", r.status_name()},
                                {"residual_norm", number_or_null(r.residual_norm)},
                                {"termination", r.state == TaskState::Done ? to_string(r.termination) : ""},
                                {"evaluations", r.evaluations},
                                {"seconds", r.seconds}};
    if (!r.error.empty()) item["error"] = r.error;
    rods.push_back(item);
  }
  const nlohmann::ordered_json document{{"rods", rods},
                                        {"count", result.rods.size()},
                                        {"converged", result.converged},
                                        {"failed_tasks", result.failed_tasks},
                                        {"not_run", result.not_run},
                                        {"samples", result.output.samples},
                                        {"frames", result.output.frames},
                                        {"seconds", result.seconds}};
  write_file_atomically(path, document.dump(1) + "\n");
}

/// A VTK ascii DataArray of `count` numbers (`components` per tuple) given by value(j).
template <class Value>
void data_array(std::string& out, const char* type, const char* name, int components, std::size_t count,
                const Value& value) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\"";
  if (name[0] != '\0') out += std::string(" Name=\"") + name + "\"";
  if (components > 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  out += " format=\"ascii\">\n         ";
  for (std::size_t j = 0; j < count; ++j) {
    append_number(out, value(j));
    if (j % 12 == 11 && j + 1 < count) out += "\n         ";
  }
  out += "\n        </DataArray>\n";
}

void write_vtp(const SceneResult& result, const std::string& path) {
  // Point p of the file -> (rod, point of the rod), and the offsets of the polylines.
  std::vector<std::pair<std::size_t, std::size_t>> points;
  std::vector<std::size_t> offsets;
  for (std::size_t r = 0; r < result.rods.size(); ++r) {
    for (std::size_t i = 0; i < written_points(result.rods[r]); ++i) points.emplace_back(r, i);
    offsets.push_back(points.size());
  }
  const auto coordinate = [&](std::size_t j) {
    const auto [r, i] = points[j / 3];
    return written_coordinate(result.rods[r], i, static_cast<int>(j % 3));
  };
  std::string out;
  out.reserve(points.size() * (result.output.frames ? 240 : 80) + 4096);
  out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <PolyData>\n    <Piece NumberOfPoints=\"" +
         std::to_string(points.size()) + "\" NumberOfVerts=\"0\" NumberOfLines=\"" +
         std::to_string(result.rods.size()) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "      <PointData Scalars=\"s\"" + std::string(result.output.frames ? " Vectors=\"d3\"" : "") + ">\n";
  data_array(out, "Float64", "s", 1, points.size(), [&](std::size_t j) {
    const auto [r, i] = points[j];
    const SceneRod& rod = result.rods[r];
    return rod.has_shape() ? rod.length * static_cast<double>(i) / static_cast<double>(result.output.samples) : 0.0;
  });
  if (result.output.frames) {
    const char* names[] = {"d1", "d2", "d3"};
    for (int d = 0; d < 3; ++d)
      data_array(out, "Float64", names[d], 3, 3 * points.size(), [&](std::size_t j) {
        const auto [r, i] = points[j / 3];
        const SceneRod& rod = result.rods[r];
        return rod.has_shape() ? rod.frames[9 * i + 3 * static_cast<std::size_t>(d) + j % 3] : 0.0;
      });
  }
  out += "      </PointData>\n      <CellData Scalars=\"status\">\n";
  const std::size_t n = result.rods.size();
  data_array(out, "Int32", "rod", 1, n, [](std::size_t r) { return static_cast<double>(r); });
  data_array(out, "Int32", "status", 1, n, [&](std::size_t r) { return double(status_code(result.rods[r])); });
  // VTK's ascii reader has no NaN: -1 marks a residual that could not be evaluated.
  data_array(out, "Float64", "residual_norm", 1, n, [&](std::size_t r) {
    const double x = result.rods[r].residual_norm;
    return std::isfinite(x) ? x : -1.0;
  });
  out += "      </CellData>\n      <Points>\n";
  data_array(out, "Float64", "", 3, 3 * points.size(), coordinate);
  out += "      </Points>\n      <Lines>\n";
  data_array(out, "Int64", "connectivity", 1, points.size(), [](std::size_t j) { return static_cast<double>(j); });
  data_array(out, "Int64", "offsets", 1, n, [&](std::size_t r) { return static_cast<double>(offsets[r]); });
  out += "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  write_file_atomically(path, out);
}

void write_obj(const SceneResult& result, const std::string& path) {
  std::string out = "# kirchhoff scene: " + std::to_string(result.rods.size()) +
                    " rods, one polyline (l) each; a rod without a shape is its clamp point twice\n";
  std::size_t first = 1;  // OBJ indices are 1-based
  for (std::size_t r = 0; r < result.rods.size(); ++r) {
    const SceneRod& rod = result.rods[r];
    const std::size_t n = written_points(rod);
    out += "# rod " + std::to_string(r) + " " + rod.status_name() + "\n";
    for (std::size_t i = 0; i < n; ++i) {
      out += "v";
      for (int k = 0; k < 3; ++k) append_number(out, written_coordinate(rod, i, k));
      out += "\n";
    }
    out += "l";
    for (std::size_t i = 0; i < n; ++i) out += " " + std::to_string(first + i);
    out += "\n";
    first += n;
  }
  write_file_atomically(path, out);
}

void write_scene_png(const SceneResult& result, const std::string& path) {
  std::vector<plot::Curve3> curves;
  int drawn_failed = 0;
  for (const SceneRod& rod : result.rods) {
    if (!rod.has_shape()) continue;
    plot::Curve3 c;
    const std::size_t n = rod.positions.size() / 3;
    for (std::size_t i = 0; i < n; ++i) {
      c.x.push_back(rod.positions[3 * i]);
      c.y.push_back(rod.positions[3 * i + 1]);
      c.z.push_back(rod.positions[3 * i + 2]);
    }
    const bool converged = rod.state == TaskState::Done && rod.status == SolveStatus::Converged;
    c.colour = converged ? plot::kBrown : plot::kRed;
    c.width = result.rods.size() > 1000 ? 0.5 : 1.2;
    drawn_failed += converged ? 0 : 1;
    curves.push_back(std::move(c));
  }
  plot::View3dOptions options;
  options.title = "scene: " + std::to_string(result.converged) + " of " + std::to_string(result.rods.size()) +
                  " rods converged";
  options.legend.push_back({"converged", plot::kBrown});
  if (drawn_failed > 0) options.legend.push_back({"not converged (" + std::to_string(drawn_failed) + ")", plot::kRed});
  if (curves.empty()) {
    plot::Curve3 origin;
    origin.x = {0}, origin.y = {0}, origin.z = {0};
    curves.push_back(origin);
    options.legend.push_back({"no rod has a shape"});
  }
  write_file_atomically(path, [&](const std::string& file) { plot::plot_3d(curves, {}, options, file); });
}

}  // namespace

void write_scene(const SceneResult& result, const std::string& folder) {
  const std::filesystem::path dir(folder);
  // Three writers at once (the picture, PLplot's, on this thread): a 10,000-rod scene spends as
  // long on its files as on a core's share of the solves.
  auto text = std::async(std::launch::async, [&] {
    write_rods_csv(result, (dir / "rods.csv").string());
    write_report_json(result, (dir / "report.json").string());
    write_obj(result, (dir / "scene.obj").string());
  });
  auto vtk = std::async(std::launch::async, [&] { write_vtp(result, (dir / "scene.vtp").string()); });
  std::exception_ptr failure;
  try {
    write_scene_png(result, (dir / "scene.png").string());
  } catch (...) {
    failure = std::current_exception();
  }
  text.get();  // rethrows a writer's exception
  vtk.get();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace kirchhoff::ensembles
