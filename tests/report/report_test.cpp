// The report's pieces: the flight record round trip, the step figures'
// geometry, reading a run's directory (and refusing a broken one by name),
// and the page's self-containment. The page itself is opened in Chromium by
// tests/web/report_page_test.cjs.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formation/model/flight_record.h"
#include "formation/model/step_figures.h"
#include "formation/report/report.h"

namespace fs = std::filesystem;
using namespace formation;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("formation-report-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

model::Threat radar(const std::string& id, double x, double y) {
  model::Threat t;
  t.id = id;
  t.kind = model::ThreatKind::kRadar;
  t.position = {x, y, 0};
  t.range = 5000;
  t.jammed_range = 1500;
  return t;
}

model::Threat mountain(const std::string& id, double x, double y, double height) {
  model::Threat t;
  t.id = id;
  t.kind = model::ThreatKind::kMountain;
  t.center = {x, y};
  t.radius = 1000;
  t.sides = 6;
  t.height = height;
  return t;
}

constexpr int kSteps = 6;  // of the paper mission, flown once per test process

// Removes the directory when the test process ends.
struct RemovedAtExit {
  fs::path dir;
  ~RemovedAtExit() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// The flown reference of the paper mission's first steps, once per test process.
const fs::path& reference_run() {
  static const RemovedAtExit run{[] {
    const fs::path d = temp_dir("reference");
    const std::string cmd = std::string(FORMATION_REFERENCE_BIN) + " --scenario " + FORMATION_PAPER_SCENARIO +
                            " --steps " + std::to_string(kSteps) + " --out " + d.string() + " > " + (d / "stdout.txt").string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(d / "stdout.txt");
    return d;
  }()};
  return run.dir;
}

}  // namespace

TEST(FlightRecord, ThreatTimelineRoundTrip) {
  model::Scenario s;
  s.name = "t";
  s.threats = {radar("R1", 0, 0), mountain("M1", 3000, 0, 800)};
  s.threats[0].disappear_at = 50;
  model::ScenarioTimeline timeline(s);
  model::Scenario later = s;
  later.threats[1].center = {4000, 500};
  later.threats.push_back(radar("R2", -2000, 100));
  timeline.change_at(20, later);
  const fs::path dir = temp_dir("timeline");
  model::write_threat_timeline((dir / "threats.json").string(), timeline);
  const auto back = model::read_threat_timeline((dir / "threats.json").string(), s);
  ASSERT_EQ(back.changes(), 1);
  EXPECT_EQ(back.at(10).threats.size(), 2u);
  ASSERT_EQ(back.at(25).threats.size(), 3u);
  EXPECT_EQ(back.at(25).threats[1].center, Eigen::Vector2d(4000, 500));
  EXPECT_EQ(back.at(25).threats[2].id, "R2");
  EXPECT_EQ(back.at(0).threats[0].disappear_at, 50);
  EXPECT_GT(back.at(0).threats[1].disappear_at, 1e299);  // "never" survives as null
  fs::remove_all(dir);
}

TEST(FlightRecord, MalformedThreatTimelineIsRefusedByFileAndField) {
  const fs::path dir = temp_dir("bad-timeline");
  const std::string path = (dir / "threats.json").string();
  model::Scenario s;
  const auto refusal = [&](const std::string& text) {
    put(path, text);
    try {
      model::read_threat_timeline(path, s);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("{\"versions\": [").find("threats.json: not JSON"), std::string::npos);
  EXPECT_NE(refusal("{\"versions\": []}").find("at least the initial version"), std::string::npos);
  EXPECT_NE(refusal(R"({"versions": [{"from_t": null, "threats": [{"id": "R", "type": "radar", "appear_at": 0,
      "disappear_at": null, "position": [0, 0], "range": 1, "jammed_range": 0}]}]})")
                .find("threats[0].position: expected 3 numbers"),
            std::string::npos);
  // The physics limits of every threat (limits::check_threat), here a range of 1e300.
  EXPECT_NE(refusal(R"({"versions": [{"from_t": null, "threats": [{"id": "R", "type": "radar", "appear_at": 0,
      "disappear_at": null, "position": [0, 0, 0], "range": 1e300, "jammed_range": 0}]}]})")
                .find("threats[0].range"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"versions": [{"from_t": null, "threats": []}, {"from_t": "soon", "threats": []}]})")
                .find("versions[1].from_t"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(FlightRecord, SolverTimesRoundTripAndRefuseGarbage) {
  const fs::path dir = temp_dir("solver");
  const std::string path = (dir / "solver.csv").string();
  model::write_solver_csv(path, {0.5, 1.25, 30});
  EXPECT_EQ(model::read_solver_csv(path), (std::vector<double>{0.5, 1.25, 30}));
  put(path, "solve_ms\n0.5\n1.2x\n");
  try {
    model::read_solver_csv(path);
    FAIL() << "accepted 1.2x";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(StepFigures, TerrainSeparationBackboneAndJammedSector) {
  model::Scenario s;
  s.safety.comm_range = 10000;
  s.threats = {mountain("M1", 0, 0, 900), radar("R1", 6000, 0)};
  model::UavSpec jammer;
  jammer.id = 7;
  jammer.role = model::Role::kRadarJammer;
  jammer.targets = {"R1"};
  jammer.jamming_range = 8000;
  jammer.aperture_deg = 30;
  model::UavSpec scout;
  scout.id = 8;
  s.uavs = {jammer, scout};
  std::vector<model::TrajectoryRow> rows(2);
  rows[0].id = 7;
  rows[0].role = model::Role::kRadarJammer;
  rows[0].p = {2000, 0, 1200};  // 4 km west of the radar: jams it
  rows[1].id = 8;
  rows[1].p = {0, 300, 1000};   // over the mountain, 2 km from the jammer
  const auto f = model::step_figures(model::ScenarioTimeline(s), rows);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].min_separation, (rows[0].p - rows[1].p).norm(), 1e-9);
  EXPECT_NEAR(f[0].longest_backbone, (rows[0].p - rows[1].p).norm(), 1e-9);
  EXPECT_EQ(f[0].uavs[1].terrain, 900);
  EXPECT_EQ(f[0].uavs[0].terrain, 0);
  ASSERT_EQ(f[0].sectors.size(), 1u);
  EXPECT_EQ(f[0].sectors[0].threat, "R1");
  EXPECT_NEAR(std::abs(f[0].sectors[0].bearing), 3.14159265358979, 1e-9);  // from the radar towards the jammer (west)
  EXPECT_EQ(f[0].sectors[0].inner, 1500);
  // The scout is 6 km from the radar, outside its 5 km: not detected.
  EXPECT_FALSE(f[0].uavs[1].detected);
  // Out of its jamming reach, the sector goes.
  rows[0].p = {-5000, 0, 1200};
  EXPECT_TRUE(model::step_figures(model::ScenarioTimeline(s), rows)[0].sectors.empty());
}

TEST(MissionReport, AFlownRunIsReadAndDrawnIntoOneSelfContainedPage) {
  const fs::path& dir = reference_run();
  for (const char* f : {"report.html", "scenario.yaml", "threats.json", "solver.csv", "connectivity.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto run = report::read_run(dir.string());
  EXPECT_EQ(run.rows.size(), kSteps * 6u);
  EXPECT_EQ(run.solve_ms.size(), static_cast<size_t>(kSteps));
  const auto data = report::report_data(run);
  EXPECT_EQ(data["t"].size(), static_cast<size_t>(kSteps));
  EXPECT_EQ(data["uavs"].size(), 6u);
  EXPECT_EQ(data["per_uav"]["x"][0].size(), static_cast<size_t>(kSteps));
  // Each row's heading, to 1e-4 rad (the recording's orientations).
  ASSERT_EQ(data["per_uav"]["psi"][1].size(), static_cast<size_t>(kSteps));
  size_t step = 0;
  for (const auto& row : run.rows) {
    if (row.id != 2) continue;
    EXPECT_NEAR(data["per_uav"]["psi"][1][step++].get<double>(), row.psi, 0.5e-4);
  }
  EXPECT_EQ(step, static_cast<size_t>(kSteps));
  EXPECT_FALSE(data.contains("origin")) << "the paper mission is not placed on Earth";
  EXPECT_EQ(data["results"]["steps"], kSteps);
  const std::string page = report::report_html(data);
  // Self-contained: no script, style or image is fetched.
  for (const char* fetch : {"src=\"http", "href=\"http", "src='http", "@import", "<link"})
    EXPECT_EQ(page.find(fetch), std::string::npos) << fetch;
  EXPECT_NE(page.find("uPlot"), std::string::npos);
  EXPECT_NE(page.find("FormationMap"), std::string::npos);
}

TEST(MissionReport, TheDataCarryTheScenariosGeodeticOrigin) {
  const fs::path dir = temp_dir("origin");
  const RemovedAtExit removed{dir};
  fs::copy(reference_run(), dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  put(dir / "scenario.yaml",
      slurp(dir / "scenario.yaml") + "\norigin: {latitude_deg: -33.8688, longitude_deg: 151.2093, altitude_m: 58}\n");
  const auto data = report::report_data(report::read_run(dir.string()));
  ASSERT_TRUE(data.contains("origin"));
  EXPECT_EQ(data["origin"]["latitude_deg"].get<double>(), -33.8688);
  EXPECT_EQ(data["origin"]["longitude_deg"].get<double>(), 151.2093);
  EXPECT_EQ(data["origin"]["altitude_m"].get<double>(), 58.0);
}

TEST(MissionReport, ScriptTextInTheDataCannotEndTheDataElement) {
  nlohmann::json data = {{"scenario", "</script><script>alert(1)</script>"}};
  const std::string page = report::report_html(data);
  const size_t data_at = page.find("window.FORMATION_REPORT = ");
  ASSERT_NE(data_at, std::string::npos);
  EXPECT_EQ(page.find("</script><script>alert", data_at), std::string::npos);
  EXPECT_EQ(page.find("<title>Mission report: </script>"), std::string::npos);
}

TEST(MissionReport, AMissingOrMalformedFileIsNamed) {
  const fs::path& good = reference_run();
  for (const char* name : {"scenario.yaml", "threats.json", "trajectory.csv", "connectivity.csv", "events.csv",
                           "results.json", "solver.csv"}) {
    const fs::path dir = temp_dir(std::string("missing-") + name);
    for (const auto& e : fs::directory_iterator(good)) fs::copy(e.path(), dir / e.path().filename());
    fs::remove(dir / name);
    try {
      report::read_run(dir.string());
      ADD_FAILURE() << "accepted without " << name;
    } catch (const report::ReportError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
  }
  // Truncated in the middle of a line, and results.json cut short.
  const fs::path dir = temp_dir("truncated");
  for (const auto& e : fs::directory_iterator(good)) fs::copy(e.path(), dir / e.path().filename());
  const std::string trajectory = slurp(dir / "trajectory.csv");
  put(dir / "trajectory.csv", trajectory.substr(0, trajectory.size() / 2 - 3));
  EXPECT_THROW(
      {
        try {
          report::read_run(dir.string());
        } catch (const report::ReportError& e) {
          EXPECT_NE(std::string(e.what()).find("trajectory.csv"), std::string::npos) << e.what();
          throw;
        }
      },
      report::ReportError);
  put(dir / "trajectory.csv", trajectory);
  const std::string results = slurp(dir / "results.json");
  put(dir / "results.json", results.substr(0, results.size() / 2));
  try {
    report::read_run(dir.string());
    ADD_FAILURE() << "accepted half a results.json";
  } catch (const report::ReportError& e) {
    EXPECT_NE(std::string(e.what()).find("results.json: not JSON"), std::string::npos) << e.what();
  }
  // The tool: exit 2, the file named, and no report.html left behind.
  fs::remove(dir / "report.html");
  const std::string cmd = std::string(FORMATION_REPORT_BIN) + " " + dir.string() + " > " +
                          (dir / "out.txt").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2);
  EXPECT_NE(slurp(dir / "out.txt").find("results.json"), std::string::npos) << slurp(dir / "out.txt");
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  const std::string none = std::string(FORMATION_REPORT_BIN) + " " + (dir / "no-such-dir").string() + " > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(none.c_str())), 2);
  fs::remove_all(dir);
}

TEST(MissionReport, TheToolDrawsTheSamePageAgainFromTheLogs) {
  const fs::path& dir = reference_run();
  const std::string first = slurp(dir / "report.html");
  fs::remove(dir / "report.html");
  const std::string cmd = std::string(FORMATION_REPORT_BIN) + " " + dir.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(slurp(dir / "report.html"), first);
}
