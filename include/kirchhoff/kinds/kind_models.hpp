#pragma once
/// \file
/// The model table: one model class per kind of problem.hpp, in a std::variant whose alternatives
/// follow RightEnd's, and the one selection of a problem's model from its right end.
///
/// A kind's model (scaled units: forces and moments divided by EI) has
///   using End = ...;                       its right-end type in problem.hpp;
///   static constexpr bool unknowns_are_left_loads;  true when the unknowns are the left-end
///                                          force and moment (global frame): the states then come
///                                          from states_from_left_end, else from the closed form;
///   static constexpr bool residual_needs_position;  false when end_residual reads only M and the
///                                          frame (the closed form's position is then skipped);
///   Model(rod, end, EI, frame_adjustment)  the right end's data scaled; a frame at the right end
///                                          checked by clamp_frame, which raises frame_adjustment;
///   unknown_names()                        the unknowns, in the order of the solver's vector;
///   default_start(rod)                     the start where the problem names none;
///   place<S>(rod, x)                       the closed form's axes and F, Mz, M3, P, z0, alpha0,
///                                          gamma0 for the unknowns x (BoundaryProblem::place
///                                          adds the origin and b);
///   end_residual<S>(rod, end, r)           the End::num_residuals residuals from the state at
///                                          s = L in the global frame.

#include <cstddef>
#include <type_traits>
#include <utility>
#include <variant>

#include "kirchhoff/kinds/clamped_clamped.hpp"
#include "kirchhoff/kinds/clamped_loaded.hpp"
#include "kirchhoff/kinds/clamped_pinned.hpp"
#include "kirchhoff/kinds/clamped_position.hpp"
#include "kirchhoff/kinds/rod_at_clamp.hpp"
#include "kirchhoff/problem.hpp"

namespace kirchhoff::detail {

// Adding a kind takes:
//   1. problem.hpp: its right-end type (name, unknown names and dimensions, num_unknowns,
//      num_residuals, fields and tie(), and `kind`), its enumerator in ProblemKind and its
//      alternative in RightEnd, both at the same new index (kMaxResiduals if it has more
//      residuals than any other). The reader, the kind's name, its unknowns and the solver's
//      compile-time sizes follow from that type.
//   2. kinds/<its name>.hpp: its model, with the interface of the file comment above.
//   3. Here: that header's #include and the model's row in KindModel, at RightEnd's index
//      (models_follow_right_end stops the build on a row out of order or missing).
//   4. src/solver.cpp: its continuation homotopies (homotopies_for, homotopy_problem); the
//      compiler stops at a kind without one.

/// The model of each right end, one row per kind, in the order of RightEnd.
template <class D>
using KindModel = std::variant<LoadedModel<D>,    // LoadedEnd
                               PositionModel<D>,  // PositionEnd
                               PinnedModel<D>,    // PinnedEnd
                               ClampedModel<D>>;  // ClampedEnd

/// True when KindModel has one row per alternative of RightEnd, each the model of that End.
template <class D, std::size_t... I>
constexpr bool models_follow_right_end(std::index_sequence<I...>) {
  return std::variant_size_v<KindModel<D>> == std::variant_size_v<RightEnd<D>> &&
         (std::is_same_v<typename std::variant_alternative_t<I, KindModel<D>>::End,
                         std::variant_alternative_t<I, RightEnd<D>>> &&
          ...);
}

/// The model of the problem's right end (the row of its kind), from the rod at its clamp.
template <class D>
KindModel<D> make_kind_model(const Problem<D>& problem, const RodAtClamp<D>& rod, double& frame_adjustment) {
  static_assert(models_follow_right_end<D>(std::make_index_sequence<kNumProblemKinds>()),
                "KindModel and RightEnd list the kinds in one order");
  return std::visit(
      [&](const auto& end) -> KindModel<D> {
        using End = std::decay_t<decltype(end)>;
        using Model = std::variant_alternative_t<static_cast<std::size_t>(End::kind), KindModel<D>>;
        return Model(rod, end, problem.rod.bending_stiffness, frame_adjustment);
      },
      problem.right);
}

}  // namespace kirchhoff::detail
