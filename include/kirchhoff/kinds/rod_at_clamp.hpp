#pragma once
/// \file
/// What every kind's model starts from: the rod and its left clamp at the working precision, and
/// the check of a clamp's frame.

#include <algorithm>
#include <string>

#include "kirchhoff/frame.hpp"
#include "kirchhoff/scalar.hpp"

namespace kirchhoff::detail {

/// What every kind's model shares: the rod and its left clamp at the working precision (the frame
/// orthonormal, d3 = d1 x d2), scaled units.
template <class D>
struct RodAtClamp {
  D length, twist_ratio;
  Vec3<D> position, d1, d2, d3;
};

/// The frame of a clamp, checked (check_frame, fields `where`.d1, `where`.d2), then made orthonormal
/// at the precision of T; `adjustment` becomes the larger of itself and this frame's adjustment.
template <class T>
OrthonormalPair<T> clamp_frame(const Vec3<T>& d1, const Vec3<T>& d2, const std::string& where, double& adjustment) {
  check_frame(d1, d2, where + ".d1", where + ".d2");
  OrthonormalPair<T> pair = nearest_orthonormal(d1, d2);
  adjustment = std::max(adjustment, pair.adjustment);
  return pair;
}

}  // namespace kirchhoff::detail
