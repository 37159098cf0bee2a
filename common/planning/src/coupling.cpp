#include "formation/planning/coupling.h"

#include <algorithm>
#include <cmath>

#include "formation/model/problem_builder.h"
#include "formation/model/reach.h"

namespace formation::planning {

namespace {
// Two plans on top of each other have no direction; any fixed one keeps
// both sides' rows consistent (they compute the same).
Eigen::Vector3d direction(const Eigen::Vector3d& q_lo, const Eigen::Vector3d& q_hi, double& distance) {
  const Eigen::Vector3d d = q_hi - q_lo;
  distance = d.norm();
  if (distance < 1e-6) {
    distance = 0;
    return Eigen::Vector3d::UnitX();
  }
  return d / distance;
}
}  // namespace

double allowance_lo(double share_lo, double room) {
  return room >= 0 ? share_lo * room : (1.0 - share_lo) * room;
}

CollisionSplit split_collision(const Eigen::Vector3d& q_lo, const Eigen::Vector3d& q_hi, double separation,
                               double share_lo) {
  CollisionSplit out;
  double D = 0;
  out.normal = direction(q_lo, q_hi, D);
  out.plane = out.normal.dot(q_lo) + allowance_lo(share_lo, D - separation);
  out.separation = separation;
  return out;
}

LinkSplit split_link(const Eigen::Vector3d& q_lo, const Eigen::Vector3d& q_hi, double range, double share_lo,
                     double closing) {
  LinkSplit out;
  double D = 0;
  out.normal = direction(q_lo, q_hi, D);
  // As much lateral room as the link has to spare, or as closing by
  // `closing` buys at its limit: r' = √(r² − 4ρ²) = min(D, r − closing).
  const double along = std::max(0.0, std::min(D, range - std::max(0.0, closing)));
  out.lateral = std::max(kLateralTrustMin, std::min(kLateralTrust * range, 0.5 * std::sqrt(std::max(0.0, range * range - along * along))));
  const double reach = std::sqrt(std::max(0.0, range * range - 4.0 * out.lateral * out.lateral));
  const double room = reach - D;
  const double a_lo = allowance_lo(share_lo, room);
  out.lo_min = out.normal.dot(q_lo) - a_lo;
  out.hi_max = out.normal.dot(q_hi) + (room - a_lo);
  return out;
}

double link_closing(int stage) {
  return std::min(kLinkClosingMax, model::recovery(stage));
}

double price_cap(double local_objective) {
  return std::isfinite(local_objective) ? std::max(0.0, local_objective) : 0.0;
}

double updated_share(double share_lo, double price_lo, double price_hi) {
  const double total = price_lo + price_hi;
  if (!(total > 1e-12) || !std::isfinite(total)) return std::clamp(share_lo, kShareMin, kShareMax);
  return std::clamp(share_lo + kShareStep * (price_lo - price_hi) / total, kShareMin, kShareMax);
}

Eigen::Vector3d coupling_gradient(CouplingKind kind, bool self_is_lo, const Eigen::Vector3d& q_lo,
                                  const Eigen::Vector3d& q_hi) {
  double D = 0;
  const Eigen::Vector3d n = direction(q_lo, q_hi, D);
  // ∂‖p_hi − p_lo‖/∂p_lo = −n, /∂p_hi = +n.
  const Eigen::Vector3d d_distance = self_is_lo ? Eigen::Vector3d(-n) : n;
  return kind == CouplingKind::kCollision ? Eigen::Vector3d(-d_distance) : d_distance;
}

Reach neighbour_reach(const model::VehicleState& state, const model::VehicleLimits& limits, double dt, int stage,
                      int age) {
  const int n = stage + 1 + std::max(0, age);
  return {model::straight_line_position(state, dt, n), model::straight_line_deviation(limits, dt, state.speed, n)};
}

GuardRow guard_stage(CouplingKind kind, const Eigen::Vector3d& own_previous, const Reach& reach, double requirement) {
  GuardRow g;
  const Eigen::Vector3d offset = own_previous - reach.centre;
  const double distance = offset.norm();
  if (kind == CouplingKind::kCollision) {
    if (distance >= requirement + reach.radius + kGuardSlack) {
      g.mode = GuardMode::kOutside;
      g.normal = offset / distance;
      g.bound = g.normal.dot(reach.centre) + requirement + reach.radius;
    } else if (distance > 0 && reach.radius < kAwaySinMax * distance) {
      g.mode = GuardMode::kAway;
      g.normal = -offset / distance;
      g.sin_angle = reach.radius / distance;
    }
  } else if (distance <= requirement - reach.radius - kGuardSlack) {
    g.mode = GuardMode::kInside;
    g.bound = requirement - reach.radius;
  }
  return g;
}

GuardRow repair_stage(const Eigen::Vector3d& own_previous, const Eigen::Vector3d& neighbour_known, double requirement) {
  GuardRow g;
  double distance = 0;
  g.mode = GuardMode::kOutside;
  g.normal = direction(neighbour_known, own_previous, distance);
  g.bound = g.normal.dot(neighbour_known) + requirement;
  return g;
}

bool repairs_instead(GuardMode mode, double known_distance, double d_min) {
  return (mode == GuardMode::kPin || mode == GuardMode::kAway) && known_distance < d_min + kRepairMargin;
}

}  // namespace formation::planning
