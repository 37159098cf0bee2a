#include "formation/planning/state_scope.h"

#include "formation/model/reach.h"

namespace formation::planning {

namespace {
model::VehicleState vehicle_of(const StateMessage& m) {
  model::VehicleState v;
  v.pose << m.position, m.heading;
  v.speed = m.speed;
  v.alive = m.alive;
  return v;
}
}  // namespace

bool StateScope::exchanges(int peer, int step) const {
  const auto it = held_.find(peer);
  if (it == held_.end() || step <= it->second.step) return true;
  return model::could_be_within(limits_, dt_, it->second.self, it->second.peer, step - it->second.step, range_);
}

void StateScope::held(int step, const StateMessage& self, const StateMessage& peer) {
  held_[peer.id] = {step, vehicle_of(self), vehicle_of(peer)};
}

}  // namespace formation::planning
