#pragma once
// What one UAV's planner tells its neighbours, in the problem's words. The
// DDS layer converts these to and from the wire types of idl/formation.idl
// field by field (doubles copied exactly), and the in-process exchange
// passes them as they are: both transports hand the planners the same bits.
// Each check_* function is the one contract for its message, used on every
// path into a planner; an empty string means usable.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace formation::planning {

// The two couplings between UAVs the formation problem has (§3 g4, g5).
enum class CouplingKind : std::uint8_t { kCollision = 0, kLink = 1 };
const char* to_string(CouplingKind kind);
std::optional<CouplingKind> coupling_kind_from_wire(int code);

// Round 0 of a step: the sender's state at the step's start.
struct StateMessage {
  int id = 0;
  int step = 0;
  int round = 0;
  int epoch = 0;  // the assignment epoch the sender flies (assignment.h)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double heading = 0;  // ψ [rad]
  double speed = 0;    // v flown over the last step [m/s]
  bool alive = true;
};

// The sender's predicted positions at stages 1..K of (step, round).
struct PlanMessage {
  int id = 0;
  int step = 0;
  int round = 0;
  int epoch = 0;  // the assignment epoch the sender flies (assignment.h)
  std::vector<Eigen::Vector3d> positions;
  // The sender's round moved its plan, shares and prices by less than its
  // tolerance, on exact data and a plan that met its rows (round_residual.h).
  bool settled = false;
  // The sender's last round of the step: it plans no more, so this plan
  // and its prices stand for every later round of the step.
  bool last = false;
};

// One coupling of the sender with `other`: per stage, the sender's price
// (multiplier of its share row, cost per metre) and the share σ it used.
struct CouplingPrice {
  int other = 0;
  CouplingKind kind = CouplingKind::kCollision;
  std::vector<double> price;
  std::vector<double> share;
};

struct PriceMessage {
  int id = 0;
  int step = 0;
  int round = 0;
  int epoch = 0;  // the assignment epoch the sender flies (assignment.h)
  std::vector<CouplingPrice> couplings;
};

// `sender`: the UAV whose topic the sample came on; `horizon`: K.
std::string check_state(const StateMessage& m, int sender);
// Epochs only grow from 0 (a negative one is refused by each check).
std::string check_plan(const PlanMessage& m, int sender, int horizon);
std::string check_prices(const PriceMessage& m, int sender, int horizon);

}  // namespace formation::planning
