#pragma once
// One row of trajectory.csv (metrics.h reads and writes the file).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "formation/model/scenario.h"

namespace formation::model {

// One row of trajectory.csv: the state at t and the control applied over
// [t, t + dt). ψ in rad, ω in rad/s.
struct TrajectoryRow {
  double t = 0;
  int id = 0;
  Eigen::Vector3d p{0, 0, 0};
  double psi = 0, v = 0, omega = 0, vz = 0;
  Role role = Role::kReconnaissance;
  bool alive = true;
  // The formation this UAV flew at t (mission/assignment.h): its assignment
  // epoch (−1: not recorded, a file written before epochs), whether it was a
  // member, its slot in the leader frame and its targets. The metrics use
  // these when recorded, so figures recomputed from trajectory.csv alone
  // match the run's after a reconfiguration.
  int epoch = -1;
  bool member = true;
  Eigen::Vector3d slot{0, 0, 0};
  std::vector<std::string> targets;
  // Exchange rounds this UAV planned in the step that starts at t (a
  // distributed run; 0: none, as in the joint reference or a step coasted).
  int rounds = 0;
};

}  // namespace formation::model
