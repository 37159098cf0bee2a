#pragma once
// The simulated vehicle: the paper's discrete unicycle plus altitude,
//   x(t+1) = x(t) + Δt (v cos ψ, v sin ψ, v_z, ω),
// with the commanded control saturated to the limits the way an autopilot
// would. An autopilot link can replace it behind the same two calls.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "formation/model/scenario.h"

namespace formation::model {

struct VehicleState {
  Eigen::Vector4d pose{0, 0, 0, 0};  // p_x, p_y, p_z [m], ψ [rad]
  double speed = 40;                 // speed over the last step [m/s]
  bool alive = true;
  Eigen::Vector3d position() const { return pose.head<3>(); }
};

struct Control {
  double v = 40, omega = 0, vz = 0;  // [m/s], [rad/s], [m/s]
};

inline VehicleState initial_state(const UavSpec& uav) {
  VehicleState s;
  s.pose << uav.position, uav.heading_deg * M_PI / 180.0;
  s.speed = uav.speed;
  return s;
}

// Clamps the command to the speed, |Δv|, turn-rate and climb limits.
inline Control saturate(const Control& c, const VehicleState& s, const VehicleLimits& L) {
  Control out;
  out.v = std::clamp(c.v, std::max(L.v_min, s.speed - L.dv_max), std::min(L.v_max, s.speed + L.dv_max));
  out.omega = std::clamp(c.omega, -L.yaw_rate_max(), L.yaw_rate_max());
  out.vz = std::clamp(c.vz, -L.climb_rate_max, L.climb_rate_max);
  return out;
}

inline VehicleState step(const VehicleState& s, const Control& c, double dt) {
  VehicleState next = s;
  next.pose += dt * Eigen::Vector4d(c.v * std::cos(s.pose[3]), c.v * std::sin(s.pose[3]), c.vz, c.omega);
  next.speed = c.v;
  return next;
}

}  // namespace formation::model
