#pragma once
// The numerical rank of a Jacobian dr/dx (SolveOptions::compute_rank): the dimension of the
// solutions through a root is the unknowns less it.

#include "stage.hpp"

namespace kirchhoff::solver_detail {

/// Singular values of J (in double) above `threshold` times the largest. J is accurate to about
/// eps^(2/3) of T (a central difference), far below the default threshold 1e-8, so that double
/// suffices for the decomposition.
template <class T>
int numerical_rank(const MatrixT<T>& J, double threshold);

}  // namespace kirchhoff::solver_detail
