#pragma once
/// \file
/// A working precision chosen at run time (a problem file's "precision_bits", a command's
/// --precision), mapped to the scalar type that computes at it. It reaches Binary128, so it needs
/// what <kirchhoff/binary128.hpp> needs (GNU mode, CMake: link kirchhoff::binary128) and is not
/// part of <kirchhoff/kirchhoff.hpp>.

#include "kirchhoff/binary128.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// Calls `body.template operator()<T>()` with the scalar type of `bits`: 53 double, 64 long double,
/// 113 Binary128, anything else Mpfr at that precision (set on the calling thread for the
/// duration of the call).
template <class Body>
decltype(auto) with_scalar_for_bits(int bits, Body&& body) {
  switch (bits) {
    case 53: return body.template operator()<double>();
    case 64: return body.template operator()<long double>();
    case 113: return body.template operator()<Binary128>();
    default: {
      MpfrPrecisionGuard precision(bits);
      return body.template operator()<Mpfr>();
    }
  }
}

}  // namespace kirchhoff
