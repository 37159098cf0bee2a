#pragma once
// The simulated radio that both transports apply, the same way: a UAV hears
// another's data of a step when the other's round-0 state is within R_comm
// of its own, the link is not cut and neither is dead. Every agent keeps
// the whole cut set and the dead set (operator commands reach everyone), not
// only its own links: the backbone edges two UAVs derive from one-hop data
// then agree (a witness of an edge must be linked to both ends).

#include <Eigen/Core>
#include <set>
#include <utility>

#include "formation/planning/messages.h"

namespace formation::planning {

class Radio {
 public:
  explicit Radio(double range) : range_(range) {}

  void cut(int a, int b) { cuts_.insert(ordered(a, b)); }
  void restore(int a, int b) { cuts_.erase(ordered(a, b)); }
  void kill(int id) { dead_.insert(id); }

  double range() const { return range_; }
  bool is_cut(int a, int b) const { return cuts_.count(ordered(a, b)) > 0; }
  bool is_dead(int id) const { return dead_.count(id) > 0; }
  // Whether UAV `self`, now at `here`, hears the UAV whose state is `other`.
  bool hears(int self, const Eigen::Vector3d& here, const StateMessage& other) const {
    return other.id != self && other.alive && !is_dead(other.id) && !is_dead(self) && !is_cut(self, other.id) &&
           (other.position - here).norm() <= range_;
  }

 private:
  static std::pair<int, int> ordered(int a, int b) { return a < b ? std::pair{a, b} : std::pair{b, a}; }
  double range_;
  std::set<std::pair<int, int>> cuts_;
  std::set<int> dead_;
};

}  // namespace formation::planning
