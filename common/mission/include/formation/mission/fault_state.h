#pragma once
// The mission's faults as its authority keeps them: the ground station, or
// the in-process swarm standing in for it (docs/faults.md). One class, so
// both accept and refuse the same commands for the same reasons and
// reconfigure at the same moments: the radio (cuts, kills, loss) and the
// formation's membership, whose every change is a new assignment epoch.

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "formation/model/scenario.h"
#include "formation/mission/assignment.h"
#include "formation/mission/radio.h"

namespace formation::mission {

// A line of events.csv: what the operator, the scenario or the ground
// station did, when it took effect, and whether it applied (or the new
// formation, for a reconfiguration).
struct MissionEvent {
  double t = 0;
  int step = 0;
  std::string source, command, outcome;
};
// events.csv (t,step,source,command,outcome), written atomically.
void write_events_csv(const std::string& path, const std::vector<MissionEvent>& events);
// Its header line and an event's line, as write_events_csv writes them
// (each ends in a newline).
const char* events_csv_header();
std::string events_csv_line(const MissionEvent& event);
// events.csv read back; throws std::runtime_error naming the file and line
// of what does not parse.
std::vector<MissionEvent> read_events_csv(const std::string& path);

// "at 20 kill_uav 3", for logs and events.csv.
std::string describe(const model::Fault& fault);

class FaultState {
 public:
  // `reconfigure` false: the ablation (--no-reconfigure); members leave the
  // radio but the formation keeps every slot and target, as before.
  FaultState(const model::Scenario& scenario, bool reconfigure);

  // Each returns an empty string when applied, else why not (then nothing
  // changed). kill: the operator's (for good: the UAV is gone, the radio
  // drops it); lose: a UAV gone silent, out of the formation but still
  // heard (and avoided) if its samples reach anyone; rejoin: a lost UAV
  // heard again (a killed one never comes back).
  std::string kill(int id);
  std::string lose(int id);
  std::string rejoin(int id);
  std::string cut(int a, int b);
  std::string restore(int a, int b);
  std::string set_loss(int a, int b, double p);
  std::string set_loss_all(double p);

  // A scenario `faults:` entry through the matching command above.
  std::string apply(const model::Fault& fault);

  const Radio& radio() const { return radio_; }
  const Assignment& assignment() const { return assignment_; }
  const std::set<int>& killed() const { return killed_; }
  const std::set<int>& lost() const { return lost_; }
  bool reconfigures() const { return reconfigure_; }
  // The assignment once per change of membership (then empty until the next).
  std::optional<Assignment> take_new_assignment();

 private:
  std::string check_uav(int id, const char* verb) const;
  void membership_changed();

  const model::Scenario& s_;
  bool reconfigure_;
  Radio radio_;
  Assignment assignment_;
  std::set<int> killed_, lost_;
  bool changed_ = false;
};

}  // namespace formation::mission
