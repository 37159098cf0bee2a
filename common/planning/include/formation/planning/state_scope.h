#pragma once
// Which UAVs a UAV's states go to: only those it could be within radio range
// of (docs/distributed.md, "Who sends to whom"). The radio lets a state
// through only within R_comm (radio.h), so a state sent farther is thrown
// away by its receiver; this decides, before sending, that it would be.
//
// A pair that last held both of its round-0 states at step s exchanges its
// states of step k > s (round 0, and the report that ends step k − 1) only
// if the two could be within R_comm at step k, from those two states and
// the limits alone (model/reach.h). Both sides decide from the same two
// states, so they agree: the sender leaves a state out exactly when the
// receiver does not wait for it, and the state would have been beyond
// R_comm, unheard. While they exchange, s moves on every step; once they do
// not, the reach of the two grows every step until they exchange again.
//
// "Held" means the pair's own round-0 states of step s reached both sides:
// each side's arrived and neither was lost to the radio's loss model, which
// both sides evaluate alike (radio.h). A state lost on the wire (a cut
// network, a paused process) makes the two sides' records differ; the one
// that still expects a state waits for it like for any late one.

#include <map>

#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"
#include "formation/planning/messages.h"

namespace formation::planning {

class StateScope {
 public:
  StateScope(const model::VehicleLimits& limits, double dt, double range)
      : limits_(limits), dt_(dt), range_(range) {}

  // Whether this UAV and `peer` exchange their states of `step`: always
  // until the pair held two states of one step.
  bool exchanges(int peer, int step) const;
  // Both round-0 states of `step` held: ours and the peer's.
  void held(int step, const StateMessage& self, const StateMessage& peer);
  // A UAV that died is forgotten: a restarted one starts with no record on
  // either side, so both expect its states.
  void forget(int peer) { held_.erase(peer); }

 private:
  struct Held {
    int step = 0;
    model::VehicleState self, peer;
  };
  model::VehicleLimits limits_;
  double dt_;
  double range_;
  std::map<int, Held> held_;
};

}  // namespace formation::planning
