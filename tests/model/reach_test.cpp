// The reach bound that decides which pairs get collision rows
// (model/reach.h): every admissible control sequence stays inside it, it
// is not vacuous, and the pair test is symmetric to the bit and never
// leaves out a pair that random admissible flights bring together; nor
// does the range test of the state scope (could_be_within).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "formation/model/reach.h"
#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"
#include "uniform_draw.h"

namespace {

namespace model = formation::model;

using formation::fixtures::uniform;

model::Scenario paper_limits() {
  model::Scenario s;
  s.time.dt = 1.0;
  s.time.horizon = 20;
  s.limits = model::VehicleLimits{};  // the paper's: 15..80 m/s, 5 m/s per step, 2°/s, 10 m/s climb
  s.safety.d_min = 40;
  return s;
}

model::VehicleState random_state(std::mt19937& rng, const model::VehicleLimits& L) {
  model::VehicleState v;
  v.pose << uniform(rng, -3000, 3000), uniform(rng, -3000, 3000), uniform(rng, 500, 3000), uniform(rng, -M_PI, M_PI);
  v.speed = uniform(rng, L.v_min, L.v_max);
  return v;
}

// One admissible control, mostly at the limits (where the far points are).
model::Control random_control(std::mt19937& rng, const model::VehicleState& s, const model::VehicleLimits& L) {
  const auto pick = [&](double lo, double hi) {
    const double u = uniform(rng, 0, 1);
    return u < 0.4 ? lo : u < 0.8 ? hi : uniform(rng, lo, hi);
  };
  model::Control c;
  c.v = pick(std::max(L.v_min, s.speed - L.dv_max), std::min(L.v_max, s.speed + L.dv_max));
  c.omega = pick(-L.yaw_rate_max(), L.yaw_rate_max());
  c.vz = pick(-L.climb_rate_max, L.climb_rate_max);
  return c;
}

// The positions after 1..steps steps of one random admissible flight.
std::vector<Eigen::Vector3d> fly(std::mt19937& rng, model::VehicleState s, const model::VehicleLimits& L, double dt,
                                 int steps, bool sustained) {
  std::vector<Eigen::Vector3d> out;
  model::Control held = random_control(rng, s, L);
  for (int k = 0; k < steps; ++k) {
    // Sustained: the same turn and climb all along, the speed pushed one way.
    model::Control c = sustained ? held : random_control(rng, s, L);
    if (sustained) c.v = std::clamp(held.v >= s.speed ? s.speed + L.dv_max : s.speed - L.dv_max, L.v_min, L.v_max);
    c = model::saturate(c, s, L);
    s = model::step(s, c, dt);
    out.push_back(s.position());
  }
  return out;
}

TEST(Reach, EveryAdmissibleFlightStaysWithinTheDeviationBound) {
  const model::Scenario sc = paper_limits();
  std::mt19937 rng(7);
  double tightest = 0;  // the largest share of the bound a flight used
  for (int trial = 0; trial < 4000; ++trial) {
    const model::VehicleState s0 = random_state(rng, sc.limits);
    const int steps = 1 + trial % 30;  // past the horizon too: aged states propagate further
    const auto path = fly(rng, s0, sc.limits, sc.time.dt, steps, trial % 2 == 0);
    for (int k = 1; k <= steps; ++k) {
      const double off = (path[k - 1] - model::straight_line_position(s0, sc.time.dt, k)).norm();
      const double bound = model::straight_line_deviation(sc.limits, sc.time.dt, s0.speed, k);
      ASSERT_LE(off, bound) << "trial " << trial << " step " << k;
      tightest = std::max(tightest, off / bound);
    }
  }
  // Not vacuous: sustained turns at the limits come close to it.
  EXPECT_GT(tightest, 0.6);
}

TEST(Reach, ASpeedOutsideTheLimitsIsBoundedToo) {
  model::Scenario sc = paper_limits();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    model::VehicleState s0 = random_state(rng, sc.limits);
    s0.speed = trial % 2 ? 120.0 : 5.0;  // a file's start speed beyond v_max or below v_min
    const auto path = fly(rng, s0, sc.limits, sc.time.dt, 20, trial % 4 < 2);
    for (int k = 1; k <= 20; ++k)
      ASSERT_LE((path[k - 1] - model::straight_line_position(s0, sc.time.dt, k)).norm(),
                model::straight_line_deviation(sc.limits, sc.time.dt, s0.speed, k))
          << "trial " << trial << " step " << k;
  }
}

TEST(Reach, ThePairTestIsSymmetricToTheBit) {
  const model::Scenario sc = paper_limits();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    const model::VehicleState a = random_state(rng, sc.limits), b = random_state(rng, sc.limits);
    const int age_a = trial % 3, age_b = trial % 5;
    EXPECT_EQ(model::first_stage_within(sc, a, age_a, b, age_b, 80.0),
              model::first_stage_within(sc, b, age_b, a, age_a, 80.0));
  }
}

TEST(Reach, NoRandomFlightOfAPairMeetsBeforeTheStageTheTestNames) {
  const model::Scenario sc = paper_limits();
  const double within = model::collision_coupling_distance(sc);
  std::mt19937 rng(5);
  int coupled = 0, uncoupled = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    // Pairs a few hundred metres to a few kilometres apart, heading anywhere.
    model::VehicleState a = random_state(rng, sc.limits), b = a;
    const double d = uniform(rng, 100, 3500), bearing = uniform(rng, -M_PI, M_PI);
    b.pose << a.pose[0] + d * std::cos(bearing), a.pose[1] + d * std::sin(bearing),
        a.pose[2] + uniform(rng, -500, 500), uniform(rng, -M_PI, M_PI);
    b.speed = uniform(rng, sc.limits.v_min, sc.limits.v_max);
    const int first = model::first_stage_within(sc, a, 0, b, 0, within);
    (first < 0 ? uncoupled : coupled)++;
    const int clear_until = first < 0 ? sc.time.horizon : first;
    for (int flight = 0; flight < 20; ++flight) {
      const auto pa = fly(rng, a, sc.limits, sc.time.dt, sc.time.horizon, flight % 2 == 0);
      const auto pb = fly(rng, b, sc.limits, sc.time.dt, sc.time.horizon, flight % 3 == 0);
      for (int k = 0; k < clear_until; ++k)
        ASSERT_GT((pa[k] - pb[k]).norm(), within) << "trial " << trial << " stage " << k << " first " << first;
    }
  }
  // Both outcomes occur: the test separates pairs, it does not couple all.
  EXPECT_GT(coupled, 100);
  EXPECT_GT(uncoupled, 100);
}

TEST(Reach, TwoParallelVehiclesFarApartAreNotCoupledAndConvergingOnesAre) {
  const model::Scenario sc = paper_limits();
  model::VehicleState a, b;
  a.pose << 0, 0, 2000, 0;
  a.speed = 40;
  b = a;
  b.pose[1] = 2000;  // 2 km abeam, same heading and speed
  EXPECT_EQ(model::first_stage_within(sc, a, 0, b, 0, 80.0), -1);
  b.pose[1] = 400;  // a lattice neighbour: can close 320 m only late in the horizon
  const int first = model::first_stage_within(sc, a, 0, b, 0, 80.0);
  EXPECT_GT(first, 3);
  EXPECT_LT(first, sc.time.horizon);
  // Head-on 2 km apart: they meet within the horizon, and earlier.
  b.pose << 2000, 0, 2000, M_PI;
  const int head_on = model::first_stage_within(sc, a, 0, b, 0, 80.0);
  EXPECT_GE(head_on, 0);
  EXPECT_LT(head_on, first + 20);
  // An older state of b is propagated for its age: it is coupled no later.
  b.pose << 0, 400, 2000, 0;
  EXPECT_LE(model::first_stage_within(sc, a, 0, b, 3, 80.0), first);
}

// Sound: two vehicles flying any admissible controls (saturated random
// commands, as the autopilot flies them) are never within the distance
// while could_be_within says they cannot be.
TEST(Reach, CouldBeWithinHoldsForEveryAdmissibleFlight) {
  const model::VehicleLimits limits;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> v(0, 100), w(-0.2, 0.2), vz(-20, 20), xy(-3000, 3000), psi(-M_PI, M_PI);
  int close_calls = 0;
  for (int trial = 0; trial < 400; ++trial) {
    model::VehicleState a, b;
    a.pose << xy(rng), xy(rng), 1000, psi(rng);
    b.pose << xy(rng), xy(rng), 1000, psi(rng);
    a.speed = 15 + v(rng) * 0.65;
    b.speed = 15 + v(rng) * 0.65;
    const model::VehicleState a0 = a, b0 = b;
    for (int k = 1; k <= 60; ++k) {
      a = model::step(a, model::saturate({v(rng), w(rng), vz(rng)}, a, limits), 1.0);
      b = model::step(b, model::saturate({v(rng), w(rng), vz(rng)}, b, limits), 1.0);
      const double apart = (a.position() - b.position()).norm();
      if (apart <= 1000.0) {
        ++close_calls;
        ASSERT_TRUE(model::could_be_within(limits, 1.0, a0, b0, k, 1000.0)) << "trial " << trial << " step " << k;
      }
    }
  }
  EXPECT_GT(close_calls, 100);  // the test met the case it is about
}

}  // namespace
