#include "formation/model/reach.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace formation::model {

Eigen::Vector3d straight_line_position(const VehicleState& state, double dt, int steps) {
  const double psi = state.pose[3];
  return state.position() + steps * dt * state.speed * Eigen::Vector3d(std::cos(psi), std::sin(psi), 0);
}

namespace {

// The bound after 1, 2, …, `steps` steps (element n − 1 for n steps), one
// pass over the steps.
std::vector<double> deviations(const VehicleLimits& L, double dt, double speed0, int steps) {
  // The admissible speeds of stage j contain [lo, hi]: the first stage is
  // within dv_max of v0 (clamped to the limits first, as the solver's bounds
  // do when v0 lies outside them), every later one within dv_max of the one
  // before.
  const double v_in = std::clamp(speed0, L.v_min, L.v_max);
  std::vector<double> out;
  out.reserve(std::max(0, steps));
  double horizontal = 0;
  for (int j = 0; j < steps; ++j) {
    const double lo = std::max(L.v_min, v_in - (j + 1) * L.dv_max);
    const double hi = std::min(L.v_max, v_in + (j + 1) * L.dv_max);
    const double turn = std::min(M_PI, j * L.yaw_rate_max() * dt);
    // |v e(ψ) − v0 e(ψ0)| is convex in v: its largest value is at an end.
    const auto off = [&](double v) { return std::sqrt(std::max(0.0, v * v + speed0 * speed0 - 2 * v * speed0 * std::cos(turn))); };
    horizontal += dt * std::max(off(lo), off(hi));
    const double vertical = (j + 1) * dt * L.climb_rate_max;
    // 1 % for the rounding of the sums and the saturation of the flown control.
    out.push_back(1.01 * std::hypot(horizontal, vertical));
  }
  return out;
}

}  // namespace

double straight_line_deviation(const VehicleLimits& L, double dt, double speed0, int steps) {
  return steps > 0 ? deviations(L, dt, speed0, steps).back() : 0.0;
}

int first_stage_within(const Scenario& s, const VehicleState& a, int age_a, const VehicleState& b, int age_b,
                       double distance) {
  const double dt = s.time.dt;
  const int K = s.time.horizon;
  const int from_a = std::max(0, age_a), from_b = std::max(0, age_b);
  const std::vector<double> dev_a = deviations(s.limits, dt, a.speed, from_a + K);
  const std::vector<double> dev_b = deviations(s.limits, dt, b.speed, from_b + K);
  for (int k = 0; k < K; ++k) {
    const int na = from_a + k + 1, nb = from_b + k + 1;
    const double apart = (straight_line_position(a, dt, na) - straight_line_position(b, dt, nb)).norm();
    // The sum of the two deviations is formed in the same order whichever
    // side asks (IEEE addition commutes), and the norm of a − b is the norm
    // of b − a: both sides get the same bits.
    if (apart <= distance + (dev_a[na - 1] + dev_b[nb - 1])) return k;
  }
  return -1;
}

bool could_be_within(const VehicleLimits& limits, double dt, const VehicleState& a, const VehicleState& b,
                     int steps, double distance) {
  const int n = std::max(0, steps);
  const double apart = (straight_line_position(a, dt, n) - straight_line_position(b, dt, n)).norm();
  return apart <= distance + (straight_line_deviation(limits, dt, a.speed, n) +
                              straight_line_deviation(limits, dt, b.speed, n));
}

double collision_coupling_distance(const Scenario& s) { return 2.0 * s.safety.d_min; }

}  // namespace formation::model
