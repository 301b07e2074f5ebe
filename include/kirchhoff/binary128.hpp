#pragma once
/// \file
/// IEEE binary128 (113-bit significand, libquadmath) as a scalar of the library: the type, its
/// ScalarTraits and the declarations of its compiled instantiations. Optional: the other headers
/// do not need it. It needs what the library was compiled with: GCC's GNU mode (-std=gnu++20;
/// CMake: CXX_EXTENSIONS ON), in which Boost.Math uses __float128 (BOOST_MATH_USE_FLOAT128), and
/// libquadmath (CMake: link kirchhoff::binary128; pkg-config: kirchhoff-binary128).

#include <limits>

#include <boost/math/tools/config.hpp>
#if !defined(BOOST_MATH_USE_FLOAT128)
#error "<kirchhoff/binary128.hpp> needs GCC in GNU mode (-std=gnu++20), as the library was compiled"
#endif
#include <boost/multiprecision/float128.hpp>
#include <boost/multiprecision/eigen.hpp>  // Eigen::NumTraits

#include "kirchhoff/boundary.hpp"
#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff {

/// IEEE binary128 (113-bit significand), through libquadmath.
using Binary128 = boost::multiprecision::float128;

template <>
struct ScalarTraits<Binary128> {
  static Binary128 epsilon() { return std::numeric_limits<Binary128>::epsilon(); }
  static Binary128 pi() { return boost::math::constants::pi<Binary128>(); }
  static double to_double(const Binary128& x) { return x.convert_to<double>(); }
  static int bits() { return 113; }
};

// Compiled once in src/instantiations.cpp.
extern template class ClosedFormRod<Binary128>;
extern template class BoundaryProblem<Binary128>;

}  // namespace kirchhoff
