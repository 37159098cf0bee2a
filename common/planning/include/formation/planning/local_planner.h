#pragma once
// One UAV's part of the distributed method, free of any transport: typed
// messages in (its neighbours' states, plans and prices of a round), its
// own plan and prices out. The DDS agent (agent/) and the in-process swarm
// (sim/swarm.h) drive the same planner through the same round protocol:
//
//   open_step(k)          → round-0 messages: state, the shifted plan, prices
//   begin_step(heard)     ← the neighbours' round-0 states; the radio decides
//                           who is heard and which couplings exist this step
//   plan_round(r, heard)  ← the neighbours' messages of round r − 1
//                         → own plan and prices of round r (r = 1..R)
//   fly()                 → the first control of the plan, applied
//
// The coordination scheme (docs/distributed.md): each coupling is split
// into two local rows from the two plans of round r − 1 (coupling.h), the
// split moves toward equal prices, and each side prices the other's
// multiplier into its own cost. A side that lacks a coupled neighbour's
// round r − 1 data guards the pair stage by stage from the neighbour's reach
// (coupling.h, guard_stage), which is safe whatever the neighbour does; if
// no solve succeeds it keeps its previous plan for the round ("holds").

#include <map>
#include <set>
#include <memory>
#include <vector>

#include "formation/model/formation_problem.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"
#include "formation/mission/assignment.h"
#include "formation/planning/coupling.h"
#include "formation/planning/messages.h"
#include "formation/mission/radio.h"
#include "formation/planning/round_problem.h"
#include "formation/planning/round_report.h"
#include "formation/planning/round_residual.h"
#include "formation/planning/solve_outcome.h"
#include "formation/planning/state_scope.h"
#include "formation/solver/interior_point_solver.h"
#include "formation/solver/settings.h"

namespace formation::planning {

// A neighbour's plan as of `step` (its t0 = step·dt): a plan made `lag`
// steps ago loses its first `lag` stages and is extrapolated at the end.
model::Plan plan_as_of(const PlanMessage& m, int step, double dt);
// Where a held neighbour plan puts the neighbour at stage k of `step`: a
// plan is held from the step it was aligned to (its t0) until a newer one
// arrives, so a plan held for n steps is read n stages on.
Eigen::Vector3d held_position(const model::Plan& plan, int step, int k, double dt,
                              const model::VehicleState& fallback);
// A held neighbour plan moved on to `step` (its t0 = step·dt, stage k at
// held_position(plan, step, k)); a plan already aligned to it, or empty,
// unchanged. Every reader of a neighbour's plan in a round (the jamming
// geometry, the shield, the guard) then reads it at this step's stages.
model::Plan plan_held_to(const model::Plan& plan, int step, double dt, const model::VehicleState& fallback);

struct PlannerSettings {
  solver::SolverSettings solver;
  model::Policy policy = model::Policy::kFormation;
  // β: each side adds β times the neighbour's price of the coupling, as a
  // linear term, to its local cost (docs/distributed.md, "The scheme").
  // 1 makes every fixed point a KKT point of the joint problem, also for a
  // pair where only one side's row binds; 0 leaves only the split update.
  // 0.5 damps the Jacobi exchange: measured best across the binding cases
  // (docs/distributed.md, "Ablation").
  double price_weight = 0.5;
  // What a round may move and still count as settled (round_residual.h).
  ResidualTolerance residual;
};

// The agents' local solves: the paper preset with the scenario's C and ξ,
// cold starts with unit multipliers (docs/solver.md, "Starting point").
solver::SolverSettings solver_settings_for(const model::Scenario& scenario);
// A joint solve of the whole formation (the reference, the round study):
// the same, cold starts on the central path.
solver::SolverSettings joint_solver_settings_for(const model::Scenario& scenario);

class LocalPlanner {
 public:
  LocalPlanner(const model::Scenario& scenario, int id, PlannerSettings settings);

  int id() const { return id_; }
  int index() const { return self_; }
  const model::Scenario& scenario() const { return s_; }
  const model::VehicleState& state() const { return states_[self_]; }
  const model::Plan& plan() const { return plans_[self_]; }
  // Scenario ids heard this step and the distance to each.
  const std::map<int, double>& heard() const { return heard_; }
  const std::map<CouplingKey, std::vector<double>>& prices() const { return prices_; }

  // The threat map in force (the ground station's, in its order); the
  // rows change, so the next solve starts cold.
  void set_threats(std::vector<model::Threat> threats);
  // A restarted agent takes up its own state at the start of `step` (from
  // the ground station's track); its plan is extrapolated from it.
  void resume(const model::VehicleState& state, int step);
  // The formation in force from the next open_step on (assignment.h): the
  // references move, the rows do not, so the warm start is kept.
  void set_assignment(const mission::Assignment& assignment);
  int epoch() const { return epoch_; }
  // Neighbours heard this step whose state names another epoch than ours.
  int heard_other_epoch() const { return heard_other_epoch_; }

  // Round 0 of `step`: what this UAV publishes before hearing anyone.
  struct Round0 {
    StateMessage state;
    PlanMessage plan;
    PriceMessage prices;
  };
  Round0 open_step(int step);
  // The neighbours' newest states at or before (step, 0), by id; returns
  // the ids the radio does not let through (their data is dropped). A state
  // from an earlier step (the newer one lost) couples the pair for collision
  // as if the neighbour had flown toward it at v_max since: a pair that may
  // be within the coupling range is coupled by every side that may think so.
  std::vector<int> begin_step(const std::map<int, StateMessage>& states, const mission::Radio& radio);
  // Neighbour-only delivery (docs/distributed.md, "Who sends to whom"),
  // decided by begin_step. awaited(): the neighbours whose plans and prices
  // this UAV waits for and reads this step, the coupled ones and the heard
  // jammers (their plans shape its radar and missile rows); plan_round
  // ignores anyone else's. recipients(): the UAVs this UAV's plans and
  // prices of this step go to: those it is coupled with, and, where it
  // cannot be sure the receiver decides alike (a state of the pair's step
  // lost or missing on either side), everyone alive; a jammer sends to
  // everyone alive. Every awaited sender sends: both sides of a pair decide
  // its couplings from the same two states when neither lost one.
  const std::set<int>& awaited() const { return awaited_; }
  // Whether this UAV's state of `step` goes to `peer` and `peer`'s is
  // awaited (state_scope.h): for `step` up to the one begun, and the next
  // (whose records are complete once this step's states are held), so for
  // the report that ends this step too. A UAV out of scope is left out of
  // begin_step as if unheard, and out of recipients().
  bool exchanges_state(int peer, int step) const { return scope_.exchanges(peer, step); }
  const std::vector<int>& recipients() const { return recipients_; }
  RoundReport plan_round(int round, const std::map<int, NeighbourRound>& heard);
  // Whether the step may end after the round just planned
  // (round_residual.h): it settled, and every neighbour this UAV reads sent
  // exact data of the round before that was settled or its last.
  bool may_end_step() const { return settled_ && neighbours_settled_; }
  // Marks the round just planned as this UAV's last of the step: its plan
  // message says so, and stands for every later round.
  void end_step() { plan_msg_.last = true; }
  // The messages of the last round planned.
  const PlanMessage& plan_message() const { return plan_msg_; }
  const PriceMessage& price_message() const { return price_msg_; }
  // Flies the first control of the plan (saturated) and returns it.
  model::Control fly();

  // The last solved local problem (open-loop analysis, tests).
  const model::FormationProblem* last_problem() const { return previous_.get(); }
  const solver::PrimalDualPoint& last_solution() const { return previous_solution_; }

 private:
  struct Coupling {
    int neighbour = 0;  // scenario index
    bool self_is_lo = true;
    int first_stage = 0;  // collision: the first stage the pair could meet at (model/reach.h)
  };
  // What plan_round takes of the neighbours' round r − 1 (by scenario
  // index): the plans it accepted (as of this step), and which neighbours
  // sent exactly round r − 1's plan and prices.
  struct AcceptedRound {
    std::map<int, model::Plan> plans;
    std::set<int> exact_plans;
    std::map<int, const PriceMessage*> exact_prices;
    // Every awaited neighbour's data is exact and settled, or its last.
    bool all_settled = true;
    bool exact(int u) const { return exact_plans.count(u) && exact_prices.count(u); }
  };
  // Input acceptance: each awaited neighbour's plan and prices checked by
  // their contracts (messages.h) and against the round asked for; refusals,
  // staleness and one-sided couplings go to the report.
  AcceptedRound accept_round(int round, const std::map<int, NeighbourRound>& heard, RoundReport& report) const;
  // A coupling's split rows at every stage it can bind, from the two round
  // r − 1 plans, and the neighbour's price of it as a linear cost
  // (coupling.h); `own_share` gets this side's share σ of each stage.
  void add_split_rows(const CouplingKey& key, const Coupling& c, const PriceMessage* theirs, RoundProblem& problem,
                      std::vector<double>& own_share) const;
  // The guard rows of neighbour `u` (scenario index) whose data is missing:
  // safe against whatever it can reach (coupling.h, guard_stage).
  void add_guard_rows(int u, RoundProblem& problem) const;
  // One guarded collision stage's row (coupling.h: guard_stage, repair_stage).
  void add_collision_guard(const GuardRow& guard, const Eigen::Vector3d& own_previous, int stage, int other,
                           RoundProblem& problem) const;
  // A shield coupled to its jammer (Scenario::shield): a beneficiary's
  // exposure terms take the jammer's round r − 1 plan, and a missile
  // jammer's problem gets the exposure of the UAVs it shields at their
  // round r − 1 plans (docs/distributed.md, "Jamming and shielding").
  bool shield_coupled() const {
    return s_.shield == model::ShieldModel::kCoupled && settings_.policy != model::Policy::kNaive &&
           settings_.policy != model::Policy::kNoJamming;
  }
  void couple_shield(model::FormationProblemData& data) const;
  PriceMessage make_price_message(int round) const;
  void decide_delivery(const std::map<int, StateMessage>& states, const mission::Radio& radio);
  // The pair's share σ_lo for this round, from lo's and hi's round r − 1
  // messages (the same bits on both sides).
  std::vector<double> pair_share(const CouplingKey& key, const PriceMessage* lo, const PriceMessage* hi) const;

  model::Scenario s_;
  int id_;
  int self_;
  PlannerSettings settings_;
  solver::InteriorPointSolver solver_;
  std::vector<model::VehicleState> states_;
  std::vector<model::Plan> plans_;
  // Every UAV's plan as of the step's first round (the round-0 plans): the
  // own rows (radar keep-out, missile exposure) and the jamming geometry
  // in them are built from these in every round of the step, as the joint
  // reference builds them from the step's shifted plans
  // (docs/distributed.md, "Jamming and shielding").
  std::vector<model::Plan> step_plans_;
  int step_plans_of_ = -1;
  int step_ = -1;
  std::vector<int> neighbours_;  // scenario indices heard this step, ascending
  std::map<int, double> heard_;
  std::map<int, int> neighbour_age_;  // scenario index → steps since its state used was made
  std::map<CouplingKey, Coupling> couplings_;
  std::set<int> awaited_;        // ids
  StateScope scope_;
  StateMessage own_state_;       // the round-0 state of the step opened
  std::set<int> in_scope_;       // ids exchanging states this step
  std::vector<int> recipients_;  // ids, ascending
  // What this UAV published for the current round: the share σ_self it
  // used and the multipliers of its rows, per coupling and stage.
  std::map<CouplingKey, std::vector<double>> shares_, prices_;
  PlanMessage plan_msg_;
  PriceMessage price_msg_;
  std::unique_ptr<model::FormationProblem> previous_;
  solver::PrimalDualPoint previous_solution_;
  int previous_step_ = -1;
  int epoch_ = 0;
  int heard_other_epoch_ = 0;
  bool settled_ = false, neighbours_settled_ = false;  // of the round just planned
};

}  // namespace formation::planning
