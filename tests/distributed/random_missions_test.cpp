// Missions no one tuned for: random formations (size, lattice, roles and
// their targets, headings and speeds, formations that start shuffled),
// random limits, time steps, horizons and radios, random threats, and
// random kills, cut links and loss. On each the agents over DDS in lockstep
// write the in-process swarm's trajectory.csv byte for byte, and the
// figures the run reports agree with the trajectory recomputed here: the
// smallest separation of live UAVs, and a verdict that says so when it is
// below d_min.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "swarm_equivalence.h"

namespace {
using namespace formation::test;

constexpr double kPi = 3.14159265358979323846;

// A valid scenario drawn from `seed`: starts d_min apart (lifted where the
// shuffle brings two closer), mountains low and away from the start.
struct Mission {
  std::string text;  // the scenario file
  double d_min;
};
Mission random_mission(unsigned seed) {
  std::mt19937 rng(seed);
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const auto pick = [&](std::initializer_list<double> v) { return *(v.begin() + integer(0, static_cast<int>(v.size()) - 1)); };

  const int n = integer(2, 7);
  const double dt = pick({0.5, 1.0, 2.0});
  const double v_min = pick({10, 15, 25}), v_max = pick({60, 80, 120});
  const double d_min = pick({30, 40, 80, 150});
  const double comm = pick({900, 1500, 10000});
  const double margin = std::min(pick({100, 300, 500}), comm - d_min - 100);
  const double heading = uniform(-kPi, kPi), lead_speed = uniform(20, 60);
  std::ostringstream y;
  y.precision(10);
  y << "name: random-" << seed << "\n"
    << "time: {dt: " << dt << ", duration: " << pick({16, 24}) << ", horizon: " << integer(5, 25) << "}\n"
    << "limits: {v_min: " << v_min << ", v_max: " << v_max << ", dv_max: " << pick({2, 5, 10})
    << ", yaw_rate_max_deg: " << pick({2, 5, 15}) << ", climb_rate_max: " << pick({5, 10}) << "}\n"
    << "safety: {d_min: " << d_min << ", comm_range: " << comm << ", link_margin: " << margin
    << ", terrain_clearance: 100}\n"
    << "leader: {position: [0, 0, 2000], velocity: [" << lead_speed * std::cos(heading) << ", "
    << lead_speed * std::sin(heading) << ", 0]}\n";

  std::vector<std::string> radars, missiles, threats;
  for (int k = 0, count = integer(0, 3); k < count; ++k) {
    const double d = uniform(2500, 6000), a = heading + uniform(-0.6, 0.6);
    std::ostringstream t;
    t.precision(10);
    const double x = d * std::cos(a), yy = d * std::sin(a);
    switch (integer(0, 2)) {
      case 0:
        radars.push_back("radar-" + std::to_string(k));
        t << "{id: " << radars.back() << ", type: radar, position: [" << x << ", " << yy << ", 0], range: " << pick({2000, 5000}) << "}";
        break;
      case 1:
        missiles.push_back("missile-" + std::to_string(k));
        t << "{id: " << missiles.back() << ", type: missile, position: [" << x << ", " << yy << ", 0], range: "
          << pick({3000, 6000}) << ", aperture_deg: " << pick({10, 30}) << "}";
        break;
      default:
        t << "{id: hill-" << k << ", type: mountain, center: [" << x << ", " << yy << "], radius: " << pick({300, 700})
          << ", sides: " << integer(3, 8) << ", height: " << pick({500, 1500}) << "}";
    }
    threats.push_back(t.str());
  }

  const int columns = static_cast<int>(std::ceil(std::sqrt(n)));
  const double pitch = pick({1.2, 2.0, 4.0}) * d_min;
  const double c = std::cos(heading), s = std::sin(heading);
  const bool shuffled = integer(0, 2) == 0;
  std::vector<std::array<double, 3>> starts;
  y << "uavs:\n";
  for (int i = 0; i < n; ++i) {
    const double sx = -(i / columns) * pitch, sy = (i % columns - (columns - 1) / 2.0) * pitch;
    const double sz = pick({-200, 0, 200});
    // Where it starts, in the leader frame: its slot, or anywhere in the
    // formation's box (it must cross the others to get to its slot).
    double lx = sx, ly = sy;
    if (shuffled) {
      lx = -integer(0, n / columns) * pitch;
      ly = uniform(-1, 1) * columns * pitch / 2;
    }
    std::array<double, 3> p{lx * c - ly * s, lx * s + ly * c, 2000 + sz};
    for (const auto& q : starts)
      if (std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) < 1.05 * d_min) p[2] += 2 * d_min + 10;
    for (const auto& q : starts)
      if (std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) < 1.05 * d_min) p[2] += 4 * d_min + 20;
    starts.push_back(p);
    y << "  - {id: " << i + 1 << ", position: [" << p[0] << ", " << p[1] << ", " << p[2] << "], heading_deg: "
      << heading * 180 / kPi + pick({0, 0, 20, -45, 90}) << ", speed: " << uniform(std::max(v_min, 20.0), std::min(v_max, 70.0))
      << ", slot: [" << sx << ", " << sy << ", " << sz << "]";
    const int role = integer(0, 3);
    if (role == 0 && !radars.empty())
      y << ", role: radar_jammer, target: " << radars[static_cast<size_t>(integer(0, static_cast<int>(radars.size()) - 1))];
    else if (role == 1 && !missiles.empty())
      y << ", role: missile_jammer, target: " << missiles[static_cast<size_t>(integer(0, static_cast<int>(missiles.size()) - 1))];
    else
      y << ", role: reconnaissance";
    y << "}\n";
  }
  y << "threats: [" ;
  for (size_t k = 0; k < threats.size(); ++k) y << (k ? ", " : "") << threats[k];
  y << "]\nfaults:\n";
  bool any_fault = false;
  for (int k = 0, count = integer(0, 2); k < count; ++k) {
    const int at = integer(0, 12);
    const int kind = integer(0, 2);
    if (kind == 0 && n > 2) {
      y << "  - {at: " << at << ", kind: kill_uav, uavs: [" << integer(1, n) << "]}\n";
    } else if (kind == 1) {
      const int a = integer(1, n);
      const int b = a % n + 1;
      y << "  - {at: " << at << ", kind: cut_link, uavs: [" << a << ", " << b << "]}\n";
    } else {
      y << "  - {at: " << at << ", kind: set_loss, loss: " << pick({0.1, 0.3, 0.6}) << "}\n";
    }
    any_fault = true;
  }
  if (!any_fault) y << "  []\n";
  if (integer(0, 2) == 0) y << "links: {loss: " << pick({0.05, 0.2, 0.5}) << ", seed: " << integer(0, 99) << "}\n";
  if (integer(0, 4) == 0) y << "model: {shield: coupled}\n";
  return {y.str(), d_min};
}

// The smallest distance between two live UAVs at one time of trajectory.csv.
double min_separation(const fs::path& trajectory) {
  const Csv csv = read_csv(trajectory);
  const int t = csv.column("t"), alive = csv.column("alive");
  const int px = csv.column("px"), py = csv.column("py"), pz = csv.column("pz");
  double best = std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < csv.rows.size(); ++a) {
    const auto& ra = csv.rows[a];
    if (ra[static_cast<size_t>(alive)] != "1") continue;
    for (size_t b = a + 1; b < csv.rows.size() && csv.rows[b][static_cast<size_t>(t)] == ra[static_cast<size_t>(t)]; ++b) {
      const auto& rb = csv.rows[b];
      if (rb[static_cast<size_t>(alive)] != "1") continue;
      const auto d = [&](int col) { return std::stod(ra[static_cast<size_t>(col)]) - std::stod(rb[static_cast<size_t>(col)]); };
      best = std::min(best, std::hypot(d(px), d(py), d(pz)));
    }
  }
  return best;
}

class RandomMission : public ::testing::TestWithParam<unsigned> {};

TEST_P(RandomMission, FliesTheSwarmsTrajectoryOverDdsAndReportsItsOwnSeparation) {
  const unsigned seed = GetParam();
  const auto [text, d_min] = random_mission(seed);
  const fs::path file = kWork / ("random-" + std::to_string(seed) + ".yaml");
  std::ofstream(file) << text;
  SCOPED_TRACE("scenario:\n" + text);
  expect_dds_run_matches_swarm(file);
  const fs::path swarm = kWork / ("swarm-random-" + std::to_string(seed));
  const auto r = results(swarm);
  const double recomputed = min_separation(swarm / "trajectory.csv");
  // The file's positions have ten significant digits.
  EXPECT_NEAR(r["min_separation_m"].get<double>(), recomputed, 1e-3 * std::max(1.0, recomputed / 1000));
  if (recomputed < d_min - 1e-3) {
    EXPECT_FALSE(r["safety"]["ok"].get<bool>()) << "separation " << recomputed << " m below d_min " << d_min << " m, yet no verdict";
    EXPECT_GT(r["collisions"].get<int>(), 0);
  }
}

// Fixed seeds: a failure names its seed and prints its scenario, and the
// same seed flies it again. Of seeds 1-60 (all pass) these four are where
// things bind: 3 starts two UAVs 48 m apart closing faster than their
// limits can part them (38.9 m against d_min 40 after the first half
// second, reported; the joint solve comes to 5.5 m), 8 holds separation at
// exactly d_min, 13 guards 575 neighbour-rounds under 60 % loss and a kill,
// and 32 flies 51 rounds on its links' fallback.
INSTANTIATE_TEST_SUITE_P(Seeds, RandomMission, ::testing::Values(3u, 8u, 13u, 32u));

}  // namespace
