// Property tests of the geometry and metrics the safety figures rest on:
// each function against a brute-force recomputation written another way,
// on random inputs (fixed seeds, so a failure reproduces). Terrain height
// and clearance, radar effective range, missile protection, separation and
// connectivity (components, λ2, the backbone).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <queue>
#include <random>
#include <vector>

#include "formation/model/communication_graph.h"
#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "formation/model/threat_geometry.h"
#include "uniform_draw.h"

namespace {

namespace model = formation::model;
constexpr double kPi = 3.14159265358979323846;

using formation::fixtures::uniform;

model::Threat random_mountain(std::mt19937& rng, int k) {
  model::Threat m;
  m.id = "m";
  m.id += std::to_string(k);
  m.kind = model::ThreatKind::kMountain;
  m.center = {uniform(rng, -2000, 2000), uniform(rng, -2000, 2000)};
  m.radius = uniform(rng, 100, 1500);
  m.sides = std::uniform_int_distribution<int>(3, 12)(rng);
  m.rotation_deg = uniform(rng, -180, 180);
  m.height = uniform(rng, 50, 5000);
  m.appear_at = uniform(rng, 0, 50);
  m.disappear_at = m.appear_at + uniform(rng, 1, 100);
  return m;
}

// Brute force: the point is left of (or on) every edge of the polygon
// walked counter-clockwise through its vertices (the model uses face
// normals and the apothem instead).
bool inside_by_vertices(const model::Threat& m, double x, double y, double* margin) {
  const double step = 2 * kPi / m.sides, start = m.rotation_deg * kPi / 180;
  double least = 1e300;
  for (int k = 0; k < m.sides; ++k) {
    const double a0 = start + k * step, a1 = start + (k + 1) * step;
    const Eigen::Vector2d v0 = m.center + m.radius * Eigen::Vector2d(std::cos(a0), std::sin(a0));
    const Eigen::Vector2d v1 = m.center + m.radius * Eigen::Vector2d(std::cos(a1), std::sin(a1));
    const Eigen::Vector2d e = v1 - v0, q = Eigen::Vector2d(x, y) - v0;
    least = std::min(least, (e.x() * q.y() - e.y() * q.x()) / e.norm());  // signed distance to the edge line
  }
  *margin = std::abs(least);
  return least >= 0;
}

TEST(GeometryProperties, TerrainHeightIsTheHighestActiveMountainContainingThePoint) {
  std::mt19937 rng(11);
  int inside = 0;
  for (int trial = 0; trial < 200; ++trial) {
    model::Scenario s;
    const int n = std::uniform_int_distribution<int>(1, 5)(rng);
    for (int k = 0; k < n; ++k) s.threats.push_back(random_mountain(rng, k));
    for (int q = 0; q < 50; ++q) {
      const double x = uniform(rng, -4000, 4000), y = uniform(rng, -4000, 4000), t = uniform(rng, 0, 160);
      double expected = 0;
      bool near_an_edge = false;
      for (const auto& m : s.threats) {
        double margin = 0;
        const bool in = inside_by_vertices(m, x, y, &margin);
        near_an_edge = near_an_edge || margin < 1e-6;
        if (in && t >= m.appear_at && t < m.disappear_at) expected = std::max(expected, m.height);
      }
      if (near_an_edge) continue;
      EXPECT_DOUBLE_EQ(model::terrain_height(s, x, y, t), expected) << "trial " << trial << " at " << x << ", " << y;
      inside += expected > 0;
      // Clearance as the metrics count it: altitude above the exact terrain.
      const double z = uniform(rng, -100, 6000);
      EXPECT_EQ(z - model::terrain_height(s, x, y, t) < 0, z < expected);
    }
  }
  EXPECT_GT(inside, 100) << "the random points must also land inside mountains";
}

model::Scenario radar_scenario(std::mt19937& rng, int jammers) {
  model::Scenario s;
  model::Threat r;
  r.id = "radar";
  r.kind = model::ThreatKind::kRadar;
  r.position = {uniform(rng, -1000, 1000), uniform(rng, -1000, 1000), 0};
  r.range = uniform(rng, 2000, 8000);
  r.jammed_range = uniform(rng, 0, r.range);
  s.threats.push_back(r);
  model::Threat decoy = r;
  decoy.id = "other-radar";
  s.threats.push_back(decoy);
  for (int k = 0; k < jammers; ++k) {
    model::UavSpec u;
    u.id = k;
    const int kind = std::uniform_int_distribution<int>(0, 3)(rng);
    u.role = kind == 3 ? model::Role::kReconnaissance : model::Role::kRadarJammer;
    if (u.role == model::Role::kRadarJammer) u.targets = {kind == 2 ? "other-radar" : "radar"};
    u.aperture_deg = uniform(rng, 5, 90);
    u.jamming_range = uniform(rng, 1000, 9000);
    s.uavs.push_back(u);
  }
  return s;
}

TEST(GeometryProperties, RadarEffectiveRangeIsBurnThroughOnlyBehindAJammerWorkingAgainstIt) {
  std::mt19937 rng(12);
  int jammed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = std::uniform_int_distribution<int>(0, 4)(rng);
    const model::Scenario s = radar_scenario(rng, n);
    const model::Threat& radar = s.threats[0];
    std::vector<model::JammerPosition> jammers;
    for (int k = 0; k < n; ++k)
      jammers.push_back({k, Eigen::Vector3d(uniform(rng, -9000, 9000), uniform(rng, -9000, 9000), uniform(rng, 0, 3000)),
                         uniform(rng, 0, 1) < 0.8});
    Eigen::Vector3d p(uniform(rng, -9000, 9000), uniform(rng, -9000, 9000), uniform(rng, 0, 3000));
    // Half of the UAVs near a jammer's bearing, so both sides of its aperture occur.
    if (n > 0 && uniform(rng, 0, 1) < 0.5)
      p = radar.position + (jammers[0].position - radar.position) * uniform(rng, 0.3, 2.0) +
          Eigen::Vector3d(uniform(rng, -800, 800), uniform(rng, -800, 800), uniform(rng, -300, 300));
    // Brute force: the angle at the radar from the law of cosines.
    bool covered = false, borderline = false;
    for (const auto& j : jammers) {
      const model::UavSpec& u = s.uavs[j.uav_index];
      if (!j.alive || u.role != model::Role::kRadarJammer || u.targets.front() != "radar") continue;
      const double a = (p - radar.position).norm(), b = (j.position - radar.position).norm(), c = (p - j.position).norm();
      if (b > u.jamming_range) continue;
      const double angle = std::acos(std::clamp((a * a + b * b - c * c) / (2 * a * b), -1.0, 1.0)) * 180 / kPi;
      borderline = borderline || std::abs(angle - u.aperture_deg / 2) < 1e-6 || std::abs(b - u.jamming_range) < 1e-6;
      covered = covered || angle <= u.aperture_deg / 2;
    }
    if (borderline) continue;
    const double expected = covered ? radar.jammed_range : radar.range;
    EXPECT_EQ(model::radar_effective_range(s, 0, p, jammers), expected) << "trial " << trial;
    jammed += covered;
    EXPECT_EQ(model::radar_detects(s, 0, p, 0.0, jammers), (p - radar.position).norm() < expected);
  }
  EXPECT_GT(jammed, 100) << "both sides of the aperture must occur";
}

TEST(GeometryProperties, AMissileSiteIsShieldedOnlyBeyondTheJammerInsideItsCone) {
  std::mt19937 rng(13);
  int shielded = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    model::Threat m;
    m.kind = model::ThreatKind::kMissile;
    m.position = {uniform(rng, -1000, 1000), uniform(rng, -1000, 1000), 0};
    m.aperture_deg = uniform(rng, 1, 60);
    const Eigen::Vector3d jammer = m.position + Eigen::Vector3d(uniform(rng, -3000, 3000), uniform(rng, -3000, 3000),
                                                                uniform(rng, 0, 2000));
    // Often near the jammer's line of sight, so both sides of the cone occur.
    const double spread = uniform(rng, 0, 1) < 0.5 ? 0.3 : 2.0;
    const Eigen::Vector3d p = m.position + (jammer - m.position) * uniform(rng, 0.2, 3.0) +
                              spread * Eigen::Vector3d(uniform(rng, -1000, 1000), uniform(rng, -1000, 1000),
                                                       uniform(rng, -1000, 1000));
    // Brute force: the angle from atan2(|a × b|, a · b).
    const Eigen::Vector3d a = p - m.position, b = jammer - m.position;
    const double angle = std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / kPi;
    if (std::abs(angle - m.aperture_deg) < 1e-6 || std::abs(a.norm() - b.norm()) < 1e-6) continue;
    const bool expected = a.norm() >= b.norm() && angle <= m.aperture_deg;
    EXPECT_EQ(model::missile_protected(m, p, jammer), expected) << "trial " << trial;
    shielded += expected;
  }
  EXPECT_GT(shielded, 200);
}

// A random step of n UAVs, some dead, in a box of the given size.
std::vector<model::TrajectoryRow> random_step(std::mt19937& rng, int n, double box, double t) {
  std::vector<model::TrajectoryRow> rows(n);
  for (int i = 0; i < n; ++i) {
    rows[i].t = t;
    rows[i].id = i + 1;
    rows[i].p = {uniform(rng, 0, box), uniform(rng, 0, box), uniform(rng, 500, 500 + box / 4)};
    rows[i].v = 40;
    rows[i].alive = uniform(rng, 0, 1) < 0.9;
  }
  return rows;
}

TEST(GeometryProperties, SeparationAndCollisionsAreThePairwiseMinimumAndCount) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = std::uniform_int_distribution<int>(2, 9)(rng);
    model::Scenario s;
    s.name = "random";
    s.time.dt = 1;
    s.safety.d_min = uniform(rng, 20, 300);
    s.safety.comm_range = 5000;
    s.leader.velocity = {40, 0, 0};
    for (int i = 0; i < n; ++i) {
      model::UavSpec u;
      u.id = i + 1;
      u.weight = 1.0 / n;
      s.uavs.push_back(u);
    }
    std::vector<model::TrajectoryRow> rows;
    double least = 1e300;
    int collisions = 0;
    for (int k = 0; k < 5; ++k) {
      const auto step = random_step(rng, n, uniform(rng, 200, 3000), k);
      rows.insert(rows.end(), step.begin(), step.end());
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
          if (!step[a].alive || !step[b].alive) continue;
          const Eigen::Vector3d d = step[a].p - step[b].p;
          const double dist = std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
          least = std::min(least, dist);
          collisions += dist < s.safety.d_min;
        }
    }
    const auto r = model::compute_results(s, rows, {}, 0.0, "test");
    if (least < 1e300) {
      EXPECT_NEAR(r.min_separation_m, least, 1e-9 * least);
    }
    EXPECT_EQ(r.collisions, collisions);
    // The verdict follows the count.
    EXPECT_EQ(r.safety.ok, collisions == 0 && r.disconnected_steps == 0) << r.safety.summary();
  }
}

// Brute force: breadth-first search over the live UAVs.
int components_by_bfs(int n, const std::vector<bool>& alive, const std::vector<model::Link>& links) {
  std::vector<std::vector<int>> adj(n);
  for (const auto& l : links) adj[l.a].push_back(l.b), adj[l.b].push_back(l.a);
  std::vector<bool> seen(n, false);
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (!alive[i] || seen[i]) continue;
    ++count;
    std::queue<int> q;
    q.push(i);
    seen[i] = true;
    while (!q.empty()) {
      const int v = q.front();
      q.pop();
      for (int w : adj[v])
        if (alive[w] && !seen[w]) seen[w] = true, q.push(w);
    }
  }
  return count;
}

TEST(GeometryProperties, ConnectivityComponentsLambda2AndTheBackbone) {
  std::mt19937 rng(15);
  int connected = 0, disconnected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = std::uniform_int_distribution<int>(2, 14)(rng);
    const double range = uniform(rng, 300, 2500);
    std::vector<Eigen::Vector3d> p(n);
    std::vector<bool> alive(n);
    for (int i = 0; i < n; ++i) {
      p[i] = {uniform(rng, 0, 4000), uniform(rng, 0, 4000), uniform(rng, 0, 500)};
      alive[i] = uniform(rng, 0, 1) < 0.9;
    }
    const auto links = model::links_in_range(p, alive, range);
    // Links: exactly the live pairs within range.
    size_t expected_links = 0;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) expected_links += alive[a] && alive[b] && (p[a] - p[b]).norm() <= range;
    EXPECT_EQ(links.size(), expected_links);
    const int components = model::connected_components(n, alive, links);
    EXPECT_EQ(components, components_by_bfs(n, alive, links)) << "trial " << trial;
    int live = 0;
    for (bool a : alive) live += a;
    const double lambda2 = model::algebraic_connectivity(n, alive, links);
    // Fiedler: λ2 > 0 exactly when the live graph is connected, and at most
    // n/(n−1) times the least degree.
    if (live >= 2) {
      EXPECT_EQ(lambda2 > 0, components == 1) << "trial " << trial << ": λ2 " << lambda2;
      std::vector<int> degree(n, 0);
      for (const auto& l : links) ++degree[l.a], ++degree[l.b];
      int least = n;
      for (int i = 0; i < n; ++i)
        if (alive[i]) least = std::min(least, degree[i]);
      EXPECT_LE(lambda2, static_cast<double>(live) / (live - 1) * least + 1e-9);
    }
    (components == 1 ? connected : disconnected)++;
    // The backbone keeps the graph's connectivity: same components.
    const auto backbone = model::backbone_links(p, links);
    EXPECT_EQ(model::connected_components(n, alive, backbone), components) << "trial " << trial;
    EXPECT_LE(backbone.size(), links.size());
  }
  EXPECT_GT(connected, 30);
  EXPECT_GT(disconnected, 30);
  // Known spectra: the complete graph K_n has λ2 = n, the path P_n 2(1 − cos(π/n)).
  for (int n = 2; n <= 8; ++n) {
    std::vector<Eigen::Vector3d> line(n), clique(n);
    for (int i = 0; i < n; ++i) line[i] = {100.0 * i, 0, 0}, clique[i] = {std::cos(i), std::sin(i), 0};
    const std::vector<bool> all(n, true);
    EXPECT_NEAR(model::algebraic_connectivity(n, all, model::links_in_range(clique, all, 10)), n, 1e-9);
    EXPECT_NEAR(model::algebraic_connectivity(n, all, model::links_in_range(line, all, 150)),
                2 * (1 - std::cos(kPi / n)), 1e-9);
  }
}

}  // namespace
