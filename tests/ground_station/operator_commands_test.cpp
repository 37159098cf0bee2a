// The operator protocol of the ground station: every verb parses and
// applies, and every kind of bad line is refused with a message naming the
// problem, leaving the scenario unchanged.

#include "operator_commands.h"

#include <gtest/gtest.h>

#include "formation/model/scenario_timeline.h"
#include "formation/model/scenario_file.h"

namespace {

using formation::ground_station::apply_operator_command;
using formation::ground_station::OperatorCommand;
using formation::ground_station::OperatorCommandError;
using formation::ground_station::parse_operator_command;
namespace model = formation::model;

model::Scenario scenario() { return model::load_scenario(FORMATION_PAPER_SCENARIO); }

std::string refusal(const std::string& line, double t = 10.0) {
  auto s = scenario();
  const auto before = s.threats.size();
  try {
    const auto c = parse_operator_command(line);
    if (!c) return "(blank)";
    apply_operator_command(*c, t, s);
  } catch (const OperatorCommandError& e) {
    EXPECT_EQ(s.threats.size(), before) << line;
    return e.what();
  }
  return "";
}

TEST(OperatorCommands, BlankAndCommentLinesAreNotCommands) {
  EXPECT_FALSE(parse_operator_command(""));
  EXPECT_FALSE(parse_operator_command("   \t"));
  EXPECT_FALSE(parse_operator_command("# a comment"));
}

TEST(OperatorCommands, AddInjectsAThreatFromNowOn) {
  auto s = scenario();
  const auto c = parse_operator_command("at 12.5 add {id: r9, type: radar, position: [1, 2, 3], range: 4000}");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->verb, OperatorCommand::Verb::kAdd);
  ASSERT_TRUE(c->at);
  EXPECT_DOUBLE_EQ(*c->at, 12.5);
  apply_operator_command(*c, 12.5, s);
  const int i = s.threat_index("r9");
  ASSERT_GE(i, 0);
  EXPECT_EQ(s.threats[i].kind, model::ThreatKind::kRadar);
  EXPECT_DOUBLE_EQ(s.threats[i].range, 4000);
  EXPECT_DOUBLE_EQ(s.threats[i].jammed_range, 1200);  // the schema's default, 0.3 range
  EXPECT_DOUBLE_EQ(s.threats[i].appear_at, 12.5);     // not before it was announced
  EXPECT_FALSE(s.threats[i].active_at(12.0));
  EXPECT_TRUE(s.threats[i].active_at(13.0));
}

TEST(OperatorCommands, MoveAndRemoveChangeTheMap) {
  auto s = scenario();
  apply_operator_command(*parse_operator_command("move radar-1 100 200"), 5, s);
  const auto& r = s.threats[s.threat_index("radar-1")];
  EXPECT_DOUBLE_EQ(r.position.x(), 100);
  EXPECT_DOUBLE_EQ(r.position.y(), 200);
  apply_operator_command(*parse_operator_command("move ridge-1 10 20"), 5, s);
  EXPECT_DOUBLE_EQ(s.threats[s.threat_index("ridge-1")].center.x(), 10);
  apply_operator_command(*parse_operator_command("remove radar-1"), 7, s);
  // Kept (a jammer targets it), inactive from t = 7 on.
  const auto& gone = s.threats[s.threat_index("radar-1")];
  EXPECT_TRUE(gone.active_at(6.9));
  EXPECT_FALSE(gone.active_at(7.0));
}

TEST(OperatorCommands, UavCommandsCheckTheirIds) {
  auto s = scenario();
  const auto kill = parse_operator_command("kill 3");
  ASSERT_TRUE(kill);
  EXPECT_EQ(kill->verb, OperatorCommand::Verb::kKill);
  EXPECT_EQ(kill->uavs, std::vector<int>{3});
  EXPECT_NO_THROW(apply_operator_command(*kill, 0, s));
  const auto cut = parse_operator_command("at 4 cut 1 2");
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->verb, OperatorCommand::Verb::kCut);
  EXPECT_EQ(cut->uavs, (std::vector<int>{1, 2}));
  EXPECT_EQ(parse_operator_command("restore 2 1")->verb, OperatorCommand::Verb::kRestore);
}

TEST(OperatorCommands, BadLinesAreRefusedWithTheReason) {
  const std::pair<const char*, const char*> cases[] = {
      {"fly 1", "unknown command 'fly'"},
      {"at", "at: expected a time"},
      {"at soon add {}", "at: expected a finite number, got 'soon'"},
      {"at -3 remove radar-1", "must not be negative"},
      {"at 5", "no command follows"},
      {"add", "add: usage"},
      {"add {id: x, type: laser, position: [0, 0, 0], range: 1}", "unknown threat type 'laser'"},
      {"add {id: x, type: radar, position: [0, 0], range: 1}", "threat.position: expected a list of 3 numbers"},
      {"add {id: x, type: radar, position: [0, 0, 0]}", "threat.range: missing key"},
      {"add {id: x, type: radar, position: [0, 0, .nan], range: 5}", "must be finite"},
      {"add {id: x, type: radar, position: [0, 0, 0], range: -5}", "threat.range: must be positive"},
      {"add {id: x, type: mountain, center: [0, 0], radius: 5, height: -20}", "threat.height: must be in (0, 20000] m, got -20"},
      {"add {id: x, type: radar, position: [0, 0, 0], range: 5, rnage: 6}", "threat.rnage: unknown key; did you mean 'range'?"},
      {"add {id: radar-1, type: radar, position: [0, 0, 0], range: 5}", "'radar-1' exists"},
      {"add {id: x, type: radar, position: [0, 0, 0], range: 5", "not valid YAML"},
      {"add {id: x, type: radar, position: [0, 0, 0], range: 5, disappear_at: 3}", "disappear_at"},
      {"move radar-1 1", "move: usage: move ID X Y [Z]"},
      {"move radar-1 1 nan", "expected a finite number"},
      {"move nowhere 1 2", "no threat with id 'nowhere'"},
      {"move ridge-1 1 2 3", "a mountain moves its centre"},
      {"remove", "remove: usage"},
      {"remove nowhere", "no threat with id 'nowhere'"},
      {"kill", "kill: usage"},
      {"kill 1.5", "expected a UAV id"},
      {"kill x", "kill: expected a UAV id (an integer), got 'x'"},
      {"cut 1 two", "cut: expected a UAV id (an integer), got 'two'"},
      {"kill 42", "no UAV with id 42"},
      {"cut 1", "cut: usage"},
      {"cut 2 2", "two different UAVs"},
      {"restore 1 77", "no UAV with id 77"},
  };
  for (const auto& [line, expected] : cases) {
    const std::string message = refusal(line);
    EXPECT_NE(message.find(expected), std::string::npos) << "'" << line << "' gave: '" << message << "'";
  }
}

TEST(OperatorCommands, ARemovedThreatNoUavTargetsLeavesTheMap) {
  auto s = scenario();
  const size_t before = s.threats.size();
  apply_operator_command(*parse_operator_command("remove ridge-1"), 5, s);  // terrain: nobody's target
  EXPECT_EQ(s.threats.size(), before - 1);
  EXPECT_LT(s.threat_index("ridge-1"), 0);
  EXPECT_THROW(apply_operator_command(*parse_operator_command("move ridge-1 0 0"), 6, s), OperatorCommandError);
  // An added threat comes and goes without a trace.
  apply_operator_command(*parse_operator_command("add {id: r9, type: radar, position: [1, 2, 3], range: 4000}"), 6, s);
  apply_operator_command(*parse_operator_command("remove r9"), 7, s);
  EXPECT_EQ(s.threats.size(), before - 1);
  // A jammer's target stays, inactive (MoveAndRemoveChangeTheMap), and so
  // does the last threat of a map: an empty map cannot be published.
  auto one = scenario();
  one.threats = {one.threats[one.threat_index("ridge-1")]};
  apply_operator_command(*parse_operator_command("remove ridge-1"), 5, one);
  ASSERT_EQ(one.threats.size(), 1u);
  EXPECT_FALSE(one.threats[0].active_at(5));
}

TEST(OperatorCommands, RemovingTwiceIsRefused) {
  auto s = scenario();
  apply_operator_command(*parse_operator_command("remove radar-1"), 5, s);
  EXPECT_THROW(apply_operator_command(*parse_operator_command("remove radar-1"), 6, s), OperatorCommandError);
}

TEST(ScenarioTimeline, EachTimeSeesTheVersionInForce) {
  auto s = scenario();
  model::ScenarioTimeline timeline(s);
  auto moved = s;
  apply_operator_command(*parse_operator_command("move radar-1 7 7"), 10, moved);
  timeline.change_at(10, moved);
  EXPECT_DOUBLE_EQ(timeline.at(9.5).threats[timeline.at(9.5).threat_index("radar-1")].position.x(), 500);
  EXPECT_DOUBLE_EQ(timeline.at(10).threats[timeline.at(10).threat_index("radar-1")].position.x(), 7);
  EXPECT_EQ(timeline.changes(), 1);
  EXPECT_THROW(timeline.change_at(5, s), std::invalid_argument);
}

TEST(ScenarioTimeline, ReferencesSurviveLaterChanges) {
  model::ScenarioTimeline timeline(scenario());
  const model::Scenario& first = timeline.initial();
  for (int k = 1; k <= 50; ++k) timeline.change_at(k, scenario());  // many reallocations for a vector
  EXPECT_EQ(first.name, "paper-six-uav");  // ASan flags a dangling reference here
  EXPECT_EQ(timeline.changes(), 50);
}

}  // namespace

namespace {

TEST(OperatorCommands, LossSetsOneLinkOrEveryLink) {
  const auto one = parse_operator_command("at 30 loss 1 2 0.25");
  ASSERT_TRUE(one);
  EXPECT_EQ(one->verb, OperatorCommand::Verb::kLoss);
  EXPECT_EQ(one->uavs, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(one->loss, 0.25);
  const auto all = parse_operator_command("loss all 0.3");
  ASSERT_TRUE(all);
  EXPECT_TRUE(all->uavs.empty());
  EXPECT_DOUBLE_EQ(all->loss, 0.3);
  EXPECT_EQ(refusal("loss all 0"), "");
  EXPECT_EQ(refusal("loss 1 2 1"), "");
}

TEST(OperatorCommands, BadLossLinesAreRefusedWithTheReason) {
  EXPECT_NE(refusal("loss 1 2 1.5").find("must be in [0, 1]"), std::string::npos);
  EXPECT_NE(refusal("loss all -0.1").find("must be in [0, 1]"), std::string::npos);
  EXPECT_NE(refusal("loss 1 1 0.5").find("two different UAVs"), std::string::npos);
  EXPECT_NE(refusal("loss 1 99 0.5").find("no UAV with id 99"), std::string::npos);
  EXPECT_NE(refusal("loss 1 2").find("usage: loss UAV UAV P | loss all P"), std::string::npos);
  EXPECT_NE(refusal("loss 1 2 lots").find("expected a finite number"), std::string::npos);
}

}  // namespace

namespace {

// A mountain that appears around a UAV leaves it no way out: refused with
// the UAV named; the same mountain later, or beside the UAV, is applied.
TEST(OperatorCommands, AMountainOnTopOfAUavIsRefused) {
  auto s = scenario();
  const std::map<int, Eigen::Vector3d> flying = {{3, {2000, 0, 500}}, {1, {0, 0, 2000}}};
  const auto on_top = parse_operator_command("add {id: m9, type: mountain, center: [2000, 0], radius: 300, height: 1000}");
  try {
    apply_operator_command(*on_top, 10.0, s, flying);
    FAIL() << "applied";
  } catch (const OperatorCommandError& e) {
    EXPECT_NE(std::string(e.what()).find("would put UAV 3 inside terrain"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.threat_index("m9"), -1);
  // Lower than the UAV: it can stay above it or climb.
  EXPECT_NO_THROW(apply_operator_command(
      *parse_operator_command("add {id: m8, type: mountain, center: [2000, 0], radius: 300, height: 400}"), 10.0, s,
      flying));
  // Moved on top of it: refused as well, and the mountain stays where it was.
  const Eigen::Vector2d before = s.threats[s.threat_index("ridge-1")].center;
  EXPECT_THROW(apply_operator_command(*parse_operator_command("move ridge-1 2000 0"), 10.0, s, flying),
               OperatorCommandError);
  EXPECT_EQ(s.threats[s.threat_index("ridge-1")].center, before);
  // Appearing later: the planner's to avoid.
  EXPECT_NO_THROW(apply_operator_command(
      *parse_operator_command("add {id: m7, type: mountain, center: [2000, 0], radius: 300, height: 1000, "
                              "appear_at: 60}"),
      10.0, s, flying));
  // Appearing in a second, wide and tall: no climb or run gets UAV 3 out by then.
  try {
    apply_operator_command(*parse_operator_command("add {id: m6, type: mountain, center: [2000, 0], radius: 2000, "
                                                   "height: 9000, appear_at: 11}"),
                           10.0, s, flying);
    FAIL() << "applied";
  } catch (const OperatorCommandError& e) {
    EXPECT_NE(std::string(e.what()).find("appears in 1.000000 s around UAV 3, which by then can neither climb"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(s.threat_index("m6"), -1);
}

TEST(OperatorCommands, AThreatMovedOutOfTheFrameIsRefused) {
  EXPECT_NE(refusal("move radar-1 5e6 0").find("move: position[0]: must be within"), std::string::npos)
      << refusal("move radar-1 5e6 0");
  EXPECT_NE(refusal("move radar-1 0 0 1e300").find("move: position[2]: an altitude must be in"), std::string::npos);
}

}  // namespace
