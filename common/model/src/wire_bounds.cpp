#include "formation/model/wire_bounds.h"

#include <cstring>
#include <stdexcept>

namespace formation::model::wire {

std::string past_bound(std::size_t got, const char* unit, const Bound& bound) {
  const std::string where = *bound.field ? std::string(bound.type) + "." + bound.field + ", idl/formation.idl"
                                          : std::string(bound.type);
  return "has " + std::to_string(got) + " " + unit + "; the wire carries at most " + std::to_string(bound.bound) +
         " (" + where + ")";
}

const Bound& bound_of(const char* type, const char* field) {
  for (const Bound& b : kBounds)
    if (std::strcmp(b.type, type) == 0 && std::strcmp(b.field, field) == 0) return b;
  throw std::logic_error(std::string("no wire bound ") + type + "." + field);
}

std::optional<limits::Refusal> check_wire(const Scenario& s) {
  if (s.uavs.size() > kUavs)
    return limits::Refusal{"uavs", "a mission of DDS processes " +
                                       past_bound(s.uavs.size(), "UAVs", bound_of("Command", "members"))};
  // The longest recipients list: every UAV's id, each with its comma.
  std::size_t listed = 1;
  for (const auto& uav : s.uavs) listed += std::to_string(uav.id).size() + 1;
  if (listed > kRecipientsChars)
    return limits::Refusal{"uavs", "the UAV ids, listed as a state's recipients, " +
                                       past_bound(listed, "characters", bound_of("UavState", "recipients")) +
                                       ": shorter ids"};
  return std::nullopt;
}

}  // namespace formation::model::wire
