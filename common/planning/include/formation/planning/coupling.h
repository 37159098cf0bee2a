#pragma once
// How a coupling constraint between two UAVs is split into two local rows
// (docs/distributed.md, "The scheme"). Every function here is written from
// the pair's canonical side: `lo` is the UAV with the lower id, `hi` the
// other, and both agents evaluate the same expressions on the same two
// stamped plans, so they derive bit-identical rows without talking again.
//
//  - collision (g4), at each stage: the plane with normal n = (q_hi − q_lo)/D
//    through c = n·q_lo + a_lo: lo keeps n·p_lo ≤ c, hi keeps
//    n·p_hi ≥ c + d. Any two positions that meet their rows satisfy
//    n·(p_hi − p_lo) ≥ d, hence ‖p_hi − p_lo‖ ≥ d.
//  - link (g5), at each stage: lo keeps ‖p_lo − m‖ ≤ σ r, hi keeps
//    ‖p_hi − m‖ ≤ (1 − σ) r, m on the segment q_lo → q_hi at σ r − a_lo from
//    q_lo; by the triangle inequality ‖p_hi − p_lo‖ ≤ r.
// The room is D − d (collision) or r − D (link): how far the two previous
// plans are inside the coupling. σ is lo's share of it and hi's is 1 − σ;
// a side's allowance is how far it may move toward the other (negative: how
// far it must move away). With room ≥ 0, lo's allowance is σ·room; with
// room < 0 (previous plans in violation, a pair that just came into radio
// range) it is −(1 − σ)|room|, so a larger σ is always the better deal for lo
// and the update below means the same in both cases. The two allowances add
// up to the room, exactly.
// With room ≥ 0 each side's region contains its own previous plan, for every
// σ in [0, 1]: a side that keeps its previous plan is safe against whatever
// the other side does with the same two plans.

#include <Eigen/Core>

#include "formation/planning/messages.h"

namespace formation::planning {

// Shares stay inside (0, 1) so both sides always keep some room and the
// messages' share field has one meaning; 0.02 leaves a residual 2 % of the
// room to the side with the lower price, which the next round shrinks again.
constexpr double kShareMin = 0.02, kShareMax = 0.98;
// Step of the normalised subgradient update of the share (below).
constexpr double kShareStep = 0.25;

// lo's allowance for a share σ of `room` (above); hi's is room − it.
double allowance_lo(double share_lo, double room);

struct CollisionSplit {
  Eigen::Vector3d normal;  // from lo toward hi
  double plane = 0;        // lo keeps normal·p ≤ plane
  double separation = 0;   // hi keeps normal·p ≥ plane + separation
};
// `separation`: the distance the pair must keep at this stage (d_min, or
// less while recovering from a violated previous plan).
CollisionSplit split_collision(const Eigen::Vector3d& q_lo, const Eigen::Vector3d& q_hi, double separation,
                               double share_lo);

struct LinkSplit {
  Eigen::Vector3d centre;
  double radius_lo = 0, radius_hi = 0;
};
LinkSplit split_link(const Eigen::Vector3d& q_lo, const Eigen::Vector3d& q_hi, double range, double share_lo);

// Primal decomposition's master step (Boyd et al., "Notes on Decomposition
// Methods", §3; Palomar & Chiang 2006, §IV-A): the value of the pair's two
// local problems falls at rate λ_lo per metre given to lo and rises at rate
// λ_hi, so lo's share moves by the sign-normalised difference of the two
// prices. Written once and called by both sides with lo's share and the
// two prices of the same round, so both get the same bits.
double updated_share(double share_lo, double price_lo, double price_hi);

// d c / d p_self of the coupling in metres, c ≤ 0 being d − ‖p_hi − p_lo‖
// (collision) or ‖p_hi − p_lo‖ − r (link), at the previous plans. The
// neighbour's price times this is the linear term each side adds to its
// local cost (the coupling's Lagrangian term with the other side frozen).
Eigen::Vector3d coupling_gradient(CouplingKind kind, bool self_is_lo, const Eigen::Vector3d& q_lo,
                                  const Eigen::Vector3d& q_hi);

}  // namespace formation::planning
