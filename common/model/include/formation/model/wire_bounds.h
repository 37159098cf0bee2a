#pragma once
// The bounds of the DDS types (idl/formation.idl) as input limits. A value
// that could not cross the wire is refused where it enters, never cut short
// on the way: two threat ids that differ only after their 64th character
// would otherwise become one instance on the topic, and a list longer than
// its sequence would fail to serialize and never arrive.
//
// Where each bound is kept:
// - the scenario file (the parser: formation_reference, `ground_station
//   --check`, the agents) and an operator's `add` (the same parser, from
//   stdin, --commands or the dashboard): a threat's id, and the number of
//   threats in the map;
// - the DDS programs at start (check_wire): the number of UAVs and the
//   length of their ids, which the per-UAV sequences and the recipients
//   string carry;
// - a DDS sample: its bounded type (a longer one does not deserialize);
// - what the station publishes about the formation (its connectivity report)
//   carries at most its bound of edges, and says how many there were.
// kBounds lists every bound of the IDL with the rule that keeps it;
// tests/contracts/wire_bounds_test.cpp reads the IDL and holds the two to
// each other, and tries one value past each input bound at each entry.

#include <cstddef>
#include <optional>
#include <string>

#include "formation/model/limits.h"
#include "formation/model/scenario.h"

namespace formation::model::wire {

inline constexpr std::size_t kThreatIdChars = 64;  // Threat.id string<64>
// The threat map, operator additions included. The threat topic keeps up to
// 1024 instances (deploy/dds/formation_qos.xml); removed threats stay on it
// until they are dropped from the map, so the map stays well inside that.
inline constexpr std::size_t kThreats = 256;
// UavState.links, DualPrices.couplings (one per other UAV) and
// Command.members (every UAV): sequence<_, 256>.
inline constexpr std::size_t kUavs = 256;
inline constexpr std::size_t kRecipientsChars = 2048;  // UavState and RoundData.recipients: ",3,7," lists UAV ids
inline constexpr std::size_t kEdges = 4096;            // ConnectivityReport.edges

// One bound of idl/formation.idl: the type and field that carry it, and how
// inputs are kept inside it.
struct Bound {
  const char* type;
  const char* field;
  std::size_t bound;
  const char* kept_by;
};

inline constexpr Bound kBounds[] = {
    {"UavState", "role", 32, "role names: the longest is missile_jammer"},
    {"UavState", "links", kUavs, "check_wire: at most 256 UAVs, so at most 255 neighbours"},
    {"UavState", "recipients", kRecipientsChars, "check_wire: the UAV ids, listed, fit in 2048 characters"},
    {"RoundData", "recipients", kRecipientsChars, "check_wire: the UAV ids, listed, fit in 2048 characters"},
    {"PredictedPlan", "positions", 256, "the parser: time.horizon is at most 200 stages"},
    {"CouplingPrice", "price", 256, "the parser: time.horizon is at most 200 stages"},
    {"CouplingPrice", "share", 256, "the parser: time.horizon is at most 200 stages"},
    {"DualPrices", "couplings", kUavs, "check_wire: at most 256 UAVs, so at most 255 couplings"},
    {"Threat", "id", kThreatIdChars, "limits::check_threat (file, add, dashboard, DDS)"},
    {"Threat", "kind", 16, "threat kinds: radar, missile, mountain"},
    {"Command", "kind", 16, "command kinds: the longest is restore"},
    {"Command", "uavs", 8, "commands name at most two UAVs"},
    {"Command", "members", kUavs, "check_wire: at most 256 UAVs"},
    {"ConnectivityReport", "edges", kEdges, "the station sends at most 4096 edges and the count of all"},
};

// The threat map's own bound: not in the IDL, but what keeps the threat
// topic inside its instances.
inline constexpr Bound kThreatMap = {"the formation/threats topic keeps 1024 instances, a removed threat's until it is dropped", "", kThreats,
                                     "the parser and add"};

// The one refusal text of a value past its bound, e.g. "has 71 characters;
// the wire carries at most 64 (Threat.id)".
std::string past_bound(std::size_t got, const char* unit, const Bound& bound);
const Bound& bound_of(const char* type, const char* field);

// Why this scenario cannot fly as DDS processes (too many UAVs, ids too
// long to list), or nullopt. The in-process run has no such bound.
std::optional<limits::Refusal> check_wire(const Scenario& scenario);

}  // namespace formation::model::wire
