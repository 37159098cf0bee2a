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
// under the final name. Under DDS Security a participant whose handshake
// with some writer of the mission never completes is replaced (Ear,
// below).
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
#include <unordered_set>
#include <vector>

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
    write(j);
  }
  // One sample of `topic`, unless it is one already recorded: a latched
  // topic's (a replacement participant is given its writers' histories
  // afresh), or any topic's while two participants of the recorder overlap
  // and a while after (both take every sample). Whether it was recorded.
  bool sample(const std::string& topic, bool latched, double received_s, const json& sample) {
    const std::string text = sample.dump();
    const std::size_t key = std::hash<std::string>{}(topic + '\n' + text);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!out_.is_open()) return false;
    if (latched) {
      if (!latched_.insert(key).second) return false;
    } else if (std::chrono::steady_clock::now() < overlap_until_) {
      if (!overlap_.insert(key).second) return false;
    } else if (!overlap_.empty()) {
      overlap_.clear();
    }
    out_ << R"({"topic":)" << json(topic).dump() << R"(,"received_s":)" << json(received_s).dump()
         << R"(,"sample":)" << text << "}\n";
    ++lines_;
    return true;
  }
  // Streams are deduplicated until `until` (Ear replacement).
  void overlap_until(std::chrono::steady_clock::time_point until) {
    std::lock_guard<std::mutex> lock(mutex_);
    overlap_until_ = until;
  }
  long lines() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_;
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!out_.is_open()) return;
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok) throw std::runtime_error(part_ + ": write failed");
    std::filesystem::rename(part_, path_);
  }

 private:
  void write(const json& j) {
    if (!out_.is_open()) return;
    out_ << j.dump() << '\n';
    ++lines_;
  }
  std::string path_, part_;
  mutable std::mutex mutex_;
  std::ofstream out_;
  long lines_ = 0;
  // Hashes of the samples recorded (of latched topics: all; of streams:
  // those of the overlap window).
  std::unordered_set<std::size_t> latched_, overlap_;
  std::chrono::steady_clock::time_point overlap_until_{};
};

using Clock = std::chrono::steady_clock;
// As the agents' (UavAgent::kJoinPatience): a handshake not done in 8 s
// did not complete in the 10-30 s after either.
constexpr auto kPatience = std::chrono::seconds(8);
constexpr int kMaxRejoins = 5;  // a writer that is not there (a UAV gone) is not waited for forever
// After the replaced participant is deleted, samples sent to both just
// before can still arrive at the new one.
constexpr auto kOverlapTail = std::chrono::seconds(5);

// What every sample goes to: the journal, and the tallies of the summary.
struct Sinks {
  explicit Sinks(Journal& j) : journal(j) {}
  double since_start() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
  Journal& journal;
  const Clock::time_point start = Clock::now();
  std::mutex heard_mutex;
  std::map<int, std::pair<long, double>> heard;  // UAV id -> states recorded, the first at [s]
  std::atomic<bool> stopped{false};              // the station's stop command
  std::atomic<bool> station_heard{false};        // a command or a threat
};

// One participant of the recorder with its readers, and the writers it
// expects to match: every UAV's state and the station's commands. Under
// DDS Security, Fast DDS 2.9.1 sometimes never completes the handshake of
// two participants (docs/security.md); the agents then join again with a
// new participant, and the recorder does so too (main), keeping this one
// until the new one has matched every writer this one has.
class Ear {
 public:
  Ear(const fd::Participation& joined, const formation::model::Scenario& scenario, Sinks& sinks)
      : node_("formation_record", joined.qos, joined.domain, joined.mission, joined.transport, joined.security,
              joined.naming),
        made_(Clock::now()) {
    // A reader's requested deadline must be at least every writer's
    // offered one (3 dt for the agents and the station): the recorder acts
    // on no deadline, so it asks for an hour and matches whatever the dt.
    node_.set_minimum_deadline(3600.0);
    const auto record = [&sinks](const std::string& topic, bool latched) {
      return [&sinks, topic, latched](const auto& sample) {
        return sinks.journal.sample(topic, latched, sinks.since_start(), fd::to_json(sample));
      };
    };
    // Every UAV's states and rounds, one reader each (unfiltered: the
    // recorder is named by no sample, so it takes them all).
    const auto on_state = record(fd::state_topic().name, false);
    auto* states = node_.reader(
        fd::state_topic(), std::function<void(const msg::UavState&)>([&sinks, on_state](const msg::UavState& st) {
          if (!on_state(st)) return;
          std::lock_guard<std::mutex> lock(sinks.heard_mutex);
          auto [it, first] = sinks.heard.try_emplace(st.id(), 0L, sinks.since_start());
          ++it->second.first;
        }));
    for (const auto& uav : scenario.uavs)
      expected_.push_back({"UAV " + std::to_string(uav.id),
                           [states, id = uav.id] { return !states->writer_participants(id).empty(); }});
    node_.reader(fd::round_topic(), std::function<void(const msg::RoundData&)>(record(fd::round_topic().name, false)));
    const auto on_threat = record(fd::threat_topic().name, true);
    node_.reader(fd::threat_topic(), std::function<void(const msg::Threat&)>([&sinks, on_threat](const msg::Threat& t) {
                   if (on_threat(t)) sinks.station_heard = true;
                 }));
    node_.reader(fd::connectivity_topic(),
                 std::function<void(const msg::ConnectivityReport&)>(record(fd::connectivity_topic().name, false)));
    const auto on_command = record(fd::command_topic().name, true);
    auto* commands = node_.reader(
        fd::command_topic(), std::function<void(const msg::Command&)>([&sinks, on_command](const msg::Command& c) {
          if (!on_command(c)) return;
          sinks.station_heard = true;
          if (c.kind().to_string() == "stop") sinks.stopped = true;
        }));
    expected_.push_back({"the ground station", [commands] { return commands->matched() > 0; }});
  }

  // The expected writers not matched yet, by name ("UAV 4", "the ground station").
  std::vector<std::string> unmatched() const {
    std::vector<std::string> out;
    for (const auto& e : expected_)
      if (!e.matched()) out.push_back(e.what);
    return out;
  }
  // Whether this one has matched every expected writer `other` has.
  bool matches_all_of(const Ear& other) const {
    for (std::size_t i = 0; i < expected_.size(); ++i)
      if (other.expected_[i].matched() && !expected_[i].matched()) return false;
    return true;
  }
  // When it first matched an expected writer (polled): a handshake that
  // stalls is judged from there, when the mission was known to be there.
  std::optional<Clock::time_point> first_match() {
    if (!first_match_ && unmatched().size() < expected_.size()) first_match_ = Clock::now();
    return first_match_;
  }
  Clock::time_point made() const { return made_; }
  unsigned long long foreign_samples() const { return node_.foreign_samples(); }

 private:
  struct Expected {
    std::string what;
    std::function<bool()> matched;
  };
  fd::Node node_;
  std::vector<Expected> expected_;
  Clock::time_point made_;
  std::optional<Clock::time_point> first_match_;
};

std::string joined_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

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
    Sinks sinks(journal);
    auto ear = std::make_unique<Ear>(*joined, scenario, sinks);
    std::unique_ptr<Ear> replaced;  // the one `ear` replaces, kept until `ear` hears as much
    int rejoins = 0;
    unsigned long long foreign = 0;  // of the participants deleted so far
    spdlog::info("recording mission {} on DDS domain {}{} into {}", fd::to_hex(joined->mission), joined->domain,
                 joined->security ? " (DDS Security, identity " + identity + ")" : "", out);
    std::string reason = "--seconds";
    double stop_seen = -1;
    while (sinks.since_start() < seconds) {
      if (g_interrupted) {
        reason = "signal";
        break;
      }
      if (sinks.stopped && stop_seen < 0) stop_seen = sinks.since_start();
      if (stop_seen >= 0 && sinks.since_start() - stop_seen >= drain) {
        reason = "the station's stop";
        break;
      }
      const auto now = Clock::now();
      const auto patience = std::chrono::duration_cast<std::chrono::seconds>(kPatience).count();
      if (replaced && ear->matches_all_of(*replaced)) {
        journal.overlap_until(now + kOverlapTail);
        foreign += replaced->foreign_samples();
        replaced.reset();
      } else if (replaced && now - ear->made() > kPatience) {
        // The new participant's own handshake with a writer the old one
        // has stalled: the old one stays, and another new one is tried.
        foreign += ear->foreign_samples();
        ear.reset();
        if (rejoins < kMaxRejoins) {
          ++rejoins;
          spdlog::warn("DDS Security: the new participant did not match all the old one had after {} s; "
                       "trying another ({} of {})", patience, rejoins, kMaxRejoins);
          ear = std::make_unique<Ear>(*joined, scenario, sinks);
        } else {
          ear = std::move(replaced);
          journal.overlap_until(now + kOverlapTail);
        }
      }
      // Under DDS Security: a writer of the mission still unmatched
      // kPatience after the first one matched is a handshake that stalled.
      const auto first = ear->first_match();
      if (joined->security && !replaced && stop_seen < 0 && rejoins < kMaxRejoins && first && now - *first > kPatience) {
        const auto missing = ear->unmatched();
        if (!missing.empty()) {
          ++rejoins;
          spdlog::warn("DDS Security: {} not matched after {} s; joining again with a new participant ({} of {})",
                       joined_names(missing), patience, rejoins, kMaxRejoins);
          journal.overlap_until(Clock::time_point::max());
          replaced = std::move(ear);
          ear = std::make_unique<Ear>(*joined, scenario, sinks);
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    foreign += ear->foreign_samples() + (replaced ? replaced->foreign_samples() : 0);
    replaced.reset();
    ear.reset();
    {
      // A UAV never heard is said by name: under DDS Security a participant
      // whose handshake with the recorder never completed is one.
      std::lock_guard<std::mutex> lock(sinks.heard_mutex);
      std::string silent;
      for (const auto& uav : scenario.uavs) {
        const auto it = sinks.heard.find(uav.id);
        if (it == sinks.heard.end()) silent += " " + std::to_string(uav.id);
        else spdlog::info("UAV {}: {} states, the first {:.2f} s after joining", uav.id, it->second.first, it->second.second);
      }
      if (!silent.empty()) spdlog::warn("no state heard from UAV{}", silent);
      if (!sinks.station_heard)
        spdlog::warn("no command and no threat heard from the ground station{}",
                     joined->security ? " (under DDS Security: or its handshake with the recorder never completed)" : "");
    }
    const long samples = journal.lines() - 1;
    journal.line({{"end", {{"reason", reason}, {"samples", samples}, {"foreign", foreign}}}});
    journal.finish();
    spdlog::info("{} samples recorded into {} ({}; {} of another mission refused)", samples, out, reason, foreign);
    return samples > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
