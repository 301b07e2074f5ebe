// Reading problem files: JSON with literal number texts, validated field by field.
#include "formats/problem_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "kirchhoff/boundary.hpp"

namespace kirchhoff::io {

using nlohmann::json;

namespace {

std::string member_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string element_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

/// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string json_error_message(const std::exception& error) {
  std::string message = error.what();
  if (!message.empty() && message.front() == '[') {
    const std::size_t end = message.find("] ");
    if (end != std::string::npos) message.erase(0, end + 2);
  }
  return message;
}

/// Builds the document like nlohmann's DOM parser, but stores every number with a fraction or
/// exponent as its literal text, and knows the path of the value being read (for the one error
/// that is about a value rather than the syntax: a number that overflows double).
class NumberTextSax : public nlohmann::detail::json_sax_dom_parser<json> {
  using Base = nlohmann::detail::json_sax_dom_parser<json>;

 public:
  explicit NumberTextSax(json& root) : Base(root, true) {}

  bool null() { note_value(); return Base::null(); }
  bool boolean(bool v) { note_value(); return Base::boolean(v); }
  bool number_integer(number_integer_t v) { note_value(); return Base::number_integer(v); }
  bool number_unsigned(number_unsigned_t v) { note_value(); return Base::number_unsigned(v); }
  bool number_float(number_float_t /*rounded*/, const string_t& text) {
    note_value();
    binary_t literal(std::vector<std::uint8_t>(text.begin(), text.end()), kLiteralNumberSubtype);
    return Base::binary(literal);
  }
  bool string(string_t& v) { note_value(); return Base::string(v); }
  bool binary(binary_t& v) { note_value(); return Base::binary(v); }
  bool start_object(std::size_t n) {
    note_value();
    levels_.push_back({false, 0, {}});
    return Base::start_object(n);
  }
  bool key(string_t& k) {
    levels_.back().key = k;
    return Base::key(k);
  }
  bool end_object() { levels_.pop_back(); return Base::end_object(); }
  bool start_array(std::size_t n) {
    note_value();
    levels_.push_back({true, 0, {}});
    return Base::start_array(n);
  }
  bool end_array() { levels_.pop_back(); return Base::end_array(); }

  template <class Exception>
  bool parse_error(std::size_t /*position*/, const std::string& token, const Exception& error) {
    constexpr int kNumberOverflow = 406;
    if (error.id == kNumberOverflow && !levels_.empty())
      throw InvalidInput(pending_value_path(), "the number " + token + " is not finite in double");
    throw InvalidInput("file", "not valid JSON: " + json_error_message(error));
  }

 private:
  struct Level {
    bool is_array;
    std::size_t next_index;  ///< arrays: index of the next element
    std::string key;         ///< objects: key of the current member
  };

  void note_value() {
    if (!levels_.empty() && levels_.back().is_array) ++levels_.back().next_index;
  }

  /// Path of the value the parser is about to deliver.
  std::string pending_value_path() const {
    std::string path;
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      const Level& level = levels_[i];
      const bool innermost = i + 1 == levels_.size();
      path = level.is_array ? element_path(path, innermost ? level.next_index : level.next_index - 1)
                            : member_path(path, level.key);
    }
    return path;
  }

  std::vector<Level> levels_;
};

const char* type_name(const json& node) {
  if (node.is_binary()) return "number";
  return node.type_name();
}

/// Decimal text: optional sign, digits with an optional point, optional exponent. No spaces,
/// no hexadecimal, no inf or nan.
bool is_decimal_text(const std::string& text) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t start = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
    return i - start;
  };
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t mantissa_digits = digits();
  if (i < text.size() && text[i] == '.') {
    ++i;
    mantissa_digits += digits();
  }
  if (mantissa_digits == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == text.size();
}

Decimal read_decimal(const json& node, const std::string& path) {
  std::string text;
  if (node.is_binary() && node.get_binary().has_subtype() &&
      node.get_binary().subtype() == kLiteralNumberSubtype) {
    const auto& bytes = node.get_binary();
    text.assign(bytes.begin(), bytes.end());
  } else if (node.is_number_integer()) {
    text = node.is_number_unsigned() ? std::to_string(node.get<std::uint64_t>())
                                     : std::to_string(node.get<std::int64_t>());
  } else if (node.is_number_float()) {
    return Decimal(node.get<double>());
  } else if (node.is_string()) {
    text = node.get<std::string>();
    if (!is_decimal_text(text))
      throw InvalidInput(path, "'" + text + "' is not a decimal number");
  } else {
    throw InvalidInput(path, std::string("expected a number, got ") + type_name(node));
  }
  // The text is validated decimal: strtod reads it in the "C" locale the program runs in.
  const double value = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(value)) throw InvalidInput(path, "the number " + text + " is not finite in double");
  return Decimal(std::move(text), value);
}

Decimal3 read_decimal3(const json& node, const std::string& path) {
  if (!node.is_array() || node.size() != 3)
    throw InvalidInput(path, std::string("expected an array of 3 numbers, got ") +
                                 (node.is_array() ? "an array of " + std::to_string(node.size())
                                                  : std::string(type_name(node))));
  Decimal3 v;
  for (std::size_t i = 0; i < 3; ++i) v[i] = read_decimal(node[i], element_path(path, i));
  return v;
}

int read_integer(const json& node, const std::string& path) {
  const Decimal d = read_decimal(node, path);
  if (d.value != std::floor(d.value) || std::abs(d.value) > std::numeric_limits<int>::max())
    throw InvalidInput(path, "expected an integer of at most 9 digits, got " + d.text);
  return static_cast<int>(d.value);
}

std::string read_string(const json& node, const std::string& path) {
  if (!node.is_string()) throw InvalidInput(path, std::string("expected a string, got ") + type_name(node));
  return node.get<std::string>();
}

/// A JSON object read member by member; `finish()` rejects the members nobody asked for.
class ObjectReader {
 public:
  ObjectReader(const json& node, std::string path) : node_(node), path_(std::move(path)) {
    if (!node_.is_object())
      throw InvalidInput(path_.empty() ? "file" : path_,
                         std::string("expected a JSON object, got ") + type_name(node_));
  }

  std::string path(const std::string& key) const { return member_path(path_, key); }

  const json* optional_member(const std::string& key) {
    read_.insert(key);
    const auto it = node_.find(key);
    return it == node_.end() ? nullptr : &*it;
  }
  const json& member(const std::string& key) {
    const json* node = optional_member(key);
    if (node == nullptr) throw InvalidInput(path(key), "missing");
    return *node;
  }
  bool has(const std::string& key) const { return node_.contains(key); }

  Decimal decimal(const std::string& key) { return read_decimal(member(key), path(key)); }
  std::optional<Decimal> optional_decimal(const std::string& key) {
    const json* node = optional_member(key);
    if (node == nullptr) return std::nullopt;
    return read_decimal(*node, path(key));
  }
  Decimal3 decimal3(const std::string& key) { return read_decimal3(member(key), path(key)); }
  int integer(const std::string& key) { return read_integer(member(key), path(key)); }
  std::string string(const std::string& key) { return read_string(member(key), path(key)); }

  /// Throws InvalidInput naming the first member that was never read.
  void finish() const {
    for (const auto& [key, value] : node_.items())
      if (read_.count(key) == 0) throw InvalidInput(path(key), "unknown field");
  }

 private:
  const json& node_;
  std::string path_;
  std::set<std::string> read_;
};

void require_non_negative(const Decimal& d, const std::string& path) {
  if (!(d.value >= 0)) throw InvalidInput(path, "must be >= 0, got " + d.text);
}

/// The rod's fields; their values are checked by the library (to_rod, validate_rod).
RodSpec read_rod(const json& node, const std::string& path) {
  ObjectReader reader(node, path);
  RodSpec rod;
  rod.length = reader.decimal("length");
  const bool any_physical =
      reader.has("young_modulus") || reader.has("poisson_ratio") || reader.has("radius");
  if (reader.has("twist_ratio")) {
    if (any_physical)
      throw InvalidInput(path, "give either twist_ratio (scaled rod) or young_modulus, poisson_ratio "
                               "and radius (physical rod), not both");
    rod.twist_ratio = reader.decimal("twist_ratio");
  } else {
    if (!any_physical)
      throw InvalidInput(path, "needs twist_ratio (scaled rod) or young_modulus, poisson_ratio and "
                               "radius (physical rod)");
    rod.young_modulus = reader.decimal("young_modulus");
    rod.poisson_ratio = reader.decimal("poisson_ratio");
    rod.radius = reader.decimal("radius");
  }
  reader.finish();
  validate_rod(to_rod<double>(rod));
  return rod;
}

/// Optional numeric members of `reader` into their fields, when present.
void read_optional(ObjectReader& reader, const std::string& key, double& field) {
  if (const auto d = reader.optional_decimal(key)) field = d->value;
}
void read_optional(ObjectReader& reader, const std::string& key, int& field) {
  if (reader.has(key)) field = reader.integer(key);
}

/// Reads the members of "solver" that `keys` lists (the others are unknown fields); the values
/// are checked by SolveOptions::validate, which names the field.
SolverSpec read_solver(const json& node, const std::string& path, const std::set<std::string>& keys) {
  ObjectReader reader(node, path);
  SolverSpec solver;
  SolveOptions& o = solver.options;
  const auto wanted = [&](const char* key) { return keys.count(key) != 0; };
  if (wanted("stages")) {
    if (const json* stages = reader.optional_member("stages")) {
      const std::string stages_path = reader.path("stages");
      if (!stages->is_array() || stages->empty())
        throw InvalidInput(stages_path, "expected a non-empty array of stage names");
      o.stages.clear();
      for (std::size_t i = 0; i < stages->size(); ++i) {
        const std::string element = element_path(stages_path, i);
        o.stages.push_back(stage_from_string(read_string((*stages)[i], element), element));
      }
    }
  }
  if (wanted("precision_bits") && reader.has("precision_bits")) {
    solver.precision_bits = reader.integer("precision_bits");
    check_precision_bits(solver.precision_bits, reader.path("precision_bits"));
  }
  if (wanted("tolerance")) read_optional(reader, "tolerance", o.tolerance);
  if (wanted("max_evaluations")) read_optional(reader, "max_evaluations", o.max_evaluations);
  if (wanted("divergence_bound")) read_optional(reader, "divergence_bound", o.divergence_bound);
  if (wanted("rank_threshold")) read_optional(reader, "rank_threshold", o.rank_threshold);
  // The stages' constants (solve_options.hpp), each optional.
  const auto stage_object = [&](const char* key, const auto& read_members) {
    if (!wanted(key)) return;
    if (const json* member = reader.optional_member(key)) {
      ObjectReader stage(*member, reader.path(key));
      read_members(stage);
      stage.finish();
    }
  };
  stage_object("simplex", [&](ObjectReader& r) {
    read_optional(r, "step_fraction", o.simplex.step_fraction);
    read_optional(r, "min_step", o.simplex.min_step);
    read_optional(r, "size_tolerance", o.simplex.size_tolerance);
  });
  stage_object("ceres", [&](ObjectReader& r) {
    read_optional(r, "function_tolerance", o.ceres.function_tolerance);
    read_optional(r, "gradient_tolerance", o.ceres.gradient_tolerance);
    read_optional(r, "parameter_tolerance", o.ceres.parameter_tolerance);
  });
  stage_object("polish", [&](ObjectReader& r) {
    read_optional(r, "max_iterations", o.polish.max_iterations);
    read_optional(r, "max_halvings", o.polish.max_halvings);
    read_optional(r, "step_floor_ulps", o.polish.step_floor_ulps);
  });
  stage_object("continuation", [&](ObjectReader& r) {
    read_optional(r, "initial_fraction", o.continuation.initial_fraction);
    read_optional(r, "initial_step", o.continuation.initial_step);
    read_optional(r, "max_step", o.continuation.max_step);
    read_optional(r, "min_step", o.continuation.min_step);
    read_optional(r, "max_steps", o.continuation.max_steps);
    read_optional(r, "max_evaluations", o.continuation.max_evaluations);
    read_optional(r, "corrector_tolerance", o.continuation.corrector_tolerance);
    read_optional(r, "max_jump", o.continuation.max_jump);
  });
  stage_object("multiple_shooting", [&](ObjectReader& r) {
    read_optional(r, "segments", o.multiple_shooting.segments);
    read_optional(r, "at_root_tolerance", o.multiple_shooting.at_root_tolerance);
  });
  stage_object("restarts", [&](ObjectReader& r) {
    read_optional(r, "starts", o.restarts.starts);
    read_optional(r, "max_evaluations", o.restarts.max_evaluations);
    read_optional(r, "at_root_tolerance", o.restarts.at_root_tolerance);
  });
  reader.finish();
  o.validate();
  return solver;
}

/// Every member "solver" of a problem file may have.
const std::set<std::string>& problem_solver_keys() {
  static const std::set<std::string> keys{"stages",   "precision_bits",   "tolerance",      "max_evaluations",
                                          "simplex",  "ceres",            "polish",         "divergence_bound",
                                          "rank_threshold", "continuation",   "multiple_shooting", "restarts"};
  return keys;
}

std::map<std::string, Decimal> read_start(const json& node, const std::string& path, ProblemKind kind) {
  ObjectReader reader(node, path);
  std::map<std::string, Decimal> start;
  // The library's names (both variants of clamped-loaded: which one applies is known only once
  // the geometry is; BoundaryProblem then refuses the other's names).
  for (const std::string& name : start_names(kind))
    if (auto value = reader.optional_decimal(name)) start[name] = *value;
  reader.finish();
  return start;
}

std::string expected_file_kinds() {
  std::string list;
  for (ProblemKind kind : all_problem_kinds()) list += to_string(kind) + ", ";
  return list + "closed-form";
}

}  // namespace

void check_precision_bits(int bits, const std::string& field) {
  if (bits < kMinPrecisionBits || bits > kMaxPrecisionBits)
    throw InvalidInput(field, "precision must be from " + std::to_string(kMinPrecisionBits) + " to " +
                                  std::to_string(kMaxPrecisionBits) + " bits, got " + std::to_string(bits));
}

json parse_json_keeping_number_text(const std::string& text) {
  json document;
  NumberTextSax sax(document);
  try {
    json::sax_parse(text, &sax);
  } catch (const InvalidInput&) {
    throw;
  } catch (const json::exception& error) {
    throw InvalidInput("file", "not valid JSON: " + json_error_message(error));
  }
  return document;
}

std::string read_text_file(const std::filesystem::path& path) {
  constexpr std::uintmax_t kMaxBytes = 64u << 20;
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw InvalidInput("file", "'" + path.string() + "' is not a readable file");
  if (std::filesystem::file_size(path, error) > kMaxBytes)
    throw InvalidInput("file", "'" + path.string() + "' is larger than 64 MiB");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream contents;
  contents << in.rdbuf();
  if (!in.good() && !in.eof()) throw InvalidInput("file", "cannot read '" + path.string() + "'");
  return contents.str();
}

std::string read_kind(const json& document) {
  ObjectReader reader(document, "");
  const std::string kind = reader.string("kind");
  if (kind == "closed-form") return kind;
  try {
    return to_string(problem_kind_from_string(kind));
  } catch (const InvalidInput&) {
    throw InvalidInput("kind", "unknown kind '" + kind + "' (expected one of " + expected_file_kinds() + ")");
  }
}

ProblemSpec parse_problem(const json& document) {
  if (read_kind(document) == "closed-form")
    throw InvalidInput("kind", "a closed-form file is evaluated by `kirchhoff eval`, not solved");
  ObjectReader top(document, "");
  ProblemSpec problem;
  problem.right = right_end_of_kind<Decimal>(problem_kind_from_string(top.string("kind")));
  problem.rod = read_rod(top.member("rod"), "rod");

  ObjectReader left(top.member("left"), "left");
  problem.left.position = left.decimal3("position");
  problem.left.d1 = left.decimal3("d1");
  problem.left.d2 = left.decimal3("d2");
  left.finish();

  // The kind's fields, where its type (problem.hpp) says they are: "right.<name>" or "<name>".
  ObjectReader right(top.member("right"), "right");
  std::visit(
      [&](auto& end) {
        std::size_t i = 0;
        const auto read = [&](auto& field) {
          std::string path = end.fields[i++];
          const bool in_right = path.rfind("right.", 0) == 0;
          ObjectReader& reader = in_right ? right : top;
          const std::string key = in_right ? path.substr(6) : path;
          if constexpr (std::is_same_v<std::decay_t<decltype(field)>, Decimal3>) {
            field = reader.decimal3(key);
          } else {
            field = reader.decimal(key);
          }
        };
        std::apply([&](auto&... fields) { (read(fields), ...); }, end.tie());
      },
      problem.right);
  right.finish();

  if (const json* start = top.optional_member("start"))
    problem.start = read_start(*start, "start", problem.kind());
  if (const json* solver = top.optional_member("solver"))
    problem.solver = read_solver(*solver, "solver", problem_solver_keys());
  top.finish();
  // The numbers' ranges and the frames are the library's to check (the messages name the field).
  const BoundaryProblem<double> validated(problem);
  return problem;
}

ClosedFormSpec parse_closed_form(const json& document) {
  if (read_kind(document) != "closed-form")
    throw InvalidInput("kind", "`kirchhoff eval` needs a closed-form file (\"kind\": \"closed-form\")");
  ObjectReader top(document, "");
  top.string("kind");
  ClosedFormSpec spec;
  spec.rod = read_rod(top.member("rod"), "rod");

  ObjectReader integrals(top.member("integrals"), "integrals");
  spec.F = integrals.decimal("F");
  require_non_negative(spec.F, "integrals.F");
  spec.Mz = integrals.decimal("Mz");
  spec.M3 = integrals.decimal("M3");
  spec.P = integrals.decimal("P");
  integrals.finish();

  ObjectReader initial(top.member("initial"), "initial");
  spec.z0 = initial.decimal("z0");
  if (!(std::abs(spec.z0.value) <= 1)) throw InvalidInput("initial.z0", "must be in [-1, 1], got " + spec.z0.text);
  spec.alpha0 = initial.optional_decimal("alpha0").value_or(Decimal("0", 0.0));
  spec.gamma0 = initial.optional_decimal("gamma0").value_or(Decimal("0", 0.0));
  initial.finish();

  const json& s = top.member("s");
  if (!s.is_array() || s.empty()) throw InvalidInput("s", "expected a non-empty array of arc lengths");
  for (std::size_t i = 0; i < s.size(); ++i) spec.s.push_back(read_decimal(s[i], element_path("s", i)));

  if (const json* solver = top.optional_member("solver"))
    spec.precision_bits = read_solver(*solver, "solver", {"precision_bits"}).precision_bits;
  top.finish();
  return spec;
}

std::string closed_form_field(const std::string& parameter, const RodSpec& rod) {
  if (parameter == "F" || parameter == "Mz" || parameter == "M3" || parameter == "P") return "integrals." + parameter;
  if (parameter == "z0" || parameter == "alpha0" || parameter == "gamma0") return "initial." + parameter;
  if (parameter == "twist_ratio") return rod.physical() ? "rod.poisson_ratio" : "rod.twist_ratio";
  return parameter;
}

ProblemSpec parse_problem_text(const std::string& text) {
  return parse_problem(parse_json_keeping_number_text(text));
}

ClosedFormSpec parse_closed_form_text(const std::string& text) {
  return parse_closed_form(parse_json_keeping_number_text(text));
}

namespace {

/// Runs `parse` on the file's text; a defect of the whole file names the file.
template <class Parse>
auto parse_file(const std::filesystem::path& path, Parse&& parse) {
  const std::string text = read_text_file(path);
  try {
    return parse(text);
  } catch (const InvalidInput& error) {
    if (error.field() != "file") throw;
    std::string reason = error.what();
    reason.erase(0, error.field().size() + 2);
    throw InvalidInput("file", "'" + path.string() + "': " + reason);
  }
}

}  // namespace

ProblemSpec read_problem_file(const std::filesystem::path& path) {
  return parse_file(path, parse_problem_text);
}

ClosedFormSpec read_closed_form_file(const std::filesystem::path& path) {
  return parse_file(path, parse_closed_form_text);
}

}  // namespace kirchhoff::io
