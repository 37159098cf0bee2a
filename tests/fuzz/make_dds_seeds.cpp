// Writes the DDS fuzz target's seed corpus: one serialized sample of each
// mission message type, as an honest agent or ground station sends it,
// prefixed with the byte that selects its type in dds_sample_fuzzer.cpp.
// Usage: make_dds_seeds DIR

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "formation/dds/conversions.h"
#include "formation/dds/node.h"
#include "formation/model/scenario_file.h"

namespace {

namespace fd = formation::dds;
namespace msg = formation::msg;

template <class PubSubType, class T>
void write(const std::filesystem::path& dir, const std::string& name, int kind, T sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)() + 4);
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("cannot serialize " + name);
  std::ofstream out(dir / name, std::ios::binary);
  out.put(static_cast<char>(kind));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_dds_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);
  const auto scenario = formation::model::load_scenario(FORMATION_PAPER_SCENARIO);
  formation::planning::StateMessage state;
  state.id = 3;
  state.step = 12;
  state.round = 1;
  state.position = {100, -200, 1500};
  state.heading = 0.1;
  state.speed = 40;
  msg::UavState s = fd::to_msg(state);
  s.role("radar_jammer");
  msg::LinkEntry link;
  link.neighbour(4);
  link.distance(500);
  link.usable(true);
  s.links().push_back(link);
  write<msg::UavStatePubSubType>(dir, "state", 0, s);
  formation::planning::PlanMessage plan;
  plan.id = 3;
  plan.step = 12;
  for (int k = 0; k < 20; ++k) plan.positions.push_back({40.0 * k, 0, 1500});
  write<msg::PredictedPlanPubSubType>(dir, "plan", 1, fd::to_msg(plan));
  formation::planning::PriceMessage prices;
  prices.id = 3;
  prices.step = 12;
  prices.couplings.push_back({4, formation::planning::CouplingKind::kCollision, std::vector<double>(20, 0.5),
                              std::vector<double>(20, 0.5)});
  write<msg::DualPricesPubSubType>(dir, "prices", 2, fd::to_msg(prices));
  write<msg::RoundDataPubSubType>(dir, "round", 6, fd::round_sample(plan, prices, ",1,3,"));
  for (size_t i = 0; i < scenario.threats.size(); ++i)
    write<msg::ThreatPubSubType>(dir, "threat-" + scenario.threats[i].id, 3,
                                 fd::to_msg(scenario.threats[i], 0.0, static_cast<int>(i), 1,
                                             static_cast<int>(scenario.threats.size())));
  msg::Command assign;
  assign.seq(7);
  assign.kind("assign");
  assign.assignment_epoch(1);
  assign.members({1, 2, 4, 5, 6});
  write<msg::CommandPubSubType>(dir, "command-assign", 4, assign);
  msg::Command cut;
  cut.seq(8);
  cut.kind("cut");
  cut.uavs({1, 2});
  write<msg::CommandPubSubType>(dir, "command-cut", 4, cut);
  msg::ConnectivityReport report;
  report.step(12);
  msg::Edge edge;
  edge.a(1);
  edge.b(2);
  report.edges().push_back(edge);
  report.components(1);
  write<msg::ConnectivityReportPubSubType>(dir, "connectivity", 5, report);
  std::printf("make_dds_seeds: wrote %s\n", dir.string().c_str());
  return 0;
}
