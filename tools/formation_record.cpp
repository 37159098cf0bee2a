// formation_record: records a mission live from DDS, as a participant of
// its own (docs/recording.md, "Recorded live"). It reads every UAV's states
// and rounds (plans and prices, whoever they are addressed to: the writer
// filters only the UAVs' readers), the ground station's threats, commands
// and connectivity, and writes each sample of this mission as one JSON line
// (formation/dds/sample_json.h) to FILE; tools/mcap/record-mcap.cjs makes
// the MCAP recording of it. Under DDS Security it reads with the keystore's
// observer identity (read-only on every topic). It stops at the station's
// stop command (after a short drain), at --seconds, or at SIGINT/SIGTERM,
// and only then renames FILE.part to FILE: no half-written recording
// under the final name.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "formation/dds/command_line.h"
#include "formation/dds/node.h"
#include "formation/dds/sample_json.h"
#include "formation/log/log.h"
#include "formation/model/scenario_file.h"

namespace {

namespace fd = formation::dds;
namespace msg = formation::msg;
using nlohmann::json;

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

// The JSON lines file, written from the DDS threads one whole line at a time.
class Journal {
 public:
  explicit Journal(const std::string& path) : path_(path), part_(path + ".part") {
    out_.open(part_, std::ios::trunc);
    if (!out_) throw std::runtime_error(part_ + ": cannot write");
  }
  ~Journal() {
    if (out_.is_open()) {  // not finished: an error path; the part file goes
      out_.close();
      std::error_code ignored;
      std::filesystem::remove(part_, ignored);
    }
  }
  // After finish() (a DDS thread may still deliver), a line is dropped.
  void line(const json& j) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!out_.is_open()) return;
    out_ << j.dump() << '\n';
    ++lines_;
  }
  long lines() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_;
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok) throw std::runtime_error(part_ + ": write failed");
    std::filesystem::rename(part_, path_);
  }

 private:
  std::string path_, part_;
  mutable std::mutex mutex_;
  std::ofstream out_;
  long lines_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Records a mission live from DDS as JSON lines (tools/mcap/record-mcap.cjs makes run.mcap of them)"};
  std::string scenario_path, out, identity = "observer", log_level = "info";
  double seconds = 3600, drain = 2.0;
  fd::ParticipantOptions participant;
  // UDPv4 unless told: over shared memory under DDS Security a recorder
  // joining a running mission waited up to 7.4 s for some UAVs, over UDP at
  // most 1.2 s (docs/recording.md).
  participant.transport = "udp";
  app.add_option("--scenario", scenario_path, "the mission's scenario file (its UAV ids; its bytes give the default "
                                              "mission id, as for the agents and the ground station)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "the recording (JSON lines), written as FILE.part and renamed at the end")->required();
  app.add_option("--seconds", seconds, "stop after this long at most [s]")->check(CLI::Range(1.0, 7.0 * 24 * 3600));
  app.add_option("--drain", drain, "after the station's stop command, keep reading this long [s]")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--identity", identity, "under --security: the keystore identity to read with")
      ->capture_default_str();
  fd::add_participant_options(app, participant, "samples of another mission are not recorded (counted)");
  app.footer("The recorder talks UDPv4 unless --transport default is given (docs/recording.md, \"Recorded live\").");
  formation::log::add_log_level_option(app, log_level);
  formation::log::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("formation_record", log_level);
  const auto joined = fd::resolve_participant_options(participant, identity, scenario_path);
  if (!joined) return 2;
  formation::model::Scenario scenario;
  try {
    scenario = formation::model::load_scenario(scenario_path);
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const std::filesystem::path target(out);
  if (target.has_parent_path() && !std::filesystem::is_directory(target.parent_path())) {
    spdlog::error("--out {}: no directory {}", out, target.parent_path().string());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    Journal journal(out);
    json uav_ids = json::array();
    for (const auto& uav : scenario.uavs) uav_ids.push_back(uav.id);
    journal.line({{"recorder",
                   {{"scenario", scenario.name},
                    {"dt", scenario.time.dt},
                    {"duration", scenario.time.duration},
                    {"uavs", uav_ids},
                    {"mission", fd::to_hex(joined->mission)},
                    {"domain", joined->domain},
                    {"secure", joined->security.has_value()},
                    {"naming", joined->naming == fd::Naming::kRos2 ? "ros2" : "formation"}}}});
    std::atomic<bool> stopped{false};
    const auto since_start = [start = std::chrono::steady_clock::now()] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    // Who was heard (for the summary): UAV id -> states recorded, first at [s].
    std::mutex heard_mutex;
    std::map<int, std::pair<long, double>> heard;
    const auto record = [&](const std::string& topic) {
      return [&journal, &since_start, topic](const auto& sample) {
        journal.line({{"topic", topic}, {"received_s", since_start()}, {"sample", fd::to_json(sample)}});
      };
    };
    // The participant and its readers.
    fd::Node node("formation_record", joined->qos, joined->domain, joined->mission, joined->transport,
                  joined->security, joined->naming);
    // A reader's requested deadline must be at least every writer's
    // offered one (3 dt for the agents and the station): the recorder acts
    // on no deadline, so it asks for an hour and matches whatever the dt.
    node.set_minimum_deadline(3600.0);
    for (const auto& uav : scenario.uavs) {
      const auto on_state = record(fd::state_topic(uav.id).name);
      node.reader(fd::state_topic(uav.id),
                  std::function<void(const msg::UavState&)>([&, on_state](const msg::UavState& st) {
                    on_state(st);
                    std::lock_guard<std::mutex> lock(heard_mutex);
                    auto [it, first] = heard.try_emplace(st.id(), 0L, since_start());
                    ++it->second.first;
                  }));
      node.reader(fd::round_topic(uav.id),
                  std::function<void(const msg::RoundData&)>(record(fd::round_topic(uav.id).name)));
    }
    node.reader(fd::threat_topic(), std::function<void(const msg::Threat&)>(record(fd::threat_topic().name)));
    node.reader(fd::connectivity_topic(),
                std::function<void(const msg::ConnectivityReport&)>(record(fd::connectivity_topic().name)));
    const auto on_command = record(fd::command_topic().name);
    node.reader(fd::command_topic(), std::function<void(const msg::Command&)>([&, on_command](const msg::Command& c) {
                  on_command(c);
                  if (c.kind().to_string() == "stop") stopped = true;
                }));
    spdlog::info("recording mission {} on DDS domain {}{} into {}", fd::to_hex(joined->mission), joined->domain,
                 joined->security ? " (DDS Security, identity " + identity + ")" : "", out);
    std::string reason = "--seconds";
    double stop_seen = -1;
    while (since_start() < seconds) {
      if (g_interrupted) {
        reason = "signal";
        break;
      }
      if (stopped && stop_seen < 0) stop_seen = since_start();
      if (stop_seen >= 0 && since_start() - stop_seen >= drain) {
        reason = "the station's stop";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    {
      // A UAV never heard is said by name: under DDS Security a participant
      // whose handshake with the recorder never completed is one.
      std::lock_guard<std::mutex> lock(heard_mutex);
      std::string silent;
      for (const auto& uav : scenario.uavs) {
        const auto it = heard.find(uav.id);
        if (it == heard.end()) silent += " " + std::to_string(uav.id);
        else spdlog::info("UAV {}: {} states, the first {:.2f} s after joining", uav.id, it->second.first, it->second.second);
      }
      if (!silent.empty()) spdlog::warn("no state heard from UAV{}", silent);
    }
    const long samples = journal.lines() - 1;
    const unsigned long long foreign = node.foreign_samples();
    journal.line({{"end", {{"reason", reason}, {"samples", samples}, {"foreign", foreign}}}});
    journal.finish();
    spdlog::info("{} samples recorded into {} ({}; {} of another mission refused)", samples, out, reason, foreign);
    return samples > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
