#pragma once
/// Problem files shared by the tests of the formats and of the library at the extremes
/// (unit/test_io.cpp, unit/test_extremes.cpp) and the tests that run the program on the same files
/// (program/test_eval_solve_precision.cpp).

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace kirchhoff::test {

using nlohmann::json;

/// The paper's example in physical units (E = 3.89e10, nu = 0.25, r = 0.005, L = 10), solved by
/// simplex, ceres in double to 1e-14.
inline const json kPaperProblem = json::parse(R"({
  "kind": "clamped-loaded",
  "rod":   { "length": 10.0, "young_modulus": 3.89e10, "poisson_ratio": 0.25, "radius": 0.005 },
  "left":  { "position": [0, 0, 0], "d1": [0, 0, 1], "d2": [1, 0, 0] },
  "right": { "force": [0, 0, -2.0], "moment": [0, 0, 5.0] },
  "start": { "M3": -2.0, "P": -2.0 },
  "solver": { "stages": ["simplex", "ceres"], "precision_bits": 53, "tolerance": 1e-14,
              "max_evaluations": 5000 }
})");

/// A closed-form file: the rod of the paper's L = 10 root (M3 to 29 digits), states at s = 0, 2.5,
/// 5 and 10.
inline const json kClosedForm = json::parse(R"({
  "kind": "closed-form",
  "rod": { "length": 10.0, "twist_ratio": 0.8 },
  "integrals": { "F": 0.1047394998, "Mz": -0.2618487496, "M3": "-0.25833185360379495392210685859", "P": -0.374 },
  "initial": { "z0": 0.0, "alpha0": 0.0, "gamma0": 0.0 },
  "s": [0.0, 2.5, 5.0, 10.0]
})");

/// A half circle (L = pi, curvature 1 about e_y) whose right frame is off by 1e-13: d1 . d2 = -1e-13.
inline const json kHalfCircleFrameOff1e13 = json::parse(R"({
  "kind": "clamped-clamped",
  "rod": { "length": 3.141592653589793, "twist_ratio": 0.8 },
  "left":  { "position": [0, 0, 0], "d1": [1, 0, 0], "d2": [0, 1, 0] },
  "right": { "position": [2, 0, 0], "d1": [-1, 0, 0], "d2": [1e-13, 1, 0] },
  "start": { "force_x": 0.01, "force_y": 0, "force_z": 0.01, "moment_x": 0, "moment_y": 0.9, "moment_z": 0 },
  "solver": { "stages": ["ceres", "polish"], "tolerance": 1e-12 }
})");

/// The document with the member at `pointer` replaced (or removed when `value` is discarded).
inline json with(json document, const std::string& pointer, const json& value) {
  if (value.is_discarded())
    document[json::json_pointer(pointer).parent_pointer()].erase(json::json_pointer(pointer).back());
  else
    document[json::json_pointer(pointer)] = value;
  return document;
}
inline const json kRemoved = json(json::value_t::discarded);

/// A physical hair rod (E = 3.89e10, nu = 0.25, r = 0.005: EI = 19.1), L = 10, clamped with
/// d3 = (1, 0, 1) / sqrt 2, loaded at the right end by the force (0, 0, -f) and moment (0, m, 0).
inline std::string hair_problem(double f, double m, double length = 10) {
  char text[1024];
  std::snprintf(text, sizeof text,
                R"({"kind": "clamped-loaded", "rod": {"young_modulus": 3.89e10, "poisson_ratio": 0.25,
                   "radius": 0.005, "length": %.17g},
                   "left": {"position": [0, 0, 0], "d1": [0, 1, 0], "d2": [-0.70710678118654752, 0, 0.70710678118654752]},
                   "right": {"force": [0, 0, %.17g], "moment": [0, %.17g, 0]}, "solver": {"tolerance": 1e-12}})",
                length, -f, m);
  return text;
}

/// A clamped-position rod of length 1 whose right end is 1.53 from its left: no root exists,
/// |R(L) - R_R| >= 0.53.
inline const char* const kTooFarPosition = R"({"kind": "clamped-position", "rod": {"length": 1, "twist_ratio": 0.8},
  "left": {"position": [0, 0, 0], "d1": [1, 0, 0], "d2": [0, 1, 0]},
  "right": {"position": [0.3, 0, 1.5]}, "tension": 0.5})";

/// The paper's example at L = 10 from the start (-2, -2) with the given "solver" object.
inline std::string paper_with(const std::string& solver) {
  return R"({"kind": "clamped-loaded", "rod": {"length": 10, "young_modulus": 3.89e10, "poisson_ratio": 0.25,
    "radius": 0.005}, "left": {"position": [0, 0, 0], "d1": [0, 0, 1], "d2": [1, 0, 0]},
    "right": {"force": [0, 0, -2.0], "moment": [0, 0, 5.0]}, "start": {"M3": -2.0, "P": -2.0},
    "solver": )" + solver + "}";
}

}  // namespace kirchhoff::test
