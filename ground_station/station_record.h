#pragma once
// station.json: what a ground station that takes a running real-time
// mission back (--resume) needs and cannot learn from the agents or the
// other outputs: which mission, of which scenario, and the clock's epoch.
// Written once, atomically, when the mission starts; everything else the
// successor rebuilds from trajectory.csv and events.csv (station.h).

#include <string>

#include "formation/dds/node.h"

namespace formation::ground_station {

struct StationRecord {
  dds::MissionId mission = 0;
  unsigned long long scenario_hash = 0;  // FNV-1a of the scenario file's bytes (dds::mission_of_text)
  long long epoch_ns = 0;                // step 0 began here on the system clock [ns since the Unix epoch]
};

void write_station_record(const std::string& path, const StationRecord& record);
// Throws std::runtime_error naming the file and what is wrong with it.
StationRecord read_station_record(const std::string& path);

}  // namespace formation::ground_station
