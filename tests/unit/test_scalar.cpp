#include <gtest/gtest.h>

#include <ceres/jet.h>

#include "kirchhoff/scalar.hpp"

namespace kirchhoff {
namespace {

TEST(ScalarTraits, MpfrPrecisionGuardSetsAndRestoresPrecision) {
  const int before = mpfr_working_bits();
  {
    MpfrPrecisionGuard guard(256);
    EXPECT_EQ(ScalarTraits<Mpfr>::bits(), 256);
    const Mpfr eps = ScalarTraits<Mpfr>::epsilon();
    EXPECT_LT(eps, Mpfr("1e-76"));
    EXPECT_GT(eps, Mpfr("1e-79"));
  }
  EXPECT_EQ(mpfr_working_bits(), before);
}

TEST(ScalarTraits, JetValuePart) {
  ceres::Jet<double, 2> x(1.5, 0);
  EXPECT_EQ(to_double(x), 1.5);
  EXPECT_EQ(to_double(ScalarTraits<ceres::Jet<double, 2>>::epsilon()), std::numeric_limits<double>::epsilon());
}

}  // namespace
}  // namespace kirchhoff
