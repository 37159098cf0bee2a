#include "formation/model/reach.h"

#include <algorithm>
#include <cmath>

namespace formation::model {

Eigen::Vector3d straight_line_position(const VehicleState& state, double dt, int steps) {
  const double psi = state.pose[3];
  return state.position() + steps * dt * state.speed * Eigen::Vector3d(std::cos(psi), std::sin(psi), 0);
}

double straight_line_deviation(const VehicleLimits& L, double dt, double speed0, int steps) {
  // The admissible speeds of stage j contain [lo, hi]: the first stage is
  // within dv_max of v0 (clamped to the limits first, as the solver's bounds
  // do when v0 lies outside them), every later one within dv_max of the one
  // before.
  const double v_in = std::clamp(speed0, L.v_min, L.v_max);
  double horizontal = 0;
  for (int j = 0; j < steps; ++j) {
    const double lo = std::max(L.v_min, v_in - (j + 1) * L.dv_max);
    const double hi = std::min(L.v_max, v_in + (j + 1) * L.dv_max);
    const double turn = std::min(M_PI, j * L.yaw_rate_max() * dt);
    // |v e(ψ) − v0 e(ψ0)| is convex in v: its largest value is at an end.
    const auto off = [&](double v) { return std::sqrt(std::max(0.0, v * v + speed0 * speed0 - 2 * v * speed0 * std::cos(turn))); };
    horizontal += dt * std::max(off(lo), off(hi));
  }
  const double vertical = steps * dt * L.climb_rate_max;
  // 1 % for the rounding of the sums and the saturation of the flown control.
  return 1.01 * std::hypot(horizontal, vertical);
}

int first_stage_within(const Scenario& s, const VehicleState& a, int age_a, const VehicleState& b, int age_b,
                       double distance) {
  const double dt = s.time.dt;
  for (int k = 0; k < s.time.horizon; ++k) {
    const int na = std::max(0, age_a) + k + 1, nb = std::max(0, age_b) + k + 1;
    const double apart = (straight_line_position(a, dt, na) - straight_line_position(b, dt, nb)).norm();
    // The sum of the two deviations is formed in the same order whichever
    // side asks (IEEE addition commutes), and the norm of a − b is the norm
    // of b − a: both sides get the same bits.
    const double da = straight_line_deviation(s.limits, dt, a.speed, na);
    const double db = straight_line_deviation(s.limits, dt, b.speed, nb);
    if (apart <= distance + (da + db)) return k;
  }
  return -1;
}

double collision_coupling_distance(const Scenario& s) { return 2.0 * s.safety.d_min; }

}  // namespace formation::model
