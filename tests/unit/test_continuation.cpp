// Pseudo-arclength continuation (ensembles/continuation.hpp): rows at exactly the requested
// values, each row re-checked by the shooting baseline and by direct solves; the paper's P > 0 branch from L = 20 to 100 at 256 bits stays on its branch (against
// the 320-bit root at L = 60 of test_separatrix); a fold is located and passed.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "ensembles/continuation.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/paper_example.hpp"
#include "kirchhoff/scalar_dispatch.hpp"
#include "support/program.hpp"

namespace kirchhoff::ensembles {
namespace {

Decimal decimal(const std::string& text) { return Decimal(text, std::stod(text)); }

/// Every digit of a double, as decimal text.
std::string csv_number_text(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

BranchOptions options_in(const std::string& parameter, const std::string& to, std::vector<std::string> at,
                         int bits = 53) {
  BranchOptions o;
  o.parameter = parse_branch_parameter(parameter);
  o.to = decimal(to);
  for (const std::string& a : at) o.at.push_back(decimal(a));
  o.precision_bits = bits;
  o.solve = paper_example("10", "0", "0").solver.options;
  o.solve.tolerance = 1e-12;
  return o;
}

const BranchPoint* row_at(const Branch& branch, double parameter) {
  for (const BranchPoint& p : branch.points)
    if ((p.kind == BranchPointKind::At || p.kind == BranchPointKind::End) && p.parameter == parameter) return &p;
  return nullptr;
}

TEST(Continuation, ParametersAreNamedAndRefusedByName) {
  EXPECT_EQ(parse_branch_parameter("length").quantity, BranchParameter::Quantity::Length);
  EXPECT_EQ(parse_branch_parameter("force_y").component, 1);
  EXPECT_EQ(parse_branch_parameter("moment_z").quantity, BranchParameter::Quantity::Moment);
  for (const char* bad : {"", "force", "force_w", "moment_xy", "Length", "tension"}) {
    try {
      parse_branch_parameter(bad);
      ADD_FAILURE() << bad;
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), "--param") << bad;
    }
  }
  ProblemSpec spec = paper_example("20", "-0.26166", "0.37532");
  BranchOptions same = options_in("length", "20", {});
  try {
    trace_branch(spec, same);
    ADD_FAILURE() << "to == from accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "--to");
  }
  BranchOptions negative = options_in("length", "-1", {});
  EXPECT_THROW(trace_branch(spec, negative), InvalidInput);
}

TEST(Continuation, ForceOfAKindWithoutAnEndLoadIsRefused) {
  ProblemSpec spec = paper_example("10", "0", "0");
  spec.right = PinnedEnd<Decimal>{{Decimal(0.0), Decimal(0.0), Decimal(9.0)}};
  spec.start.clear();
  try {
    trace_branch(spec, options_in("force_z", "1", {}));
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "--param");
  }
}

// The paper's P > 0 root at L = 20 continued to L = 24 in double: rows at exactly 22 and 24, each
// a root by the shooting baseline, and the same root as a direct solve at that length started
// from the L = 20 root (which stays on the branch over so short a change).
TEST(Continuation, PaperBranchInLengthHasExactRowsCheckedByShootingAndByDirectSolves) {
  const ProblemSpec spec = paper_example("20", "-0.26166", "0.37532");
  const Branch branch = trace_branch(spec, options_in("length", "24", {"22", "21.5"}));
  ASSERT_TRUE(branch.reached) << branch.message;
  EXPECT_TRUE(branch.at_missed.empty());
  EXPECT_EQ(branch.points.front().kind, BranchPointKind::Start);
  EXPECT_EQ(branch.points.back().kind, BranchPointKind::End);
  EXPECT_EQ(branch.points.back().parameter, 24.0);
  double last = 20;
  for (const BranchPoint& p : branch.points) {
    EXPECT_EQ(p.status, SolveStatus::Converged) << p.parameter;
    EXPECT_LE(p.residual_norm, 1e-12) << p.parameter;
    EXPECT_LT(p.shooting_residual_norm, 1e-8) << p.parameter;  // rk8pd at 1e-12: the independent check
    EXPECT_GE(p.parameter, last) << "no fold on this stretch";
    last = p.parameter;
  }
  for (const char* length : {"21.5", "22", "24"}) {
    const BranchPoint* row = row_at(branch, std::stod(length));
    ASSERT_NE(row, nullptr) << length;
    ProblemSpec direct = paper_example(length, "-0.2616596097803259", "0.37531578228722046");
    direct.solver.options.tolerance = 1e-12;
    const SolveSummary<double> s = solve<double>(direct);
    ASSERT_EQ(s.status, SolveStatus::Converged) << length;
    for (std::size_t j = 0; j < 2; ++j) EXPECT_NEAR(row->unknowns_double[j], s.unknowns[j], 1e-9) << length;
  }
}

// The root at a row, polished at `bits` (Newton at that precision) from the row's digits: how far
// the polish moves it (max over the unknowns). A row that holds its digits barely moves.
double polish_moves(const ProblemSpec& spec, const BranchPoint& row, int bits) {
  return with_scalar_for_bits(bits, [&]<class T>() {
    const BoundaryProblem<T> problem(spec);
    const BoundaryProblem<double> problem_double(spec);
    std::vector<T> start;
    for (const std::string& u : row.unknowns) start.push_back(to_scalar<T>(Decimal(u, std::stod(u))));
    SolveOptions polish = spec.solver.options;
    polish.stages = {Stage::Polish};
    const SolveSummary<T> s = solve<T>(problem, problem_double, start, polish);
    double moved = 0;
    for (std::size_t j = 0; j < start.size(); ++j) moved = std::max(moved, std::abs(to_double(T(s.unknowns[j] - start[j]))));
    return s.status == SolveStatus::Converged ? moved : 1.0;
  });
}

// The paper's P > 0 branch from L = 20 to L = 100 at 256 bits: it must stay on its branch where
// other roots lie 6e-4 apart. References: the root at L = 60 to 40 digits (ceres +
// polish at 320 bits along natural continuation, test_separatrix); each requested row polished
// again at 512 bits from its digits; the shooting baseline (rk8pd, double) while double can
// still resolve the residual (L <= 60; the condition grows like exp(lambda L)).
TEST(Continuation, PapersPositiveBranchFromTwentyToAHundredAt256BitsStaysOnItsBranch) {
  const ProblemSpec spec = paper_example("20", "-0.26166", "0.37532");
  const Branch branch = trace_branch(spec, options_in("length", "100", {"30", "40", "50", "60", "80"}, 256));
  ASSERT_TRUE(branch.reached) << branch.message;
  EXPECT_EQ(branch.folds, 0);
  const BranchPoint* at60 = row_at(branch, 60);
  ASSERT_NE(at60, nullptr);
  using Ref = Mpfr;
  MpfrPrecisionGuard guard(256);
  EXPECT_LT(std::abs(to_double(Ref(at60->unknowns[0].c_str()) - Ref("-0.2618487495599207805134568083979070811695"))), 1e-38);
  EXPECT_LT(std::abs(to_double(Ref(at60->unknowns[1].c_str()) - Ref("0.3753854445790919465284357134588109081732"))), 1e-38);
  for (const char* length : {"30", "40", "50", "60", "80", "100"}) {
    const BranchPoint* row = row_at(branch, std::stod(length));
    ASSERT_NE(row, nullptr) << length;
    EXPECT_EQ(row->status, SolveStatus::Converged) << length;
    EXPECT_LT(row->residual_norm, 1e-60) << length;
    // On the branch: within 1e-5 of the L = 60 root (it flattens to its limit past L = 30; the
    // nearest other roots are 6e-4 away).
    for (std::size_t j = 0; j < 2; ++j) EXPECT_NEAR(row->unknowns_double[j], at60->unknowns_double[j], 1e-5) << length;
    const ProblemSpec at_length = paper_example(length, row->unknowns[0], row->unknowns[1]);
    EXPECT_LT(polish_moves(at_length, *row, 512), 1e-55) << length;
    if (std::stod(length) <= 60) {
      EXPECT_LT(row->shooting_residual_norm, 1e-6) << length;
    }
  }
}

// Down in L the same branch meets a fold near L = 9.58, where it turns back into the branch of the
// P < 0 root: the fold is located (d L / ds = 0 there, and dr/dx is singular), passed, and the
// branch past it holds the root a direct solve at L = 20 reaches from (-2, -2).
TEST(Continuation, FoldOfThePapersBranchIsLocatedAndPassed) {
  const ProblemSpec spec = paper_example("20", "-0.26166", "0.37532");
  const Branch branch = trace_branch(spec, options_in("length", "5", {"12", "20"}));
  EXPECT_FALSE(branch.reached);  // past the fold the branch never gets below L = 9.58
  ASSERT_GE(branch.folds, 1);
  const BranchPoint* fold = nullptr;
  for (const BranchPoint& p : branch.points)
    if (p.kind == BranchPointKind::Fold && fold == nullptr) fold = &p;
  ASSERT_NE(fold, nullptr);
  EXPECT_NEAR(fold->parameter, 9.5796, 1e-3);
  EXPECT_LT(std::abs(fold->parameter_slope), 1e-6);
  for (const BranchPoint& p : branch.points) EXPECT_GE(p.parameter, fold->parameter - 1e-12) << "the fold is the minimum";
  {  // dr/dx at the fold: rank 1 of 2 (its smaller singular value vanishes with the slope)
    const ProblemSpec at_fold = paper_example(csv_number_text(fold->parameter), "0", "0");
    const BoundaryProblem<double> problem(at_fold);
    Eigen::MatrixXd J;
    int evaluations = 0;
    ASSERT_TRUE(detail::jacobian(problem, fold->unknowns_double, J, evaluations));
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
    EXPECT_LT(sv[1], 1e-6 * sv[0]);
  }
  std::vector<const BranchPoint*> at12, at20;
  for (const BranchPoint& p : branch.points) {
    if (p.kind == BranchPointKind::At && p.parameter == 12) at12.push_back(&p);
    if ((p.kind == BranchPointKind::At || p.kind == BranchPointKind::Start) && p.parameter == 20) at20.push_back(&p);
  }
  ASSERT_EQ(at12.size(), 2u);  // before and after the fold: two roots at L = 12
  ASSERT_EQ(at20.size(), 2u);
  for (const BranchPoint* p : {at12[0], at12[1], at20[0], at20[1]}) {
    EXPECT_EQ(p->status, SolveStatus::Converged);
    EXPECT_LT(p->shooting_residual_norm, 1e-9);
  }
  EXPECT_GT(std::abs(at12[0]->unknowns_double[1] - at12[1]->unknowns_double[1]), 0.1);
  ProblemSpec direct = paper_example("20", "-2", "-2");
  direct.solver.options.tolerance = 1e-12;
  const SolveSummary<double> s = solve<double>(direct);
  ASSERT_EQ(s.status, SolveStatus::Converged);
  for (std::size_t j = 0; j < 2; ++j) EXPECT_NEAR(at20[1]->unknowns_double[j], s.unknowns[j], 1e-9);
}

// The paper's root near (-0.2618, 0.3754) at L = 30, which no start of the 15 x 15 basin grid
// reaches (Basin.BranchesFindTheThirtyPositiveRootNoStartReaches): from the L = 20 default start (-2, -2) down in L through the fold and back up
// the P > 0 branch, it is the row at L = 30; the same digits as the 256-bit branch above.
TEST(Continuation, ThePositiveRootAtThirtyIsReachedThroughTheFoldFromTheDefaultStart) {
  const ProblemSpec spec = paper_example("20", "-2", "-2");
  const Branch branch = trace_branch(spec, options_in("length", "5", {"30"}));
  EXPECT_EQ(branch.folds, 1);
  const BranchPoint* at30 = row_at(branch, 30);
  ASSERT_NE(at30, nullptr);
  EXPECT_EQ(at30->status, SolveStatus::Converged);
  EXPECT_LT(at30->shooting_residual_norm, 1e-9);
  EXPECT_NEAR(at30->unknowns_double[0], -0.26184824176793819483, 1e-9);
  EXPECT_NEAR(at30->unknowns_double[1], 0.37538525769852755799, 1e-9);
}

}  // namespace
}  // namespace kirchhoff::ensembles
