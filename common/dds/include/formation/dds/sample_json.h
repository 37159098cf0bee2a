#pragma once
// The IDL's messages (idl/formation.idl) as JSON, field for field, as the
// generated code reads them: 64-bit integers as decimal strings (JSON
// numbers lose them past 2^53), NaN as null. What the recorder
// (tools/formation_record.cpp) writes and the ROS 2 wire test compares
// against the .msg decoding.
#include <nlohmann/json.hpp>

#include "formation.h"

namespace formation::dds {

nlohmann::json to_json(const msg::Vec3& v);
nlohmann::json to_json(const msg::LinkEntry& l);
nlohmann::json to_json(const msg::PlanningTelemetry& p);
nlohmann::json to_json(const msg::UavState& s);
nlohmann::json to_json(const msg::PredictedPlan& p);
nlohmann::json to_json(const msg::CouplingPrice& c);
nlohmann::json to_json(const msg::DualPrices& d);
nlohmann::json to_json(const msg::RoundData& r);
nlohmann::json to_json(const msg::Threat& t);
nlohmann::json to_json(const msg::Command& c);
nlohmann::json to_json(const msg::ConnectivityReport& c);

}  // namespace formation::dds
