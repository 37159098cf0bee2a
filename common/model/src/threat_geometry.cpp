#include "formation/model/threat_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace formation::model {

namespace {
// Smooth-footprint shape (docs/model.md, g1): log-sum-exp sharpness and the
// width of the sigmoid edge.
constexpr double kLseSharpness = 1.0 / 20.0;  // [1/m]
constexpr double kEdgeWidth = 20.0;           // [m]
// Jammers start moving to their ideal position this far (beyond the
// threat's range) before the formation centre gets there.
constexpr double kEngageLead = 3000.0;  // [m]

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (na < 1e-9 || nb < 1e-9) return 0.0;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0));
}
}  // namespace

Eigen::Vector3d LeaderPath::position_at(double t) const {
  const double speed = velocity.norm();
  Eigen::Vector3d p = position;
  double remaining = std::max(0.0, t) * speed;
  for (const auto& w : waypoints) {
    const double len = (w - p).norm();
    if (remaining <= len) return p + (w - p) * (len > 0 ? remaining / len : 0.0);
    remaining -= len;
    p = w;
  }
  return p + velocity_at(t) * (speed > 0 ? remaining / speed : 0.0);
}

Eigen::Vector3d LeaderPath::velocity_at(double t) const {
  const double speed = velocity.norm();
  Eigen::Vector3d p = position;
  Eigen::Vector3d direction = velocity / std::max(speed, 1e-12);
  double remaining = std::max(0.0, t) * speed;
  for (const auto& w : waypoints) {
    const double len = (w - p).norm();
    if (len > 1e-9) direction = (w - p) / len;
    if (remaining <= len) return direction * speed;
    remaining -= len;
    p = w;
  }
  return direction * speed;
}

double LeaderPath::heading_at(double t) const {
  const Eigen::Vector3d v = velocity_at(t);
  if (v.head<2>().norm() < 1e-9) return std::atan2(velocity.y(), velocity.x());
  return std::atan2(v.y(), v.x());
}

Eigen::Vector3d slot_position(const Scenario& s, const UavSpec& uav, double t) {
  const double h = s.leader.heading_at(t);
  const Eigen::Vector3d& q = uav.slot;
  return s.leader.position_at(t) +
         Eigen::Vector3d(std::cos(h) * q.x() - std::sin(h) * q.y(),
                         std::sin(h) * q.x() + std::cos(h) * q.y(), q.z());
}

Eigen::Vector3d formation_centre(const Scenario& s, double t) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int members = 0;
  for (const auto& uav : s.uavs)
    if (uav.member) mean += slot_position(s, uav, t), ++members;
  if (members == 0) return s.leader.position_at(t);
  return mean / static_cast<double>(members);
}

bool works_against(const UavSpec& uav, const std::string& threat_id) {
  return std::find(uav.targets.begin(), uav.targets.end(), threat_id) != uav.targets.end();
}

int engaged_target(const Scenario& s, const UavSpec& uav, double t) {
  if (uav.role == Role::kReconnaissance) return -1;
  const Eigen::Vector3d centre = formation_centre(s, t);
  int best = -1;
  double best_depth = 0;
  for (const std::string& id : uav.targets) {
    const int ti = s.threat_index(id);
    if (ti < 0 || !s.threats[ti].active_at(t)) continue;
    // How far inside (negative: short of) the threat's range the centre is.
    const double depth = s.threats[ti].range - (centre - s.threats[ti].position).norm();
    if (best < 0 || depth > best_depth) best = ti, best_depth = depth;
  }
  return best;
}

Eigen::Vector3d reference_position(const Scenario& s, const UavSpec& uav, double t) {
  const Eigen::Vector3d slot = slot_position(s, uav, t);
  const int ti = engaged_target(s, uav, t);
  if (ti < 0) return slot;
  const Threat& threat = s.threats[ti];
  const Eigen::Vector3d centre = formation_centre(s, t);
  const Eigen::Vector3d offset = centre - threat.position;
  const double distance = offset.norm();
  if (distance < 1e-6) return slot;
  const Eigen::Vector3d direction = offset / distance;
  double rho = 0;
  if (uav.role == Role::kRadarJammer) {
    // p_l2: on the radar-to-formation line, `standoff` ahead of the centre,
    // outside the burn-through range and within the jammer's reach.
    const double inner = threat.jammed_range + 200.0;
    const double outer = std::max(inner, uav.jamming_range - 200.0);
    rho = std::clamp(distance - uav.standoff, inner, outer);
  } else {
    // p_l1: on the missile-to-formation line, `standoff` ahead of the
    // centre, so the formation lies beyond it inside its shielding cone.
    rho = std::max(distance - uav.standoff, 200.0);
  }
  const Eigen::Vector3d ideal = threat.position + direction * rho;
  const double blend = std::clamp((threat.range + kEngageLead - distance) / kEngageLead, 0.0, 1.0);
  return (1.0 - blend) * slot + blend * ideal;
}

MountainFootprint::MountainFootprint(const Threat& mountain, double buffer)
    : center_(mountain.center.x(), mountain.center.y()), sides_(mountain.sides) {
  const double step = 2.0 * M_PI / mountain.sides;
  normals_.reserve(static_cast<size_t>(mountain.sides));
  for (int k = 0; k < mountain.sides; ++k) {
    const double a = mountain.rotation_deg * kDegToRad + (k + 0.5) * step;
    normals_.emplace_back(std::cos(a), std::sin(a));
  }
  apothem_ = mountain.radius * std::cos(M_PI / mountain.sides);
  // The edge sits far enough out that S >= σ(5) over the exact footprint:
  // the log-sum-exp overshoot is at most log(n)/κ.
  edge_ = apothem_ + std::max(buffer, 5.0 * kEdgeWidth + std::log(double(mountain.sides)) / kLseSharpness);
}

bool MountainFootprint::contains(double x, double y) const {
  const Eigen::Vector2d d(x - center_.x(), y - center_.y());
  for (const auto& n : normals_)
    if (n.dot(d) > apothem_) return false;
  return true;
}

double MountainFootprint::gauge(double x, double y, double* weights, double& sum) const {
  const Eigen::Vector2d d(x - center_.x(), y - center_.y());
  // G = (1/κ) log Σ exp(κ n_k·d) >= max_k n_k·d, a smooth polygon gauge.
  double e_max = -1e300;
  for (int k = 0; k < sides_; ++k) {
    weights[k] = kLseSharpness * normals_[k].dot(d);
    e_max = std::max(e_max, weights[k]);
  }
  sum = 0;
  for (int k = 0; k < sides_; ++k) sum += (weights[k] = std::exp(weights[k] - e_max));
  return (e_max + std::log(sum)) / kLseSharpness;
}

double MountainFootprint::value(double x, double y) const {
  std::array<double, kMaxSides> weights;
  double sum = 0;
  const double z = (edge_ - gauge(x, y, weights.data(), sum)) / kEdgeWidth;
  return 1.0 / (1.0 + std::exp(-z));
}

SmoothValue2 MountainFootprint::indicator(double x, double y) const {
  std::array<double, kMaxSides> weights;
  double sum = 0;
  const double G = gauge(x, y, weights.data(), sum);
  Eigen::Vector2d dG = Eigen::Vector2d::Zero();
  Eigen::Matrix2d nn = Eigen::Matrix2d::Zero();
  for (int k = 0; k < sides_; ++k) {
    const double pk = weights[k] / sum;
    dG += pk * normals_[k];
    nn += pk * normals_[k] * normals_[k].transpose();
  }
  const Eigen::Matrix2d d2G = kLseSharpness * (nn - dG * dG.transpose());
  const double z = (edge_ - G) / kEdgeWidth;
  SmoothValue2 out;
  const double S = 1.0 / (1.0 + std::exp(-z));
  const double s1 = S * (1.0 - S), s2 = s1 * (1.0 - 2.0 * S);
  out.value = S;
  out.gradient = -s1 / kEdgeWidth * dG;
  out.hessian = s2 / (kEdgeWidth * kEdgeWidth) * dG * dG.transpose() - s1 / kEdgeWidth * d2G;
  return out;
}

bool inside_polygon(const Threat& m, double x, double y) { return MountainFootprint(m, 0.0).contains(x, y); }

double terrain_height(const Scenario& s, double x, double y, double t) {
  double h = 0;
  for (const auto& threat : s.threats)
    if (threat.kind == ThreatKind::kMountain && threat.active_at(t) && inside_polygon(threat, x, y))
      h = std::max(h, threat.height);
  return h;
}

SmoothValue2 footprint_indicator(const Threat& m, double buffer, double x, double y) {
  return MountainFootprint(m, buffer).indicator(x, y);
}

double radar_effective_range(const Scenario& s, int radar_index, const Eigen::Vector3d& p,
                             const std::vector<JammerPosition>& jammers) {
  const Threat& radar = s.threats[radar_index];
  for (const auto& j : jammers) {
    if (!j.alive || j.uav_index < 0) continue;
    const UavSpec& uav = s.uavs[j.uav_index];
    if (uav.role != Role::kRadarJammer || !works_against(uav, radar.id)) continue;
    const Eigen::Vector3d to_jammer = j.position - radar.position;
    if (to_jammer.norm() > uav.jamming_range) continue;
    if (angle_between(p - radar.position, to_jammer) <= 0.5 * uav.aperture_deg * kDegToRad)
      return radar.jammed_range;
  }
  return radar.range;
}

bool radar_detects(const Scenario& s, int radar_index, const Eigen::Vector3d& p, double t,
                   const std::vector<JammerPosition>& jammers) {
  const Threat& radar = s.threats[radar_index];
  if (radar.kind != ThreatKind::kRadar || !radar.active_at(t)) return false;
  return (p - radar.position).norm() < radar_effective_range(s, radar_index, p, jammers);
}

bool missile_protected(const Threat& missile, const Eigen::Vector3d& p,
                       const Eigen::Vector3d& jammer) {
  const Eigen::Vector3d a = p - missile.position, b = jammer - missile.position;
  if (a.norm() < b.norm()) return false;  // d_m < 0: in front of the jammer
  return angle_between(a, b) <= missile.aperture_deg * kDegToRad;
}

bool missile_exposed(const Scenario& s, int missile_index, const Eigen::Vector3d& p, double t,
                     const std::vector<JammerPosition>& jammers) {
  const Threat& missile = s.threats[missile_index];
  if (missile.kind != ThreatKind::kMissile || !missile.active_at(t)) return false;
  if ((p - missile.position).norm() > missile.range) return false;
  for (const auto& j : jammers) {
    if (!j.alive || j.uav_index < 0) continue;
    const UavSpec& uav = s.uavs[j.uav_index];
    if (uav.role != Role::kMissileJammer || !works_against(uav, missile.id)) continue;
    if (missile_protected(missile, p, j.position)) return false;
  }
  return true;
}

}  // namespace formation::model
