// The multiple-shooting stage: [0, L] cut into k segments, the state at each interior node
// (position, rotation vector of the frame, moment) unknowns beside the problem's own, each segment
// by the closed form from its node, Levenberg-Marquardt with exact (Jet) derivatives on the
// matching conditions and the problem's end residual, in double. Returns the problem's unknowns;
// runs only where they are not yet at a root.

#include <algorithm>
#include <array>
#include <cmath>
#include <new>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "ceres_stage.hpp"
#include "stage.hpp"

namespace kirchhoff::solver_detail {

namespace {

/// Unknowns of one interior node: position (3), rotation vector of the frame relative to the
/// node's reference frame (3), moment (3); global frame, scaled units.
constexpr int kNodeUnknowns = 9;
/// Matching conditions at a node: position / h, d1, d2, moment * h (h the segment length), so
/// that each is O(1) for a rod bent on the scale of its segments.
constexpr int kMatchResiduals = 12;

/// The state at a node from its unknowns p: the frame is rotation(p[3..5]) applied to `reference`
/// (its columns d1, d2, d3), so that the frame stays orthonormal and p[3..5] = 0 is the reference.
template <class J>
RodIvpState<J> node_state(const J* p, const Mat3<double>& reference) {
  J rotation[9];  // column major
  ceres::AngleAxisToRotationMatrix(p + 3, rotation);
  Mat3<J> frame;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 3; ++i) {
      frame(i, c) = J(0);
      for (int k = 0; k < 3; ++k) frame(i, c) += rotation[3 * k + i] * J(reference(k, c));
    }
  return {Vec3<J>(p[0], p[1], p[2]), frame.col(0), frame.col(1), frame.col(2), Vec3<J>(p[6], p[7], p[8])};
}

/// The matching residual (kMatchResiduals) of a segment's end state against the next node's.
template <class J>
void match(const RodIvpState<J>& end, const RodIvpState<J>& node, double h, J* r) {
  const Vec3<J> dR = (end.R - node.R) / J(h), e1 = end.d1 - node.d1, e2 = end.d2 - node.d2;
  const Vec3<J> dM = (end.M - node.M) * J(h);
  for (int i = 0; i < 3; ++i) {
    r[i] = dR[i];
    r[3 + i] = e1[i];
    r[6 + i] = e2[i];
    r[9 + i] = dM[i];
  }
}

/// One segment [a h, (a + 1) h]: from the left clamp (the problem's own unknowns x: `from` is
/// null) or from a node's unknowns, to the next node (matching) or, for the last, to the
/// problem's end_residual at L. Parameters: x, then the start node (if any), then the end node
/// (if any). The force is the problem's, from x (constant along the rod).
struct Segment {
  const BoundaryProblem<double>* problem;
  double h;                     ///< segment length
  const Mat3<double>* from;     ///< reference frame of the start node, null: the left clamp
  const Mat3<double>* to;       ///< reference frame of the end node, null: the right end
  template <class J>
  bool evaluate(const J* x, const J* start, const J* end_node, J* r) const {
    const auto fill = [&](J* out) {
      const RodIvpState<J> end =
          from == nullptr ? problem->states<J>(x, {J(h)})[0]
                          : states_from_left_end<J>(node_state(start, *from), problem->force<J>(x),
                                                    J(problem->twist_ratio()), J(h), {J(h)})[0];
      if (to != nullptr) {
        match(end, node_state(end_node, *to), h, out);
      } else {
        problem->end_residual<J>(end, out);
      }
    };
    std::array<J, std::max(kMaxResiduals, kMatchResiduals)> buffer;
    const int m = to != nullptr ? kMatchResiduals : problem->num_residuals();
    if (!detail::evaluates(fill, buffer.data(), m)) return false;
    std::copy(buffer.begin(), buffer.begin() + m, r);
    return true;
  }
};

/// A Segment for Ceres' AutoDiffCostFunction, by its parameter blocks.
struct SegmentClampToNode : Segment {
  template <class J>
  bool operator()(const J* x, const J* to_node, J* r) const { return evaluate<J>(x, nullptr, to_node, r); }
};
struct SegmentNodeToNode : Segment {
  template <class J>
  bool operator()(const J* x, const J* from_node, const J* to_node, J* r) const {
    return evaluate<J>(x, from_node, to_node, r);
  }
};
struct SegmentNodeToEnd : Segment {
  template <class J>
  bool operator()(const J* x, const J* from_node, J* r) const { return evaluate<J>(x, from_node, nullptr, r); }
};

/// The interior nodes' initial state at s = j L / k, j = 1 .. k-1: the closed form from x (a
/// single shooting pass), and where it cannot be evaluated there, the straight rod on from the
/// last node it could (its frame and moment kept). Throws where x cannot be placed at all.
std::vector<RodIvpState<double>> initial_nodes(const BoundaryProblem<double>& problem, const std::vector<double>& x,
                                               int segments, double h) {
  RodIvpState<double> last = problem.initial_state(x);  // throws where x cannot be placed
  double s_last = 0;
  std::vector<RodIvpState<double>> nodes;
  for (int j = 1; j < segments; ++j) {
    const double s = j * h;
    RodIvpState<double> y;
    bool ok = false;
    try {
      y = problem.states<double>(x.data(), {s})[0];
      double packed[kRodIvpDimension];
      pack_state(y, packed);
      ok = std::all_of(packed, packed + kRodIvpDimension, [](double v) { return std::isfinite(v); });
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) {
      y = last;
      y.R = last.R + (s - s_last) * last.d3;
    }
    nodes.push_back(y);
    last = y, s_last = s;
  }
  return nodes;
}

}  // namespace

std::vector<double> multiple_shooting_stage(const StageInput<double>& in, const std::vector<double>& x,
                                            StageSummary& stage) {
  const BoundaryProblem<double>& problem = in.problem;
  const SolveOptions& options = in.options;
  const MultipleShootingOptions& o = options.multiple_shooting;
  if (already_at_root(problem, x, o.at_root_tolerance, options,
                      "already at a root (|r| <= at_root_tolerance in double): nothing to shoot", stage))
    return x;
  SolveOptions local = options;
  local.deflated_roots.clear();  // the matching conditions are not deflated
  if (o.segments == 1) return ceres_refine(problem, x, local, stage);
  const int k = o.segments;
  const double h = to_double(problem.length()) / k;
  std::vector<RodIvpState<double>> nodes;
  try {
    nodes = initial_nodes(problem, x, k, h);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& error) {
    stage.message = std::string("not evaluable at the start: ") + error.what();
    return x;
  }
  std::vector<Mat3<double>> frames(nodes.size());
  std::vector<std::array<double, kNodeUnknowns>> p(nodes.size());
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    frames[j].col(0) = nodes[j].d1, frames[j].col(1) = nodes[j].d2, frames[j].col(2) = nodes[j].d3;
    p[j] = {nodes[j].R[0], nodes[j].R[1], nodes[j].R[2], 0, 0, 0, nodes[j].M[0], nodes[j].M[1], nodes[j].M[2]};
  }
  std::vector<double> y = x;
  ceres::Problem cp;
  std::visit(
      [&](const auto& end) {
        // The kind's sizes at compile time, as in ceres_refine.
        using End = std::decay_t<decltype(end)>;
        constexpr int n = End::num_unknowns, m = End::num_residuals;
        cp.AddResidualBlock(new ceres::AutoDiffCostFunction<SegmentClampToNode, kMatchResiduals, n, kNodeUnknowns>(
                                new SegmentClampToNode{{&problem, h, nullptr, &frames[0]}}),
                            nullptr, y.data(), p[0].data());
        for (int j = 1; j + 1 < k; ++j)
          cp.AddResidualBlock(
              new ceres::AutoDiffCostFunction<SegmentNodeToNode, kMatchResiduals, n, kNodeUnknowns, kNodeUnknowns>(
                  new SegmentNodeToNode{{&problem, h, &frames[j - 1], &frames[j]}}),
              nullptr, y.data(), p[j - 1].data(), p[j].data());
        cp.AddResidualBlock(new ceres::AutoDiffCostFunction<SegmentNodeToEnd, m, n, kNodeUnknowns>(
                                new SegmentNodeToEnd{{&problem, h, &frames[k - 2], nullptr}}),
                            nullptr, y.data(), p[k - 2].data());
      },
      problem.problem().right);
  levenberg_marquardt(cp, local, stage);
  // The problem's own unknowns, judged by the ordinary residual (run_stage): kept only where
  // they lower it, so that a failed stage leaves the start to the next.
  std::vector<double> r0, r1;
  const bool ok0 = detail::try_residual(problem, x, r0), ok1 = detail::try_residual(problem, y, r1);
  if (ok1 && (!ok0 || detail::half_squared_norm(r1) < detail::half_squared_norm(r0))) return y;
  stage.message += "; the ordinary residual did not fall: unknowns unchanged";
  return x;
}

}  // namespace kirchhoff::solver_detail
