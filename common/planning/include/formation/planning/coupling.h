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
//  - link (g5), at each stage: with a lateral trust radius
//    ρ = min(0.1 r, ½√(r² − min(D, r − closing)²)) (at least 0.5 m), the
//    reach along n is r' = √(r² − 4ρ²); lo keeps n·p_lo ≥ n·q_lo − a_lo and
//    hi keeps n·p_hi ≤ n·q_hi + a_hi (the room r' − D split as above, at
//    least −closing: a link at its limit closes a little to move), and
//    each keeps ‖(I − nnᵀ)(p − q)‖ ≤ ρ around its own previous plan. Then
//    n·(p_hi − p_lo) ≤ r' and the lateral difference is at most 2ρ, so
//    ‖p_hi − p_lo‖ ≤ r whenever n·(p_hi − p_lo) ≥ −r' (the pair has not
//    crossed: the collision split of the same pair, with the same n, keeps
//    n·(p_hi − p_lo) ≥ d > 0; beyond the collision coupling range the two
//    cannot reach each other within the horizon). Unlike two balls around
//    one point, this lets a chain of UAVs at its range limit still move
//    sideways together (the balls pinned it to a point at the limit).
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

#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"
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

// The lateral trust radius of a link split: at most this fraction of its
// range, and never below kLateralTrustMin [m].
constexpr double kLateralTrust = 0.1;
constexpr double kLateralTrustMin = 0.5;

struct LinkSplit {
  Eigen::Vector3d normal;  // from lo toward hi
  double lo_min = 0;       // lo keeps normal·p_lo ≥ lo_min
  double hi_max = 0;       // hi keeps normal·p_hi ≤ hi_max
  double lateral = 0;      // each keeps ‖(I − nnᵀ)(p − q)‖ ≤ lateral
};
// `closing` [m]: how much closer than their previous plans the pair may be
// asked to come at this stage to keep lateral room. A link at its limit
// (D = r) leaves none: ρ = ½√(r² − D²) → 0 pins both ends sideways, so a
// chain held at its range could not change its along-track motion from
// round to round (the stretched scenario: plans chattered at the turn-rate
// limits and links were lost, docs/distributed.md). With `closing` the
// reach is r' = √(r² − 4ρ²) = min(D, r − closing): the pair closes by at
// most `closing` (shared as the room is) and each end gets
// ρ = ½√(r² − (r − closing)²) ≈ √(r·closing/2) of lateral room. 0 keeps
// the previous plans feasible (room ≥ 0), as at the first stage.
LinkSplit split_link(const Eigen::Vector3d& q_lo, const Eigen::Vector3d& q_hi, double range, double share_lo,
                     double closing = 0.0);
// The closing asked of a link at stage k: the recovery bound of
// docs/model.md (model::recovery), 0.25 k² m (what a UAV turning at its rate limit gains
// sideways), at most kLinkClosingMax. 0 at stage 0, whose position the
// current state all but fixes; 1 m (≈ 21 m of lateral room on a 900 m link)
// from stage 2 on, 0.1 % of the range: the price of keeping it movable.
constexpr double kLinkClosingMax = 1.0;         // [m]
double link_closing(int stage);

// Primal decomposition's master step (Boyd et al., "Notes on Decomposition
// Methods", §3; Palomar & Chiang 2006, §IV-A): the value of the pair's two
// local problems falls at rate λ_lo per metre given to lo and rises at rate
// λ_hi, so lo's share moves by the sign-normalised difference of the two
// prices. Written once and called by both sides with lo's share and the
// two prices of the same round, so both get the same bits.
double updated_share(double share_lo, double price_lo, double price_hi);

// The most a side publishes as its price [per metre of room]: its own
// local objective (tracking, effort, exposure, energy; the neighbours'
// price terms left out). A metre of room cannot be worth more than all
// the side has to gain. A larger multiplier is the barrier's μ/s of a row
// whose feasible set is a sliver, not a sensitivity: a UAV in the middle of
// a chain at its range, held from both sides by two links at their limits
// (stretched), published 2.8·10⁴ where its objective was 3, the
// neighbour's price term then dominated its whole cost, and the chain lost
// links at 6 rounds per step (docs/distributed.md, "The prices in the
// local costs").
double price_cap(double local_objective);

// A coupled neighbour whose round r − 1 plan or prices are missing (late,
// lost or refused): the pair's split cannot be derived, but the neighbour
// may have this UAV's round r − 1 plan P and split from it. Each stage k is
// then guarded by a row that holds whatever the neighbour plans, from the
// neighbour's reach alone (neighbour_reach: a ball B(c, R) that holds every
// position its limits let it fly to by then):
//  - kOutside: a collision stage whose P_k is at least d + R (+ kGuardSlack)
//    from c keeps n·p ≥ n·c + d + R (n from c toward P_k: outside the ball
//    grown by d), safe against any position in the ball;
//  - kInside: a link stage whose P_k is within r − R (− kGuardSlack) of c
//    keeps ‖p − c‖ ≤ r − R;
//  - kAway: a collision stage nearer than that, but outside the ball (sin α =
//    R / ‖c − P_k‖ ≤ kAwaySinMax), may move only away from the ball: p − P_k
//    in the polar cone of the directions from P_k into it, the cone of
//    half-angle 90° − α around −a (a from P_k toward c). Every neighbour plan
//    Q_k lies in the ball, so (p − P_k)·(Q_k − P_k) ≤ 0: p stays on P_k's
//    side of the plane of every collision split the neighbour can derive
//    from P and its own plan (P_k is in this UAV's region of each), and
//    against a neighbour that guards the same way the pair's distance does
//    not shrink. The row's apex sits kPinRadius toward the ball, so P_k is
//    strictly inside it (model::RowKind::kAwayCone);
//  - kPin: every other stage is pinned to P_k (‖p − P_k‖ ≤ kPinRadius): P_k
//    lies in this UAV's region of every split the neighbour can derive from
//    P (above), so the pair stays safe either way.
// The cone leaves the stage free to move away from the guarded neighbour
// and sideways to it, where the pin would hold it against every other pair
// too (a formation in which each UAV guards several neighbours froze).
constexpr double kGuardSlack = 1.0;  // [m]
constexpr double kPinRadius = 0.25;  // [m], below the solver's tolerance on d_min-sized rows
// Beyond this the cone (half-angle 90° − α, 26° here) is all but a pin.
constexpr double kAwaySinMax = 0.9;
// Where a UAV can be at stage k (k + 1 steps after its state) when its
// state is `age` steps old: within `radius` of `centre`, its state flown
// straight and level at its speed for n = k + 1 + age steps, the radius the
// bound of model/reach.h on what its limits let it fly away from that line
// (the test that couples pairs). At the paper's limits from 40 m/s that is
// 11 m one step ahead and 125 m six steps ahead, where the ball of
// (v_max + climb_max) dt n around the state would be 91 m and 546 m.
struct Reach {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0;
};
Reach neighbour_reach(const model::VehicleState& state, const model::VehicleLimits& limits, double dt, int stage,
                      int age);
enum class GuardMode { kPin, kOutside, kInside, kAway };
struct GuardRow {
  GuardMode mode = GuardMode::kPin;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // kOutside: n·p ≥ bound; kAway: a, toward the ball
  double bound = 0;      // kOutside: the plane; kInside: the ball's radius around the centre
  double sin_angle = 0;  // kAway: sin α
};
GuardRow guard_stage(CouplingKind kind, const Eigen::Vector3d& own_previous, const Reach& reach, double requirement);
// A guarded collision stage that guard_stage would pin while the pair is in
// conflict there: the neighbour's newest plan known, Q_k, is nearer than
// d_min to this UAV's P_k. The pin's argument needs room ≥ 0 (P_k in this
// UAV's region of every split derived from P); in conflict no such region
// holds P_k, and a pin on both sides keeps the conflict where it is while
// the plans' tails bring it closer every step. So the stage takes the
// whole repair itself, as a split with its share of the room 0 would ask:
// kOutside, n·p ≥ n·Q_k + requirement, n from Q_k toward P_k (requirement:
// model::collision_requirement, which relaxes it within the recovery bound).
// A neighbour that split from P and Q moved away along the same line by its
// own share; one that guarded holds or repairs too: either way the pair
// ends at least the requirement apart (property-tested). Q_k may be older
// than the plan the neighbour split from, so under loss this is a rule, not
// a proof (docs/faults.md, "Safety under loss"). The planner asks
// kRepairMargin more.
GuardRow repair_stage(const Eigen::Vector3d& own_previous, const Eigen::Vector3d& neighbour_known, double requirement);
// What a repair asks beyond the requirement [m]: a guarded neighbour may
// still give up its pin's radius, or its cone's apex shift.
constexpr double kRepairMargin = 2 * kPinRadius;
// Whether a guarded collision stage takes the repair (repair_stage) instead
// of guard_stage's row: where that row would pin the stage or let it move
// only away (kPin, kAway) and the neighbour's newest known plan is nearer
// than d_min + kRepairMargin to P_k. In conflict (nearer than d_min) the
// pin's argument fails (above); short of it, a pin lets the stage move
// kPinRadius and a cone's apex sits kPinRadius toward the neighbour, so two
// UAVs that guard each other round after round may close by 2 kPinRadius a
// round, from round-r − 1 plans that were safe, to below d_min. The repair
// takes such a pair back to d_min + kRepairMargin.
bool repairs_instead(GuardMode mode, double known_distance, double d_min);

// d c / d p_self of the coupling in metres, c ≤ 0 being d − ‖p_hi − p_lo‖
// (collision) or ‖p_hi − p_lo‖ − r (link), at the previous plans. The
// neighbour's price times this is the linear term each side adds to its
// local cost (the coupling's Lagrangian term with the other side frozen).
Eigen::Vector3d coupling_gradient(CouplingKind kind, bool self_is_lo, const Eigen::Vector3d& q_lo,
                                  const Eigen::Vector3d& q_hi);

}  // namespace formation::planning
