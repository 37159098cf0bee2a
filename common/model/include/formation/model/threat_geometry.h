#pragma once
// Threat geometry shared by the optimisation model and the metrics: where a
// UAV should be (slot or ideal jamming / shielding position), the terrain
// under it, when a radar sees it and when a missile site can engage it.
// Reference positions depend on the scenario and t only, so any tool can
// recompute them from the scenario file (docs/model.md).

#include <Eigen/Core>
#include <numbers>
#include <vector>

#include "formation/model/scenario.h"

namespace formation::model {

// Scenario files give angles in degrees.
inline constexpr double kDegToRad = std::numbers::pi / 180.0;

// Leader frame: x along the leader's heading, y to its left, z up.
Eigen::Vector3d slot_position(const Scenario& scenario, const UavSpec& uav, double t);
// Leader position plus the mean slot of the formation's members: its centre.
Eigen::Vector3d formation_centre(const Scenario& scenario, double t);
// Whether the jammer works against the threat (one of its targets).
bool works_against(const UavSpec& uav, const std::string& threat_id);
// The target a jammer engages at t: of its active targets, the one the
// formation's centre is deepest inside (or least short of) the range of;
// −1 for none (reconnaissance, or no target active).
int engaged_target(const Scenario& scenario, const UavSpec& uav, double t);
// The role's reference at t: the slot for reconnaissance UAVs; for jammers
// the ideal jamming (p_l2) or shielding (p_l1) position against their
// engaged target, blended in as the formation approaches it, the slot
// otherwise.
Eigen::Vector3d reference_position(const Scenario& scenario, const UavSpec& uav, double t);

// Exact terrain: the highest mountain (active at t) whose regular-polygon
// footprint contains (x, y); 0 (ground) elsewhere.
double terrain_height(const Scenario& scenario, double x, double y, double t);
bool inside_polygon(const Threat& mountain, double x, double y);

// Smooth footprint indicator S(x, y) in (0, 1) of a mountain: ≈1 inside
// the footprint grown by the buffer, ≈0 outside; with its gradient and
// Hessian in (x, y). See docs/model.md, g1.
struct SmoothValue2 {
  double value = 0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
};
SmoothValue2 footprint_indicator(const Threat& mountain, double buffer, double x, double y);

// A mountain's footprint as the indicator evaluates it, with its face
// normals, apothem and edge computed once: a problem evaluates the indicator
// at every terrain row of every iterate, and the polygon does not change.
class MountainFootprint {
 public:
  static constexpr int kMaxSides = 64;  // the scenario limit (limits.cpp)
  MountainFootprint(const Threat& mountain, double buffer);
  // The exact polygon (no buffer, no smoothing).
  bool contains(double x, double y) const;
  // S alone (a constraint value), and S with its derivatives.
  double value(double x, double y) const;
  SmoothValue2 indicator(double x, double y) const;

 private:
  // The log-sum-exp gauge G at (x, y); weights[k] = exp(κ n_k·d − max) and
  // their sum, for the derivatives.
  double gauge(double x, double y, double* weights, double& sum) const;

  Eigen::Vector2d center_;
  int sides_ = 0;
  std::vector<Eigen::Vector2d> normals_;  // outward face normals
  double apothem_ = 0;
  double edge_ = 0;  // where S = 1/2
};

// Radar r's effective detection range for a UAV at p: the burn-through
// range when a live radar jammer assigned to r is within its jamming range
// of the radar and inside its aperture (the angle at the radar between the
// UAV and the jammer at most θ/2), the full range otherwise.
struct JammerPosition {
  int uav_index = -1;
  Eigen::Vector3d position{0, 0, 0};
  bool alive = true;
};
double radar_effective_range(const Scenario& scenario, int radar_index, const Eigen::Vector3d& p,
                             const std::vector<JammerPosition>& jammers);
bool radar_detects(const Scenario& scenario, int radar_index, const Eigen::Vector3d& p, double t,
                   const std::vector<JammerPosition>& jammers);

// Missile site m is shielded from the UAV at p by its missile jammer at
// p_o when ‖p − p_m‖ >= ‖p_o − p_m‖ (d_m >= 0) and the angle between
// p − p_m and p_o − p_m is at most the interfere angle.
bool missile_protected(const Threat& missile, const Eigen::Vector3d& p,
                       const Eigen::Vector3d& jammer);
// Inside the engagement range of an active site and not protected by any
// live jammer assigned to it.
bool missile_exposed(const Scenario& scenario, int missile_index, const Eigen::Vector3d& p,
                     double t, const std::vector<JammerPosition>& jammers);

}  // namespace formation::model
