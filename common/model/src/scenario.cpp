#include "formation/model/scenario.h"

#include <algorithm>

namespace formation::model {

const char* to_string(Role role) {
  switch (role) {
    case Role::kReconnaissance: return "reconnaissance";
    case Role::kRadarJammer: return "radar_jammer";
    case Role::kMissileJammer: return "missile_jammer";
  }
  return "?";
}

const char* to_string(ThreatKind kind) {
  switch (kind) {
    case ThreatKind::kRadar: return "radar";
    case ThreatKind::kMissile: return "missile";
    case ThreatKind::kMountain: return "mountain";
  }
  return "?";
}

std::optional<Role> role_from_string(const std::string& text) {
  if (text == "reconnaissance") return Role::kReconnaissance;
  if (text == "radar_jammer") return Role::kRadarJammer;
  if (text == "missile_jammer") return Role::kMissileJammer;
  return std::nullopt;
}

std::optional<ThreatKind> threat_kind_from_string(const std::string& text) {
  if (text == "radar") return ThreatKind::kRadar;
  if (text == "missile") return ThreatKind::kMissile;
  if (text == "mountain") return ThreatKind::kMountain;
  return std::nullopt;
}

int TimeGrid::steps() const { return static_cast<int>(std::floor(duration / dt + 1e-9)); }
double VehicleLimits::yaw_rate_max() const { return yaw_rate_max_deg * M_PI / 180.0; }

int Scenario::uav_index(int id) const {
  for (size_t i = 0; i < uavs.size(); ++i)
    if (uavs[i].id == id) return static_cast<int>(i);
  return -1;
}

int Scenario::threat_index(const std::string& id) const {
  for (size_t i = 0; i < threats.size(); ++i)
    if (threats[i].id == id) return static_cast<int>(i);
  return -1;
}

}  // namespace formation::model
