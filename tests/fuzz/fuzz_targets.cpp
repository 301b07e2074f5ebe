// The fuzz targets' bodies (fuzz_targets.hpp says what each checks).
#include "fuzz/fuzz_targets.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "ensembles/scene.hpp"
#include "fuzz/byte_source.hpp"
#include "formats/problem_io.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff::fuzz {

namespace {

[[noreturn]] void defect(const std::string& what) { throw FuzzDefect(what); }

/// Runs `body`; InvalidInput is the clean refusal, any other exception a defect of `what`.
template <class Body>
bool refused_cleanly(const char* what, Body&& body) {
  try {
    body();
    return false;
  } catch (const InvalidInput&) {
    return true;
  } catch (const FuzzDefect&) {
    throw;
  } catch (const std::exception& error) {
    defect(std::string(what) + " threw something other than InvalidInput: " + error.what());
  }
}

template <class T>
void expect_finite(const T& x, const std::string& what) {
  if (!is_finite(x)) defect(what + " is not finite: " + Decimal(to_double(x)).text);
}

template <class T>
void expect_finite_vector(const Vec3<T>& v, const std::string& what) {
  for (int i = 0; i < 3; ++i) expect_finite(v[i], what + "[" + std::to_string(i) + "]");
}

}  // namespace

// --- reader ----------------------------------------------------------------------------------

void reader(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json document;
  if (refused_cleanly("parse_json_keeping_number_text", [&] { document = io::parse_json_keeping_number_text(text); }))
    return;
  // Every command's reader on the same document: a file may be given to any command.
  refused_cleanly("parse_problem", [&] {
    const ProblemSpec spec = io::parse_problem(document);
    spec.solver.options.validate();
    const BoundaryProblem<double> problem(spec);  // what `solve` validates before any work
  });
  refused_cleanly("parse_closed_form", [&] {
    const ClosedFormSpec spec = io::parse_closed_form(document);
    const ClosedFormRod<double> rod(io::rod_parameters<double>(spec));
    // The first few points (the closed_form target explores states).
    for (std::size_t i = 0; i < spec.s.size() && i < 4; ++i) {
      const RodState<double> st = rod.state(to_scalar<double>(spec.s[i]));
      expect_finite_vector(st.R, "eval R");
    }
  });
  refused_cleanly("parse_scene", [&] {
    const ensembles::Scene scene = ensembles::parse_scene(document);
    for (std::size_t i = 0; i < scene.rods.size() && i < 8; ++i) {
      const BoundaryProblem<double> problem(scene.rods[i]);
    }
  });
}

// --- closed_form -----------------------------------------------------------------------------

namespace {

template <class T>
void check_state(const RodState<T>& st) {
  for (const auto& [value, name] : {std::pair{&st.z, "z"}, {&st.alpha, "alpha"}, {&st.beta, "beta"},
                                    {&st.gamma, "gamma"}, {&st.one_minus_z, "1 - z"}, {&st.one_plus_z, "1 + z"}})
    expect_finite(*value, std::string("state ") + name);
  for (const auto& [value, name] : {std::pair{&st.kappa, "kappa"}, {&st.d1, "d1"}, {&st.d2, "d2"}, {&st.d3, "d3"},
                                    {&st.M, "M"}, {&st.R, "R"}})
    expect_finite_vector(*value, std::string("state ") + name);
}

template <class T>
void closed_form_in(ByteSource& in, const std::array<double, 8>& p) {
  const RodParameters<T> parameters{T(p[0]), T(p[1]), T(p[2]), T(p[3]), T(p[4]), T(p[5]), T(p[6]), T(p[7])};
  std::unique_ptr<ClosedFormRod<T>> rod;
  if (refused_cleanly("ClosedFormRod", [&] { rod = std::make_unique<ClosedFormRod<T>>(parameters); })) return;
  const int points = 1 + in.byte() % 4;
  for (int i = 0; i < points; ++i) {
    const double s = in.number();
    RodState<T> st;
    if (!refused_cleanly("ClosedFormRod::state", [&] { st = rod->state(T(s)); })) check_state(st);
  }
}

}  // namespace

void closed_form(const std::uint8_t* data, std::size_t size) {
  ByteSource in(data, size);
  const std::uint8_t precision = in.byte();
  std::array<double, 8> p;  // b, F, Mz, M3, P, z0, alpha0, gamma0
  for (double& x : p) x = in.number();
  if (precision % 4 == 3) {
    MpfrPrecisionGuard guard(24 + (precision / 4) % 65);  // 24..88 bits
    closed_form_in<Mpfr>(in, p);
  } else {
    closed_form_in<double>(in, p);
  }
}

// --- solve -----------------------------------------------------------------------------------

namespace {

Decimal number(ByteSource& in) { return Decimal(std::string(), in.number()); }

Decimal3 vector3(ByteSource& in) { return {number(in), number(in), number(in)}; }

/// A frame (d1, d2): mostly an exact rotation from two angles, else raw numbers (mostly refused).
void frame(ByteSource& in, Decimal3& d1, Decimal3& d2) {
  if (in.byte() % 4 == 0) {
    d1 = vector3(in);
    d2 = vector3(in);
    return;
  }
  const double a = in.number(), b = in.number();
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
  d1 = {Decimal(std::string(), ca * cb), Decimal(std::string(), sa * cb), Decimal(std::string(), -sb)};
  d2 = {Decimal(std::string(), -sa), Decimal(std::string(), ca), Decimal(std::string(), 0.0)};
}

ProblemSpec problem_from(ByteSource& in) {
  ProblemSpec spec;
  const std::uint8_t head = in.byte();
  spec.right = right_end_of_kind<Decimal>(static_cast<ProblemKind>(head % kNumProblemKinds));
  spec.rod.length = number(in);
  if (head & 0x10) {
    spec.rod.young_modulus = number(in);
    spec.rod.poisson_ratio = number(in);
    spec.rod.radius = number(in);
  } else {
    spec.rod.twist_ratio = number(in);
  }
  spec.left.position = vector3(in);
  frame(in, spec.left.d1, spec.left.d2);
  std::visit(
      [&](auto& end) {
        using End = std::decay_t<decltype(end)>;
        if constexpr (std::is_same_v<End, LoadedEnd<Decimal>>) {
          end.force = vector3(in);
          end.moment = vector3(in);
        } else if constexpr (std::is_same_v<End, PositionEnd<Decimal>>) {
          end.position = vector3(in);
          end.tension = number(in);
        } else if constexpr (std::is_same_v<End, PinnedEnd<Decimal>>) {
          end.position = vector3(in);
        } else {
          end.position = vector3(in);
          frame(in, end.d1, end.d2);
        }
      },
      spec.right);
  // A start value for some of the kind's names (each name's presence one bit).
  const std::uint8_t present = in.byte();
  const std::vector<std::string> names = start_names(spec.kind());
  for (std::size_t i = 0; i < names.size() && i < 8; ++i)
    if (present & (1u << i)) spec.start[names[i]] = number(in);
  return spec;
}

SolveOptions short_solve_options(ByteSource& in) {
  SolveOptions options;
  const std::uint8_t stages = in.byte();
  options.stages.clear();
  // Bit k < 7 selects the stage table's k-th stage (all_stages); bit 7 sets the tolerance below.
  for (std::size_t k = 0; k < all_stages().size() && k < 7; ++k)
    if (stages & (1u << k)) options.stages.push_back(all_stages()[k]);
  if (options.stages.empty()) options.stages = {Stage::Simplex, Stage::Ceres};
  options.max_evaluations = 1 + in.byte() % 16;
  // The restarts stage has a budget of its own (50000 by default): held to the same 16, or one
  // input of slow evaluations (Jet Taylor integrations near kWeakForceSteps, ~0.07 s each at -O3)
  // would run 24 starts x 2 stages x 16 evaluations (solve/restarts-budget-slow).
  options.restarts.max_evaluations = options.max_evaluations;
  options.continuation.max_evaluations = options.max_evaluations;  // likewise (80000 by default)
  options.continuation.max_steps = 1 + in.byte() % 8;
  if (stages & 0x80) options.tolerance = std::ldexp(1.0, -(in.byte() % 64));
  return options;
}

template <class T>
void check_solve(const BoundaryProblem<T>& problem, const BoundaryProblem<double>& problem_double,
                 const SolveOptions& options) {
  SolveSummary<T> summary;
  if (refused_cleanly("solve", [&] { summary = kirchhoff::solve<T>(problem, problem_double, problem.start(), options); }))
    defect("solve refused a validated problem with valid options");
  // Every stage held to its budget (work bounded in evaluations, each bounded by the Taylor cap),
  // give or take the one step it may finish: a simplex shrink, a Levenberg-Marquardt iteration, the
  // two stages of a restart or of the first homotopy problem.
  const int slack = 2 * static_cast<int>(problem.num_unknowns()) + 8;
  for (const StageSummary& stage : summary.stages) {
    const int budget = options.budget(stage.stage);
    if (stage.evaluations > budget + slack)
      defect("stage " + to_string(stage.stage) + " took " + std::to_string(stage.evaluations) +
             " evaluations, its budget " + std::to_string(budget));
  }
  if (summary.status != SolveStatus::Converged) return;
  // A converged verdict: a finite result whose residual, recomputed here, meets the tolerance.
  for (std::size_t i = 0; i < summary.unknowns.size(); ++i) expect_finite(summary.unknowns[i], "converged unknown");
  expect_finite(summary.residual_norm, "converged residual norm");
  if (!(summary.residual_norm <= options.tolerance)) defect("converged with |r| above the tolerance");
  std::vector<T> r;
  if (!detail::try_residual(problem, summary.unknowns, r)) defect("converged where the residual cannot be evaluated");
  using std::sqrt;
  const double norm = to_double(T(sqrt(2 * detail::half_squared_norm(r))));
  if (!(norm <= 2 * options.tolerance))
    defect("converged with |r| = " + Decimal(norm).text + " recomputed, tolerance " + Decimal(options.tolerance).text);
}

template <class T>
void residual_and_solve(const ProblemSpec& spec, ByteSource& in, bool solve_too) {
  std::unique_ptr<BoundaryProblem<T>> problem;
  if (refused_cleanly("BoundaryProblem", [&] { problem = std::make_unique<BoundaryProblem<T>>(spec); })) return;
  std::vector<T> x(problem->num_unknowns());
  for (T& xi : x) xi = T(in.number());
  std::vector<T> r(problem->num_residuals());
  try {
    problem->template residual<T>(x.data(), r.data());
  } catch (const std::exception&) {
    // The residual may throw where the closed form or the integration rejects x: the solver's
    // stages treat that as "not evaluable" (detail::evaluates).
  }
  if (!solve_too) return;
  const SolveOptions options = short_solve_options(in);
  const BoundaryProblem<double> problem_double(spec);
  check_solve<T>(*problem, problem_double, options);
}

}  // namespace

void solve(const std::uint8_t* data, std::size_t size) {
  ByteSource in(data, size);
  const std::uint8_t mode = in.byte();
  const ProblemSpec spec = problem_from(in);
  if (mode % 8 == 7) {  // residual only, in MPFR at 24..88 bits
    MpfrPrecisionGuard guard(24 + (mode / 8) % 65);
    residual_and_solve<Mpfr>(spec, in, false);
  } else {
    residual_and_solve<double>(spec, in, true);
  }
}

}  // namespace kirchhoff::fuzz
