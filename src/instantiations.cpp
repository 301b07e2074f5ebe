// Explicit instantiations of the templated core for the library's plain scalar types.
#include "kirchhoff/closed_form.hpp"

namespace kirchhoff {
template class ClosedFormRod<double>;
template class ClosedFormRod<long double>;
template class ClosedFormRod<Binary128>;
template class ClosedFormRod<Mpfr>;
}  // namespace kirchhoff
