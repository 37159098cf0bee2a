#include "formation/planning/messages.h"

#include <cmath>

namespace formation::planning {

const char* to_string(CouplingKind kind) { return kind == CouplingKind::kCollision ? "collision" : "link"; }

std::optional<CouplingKind> coupling_kind_from_wire(int code) {
  if (code == 0) return CouplingKind::kCollision;
  if (code == 1) return CouplingKind::kLink;
  return std::nullopt;
}

namespace {
std::string stamp_error(int id, int sender, int step, int round, int epoch) {
  if (epoch < 0) return "of UAV " + std::to_string(sender) + " has the negative epoch " + std::to_string(epoch);
  if (id != sender) return "claims id " + std::to_string(id) + " on UAV " + std::to_string(sender) + "'s topic";
  if (step < -1) return "step " + std::to_string(step) + " is before the mission";
  if (round < -1) return "round " + std::to_string(round) + " is not a round";
  return {};
}
}  // namespace

std::string check_state(const StateMessage& m, int sender) {
  if (auto e = stamp_error(m.id, sender, m.step, m.round, m.epoch); !e.empty()) return "state " + e;
  if (!m.position.allFinite() || !std::isfinite(m.heading) || !std::isfinite(m.speed))
    return "state of UAV " + std::to_string(sender) + " is not finite";
  if (!(m.speed > 0)) return "state of UAV " + std::to_string(sender) + " has speed " + std::to_string(m.speed);
  return {};
}

std::string check_plan(const PlanMessage& m, int sender, int horizon) {
  if (auto e = stamp_error(m.id, sender, m.step, m.round, m.epoch); !e.empty()) return "plan " + e;
  if (static_cast<int>(m.positions.size()) != horizon)
    return "plan of UAV " + std::to_string(sender) + " has " + std::to_string(m.positions.size()) +
           " stages, the horizon is " + std::to_string(horizon);
  for (const auto& p : m.positions)
    if (!p.allFinite()) return "plan of UAV " + std::to_string(sender) + " is not finite";
  return {};
}

std::string check_prices(const PriceMessage& m, int sender, int horizon) {
  if (auto e = stamp_error(m.id, sender, m.step, m.round, m.epoch); !e.empty()) return "prices " + e;
  const std::string who = "prices of UAV " + std::to_string(sender);
  for (const auto& c : m.couplings) {
    if (c.other == sender) return who + " name a coupling with itself";
    if (static_cast<int>(c.price.size()) != horizon || static_cast<int>(c.share.size()) != horizon)
      return who + ": coupling with " + std::to_string(c.other) + " is not " + std::to_string(horizon) + " stages long";
    for (double v : c.price)
      if (!std::isfinite(v) || v < 0) return who + ": a price is negative or not finite";
    for (double v : c.share)
      if (!std::isfinite(v) || v <= 0 || v >= 1) return who + ": a share is outside (0, 1)";
  }
  return {};
}

}  // namespace formation::planning
