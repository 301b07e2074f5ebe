// The stage table: every stage of the pipeline with its name, budget, runner and one line on what
// it does. Parsing and printing of stage names, the budgets, the pipeline's dispatch and the list
// of stages (all_stages) all come from it.

#include <algorithm>
#include <string>
#include <vector>

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/solve_options.hpp"
#include "stage.hpp"

namespace kirchhoff {

namespace solver_detail {

// The runners, each defined in its own file (<name>_stage.cpp): at the working precision T, or in
// double on the double twin (adapted by in_double).
template <class T>
std::vector<T> simplex_stage(const StageInput<T>& in, const std::vector<T>& x, StageSummary& stage);
template <class T>
std::vector<T> polish_stage(const StageInput<T>& in, const std::vector<T>& x, StageSummary& stage);
std::vector<double> ceres_stage(const StageInput<double>& in, const std::vector<double>& x, StageSummary& stage);
std::vector<double> homotopy_stage(const StageInput<double>& in, const std::vector<double>& x, StageSummary& stage);
std::vector<double> restarts_stage(const StageInput<double>& in, const std::vector<double>& x, StageSummary& stage);
std::vector<double> multiple_shooting_stage(const StageInput<double>& in, const std::vector<double>& x,
                                            StageSummary& stage);

namespace {

/// One stage: its name in a problem file and on the command line, its enumerator, the evaluations
/// it may spend (SolveOptions::budget), its runner at the working precision T, and one line on
/// what it does.
template <class T>
struct StageRow {
  const char* name;
  Stage stage;
  int (*budget)(const SolveOptions& options);
  StageRunner<T> run;
  const char* description;
};

/// The budget of most stages: max_evaluations residual evaluations (a Jacobian counts as one).
int per_stage(const SolveOptions& options) { return options.max_evaluations; }

// To add a stage: write its runner in one file (<name>_stage.cpp, declared above), add its
// enumerator to Stage (and its options, if any, to SolveOptions), and add one row here.
// The order is that of all_stages() and of the names in stage_from_string's message.
template <class T>
constexpr StageRow<T> kStageTable[] = {
    {"simplex", Stage::Simplex, &per_stage, &simplex_stage<T>,
     "Nelder-Mead on the cost |r|^2/2 (in double before another stage)"},
    {"ceres", Stage::Ceres, &per_stage, &in_double<T, &ceres_stage>,
     "Levenberg-Marquardt on r with exact (Jet) derivatives, in double"},
    {"continuation", Stage::Continuation,
     [](const SolveOptions& options) { return options.continuation.max_evaluations; }, &in_double<T, &homotopy_stage>,
     "homotopy from a short or straight rod to the problem, in double, where not yet at a root"},
    {"polish", Stage::Polish, &per_stage, &polish_stage<T>, "Newton at the working precision"},
    {"restarts", Stage::Restarts, [](const SolveOptions& options) { return options.restarts.max_evaluations; },
     &in_double<T, &restarts_stage>, "simplex and ceres from starts scattered about the start, where not yet at a root"},
    {"multiple-shooting", Stage::MultipleShooting, &per_stage, &in_double<T, &multiple_shooting_stage>,
     "Levenberg-Marquardt on [0, L] in segments with matching conditions, in double, where not yet at a root"},
};

/// The row of `stage`; nullptr for a value that is not in the table.
template <class T>
const StageRow<T>* row_of(Stage stage) {
  for (const StageRow<T>& row : kStageTable<T>)
    if (row.stage == stage) return &row;
  return nullptr;
}

}  // namespace

template <class T>
StageRunner<T> stage_runner(Stage stage) {
  const StageRow<T>* row = row_of<T>(stage);
  return row != nullptr ? row->run : nullptr;
}

#define KIRCHHOFF_INSTANTIATE(T) template StageRunner<T> stage_runner<T>(Stage);
KIRCHHOFF_FOR_EACH_SCALAR(KIRCHHOFF_INSTANTIATE)
#undef KIRCHHOFF_INSTANTIATE

}  // namespace solver_detail

namespace {
// The rows' names, budgets and descriptions are the same for every T: read from double's.
using Row = solver_detail::StageRow<double>;
constexpr const auto& kStages = solver_detail::kStageTable<double>;
}  // namespace

const std::vector<Stage>& all_stages() {
  static const std::vector<Stage> stages = [] {
    std::vector<Stage> out;
    for (const Row& row : kStages) out.push_back(row.stage);
    return out;
  }();
  return stages;
}

std::string to_string(Stage stage) {
  const Row* row = solver_detail::row_of<double>(stage);
  return row != nullptr ? row->name : "unknown";
}

std::string stage_description(Stage stage) {
  const Row* row = solver_detail::row_of<double>(stage);
  return row != nullptr ? row->description : "unknown";
}

Stage stage_from_string(const std::string& name, const std::string& field) {
  std::string expected;
  for (std::size_t i = 0; i < std::size(kStages); ++i) {
    if (name == kStages[i].name) return kStages[i].stage;
    expected += (i == 0 ? "" : i + 1 == std::size(kStages) ? " or " : ", ") + std::string(kStages[i].name);
  }
  throw InvalidInput(field, "unknown stage '" + name + "' (expected " + expected + ")");
}

int SolveOptions::budget(Stage stage) const {
  const Row* row = solver_detail::row_of<double>(stage);
  return row != nullptr ? row->budget(*this) : max_evaluations;
}

}  // namespace kirchhoff
