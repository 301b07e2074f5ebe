// Explicit instantiations of the templated core for the library's plain scalar types (declared
// `extern template` in the headers, so that users do not compile them again).
#include "kirchhoff/binary128.hpp"
#include "kirchhoff/boundary.hpp"
#include "kirchhoff/closed_form.hpp"

namespace kirchhoff {
template class ClosedFormRod<double>;
template class ClosedFormRod<long double>;
template class ClosedFormRod<Binary128>;
template class ClosedFormRod<Mpfr>;
template class BoundaryProblem<double>;
template class BoundaryProblem<long double>;
template class BoundaryProblem<Binary128>;
template class BoundaryProblem<Mpfr>;
}  // namespace kirchhoff
