// Explicit instantiations of the templated core for the library's scalar types.
#include "kirchhoff/scalar.hpp"
