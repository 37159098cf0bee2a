#pragma once
// The ground station's operator protocol: one command per line on stdin.
//
//   [at T] add {id: R9, type: radar, position: [x, y, z], range: 6000}
//   [at T] move ID X Y [Z]      (a mountain moves its centre: X Y)
//   [at T] remove ID
//   [at T] kill UAV
//   [at T] cut UAV UAV
//   [at T] restore UAV UAV
//   [at T] loss UAV UAV P       (the link loses each sample with probability P)
//   [at T] loss all P           (every link)
//   # comment
//
// `add` takes one threat in the scenario file's schema (docs/model.md), so
// an injected threat is checked exactly like a file's. `at T` (simulated
// seconds) schedules the command; without it, it applies at the next step.
// A bad line is refused with the reason and changes nothing.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/model/scenario.h"

namespace formation::ground_station {

class OperatorCommandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OperatorCommand {
  enum class Verb { kAdd, kMove, kRemove, kKill, kCut, kRestore, kLoss };
  Verb verb = Verb::kAdd;
  std::optional<double> at;    // simulated time [s]; none: the next step
  model::Threat threat;        // add
  std::string threat_id;       // move, remove
  Eigen::Vector3d position{0, 0, 0};
  bool has_z = false;          // move: Z given
  std::vector<int> uavs;       // kill (one), cut, restore and loss (two; loss all: none)
  double loss = 0;             // loss: probability in [0, 1]
  std::string text;            // the line as given, for the event log
  std::string where;           // "line 3" or "scenario faults[0]", for messages
};

const char* to_string(OperatorCommand::Verb verb);

// Parses one line; nullopt for a blank line or a comment. Throws
// OperatorCommandError naming what is wrong.
std::optional<OperatorCommand> parse_operator_command(const std::string& line);

// The scenario's `faults:` entry as the command it stands for.
OperatorCommand command_of(const model::Fault& fault);

// Applies a threat command (add, move, remove) at simulated time `t` to
// `scenario`, or checks a UAV command's ids against it. Throws
// OperatorCommandError, leaving `scenario` unchanged, when it cannot apply,
// among others when a mountain active now would have one of the UAVs at
// `uav_positions` (id → position now) inside it.
void apply_operator_command(const OperatorCommand& command, double t, model::Scenario& scenario,
                            const std::map<int, Eigen::Vector3d>& uav_positions = {});

}  // namespace formation::ground_station
