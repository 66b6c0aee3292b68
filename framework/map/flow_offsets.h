// Curve-map offsets from the pants' flows (--curve-anchor flows): each curve
// of B is turned so that B's seam ends sit where B's own flows put A's.
//
// A's seam s has twists over its pants' flows s and s + 2 (seam_twist.h).
// Carried to B by the curve maps, its ends give B's seam twists whose
// fractional parts are fixed by where the ends land; between remeshes of one
// shape they differ from A's by under 0.1, between different shapes by up to
// half a turn (the alignment's offsets then turn each hexagon of B against
// A's). This step adds to every curve map a rotation delta_k, the same for
// both pants at a cycle, minimizing the summed squared twist errors
// wrapped(psi_f(B's end 1) - psi_f(B's end 0) - A's twist) over every pants,
// seam and both flows (coordinate descent over the curves, each on a grid of
// 1/512 of the curve).
#pragma once

#include <array>
#include <vector>

#include "framework/map/seam_twist.h"

namespace tailor::map {

/// A flow's stream function along one boundary of a pants of B, sampled at
/// the boundary's vertices by B's curve parameter (any order).
struct LoopFlow {
  std::vector<double> t, psi;
  bool empty() const { return t.empty(); }
  /// psi at curve parameter t (mod 1), linear between neighbouring samples
  /// (their difference wrapped, so the function's jump does not count);
  /// defined up to an integer.
  double at(double t) const;
  void sort_by_t();
};

/// What the offsets need of one pants.
struct FlowTerms {
  std::array<int, 3> curve{-1, -1, -1};  // per slot: its curve
  /// [flow f][slot q]: psi_f along slot q of B's pants; empty on flow f's
  /// third boundary (psi_f = 0 there) or where the flow is not solved.
  std::array<std::array<LoopFlow, 3>, 3> flow;
  std::array<bool, 3> solved{false, false, false};  // per flow
  /// Per seam s: B's curve parameters of A's ends on slots s and s + 1
  /// under the current curve maps.
  std::array<std::array<double, 2>, 3> end_t{};
  std::array<SeamTwist, 3> wanted{};  // A's seams' twists
};

/// The summed squared wrapped twist errors with rotations `delta` (per curve).
double flow_twist_energy(const std::vector<FlowTerms>& pants, const std::vector<double>& delta);

/// Per curve the rotation to add to B's curve maps (0 for curves no term
/// touches), from 0 by coordinate descent.
std::vector<double> flow_offsets(const std::vector<FlowTerms>& pants, int n_curves);

}  // namespace tailor::map
