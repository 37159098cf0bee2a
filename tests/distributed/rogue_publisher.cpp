// A misbehaving participant for the integration tests: joins the mission's
// domain and, for a while, publishes samples no honest agent would send
// (NaN states, a state claiming another UAV's id, NaN and unknown-kind
// threats, NaN plans and negative prices). The agents and the ground station
// must refuse them and fly on. It also listens to the victim's states and
// says how many it received. With DDS Security (--security DIR --identity
// NAME: another participant's identity, or one of a foreign CA) a writer
// its permissions refuse is reported ("rogue: refused ...") and skipped.

#include <CLI/CLI.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <atomic>
#include <optional>
#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>
#include <vector>

#include "formation/dds/node.h"
#include "formation/dds/qos_file.h"

int main(int argc, char** argv) {
  CLI::App app{"rogue DDS publisher (tests only)"};
  int domain = 0, victim = 2, seconds = 3;
  app.add_option("--domain", domain)->required();
  app.add_option("--victim", victim, "UAV id whose topics are spoofed");
  app.add_option("--seconds", seconds);
  std::string mission = "0";
  app.add_option("--mission", mission, "the mission it pretends to belong to (hex; default 0, another mission)");
  std::string keystore, identity = "rogue";
  app.add_option("--security", keystore, "a DDS Security keystore (deploy/keystore.sh)");
  app.add_option("--identity", identity, "whose identity in it to use (ground_station, uav<k>, observer)");
  bool forge_stop = false;
  app.add_flag("--forge-stop", forge_stop, "also publish a 'stop' command on formation/commands");
  CLI11_PARSE(app, argc, argv);
  // The verdicts ("rogue: ...") are the only lines on stdout: Fast DDS's own
  // log (its refusals under DDS Security) goes to stderr. Its default
  // consumer writes to stdout from its logging thread, in pieces, and split a
  // verdict line in the middle (CI failure of the insider test).
  {
    namespace fl = eprosima::fastdds::dds;
    fl::Log::ClearConsumers();
    auto to_stderr = std::make_unique<fl::StdoutErrConsumer>();
    to_stderr->stderr_threshold(fl::Log::Kind::Info);
    fl::Log::RegisterConsumer(std::move(to_stderr));
  }
  using namespace formation;
  namespace dds = formation::dds;
  try {
    const auto id = dds::mission_from_hex(mission);
    if (!id) {
      std::cerr << "rogue: --mission: expected hex digits\n";
      return 2;
    }
    std::optional<dds::Credentials> credentials;
    if (!keystore.empty()) credentials = dds::load_credentials(keystore, identity);
    dds::Node node("rogue", dds::default_qos_file(), domain, *id, dds::Transport::kDefault, credentials);
    // Each writer on its own: DDS Security may refuse some.
    const auto try_writer = [&](const auto& topic) {
      try {
        return node.writer(topic);
      } catch (const dds::DdsError& e) {
        std::cout << "rogue: refused " << topic.label() << ": " << e.what() << "\n";
        return decltype(node.writer(topic))();
      }
    };
    auto state = try_writer(dds::state_topic(victim));
    auto rounds = try_writer(dds::round_topic(victim));
    auto threats = try_writer(dds::threat_topic());
    auto commands = forge_stop ? try_writer(dds::command_topic()) : nullptr;
    std::atomic<int> heard{0};
    try {
      // Its own samples (NaN positions, or another id) come back to it: not counted.
      node.reader(dds::state_topic(), [&](const msg::UavState& m) {
        if (m.id() == victim && std::isfinite(m.position().x())) ++heard;
      });
    } catch (const dds::DdsError& e) {
      std::cout << "rogue: refused reading " << dds::state_topic().label() << ": " << e.what() << "\n";
    }
    // The victim's rounds: a UAV's identity may read them (each sample is
    // sent only to the readers it names), another's may not (docs/security.md).
    try {
      node.reader(dds::round_topic(), [](const msg::RoundData&) {});
    } catch (const dds::DdsError& e) {
      std::cout << "rogue: refused reading " << dds::round_topic().label() << ": " << e.what() << "\n";
    }
    const auto write = [](auto& writer, const auto& sample) {
      if (writer) writer->write(sample);
    };
    const double nan = std::nan("");
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    int sent = 0;
    for (int step = 0; std::chrono::steady_clock::now() < end; ++step) {
      msg::UavState s;
      s.id(victim);
      s.step(step);
      s.round(0);
      s.speed(40);
      msg::Vec3 p;
      p.x(nan);
      s.position(p);
      write(state, s);  // NaN position
      s.id(victim + 1000);
      p.x(0);
      s.position(p);
      write(state, s);  // someone else's id on the victim's topic
      msg::RoundData r;
      r.id(victim);
      r.recipients("*");  // for every reader: a forger names whom it likes
      r.plan().id(victim);
      r.plan().step(step);
      r.plan().positions().push_back(p);
      r.plan().positions().back().y(nan);  // NaN and the wrong length
      r.prices().id(victim);
      r.prices().step(step);
      msg::CouplingPrice c;
      c.price({-1.0});
      c.share({0.5});
      r.prices().couplings().push_back(c);  // a negative price
      write(rounds, r);
      msg::Threat t;
      t.id("rogue-" + std::to_string(step % 4));
      t.kind(step % 2 ? "laser" : "radar");
      t.range(nan);
      t.revision(1 << 30);
      t.map_size(1);
      write(threats, t);  // unknown kind / NaN range
      if (step == 0) {
        msg::Command stop;
        stop.kind("stop");
        write(commands, stop);  // a forged stop
      }
      sent += 6;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::cout << "rogue: " << sent << " bad samples published\n";
    std::cout << "rogue: received " << heard << " states of uav" << victim << "\n";
  } catch (const std::exception& e) {
    std::cerr << "rogue: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
