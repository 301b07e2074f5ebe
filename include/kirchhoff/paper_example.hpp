#pragma once
/// \file
/// The example of Shu & Weber, Sec. 4 (Table 1): a human hair, E = 3.89e10 dyn/cm^2, nu = 0.25,
/// r = 0.005 cm, clamped at the origin with d1 = (0, 0, 1), d2 = (1, 0, 0); at the right end the
/// force (0, 0, -2) dyn and the moment (0, 0, 5) dyn cm. Lengths in cm.

#include <string>

#include "kirchhoff/problem_spec.hpp"

namespace kirchhoff {

/// The clamped-loaded problem of length `length` from the start (M3, P); numbers as decimal text
/// so that runs at any precision receive them exactly.
inline ProblemSpec paper_example(const std::string& length, const std::string& start_M3, const std::string& start_P) {
  const auto dec = [](const std::string& text) { return Decimal(text, std::stod(text)); };
  ProblemSpec spec;
  spec.rod.length = dec(length);
  spec.rod.young_modulus = dec("3.89e10");
  spec.rod.poisson_ratio = dec("0.25");
  spec.rod.radius = dec("0.005");
  spec.left = {{dec("0"), dec("0"), dec("0")}, {dec("0"), dec("0"), dec("1")}, {dec("1"), dec("0"), dec("0")}};
  spec.right = LoadedEnd<Decimal>{{dec("0"), dec("0"), dec("-2")}, {dec("0"), dec("0"), dec("5")}};
  spec.start = {{"M3", dec(start_M3)}, {"P", dec(start_P)}};
  return spec;
}

}  // namespace kirchhoff
