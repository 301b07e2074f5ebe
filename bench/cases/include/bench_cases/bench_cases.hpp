#pragma once
/// Benchmark definitions shared by `kirchhoff bench` and the kirchhoff_bench binary (bench/), so
/// that both time exactly the same code. All cases run on the paper's example at L = 10
/// (docs/cli.md, "bench").

#include <string>

#include "kirchhoff/closed_form.hpp"
#include "kirchhoff/decimal.hpp"
#include "kirchhoff/detail/mpfr_fast.hpp"

namespace kirchhoff::bench_cases {

/// The paper's rod: L = 10, b = 0.8, and Table 1's converged integrals with z0 = 0.
inline const Decimal kPaperLength{"10", 10.0};

template <class T>
RodParameters<T> paper_rod_parameters() {
  return RodParameters<T>{to_scalar<T>(Decimal("0.8", 0.8)),         to_scalar<T>(Decimal("0.1047394998", 0.1047394998)),
                          to_scalar<T>(Decimal("-0.2618487496", -0.2618487496)), to_scalar<T>(Decimal("-0.2583", -0.2583)),
                          to_scalar<T>(Decimal("-0.374", -0.374)),    T(0), T(0), T(0)};
}

/// Registers with Google Benchmark (times in nanoseconds): eval_at_L/double, eval_at_L/mpfr256,
/// eval_at_L/mpfr1024 and their _carlson twins (ClosedFormRod<T>::state(L)) and, once include/kirchhoff/shooting.hpp provides it,
/// shoot_at_L/rk8pd_1e-12. Repetitions and the minimum time are left to the caller's flags.
void register_core_benchmarks();

}  // namespace kirchhoff::bench_cases
