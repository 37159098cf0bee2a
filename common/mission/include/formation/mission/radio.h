#pragma once
// The simulated radio that both transports apply, the same way: a UAV hears
// another's data of a step when the other's round-0 state is within R_comm
// of its own, the link is not cut and neither is dead. Every agent keeps
// the whole cut set and the dead set (operator commands reach everyone), not
// only its own links: the backbone edges two UAVs derive from one-hop data
// then agree (a witness of an edge must be linked to both ends).
//
// Message loss (docs/faults.md): each link loses each sample with its
// probability, decided by the receiver from a hash of (seed, receiver,
// sender, channel, step, round), so the in-process swarm and the DDS agents
// lose exactly the same samples in lockstep. A lost sample is as if it had
// not arrived: the receiver uses the newest older sample it kept.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>


namespace formation::mission {

// A round is one sample on the wire (idl RoundData: the plan and the prices
// together), so a loss takes both: a receiver never holds a plan of one
// round with the prices of another.
enum class Channel : std::uint8_t { kState = 0, kRound = 1 };

class Radio {
 public:
  explicit Radio(double range, double loss = 0.0, std::uint64_t seed = 0)
      : range_(range), loss_all_(loss), seed_(seed) {}

  void cut(int a, int b) { cuts_.insert(ordered(a, b)); }
  void restore(int a, int b) { cuts_.erase(ordered(a, b)); }
  void kill(int id) { dead_.insert(id); }
  // Loss probability of one link, or of every link (which clears the
  // links set one by one). Both in [0, 1] (std::invalid_argument otherwise).
  void set_loss(int a, int b, double p);
  void set_loss_all(double p);

  double range() const { return range_; }
  bool is_cut(int a, int b) const { return cuts_.count(ordered(a, b)) > 0; }
  bool is_dead(int id) const { return dead_.count(id) > 0; }
  double loss(int a, int b) const;
  // No link loses anything (the common case: drops() is then always false).
  bool lossless() const;
  // Whether UAV `self`, now at `here`, hears UAV `other`, alive or not, at `there`.
  bool hears(int self, const Eigen::Vector3d& here, int other, bool other_alive, const Eigen::Vector3d& there) const {
    return other != self && other_alive && !is_dead(other) && !is_dead(self) && !is_cut(self, other) &&
           (there - here).norm() <= range_;
  }
  // Whether `receiver` loses `sender`'s sample of (step, round) on `channel`.
  bool drops(int receiver, int sender, Channel channel, int step, int round) const;

 private:
  static std::pair<int, int> ordered(int a, int b) { return a < b ? std::pair{a, b} : std::pair{b, a}; }
  double range_;
  double loss_all_;
  std::uint64_t seed_;
  std::map<std::pair<int, int>, double> loss_;
  std::set<std::pair<int, int>> cuts_;
  std::set<int> dead_;
};

}  // namespace formation::mission
