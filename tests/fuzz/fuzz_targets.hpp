#pragma once
// The bodies of the libFuzzer targets (tests/fuzz/fuzz_main.cpp) and of their replay in the
// GoogleTest suite (tests/unit/test_fuzz_regressions.cpp): each takes any bytes, lets the library
// refuse them cleanly (kirchhoff::InvalidInput, or a solve that says it did not converge) and
// throws FuzzDefect for anything the contract forbids (docs/problem-format.md, errors.hpp):
//   reader       any text as a problem, closed-form or scene file: parsed and validated, or
//                InvalidInput; no other exception;
//   closed_form  the closed form on parameters from bytes (double, or MPFR at 24..88 bits):
//                InvalidInput, or every number of every state finite;
//   solve        a problem of any kind from bytes: its residual at unknowns from bytes, then a
//                short solve (every budget <= 16 evaluations); every stage within its budget
//                (give or take the step it may finish), and a "converged" verdict must have a
//                finite result whose residual, recomputed, meets the tolerance.
// A crash, a sanitizer report or a FuzzDefect is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace kirchhoff::fuzz {

/// A broken contract, with what was seen.
class FuzzDefect : public std::logic_error {
 public:
  explicit FuzzDefect(const std::string& what) : std::logic_error(what) {}
};

void reader(const std::uint8_t* data, std::size_t size);
void closed_form(const std::uint8_t* data, std::size_t size);
void solve(const std::uint8_t* data, std::size_t size);

}  // namespace kirchhoff::fuzz
