#pragma once
// One control step of one UAV through the round protocol, written once for
// every transport (exchange.h): the DDS agent runs it over Fast DDS, the
// in-process swarm in memory, and in lockstep both feed the planner the
// same bits. The phases of a step (local_planner.h):
//
//   kOpen    open_step; the round-0 state goes to the UAVs in state scope;
//            wait for theirs
//   kBegin   the newest state of each at or before (step, 0) that the
//            radio lets through → begin_step; round 0's plan and prices go
//            to the recipients; wait for the awaited neighbours' round 0
//   kRound   r = 1..R: their newest plan and prices at or before round
//            r − 1 → plan_round; round r's go out and the next wait starts.
//            R is fixed, or the round after which the UAV settled
//            (round_residual.h): that round's plan goes out marked last.
//            Round `max`'s goes nowhere (everyone stops there: nobody
//            reads it)
//   kFly     the first control flown; the report (round −1) goes where the
//            next step's round-0 state will go
//
// A transport that delivers at once (the swarm) drives every UAV's runner
// one phase at a time and delivers between phases; one that delivers as it
// goes (the agent) runs the phases back to back, its waits blocking.

#include <map>
#include <set>
#include <vector>

#include "formation/model/vehicle.h"
#include "formation/planning/exchange.h"
#include "formation/planning/local_planner.h"
#include "formation/planning/round_residual.h"
#include "formation/mission/radio.h"
#include "formation/planning/telemetry.h"

namespace formation::planning {

// What one step of one UAV did.
struct StepReport {
  int step = 0;
  model::VehicleState before;  // the state the step started from
  model::Control applied;      // flown over the step (saturated)
  bool flown = false;
  std::map<int, double> heard;  // ids heard at round 0, with their distances [m]
  std::vector<int> unheard;     // ids whose states the radio did not let through
  int recipients = 0;           // of this step's plans and prices
  int rounds_sent = 0;          // rounds whose plan and prices went to them (round 0 included)
  int heard_other_epoch = 0;    // heard states naming another assignment epoch
  // Heard neighbours whose state was not this step's round 0 (late or lost:
  // an older one was used).
  int state_misses = 0;
  std::vector<RoundReport> rounds;  // rounds 1..R
  double plan_s = 0;                // wall time in plan_round [s]
  // All rounds' solver time [ms].
  double solve_ms() const;
};

class StepRunner {
 public:
  enum class Phase { kOpen, kBegin, kRound, kFly, kDone };

  // `planner`, `exchange` and `radio` are borrowed for the runner's life:
  // the radio is the mission's (faults change it between steps).
  StepRunner(LocalPlanner& planner, Exchange& exchange, const mission::Radio& radio);

  // Starts `step` with exchange rounds within `limits`. `send_last`: round
  // `limits.max`'s plan and prices go out too (the open-loop study reads
  // them).
  void start(int step, RoundLimits limits, bool send_last = false);
  // The next phase of the step; false once the step is done.
  bool advance();
  Phase phase() const { return phase_; }
  // The rounds planned so far in this step.
  int round() const { return round_; }
  // The whole step, phase after phase.
  const StepReport& run(int step, RoundLimits limits) {
    start(step, limits);
    while (advance()) {
    }
    return report_;
  }
  // Steps flown without the protocol (a restarted or paused agent catching
  // up): the first control of the last plan, nothing sent.
  void coast(int step);

  const StepReport& report() const { return report_; }
  // This UAV's figures over the mission so far, updated as each round is
  // planned (so the report that ends a step carries that step's).
  const Telemetry& telemetry() const { return telemetry_; }
  const LocalPlanner& planner() const { return planner_; }

  // The UAVs alive that this UAV exchanges its states of `step` with
  // (state_scope.h): both sides of a pair decide alike.
  std::set<int> state_scope(int step) const;
  // The hello a UAV announces itself with before the start (step −1).
  StateMessage hello() const;

 private:
  void open();
  void begin();
  // Plans `round`; returns whether it was the step's last.
  bool plan(int round);
  void fly();
  Exchange::Keep kept_by_radio() const;

  LocalPlanner& planner_;
  Exchange& exchange_;
  const mission::Radio& radio_;
  Phase phase_ = Phase::kDone;
  int step_ = 0, round_ = 0;
  RoundLimits limits_;
  bool send_last_ = false;
  StepReport report_;
  Telemetry telemetry_;
};

}  // namespace formation::planning
