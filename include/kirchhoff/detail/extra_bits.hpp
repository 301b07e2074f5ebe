#pragma once
/// \file
/// One evaluation in Mpfr at a raised precision, its result rounded back (the weak-force
/// position and the boundary problem's MPFR states use it where a formula loses known bits).

#include "kirchhoff/ivp.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// evaluate() at the working precision plus extra_bits (<= kMostExtraBits; the inputs it reads
/// are exact there), its result (a Vec3 or states) rounded back to the working precision.
template <class Evaluate>
auto at_extra_bits(int extra_bits, const Evaluate& evaluate) {
  const int bits = ScalarTraits<Mpfr>::bits();
  auto result = [&] {
    const MpfrPrecisionGuard guard(bits + extra_bits);
    return evaluate();
  }();
  set_precision(result, bits);
  return result;
}

}  // namespace kirchhoff::detail
