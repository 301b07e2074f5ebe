// Pseudo-arclength continuation of a branch of equilibria (continuation.hpp).
#include "ensembles/continuation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

#include <Eigen/Dense>
#include <boost/multiprecision/eigen.hpp>

#include "ensembles/output_file.hpp"
#include "ensembles/runner.hpp"
#include "formats/plot_rods.hpp"
#include "kirchhoff/arclength.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/errors.hpp"
#include "kirchhoff/scalar_dispatch.hpp"
#include "table_text.hpp"

namespace kirchhoff::ensembles {

namespace {

template <class T>
using VectorT = ArcVector<T>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The parameter's value in the problem as written, and a reference to it in the problem in T.
const Decimal& parameter_in(const ProblemSpec& spec, const BranchParameter& p) {
  if (p.quantity == BranchParameter::Quantity::Length) return spec.rod.length;
  const auto* loaded = std::get_if<LoadedEnd<Decimal>>(&spec.right);
  if (loaded == nullptr)
    throw InvalidInput("--param", p.name + " is a load of the right end, which only clamped-loaded problems give; this one is " +
                                      to_string(spec.kind()) + " (use length)");
  return (p.quantity == BranchParameter::Quantity::Force ? loaded->force : loaded->moment)[static_cast<std::size_t>(p.component)];
}

template <class T>
T& parameter_in(Problem<T>& problem, const BranchParameter& p) {
  if (p.quantity == BranchParameter::Quantity::Length) return problem.rod.length;
  auto& loaded = std::get<LoadedEnd<T>>(problem.right);  // checked by the Decimal overload
  return (p.quantity == BranchParameter::Quantity::Force ? loaded.force : loaded.moment)[p.component];
}

template <class T>
T norm_of(const std::vector<T>& v) {
  using std::sqrt;
  T sum(0);
  for (const T& vi : v) sum += vi * vi;
  return sqrt(sum);
}

/// The branch in T: the residual G(x, lambda), the predictor, the correctors and the rows.
template <class T>
class Tracer {
 public:
  Tracer(const ProblemSpec& spec, const BranchOptions& options)
      : options_(options),
        base_(to_problem<T>(spec)),
        names_(BoundaryProblem<T>(base_).unknown_names()),
        base_double_(to_problem<double>(spec)),
        n_(static_cast<int>(names_.size())),
        m_(BoundaryProblem<T>(base_).num_residuals()),
        from_(to_scalar<T>(parameter_in(spec, options.parameter))),
        span_(to_scalar<T>(options.to) - from_),
        tolerance_(options.solve.tolerance) {}

  Tracer(const Tracer&) = delete;  // arc_ calls back into this object
  Tracer& operator=(const Tracer&) = delete;

  Branch trace() {
    const auto started = std::chrono::steady_clock::now();
    Branch branch;
    branch.parameter = options_.parameter;
    branch.unknown_names = names_;
    branch.precision_bits = ScalarTraits<T>::bits();
    branch.from = to_double(from_), branch.to = to_double(from_ + span_);
    seconds_ = [started] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };

    // The first point: the pipeline from the problem's start, at the working precision.
    const BoundaryProblem<T> problem(base_);
    const BoundaryProblem<double> problem_double(base_double_);
    const SolveSummary<T> first = solve<T>(problem, problem_double, problem.start(), options_.solve);
    for (const StageSummary& s : first.stages) evaluations_ += s.evaluations;
    if (first.status != SolveStatus::Converged) {
      branch.message = "the problem's start did not converge (" + first.message + "): no branch to follow";
      branch.seconds = seconds_();
      return branch;
    }
    // Finished at the working precision (the file's stages may stop at double's).
    std::vector<T> y = first.unknowns;
    y.push_back(T(0));
    if (const Correction c = correct_at(y, from_); c.converged) y = c.y;
    VectorT<T> tau;
    VectorT<T> along_u = VectorT<T>::Zero(n_ + 1);
    along_u[n_] = T(1);
    if (!arc_.tangent(y, along_u, tau)) {
      branch.message = "the Jacobian at the start cannot be evaluated: no tangent";
      branch.seconds = seconds_();
      return branch;
    }
    add_row(branch, 0, BranchPointKind::Start, y, lambda_of(y), tau);
    for (const Decimal& a : options_.at)
      if (to_scalar<T>(a) == from_) crossed_.push_back(&a);

    T h(options_.initial_step);
    int attempts = 0;
    branch.message = "maximum steps reached before the end";
    const InterruptScope interrupt;
    while (attempts < options_.max_steps) {
      if (interrupt.requested()) {
        branch.message = "interrupted (SIGINT): the branch traced so far is written";
        break;
      }
      ++attempts;
      const typename Arclength<T>::Step step = arc_.try_step(y, tau, h);
      if (!step.accepted) {
        ++branch.rejected_steps;
        h /= 2;
        if (h < T(options_.min_step)) {
          std::ostringstream why;
          why << "step below min_step (" << options_.min_step << ") at " << options_.parameter.name << " = "
              << to_double(lambda_of(y)) << ": "
              << (step.point.converged ? "the branch turns too sharply" : "the corrector does not converge there");
          branch.message = why.str();
          break;
        }
        continue;
      }
      ++branch.steps;
      if (finish_step(branch, y, tau, step.point.y, step.tangent)) {
        branch.reached = branch.points.back().status == SolveStatus::Converged;
        branch.message = branch.reached ? "reached " + options_.parameter.name + " = " + options_.to.text
                                        : "the point at " + options_.parameter.name + " = " + options_.to.text +
                                              " did not converge";
        break;
      }
      y = step.point.y, tau = step.tangent;
      if (arc_.easy(step, h)) h = std::min(T(1.5) * h, T(options_.max_step));
      if (y[n_] < T(-1)) {
        branch.message = "the branch turned back and left the range past the start";
        break;
      }
    }
    for (const Decimal& a : options_.at)
      if (std::find(crossed_.begin(), crossed_.end(), &a) == crossed_.end()) branch.at_missed.push_back(a.value);
    branch.seconds = seconds_();
    return branch;
  }

 private:
  using Correction = typename Arclength<T>::Correction;

  T lambda_of(const std::vector<T>& y) const { return from_ + span_ * y[static_cast<std::size_t>(n_)]; }

  static std::vector<T> difference(const std::vector<T>& a, const std::vector<T>& b) {
    std::vector<T> d(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
    return d;
  }

  /// G(x, lambda) into r; false where the problem is invalid there (a length <= 0) or the closed
  /// form cannot evaluate it.
  bool residual(const std::vector<T>& x, const T& lambda, std::vector<T>& r) const {
    Problem<T> p = base_;
    parameter_in(p, options_.parameter) = lambda;
    try {
      const BoundaryProblem<T> problem(p);
      if (problem.unknown_names() != names_) return false;  // the unknowns changed meaning
      return detail::try_residual(problem, std::vector<T>(x.begin(), x.begin() + n_), r);
    } catch (const InvalidInput&) {
      return false;
    }
  }

  bool residual_y(const std::vector<T>& y, std::vector<T>& r) const { return residual(y, lambda_of(y), r); }

  /// The point at exactly lambda (G(x, lambda) = 0 in x) from x's guess: y with u from lambda.
  Correction correct_at(const std::vector<T>& guess, const T& lambda) {
    const auto f = [&](const std::vector<T>& x, std::vector<T>& r) { return residual(x, lambda, r); };
    Correction c = arc_.newton(f, m_, std::vector<T>(guess.begin(), guess.begin() + n_));
    if (c.y.empty()) c.y.assign(guess.begin(), guess.begin() + n_);
    c.y.push_back((lambda - from_) / span_);
    return c;
  }

  /// The rows a step from (y, tau) to (next, tau_next) adds: the fold it passed, the requested
  /// values it crossed (in the order met), itself. True when it crossed `to` (the End row,
  /// converged or not, ends the branch there).
  bool finish_step(Branch& branch, const std::vector<T>& y, const VectorT<T>& tau, const std::vector<T>& next,
                   const VectorT<T>& tau_next) {
    const int step = branch.steps;
    if ((tau[n_] > 0) != (tau_next[n_] > 0)) {
      const auto [fold, fold_tau] = arc_.locate_fold(y, tau, next);
      ++branch.folds;
      if (crossings(branch, step, y, fold)) return true;
      add_row(branch, step, BranchPointKind::Fold, fold, lambda_of(fold), fold_tau);
      if (crossings(branch, step, fold, next)) return true;
    } else if (crossings(branch, step, y, next)) {
      return true;
    }
    add_row(branch, step, BranchPointKind::Step, next, lambda_of(next), tau_next);
    return false;
  }

  /// Rows at the requested values and at `to` strictly past a and up to b, where u is monotone
  /// between them; true when `to` was among them.
  bool crossings(Branch& branch, int step, const std::vector<T>& a, const std::vector<T>& b) {
    const T ua = a[static_cast<std::size_t>(n_)], ub = b[static_cast<std::size_t>(n_)];
    const auto between = [&](const T& u) { return ua < ub ? (u > ua && u <= ub) : (u < ua && u >= ub); };
    std::vector<std::pair<T, const Decimal*>> met;  // u of each value crossed
    for (const Decimal& value : options_.at) {
      const T u = (to_scalar<T>(value) - from_) / span_;
      if (between(u)) met.emplace_back(u, &value);
    }
    const bool ends = between(T(1));
    if (ends) met.emplace_back(T(1), &options_.to);
    std::sort(met.begin(), met.end(), [&](const auto& p, const auto& q) { return ua < ub ? p.first < q.first : p.first > q.first; });
    for (const auto& [u, value] : met) {
      const T w = (u - ua) / (ub - ua);
      std::vector<T> guess(a.size());
      for (std::size_t j = 0; j < a.size(); ++j) guess[j] = a[j] + w * (b[j] - a[j]);
      const T lambda = to_scalar<T>(*value);
      const Correction c = correct_at(guess, lambda);
      VectorT<T> t;
      VectorT<T> direction(n_ + 1);
      for (int j = 0; j <= n_; ++j) direction[j] = b[static_cast<std::size_t>(j)] - a[static_cast<std::size_t>(j)];
      if (!arc_.tangent(c.y, direction, t)) t = direction / direction.norm();
      const bool is_end = value == &options_.to;
      add_row(branch, step, is_end ? BranchPointKind::End : BranchPointKind::At, c.y, lambda, t, &c);
      if (is_end) return true;
      crossed_.push_back(value);
    }
    return false;
  }

  void add_row(Branch& branch, int step, BranchPointKind kind, const std::vector<T>& y, const T& lambda,
               const VectorT<T>& tau, const Correction* at = nullptr) {
    BranchPoint p;
    p.step = step;
    p.kind = kind;
    p.parameter = to_double(lambda);
    std::vector<T> r;
    const std::vector<T> x(y.begin(), y.begin() + n_);
    const bool evaluable = residual(x, lambda, r);
    const T residual_norm = evaluable ? norm_of(r) : T(0);
    p.residual_norm = evaluable ? to_double(residual_norm) : kNaN;
    p.status = evaluable && (at == nullptr || at->converged) && residual_norm <= tolerance_
                   ? SolveStatus::Converged
                   : SolveStatus::NotConverged;
    for (const T& v : x) p.unknowns.push_back(to_decimal_string(v));
    p.unknowns_double = to_doubles(x);
    p.shooting_residual_norm = shooting_check(p.unknowns_double, p.parameter);
    p.parameter_slope = to_double(span_ * tau[n_]);
    p.evaluations = evaluations_ + arc_.evaluations - evaluations_reported_;
    evaluations_reported_ = evaluations_ + arc_.evaluations;
    p.seconds = seconds_();
    branch.points.push_back(std::move(p));
  }

  /// |r| of the shooting baseline (rk8pd, double) at x and lambda; NaN where it fails.
  double shooting_check(const std::vector<double>& x, double lambda) const {
    Problem<double> p = base_double_;
    parameter_in(p, options_.parameter) = lambda;
    try {
      const std::vector<double> r = shooting_residual(BoundaryProblem<double>(p), x);
      return norm_of(r);
    } catch (const std::exception&) {
      return kNaN;
    }
  }

  const BranchOptions& options_;
  Problem<T> base_;
  std::vector<std::string> names_;
  Problem<double> base_double_;
  int n_ = 0, m_ = 0;
  T from_{0}, span_{1}, tolerance_{0};
  int evaluations_ = 0, evaluations_reported_ = 0;  ///< the first solve's; arc_ counts the rest
  Arclength<T> arc_{[this](const std::vector<T>& y, std::vector<T>& r) { return residual_y(y, r); }, m_, tolerance_,
                    ArclengthOptions{options_.max_corrector_iterations, options_.max_correction, options_.max_turn}};
  std::vector<const Decimal*> crossed_;  ///< requested values that got their row
  std::function<double()> seconds_;
};

}  // namespace

BranchParameter parse_branch_parameter(const std::string& name) {
  BranchParameter p;
  p.name = name;
  if (name == "length") return p;
  const auto component = [&](char c) { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1; };
  for (const auto& [prefix, quantity] : {std::pair{std::string("force_"), BranchParameter::Quantity::Force},
                                         std::pair{std::string("moment_"), BranchParameter::Quantity::Moment}})
    if (name.size() == prefix.size() + 1 && name.compare(0, prefix.size(), prefix) == 0 && component(name.back()) >= 0) {
      p.quantity = quantity;
      p.component = component(name.back());
      return p;
    }
  throw InvalidInput("--param", "unknown parameter '" + name +
                                    "' (expected length, force_x, force_y, force_z, moment_x, moment_y or moment_z)");
}

const char* to_string(BranchPointKind kind) {
  switch (kind) {
    case BranchPointKind::Start: return "start";
    case BranchPointKind::Step: return "step";
    case BranchPointKind::At: return "at";
    case BranchPointKind::Fold: return "fold";
    case BranchPointKind::End: return "end";
  }
  return "step";
}

Branch trace_branch(const ProblemSpec& spec, const BranchOptions& options) {
  const double from = parameter_in(spec, options.parameter).value;
  if (!std::isfinite(options.to.value)) throw InvalidInput("--to", "must be a finite number, got '" + options.to.text + "'");
  for (const Decimal& a : options.at)
    if (!std::isfinite(a.value)) throw InvalidInput("--at", "must be finite numbers, got '" + a.text + "'");
  if (options.to.value == from)
    throw InvalidInput("--to", "equals the problem's " + options.parameter.name + " (" + options.to.text + "): nothing to trace");
  if (options.parameter.quantity == BranchParameter::Quantity::Length) {
    if (!(options.to.value > 0)) throw InvalidInput("--to", "a length must be > 0, got " + options.to.text);
    for (const Decimal& a : options.at)
      if (!(a.value > 0)) throw InvalidInput("--at", "a length must be > 0, got " + a.text);
  }
  if (!(options.min_step > 0 && options.min_step <= options.initial_step && options.initial_step <= options.max_step))
    throw InvalidInput("--step", "needs 0 < min_step <= initial_step <= max_step");
  return with_scalar_for_bits(options.precision_bits, [&]<class T>() { return Tracer<T>(spec, options).trace(); });
}

void write_branch(const Branch& branch, const std::string& folder) {
  std::ostringstream csv;
  csv << "step,point,param,status,residual_norm";
  for (const std::string& name : branch.unknown_names) csv << ',' << name;
  csv << ",shooting_residual_norm,parameter_slope,evaluations,seconds\n";
  for (const BranchPoint& p : branch.points) {
    csv << p.step << ',' << to_string(p.kind) << ',' << csv_number(p.parameter) << ',' << to_string(p.status) << ','
        << csv_number(p.residual_norm);
    for (const std::string& u : p.unknowns) csv << ',' << u;
    csv << ',' << csv_number(p.shooting_residual_norm) << ',' << csv_number(p.parameter_slope) << ',' << p.evaluations
        << ',' << csv_number(p.seconds) << '\n';
  }
  write_file_atomically(folder + "/branch.csv", csv.str());

  std::vector<plot::Curve> curves;
  for (std::size_t k = 0; k < branch.unknown_names.size(); ++k) {
    plot::Curve curve;
    curve.label = branch.unknown_names[k];
    for (const BranchPoint& p : branch.points) {
      curve.x.push_back(p.parameter);
      curve.y.push_back(p.unknowns_double[k]);
    }
    curves.push_back(std::move(curve));
  }
  plot::Curve marked;  // the rows asked for and the folds
  marked.label = "--at, --to, folds";
  marked.style = 0;
  marked.symbol = 2;
  marked.colour = 15;
  for (const BranchPoint& p : branch.points)
    if (p.kind == BranchPointKind::At || p.kind == BranchPointKind::End || p.kind == BranchPointKind::Fold)
      for (double v : p.unknowns_double) marked.x.push_back(p.parameter), marked.y.push_back(v);
  if (!marked.x.empty()) curves.push_back(std::move(marked));
  plot::PlotOptions options;
  options.title = "branch in " + branch.parameter.name + " (" + std::to_string(branch.precision_bits) + " bits)";
  options.x_label = branch.parameter.name;
  options.y_label = "unknowns (scaled units)";
  options.equal_aspect = false;
  options.legend_outside = curves.size() > 4;
  write_file_atomically(folder + "/branch.png", [&](const std::string& file) { plot::plot_curves(curves, options, file); });
}

}  // namespace kirchhoff::ensembles
