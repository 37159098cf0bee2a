// A misbehaving participant for the integration tests: joins the mission's
// domain and, for a while, publishes samples no honest agent would send
// (NaN states, a state claiming another UAV's id, NaN and unknown-kind
// threats, NaN plans and negative prices). The agents and the ground station
// must refuse them and fly on.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>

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
  CLI11_PARSE(app, argc, argv);
  using namespace formation;
  namespace dds = formation::dds;
  try {
    const auto id = dds::mission_from_hex(mission);
    if (!id) {
      std::cerr << "rogue: --mission: expected hex digits\n";
      return 2;
    }
    dds::Node node("rogue", dds::default_qos_file(), domain, *id);
    auto state = node.writer(dds::state_topic(victim));
    auto plan = node.writer(dds::plan_topic(victim));
    auto prices = node.writer(dds::prices_topic(victim));
    auto threats = node.writer(dds::threat_topic());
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
      state->write(s);  // NaN position
      s.id(victim + 1000);
      p.x(0);
      s.position(p);
      state->write(s);  // someone else's id on the victim's topic
      msg::PredictedPlan pl;
      pl.id(victim);
      pl.step(step);
      pl.positions().push_back(p);
      pl.positions().back().y(nan);
      plan->write(pl);  // NaN and the wrong length
      msg::DualPrices pr;
      pr.id(victim);
      pr.step(step);
      msg::CouplingPrice c;
      c.price({-1.0});
      c.share({0.5});
      pr.couplings().push_back(c);
      prices->write(pr);  // a negative price
      msg::Threat t;
      t.id("rogue-" + std::to_string(step % 4));
      t.kind(step % 2 ? "laser" : "radar");
      t.range(nan);
      t.revision(1 << 30);
      t.map_size(1);
      threats->write(t);  // unknown kind / NaN range
      sent += 6;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::cout << "rogue: " << sent << " bad samples published\n";
  } catch (const std::exception& e) {
    std::cerr << "rogue: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
