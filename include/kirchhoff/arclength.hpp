#pragma once
/// \file
/// Pseudo-arclength continuation (Keller) of the roots of G(y) = 0, y = (x, u) in R^(n+1) with G
/// in R^m (m >= n, rank n along the branch; less where the kind has a family of roots): the
/// tangent, the minimum-norm Newton corrector, one predictor-corrector step with its acceptance
/// tests, and the bisection that locates a fold of u. In any scalar T. The continuation of a
/// branch of equilibria in a problem parameter u (rescaled) is built on it. The solver's homotopy
/// stage (solve_options.hpp, Stage::Continuation) keeps its own natural continuation: on random
/// clamped-position problems this corrector stalls where natural continuation does (a singular
/// point of the unknowns, not a fold), so it gains nothing there.

#include <cmath>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "kirchhoff/scalar.hpp"
#include "kirchhoff/solver.hpp"

namespace kirchhoff {

/// The corrector's budget and a step's acceptance tests (Arclength::try_step).
struct ArclengthOptions {
  int max_corrector_iterations = 16;  ///< Newton iterations per point
  double max_correction = 0.25;       ///< |y_corrected - y_predicted| / step at most
  double max_turn = 0.3;              ///< radians between consecutive tangents at most
};

/// A point or tangent of the continuation, y = (x, u), as an Eigen vector.
template <class T>
using ArcVector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// The continuation machinery over one residual G (m entries; false where not evaluable).
template <class T>
class Arclength {
 public:
  /// G(y, r): writes the m residuals of y to r; false where G cannot be evaluated.
  using Residual = std::function<bool(const std::vector<T>&, std::vector<T>&)>;

  /// A corrected point: converged when |G| <= tolerance.
  struct Correction {
    std::vector<T> y;        ///< the corrected point (empty when the corrector failed to evaluate)
    T residual_norm{0};      ///< |G| (the first m entries of the corrected system)
    bool converged = false;  ///< |G| <= tolerance
  };

  /// A trial step: accepted when its corrector converged with Newton contracting, the correction
  /// is at most max_correction of the step and the tangent turned by at most max_turn.
  struct Step {
    bool accepted = false;    ///< the tests passed
    Correction point;         ///< the corrected point
    ArcVector<T> tangent;     ///< the unit tangent at the corrected point
    T correction{0};          ///< |y_corrected - y_predicted|
    T turn_cos{1};            ///< cos of the angle between the tangents
  };

  /// G with m entries; a point is converged when |G| <= tolerance.
  Arclength(Residual g, int m, T tolerance, ArclengthOptions options = {})
      : g_(std::move(g)), m_(m), tolerance_(std::move(tolerance)), options_(options) {}

  int evaluations = 0;  ///< of G, every call here

  /// The unit tangent at y: J tau = 0 with previous . tau = 1 (least squares, minimum norm),
  /// normalised: it continues `previous`.
  bool tangent(const std::vector<T>& y, const ArcVector<T>& previous, ArcVector<T>& tau) {
    const int n1 = static_cast<int>(y.size());
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> J;
    if (!detail::jacobian_of(g_, m_, y, J, evaluations)) return false;
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> A(m_ + 1, n1);
    A.topRows(m_) = J;
    A.row(m_) = previous.transpose();
    ArcVector<T> b = ArcVector<T>::Zero(m_ + 1);
    b[m_] = T(1);
    tau = A.completeOrthogonalDecomposition().solve(b);
    const T length = tau.norm();
    if (!is_finite(length) || !(length > 0)) return false;
    tau /= length;
    return true;
  }

  /// Minimum-norm Newton on f (rows entries, the first m of them G) from y. Converged when |G| <=
  /// tolerance; it goes on while the steps contract (each at most half the previous) down to a
  /// few ulps. A step that does not contract before the tolerance is met fails the point: the
  /// start lies outside Newton's basin (the predictor went too far).
  template <class F>
  Correction newton(const F& f, int rows, std::vector<T> y) {
    using std::abs;
    Correction out;
    std::vector<T> r;
    ++evaluations;
    if (!f(y, r)) return out;
    T current = norm(r);
    T previous_step = std::numeric_limits<T>::infinity();
    const T ulps = T(8) * ScalarTraits<T>::epsilon();
    for (int k = 0; k < options_.max_corrector_iterations && current != 0; ++k) {
      Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> J;
      if (!detail::jacobian_of(f, rows, y, J, evaluations)) return out;
      ArcVector<T> rv(rows);
      for (int i = 0; i < rows; ++i) rv[i] = r[static_cast<std::size_t>(i)];
      const ArcVector<T> d = J.completeOrthogonalDecomposition().solve(rv);
      bool at_floor = true;
      for (std::size_t j = 0; j < y.size(); ++j)
        if (abs(d[static_cast<int>(j)]) > ulps * std::max<T>(T(1), T(abs(y[j])))) at_floor = false;
      if (at_floor) break;
      const T step = d.norm();
      if (step > previous_step / 2) {
        if (current <= tolerance_) break;  // rounding noise past the tolerance
        return out;
      }
      std::vector<T> trial = y;
      for (std::size_t j = 0; j < y.size(); ++j) trial[j] -= d[static_cast<int>(j)];
      std::vector<T> rt;
      ++evaluations;
      if (!f(trial, rt)) return out;
      const T trial_norm = norm(rt);
      if (current <= tolerance_ && !(trial_norm < current)) break;
      y = std::move(trial), r = std::move(rt), current = trial_norm, previous_step = step;
    }
    out.y = std::move(y);
    out.residual_norm = current;
    out.converged = current <= tolerance_;
    return out;
  }

  /// The corrector of a step: G(y) = 0 and tau . (y - predicted) = 0.
  Correction correct_along(const std::vector<T>& predicted, const ArcVector<T>& tau) {
    const auto f = [&](const std::vector<T>& v, std::vector<T>& r) {
      if (!g_(v, r)) return false;
      T c(0);
      for (std::size_t j = 0; j < v.size(); ++j) c += tau[static_cast<int>(j)] * (v[j] - predicted[j]);
      r.push_back(c);
      return true;
    };
    return newton(f, m_ + 1, predicted);
  }

  /// Predicts y + h tau, corrects, and tests the step (see Step).
  Step try_step(const std::vector<T>& y, const ArcVector<T>& tau, const T& h) {
    Step s;
    std::vector<T> predicted = y;
    for (std::size_t j = 0; j < y.size(); ++j) predicted[j] += h * tau[static_cast<int>(j)];
    s.point = correct_along(predicted, tau);
    if (!s.point.converged || !tangent(s.point.y, tau, s.tangent)) return s;
    T squared(0);
    for (std::size_t j = 0; j < y.size(); ++j) squared += (s.point.y[j] - predicted[j]) * (s.point.y[j] - predicted[j]);
    using std::sqrt;
    s.correction = sqrt(squared);
    s.turn_cos = tau.dot(s.tangent);
    s.accepted = s.correction <= T(options_.max_correction) * h && s.turn_cos >= T(std::cos(options_.max_turn));
    return s;
  }

  /// True when the step was easy (a tenth of the correction allowed, half the turn): grow it.
  bool easy(const Step& s, const T& h) const {
    return s.correction <= T(0.1 * options_.max_correction) * h && s.turn_cos >= T(std::cos(options_.max_turn / 2));
  }

  /// The fold of the last coordinate between y (tangent tau) and next: bisection in arclength
  /// along tau for where the tangent's last component changes sign, to sqrt(eps) of the step.
  std::pair<std::vector<T>, ArcVector<T>> locate_fold(const std::vector<T>& y, const ArcVector<T>& tau,
                                                      const std::vector<T>& next) {
    using std::sqrt;
    const int u = static_cast<int>(y.size()) - 1;
    T lo(0), hi(0);
    for (std::size_t j = 0; j < y.size(); ++j) hi += tau[static_cast<int>(j)] * (next[j] - y[j]);
    const T resolution = sqrt(ScalarTraits<T>::epsilon()) * hi;
    std::vector<T> best = next;
    ArcVector<T> best_tau = tau;
    for (int k = 0; k < 200 && hi - lo > resolution; ++k) {
      const T mid = (lo + hi) / 2;
      std::vector<T> predicted = y;
      for (std::size_t j = 0; j < y.size(); ++j) predicted[j] += mid * tau[static_cast<int>(j)];
      const Correction c = correct_along(predicted, tau);
      ArcVector<T> t;
      if (!c.converged || !tangent(c.y, tau, t)) break;  // keep the best bracket so far
      if ((t[u] > 0) == (tau[u] > 0)) {
        lo = mid;
      } else {
        hi = mid;
        best = c.y, best_tau = t;
      }
    }
    return {best, best_tau};
  }

 private:
  /// |G|: the first m entries.
  T norm(const std::vector<T>& r) const {
    using std::sqrt;
    T sum(0);
    for (int i = 0; i < m_; ++i) sum += r[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)];
    return sqrt(sum);
  }

  Residual g_;
  int m_;
  T tolerance_;
  ArclengthOptions options_;
};

}  // namespace kirchhoff
