// A planner's telemetry in the report sample: every figure crosses the wire
// unchanged (the ground station sums what the planners counted), and a
// report whose telemetry no honest agent could send is refused by the one
// check of a state sample.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "formation/dds/conversions.h"
#include "formation/planning/telemetry.h"

namespace {

namespace dds = formation::dds;
namespace planning = formation::planning;

// Every field a different value: a field copied into another would show.
planning::Telemetry distinct() {
  planning::Telemetry t;
  double v = 1;
  planning::for_each_figure([&](const char*, auto field, planning::Combine) {
    t.*field = static_cast<std::decay_t<decltype(t.*field)>>(v);
    v += 1.25;
  });
  t.last_solve_ms = 0.375;
  t.last_status = 2;
  return t;
}

formation::msg::UavState report_of(int id, const planning::Telemetry& t) {
  planning::StateMessage s;
  s.id = id;
  s.step = 3;
  s.speed = 40;
  formation::msg::UavState m = dds::to_msg(s);
  m.planning(dds::to_msg(t));
  return m;
}

TEST(ReportTelemetry, EveryFigureCrossesTheWireUnchanged) {
  const planning::Telemetry sent = distinct();
  const planning::Telemetry got = dds::from_msg(dds::to_msg(sent));
  planning::for_each_figure([&](const char* name, auto field, planning::Combine) {
    EXPECT_EQ(got.*field, sent.*field) << name;
  });
  EXPECT_EQ(got.last_solve_ms, sent.last_solve_ms);
  EXPECT_EQ(got.last_status, sent.last_status);
  EXPECT_EQ(planning::to_json(got), planning::to_json(sent));
}

TEST(ReportTelemetry, ARecordNoAgentCouldSendIsRefused) {
  EXPECT_EQ(dds::check_uav_state(report_of(4, distinct()), 4), "");
  struct Spoiled {
    const char* what;
    void (*spoil)(planning::Telemetry&);
  };
  const Spoiled cases[] = {
      {"plan_s", [](planning::Telemetry& t) { t.plan_s = std::numeric_limits<double>::quiet_NaN(); }},
      {"max_split_shortfall_m", [](planning::Telemetry& t) { t.max_split_shortfall_m = -1; }},
      {"max_link_shortfall_m", [](planning::Telemetry& t) { t.max_link_shortfall_m = std::numeric_limits<double>::infinity(); }},
      {"last_solve_ms", [](planning::Telemetry& t) { t.last_solve_ms = -0.5; }},
      {"last_status", [](planning::Telemetry& t) { t.last_status = 7; }},
  };
  for (const Spoiled& c : cases) {
    planning::Telemetry t = distinct();
    c.spoil(t);
    const std::string refusal = dds::check_uav_state(report_of(4, t), 4);
    EXPECT_NE(refusal.find(c.what), std::string::npos) << c.what << ": " << refusal;
    EXPECT_NE(refusal.find("state of UAV 4"), std::string::npos) << refusal;
  }
}

}  // namespace
