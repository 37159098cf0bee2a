#include "station_record.h"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "formation/model/metrics.h"

namespace formation::ground_station {

void write_station_record(const std::string& path, const StationRecord& record) {
  const nlohmann::json json = {{"mission", dds::to_hex(record.mission)},
                               {"scenario_hash", dds::to_hex(record.scenario_hash)},
                               {"epoch_ns", record.epoch_ns}};
  model::write_text_atomically(path, json.dump(2) + "\n");
}

StationRecord read_station_record(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (only a real-time mission's station writes it, when the mission starts)");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  const auto hex = [&](const char* key) {
    if (!json.is_object() || !json.contains(key) || !json[key].is_string())
      throw std::runtime_error(path + ": " + key + ": missing or not a string");
    const auto value = dds::mission_from_hex(json[key].get<std::string>());
    if (!value) throw std::runtime_error(path + ": " + key + ": not 1 to 16 hex digits");
    return *value;
  };
  StationRecord record;
  record.mission = hex("mission");
  record.scenario_hash = hex("scenario_hash");
  if (!json.contains("epoch_ns") || !json["epoch_ns"].is_number_integer() || json["epoch_ns"].get<long long>() <= 0)
    throw std::runtime_error(path + ": epoch_ns: missing or not a positive integer");
  record.epoch_ns = json["epoch_ns"].get<long long>();
  return record;
}

}  // namespace formation::ground_station
