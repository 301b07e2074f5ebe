#pragma once
/// The basin grid of the paper's example that the ensemble tests and studies share.

#include "ensembles/basin.hpp"
#include "kirchhoff/paper_example.hpp"

namespace kirchhoff::test {

/// points x points starts of (M3, P) in [-2, 2]^2, the paper's solver options, `threads`
/// threads, no progress line.
inline ensembles::BasinOptions paper_grid(int points, int threads) {
  ensembles::BasinOptions options;
  options.axes = {ensembles::BasinAxis{"M3", -2, 2, points}, ensembles::BasinAxis{"P", -2, 2, points}};
  options.solve = paper_example("10.0", "-2.0", "-2.0").solver.options;
  options.runner.threads = threads;
  options.runner.progress = false;
  return options;
}

}  // namespace kirchhoff::test
