// The pair split of common/planning/coupling.h: the safety invariant as a
// property over random plans, the allowances, the direction of the share
// update, and the coupling gradient.
#include "formation/planning/coupling.h"
#include "formation/model/vehicle.h"

#include <gtest/gtest.h>
#include <cmath>

#include <limits>
#include <random>

namespace formation::planning {
namespace {

Eigen::Vector3d random_point(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// The point of the half-space {n·p ≤ c} (or ≥ when `above`) nearest to p.
Eigen::Vector3d into_half_space(Eigen::Vector3d p, const Eigen::Vector3d& n, double c, bool above) {
  const double v = n.dot(p) - c;
  if ((!above && v > 0) || (above && v < 0)) p -= v * n;
  return p;
}

TEST(CouplingSplit, AnyTwoPositionsMeetingTheirCollisionRowsAreFarEnoughApart) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> share(kShareMin, kShareMax), sep(1.0, 300.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const Eigen::Vector3d q_lo = random_point(rng, 500), q_hi = q_lo + random_point(rng, trial % 3 ? 400 : 60);
    const double d = sep(rng), s = share(rng);
    const CollisionSplit split = split_collision(q_lo, q_hi, d, s);
    // Positions anywhere, pushed onto their side's region (as a solver would end there).
    const Eigen::Vector3d p_lo = into_half_space(q_lo + random_point(rng, 300), split.normal, split.plane, false);
    const Eigen::Vector3d p_hi =
        into_half_space(q_hi + random_point(rng, 300), split.normal, split.plane + split.separation, true);
    ASSERT_GE((p_hi - p_lo).norm(), d - 1e-9) << "trial " << trial;
  }
}

// The point of the cylinder ‖(I − nnᵀ)(p − q)‖ ≤ ρ nearest to p.
Eigen::Vector3d into_cylinder(Eigen::Vector3d p, const Eigen::Vector3d& q, const Eigen::Vector3d& n, double rho) {
  const Eigen::Vector3d d = p - q;
  const Eigen::Vector3d across = d - n.dot(d) * n;
  if (across.norm() > rho) p -= across * (1.0 - rho / across.norm());
  return p;
}

TEST(CouplingSplit, AnyTwoPositionsMeetingTheirLinkRowsAreInRange) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> share(kShareMin, kShareMax), range(100.0, 3000.0),
      closing_draw(0.0, kLinkClosingMax);
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double r = range(rng), s = share(rng);
    // Half the trials may ask the pair to close (a link at its limit kept movable).
    const double closing = trial % 2 ? closing_draw(rng) : 0.0;
    // Previous plans inside, at and beyond the range (a link being recovered).
    const Eigen::Vector3d q_lo = random_point(rng, 1000), q_hi = q_lo + random_point(rng, r * 0.8);
    const LinkSplit split = split_link(q_lo, q_hi, r, s, closing);
    const Eigen::Vector3d& n = split.normal;
    EXPECT_LE(split.lateral, kLateralTrust * r + 1e-9);
    EXPECT_GE(split.lateral, kLateralTrustMin);
    // Never forced closer than `closing` while within range.
    const double D = (q_hi - q_lo).norm();
    if (D <= r - 1.0) {
      EXPECT_GE(split.hi_max - split.lo_min, D - closing - 1e-6 * r);
    }
    Eigen::Vector3d p_lo = into_half_space(q_lo + random_point(rng, r), -n, -split.lo_min, false);
    Eigen::Vector3d p_hi = into_half_space(q_hi + random_point(rng, r), n, split.hi_max, false);
    p_lo = into_cylinder(p_lo, q_lo, n, split.lateral);
    p_hi = into_cylinder(p_hi, q_hi, n, split.lateral);
    // The cylinder keeps the along-n coordinate, so both rows still hold.
    ASSERT_GE(n.dot(p_lo), split.lo_min - 1e-9);
    ASSERT_LE(n.dot(p_hi), split.hi_max + 1e-9);
    // The pair has not crossed (the collision split of the same pair sees to it).
    if (n.dot(p_hi - p_lo) < 0) continue;
    ++checked;
    ASSERT_LE((p_hi - p_lo).norm(), r * (1 + 1e-12)) << "trial " << trial;
  }
  EXPECT_GT(checked, 10000);
}

// A chain held at its range (stretched): at D = r a split without closing
// would leave each end kLateralTrustMin of sideways room, so the chain could not change
// its along-track motion between rounds. Closing by at most `closing` buys
// ½√(r² − (r − closing)²) of it.
TEST(CouplingSplit, ALinkAtItsLimitKeepsSidewaysRoomByClosingALittle) {
  const double r = 900;
  const Eigen::Vector3d q_lo(0, 0, 1500), q_hi(0, r, 1500);
  const LinkSplit pinned = split_link(q_lo, q_hi, r, 0.5, 0.0);
  EXPECT_DOUBLE_EQ(pinned.lateral, kLateralTrustMin);
  const double closing = link_closing(2);
  EXPECT_DOUBLE_EQ(closing, kLinkClosingMax);
  const LinkSplit movable = split_link(q_lo, q_hi, r, 0.5, closing);
  EXPECT_NEAR(movable.lateral, 0.5 * std::sqrt(r * r - (r - closing) * (r - closing)), 1e-9);
  EXPECT_GT(movable.lateral, 20.0);
  // What it costs: the two ends close by `closing`, no more, shared as the room is.
  EXPECT_NEAR((movable.hi_max - movable.lo_min) - r, -closing, 1e-9);
  EXPECT_NEAR(movable.lo_min - q_lo.y(), 0.5 * closing, 1e-9);
  // A link with range to spare is not asked to close at all.
  const Eigen::Vector3d q_near(0, 600, 1500);
  const LinkSplit slack = split_link(q_lo, q_near, r, 0.5, closing);
  EXPECT_GE(slack.hi_max - slack.lo_min, 600.0);
  // The first stage, which the current state all but fixes, is never asked to close.
  EXPECT_DOUBLE_EQ(link_closing(0), 0.0);
  for (int k = 1; k < 30; ++k) {
    EXPECT_GE(link_closing(k), link_closing(k - 1));
    EXPECT_LE(link_closing(k), kLinkClosingMax);
  }
}

TEST(CouplingUpdate, APriceIsNeverWorthMoreThanTheWholeLocalObjective) {
  EXPECT_DOUBLE_EQ(price_cap(3.0), 3.0);
  EXPECT_DOUBLE_EQ(price_cap(0.0), 0.0);
  EXPECT_DOUBLE_EQ(price_cap(-2.0), 0.0);  // never a negative price
  EXPECT_DOUBLE_EQ(price_cap(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_DOUBLE_EQ(price_cap(std::numeric_limits<double>::infinity()), 0.0);
}

TEST(CouplingSplit, AllowancesAddUpToTheRoomAndGrowWithTheShare) {
  for (double room : {-80.0, -1.0, 0.0, 3.0, 250.0})
    for (double s = kShareMin; s <= kShareMax; s += 0.01) {
      const double lo = allowance_lo(s, room), hi = allowance_lo(1.0 - s, room);
      EXPECT_NEAR(lo + hi, room, 1e-12);
      EXPECT_LE(lo, allowance_lo(s + 0.01, room) + 1e-15) << "a larger share must never be a worse deal";
    }
}

TEST(CouplingSplit, EachSideKeepsItsPreviousPlanWhileThereIsRoom) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d q_lo = random_point(rng, 500), q_hi = q_lo + random_point(rng, 400);
    const double D = (q_hi - q_lo).norm();
    for (double s : {kShareMin, 0.3, 0.5, 0.8, kShareMax}) {
      const CollisionSplit c = split_collision(q_lo, q_hi, std::min(D, 40.0), s);
      EXPECT_LE(c.normal.dot(q_lo), c.plane + 1e-9);
      EXPECT_GE(c.normal.dot(q_hi), c.plane + c.separation - 1e-9);
      const LinkSplit l = split_link(q_lo, q_hi, D + 1.0, s);
      EXPECT_GE(l.normal.dot(q_lo), l.lo_min - 1e-9);
      EXPECT_LE(l.normal.dot(q_hi), l.hi_max + 1e-9);
    }
  }
}

TEST(CouplingUpdate, TheSideWithTheHigherPriceGetsMoreRoom) {
  const Eigen::Vector3d q_lo(0, 0, 0), q_hi(100, 0, 0);
  for (double room_sign : {1.0, -1.0}) {
    const double separation = room_sign > 0 ? 60.0 : 130.0;  // room +40 m or −30 m
    const double before = 0.5;
    const double after = updated_share(before, /*price_lo=*/2.0, /*price_hi=*/0.5);
    EXPECT_GT(after, before);
    // lo's plane moves toward hi: lo may go further (or must retreat less).
    EXPECT_GT(split_collision(q_lo, q_hi, separation, after).plane, split_collision(q_lo, q_hi, separation, before).plane);
    // ... and hi's boundary moves toward hi by the same amount: hi gets less.
    const auto hi_bound = [&](double s) {
      const CollisionSplit c = split_collision(q_lo, q_hi, separation, s);
      return c.plane + c.separation;
    };
    EXPECT_GT(hi_bound(after), hi_bound(before));
    // The link: lo may fall back further from hi (or must close in less),
    // and hi gets less room to run ahead.
    const double range = room_sign > 0 ? 150.0 : 80.0;
    EXPECT_LT(split_link(q_lo, q_hi, range, after).lo_min, split_link(q_lo, q_hi, range, before).lo_min);
    EXPECT_LT(split_link(q_lo, q_hi, range, after).hi_max, split_link(q_lo, q_hi, range, before).hi_max);
    // The other way round when hi's price is the higher.
    EXPECT_LT(updated_share(0.5, 0.1, 3.0), 0.5);
  }
  // Equal prices, or none: the split stays.
  EXPECT_DOUBLE_EQ(updated_share(0.37, 1.0, 1.0), 0.37);
  EXPECT_DOUBLE_EQ(updated_share(0.37, 0.0, 0.0), 0.37);
  // Never outside the bounds, whatever the prices.
  EXPECT_GE(updated_share(kShareMin, 0.0, 1e9), kShareMin);
  EXPECT_LE(updated_share(kShareMax, 1e9, 0.0), kShareMax);
}

TEST(CouplingUpdate, EitherSideComputesTheSameSplit) {
  // Both agents call updated_share with lo's share and (λ_lo, λ_hi): the
  // mirrored call from hi's side gives the complement.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 1000; ++i) {
    const double s = kShareMin + (kShareMax - kShareMin) * u(rng), a = u(rng), b = u(rng);
    EXPECT_NEAR(updated_share(s, a, b), 1.0 - updated_share(1.0 - s, b, a), 1e-12);
  }
}

TEST(CouplingGradient, IsTheDerivativeOfTheCouplingInMetres) {
  const Eigen::Vector3d q_lo(10, -20, 5), q_hi(130, 40, -15);
  const double h = 1e-5;
  for (CouplingKind kind : {CouplingKind::kCollision, CouplingKind::kLink})
    for (bool self_is_lo : {true, false}) {
      const auto c = [&](const Eigen::Vector3d& p_self) {
        const double d = self_is_lo ? (q_hi - p_self).norm() : (p_self - q_lo).norm();
        return kind == CouplingKind::kCollision ? 100.0 - d : d - 900.0;
      };
      const Eigen::Vector3d q_self = self_is_lo ? q_lo : q_hi;
      const Eigen::Vector3d g = coupling_gradient(kind, self_is_lo, q_lo, q_hi);
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[a] = h;
        EXPECT_NEAR((c(q_self + e) - c(q_self - e)) / (2 * h), g[a], 1e-7);
      }
    }
}

}  // namespace
}  // namespace formation::planning

namespace formation::planning {
namespace {

model::VehicleLimits paper_limits() {
  model::VehicleLimits lim;  // v 15..80 m/s, 5 m/s per step, 2 deg/s, 10 m/s climb
  return lim;
}

// Flies `state` for `steps` steps of the vehicle model with random
// commands, saturated as the vehicle saturates them.
Eigen::Vector3d fly_randomly(model::VehicleState state, const model::VehicleLimits& lim, int steps, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < steps; ++i) {
    // Mostly the extremes: that is where the bound is tight.
    const auto pick = [&](double lo, double hi) {
      const double x = u(rng);
      return x > 0.5 ? hi : x < -0.5 ? lo : lo + (hi - lo) * (x + 1) / 2;
    };
    const model::Control wanted{pick(0, 200), pick(-1, 1), pick(-50, 50)};
    state = model::step(state, model::saturate(wanted, state, lim), 1.0);
  }
  return state.position();
}

TEST(CouplingGuard, TheReachHoldsEveryPositionTheVehicleCanFlyTo) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const model::VehicleLimits lim = paper_limits();
  double tightest = 0;  // the largest share of the radius a flown position used
  for (int trial = 0; trial < 400; ++trial) {
    model::VehicleState x;
    x.pose << u(rng) * 2000, u(rng) * 2000, 1500 + u(rng) * 500, u(rng) * M_PI;
    x.speed = lim.v_min + (lim.v_max - lim.v_min) * (u(rng) + 1) / 2;
    const int stage = trial % 20, age = trial % 3;
    const Reach reach = neighbour_reach(x, lim, 1.0, stage, age);
    for (int probe = 0; probe < 50; ++probe) {
      const double off = (fly_randomly(x, lim, stage + 1 + age, rng) - reach.centre).norm();
      EXPECT_LE(off, reach.radius) << "stage " << stage << " age " << age;
      tightest = std::max(tightest, off / reach.radius);
    }
  }
  EXPECT_GT(tightest, 0.5) << "the bound is meant to be tight, not only safe";
  // At the paper's limits, from 40 m/s: 11 m one step ahead and 125 m
  // six steps ahead (the ball of (v_max + climb_max) dt n around the state
  // would be 91 m and 546 m).
  model::VehicleState x;
  x.speed = 40;
  EXPECT_NEAR(neighbour_reach(x, lim, 1.0, 0, 0).radius, 1.01 * std::hypot(5.0, 10.0), 1e-9);
  EXPECT_LT(neighbour_reach(x, lim, 1.0, 5, 0).radius, 170.0);
  EXPECT_GT(neighbour_reach(x, lim, 1.0, 5, 2).radius, neighbour_reach(x, lim, 1.0, 5, 0).radius);
  EXPECT_NEAR(neighbour_reach(x, lim, 1.0, 3, 0).centre.x(), 4 * 40.0, 1e-9) << "straight and level at its speed";
}

// A position meeting an away guard (exactly: the cone with its apex
// kPinRadius toward the ball; the model's row lies inside it).
bool meets_away(const GuardRow& g, const Eigen::Vector3d& own, const Eigen::Vector3d& p) {
  const Eigen::Vector3d u = p - (own + kPinRadius * g.normal);
  const double along = g.normal.dot(u);
  const double across = (u - along * g.normal).norm();
  return g.sin_angle * across + std::sqrt(1 - g.sin_angle * g.sin_angle) * along <= 0;
}

TEST(CouplingGuard, HoldsAgainstAnyPositionTheNeighbourCanReach) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto random_unit = [&] {
    Eigen::Vector3d v(u(rng), u(rng), u(rng));
    return Eigen::Vector3d(v.normalized());
  };
  const model::VehicleLimits lim = paper_limits();
  int outside = 0, inside = 0, away = 0, pinned = 0, away_probes = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    model::VehicleState x;
    x.pose << u(rng) * 2000, u(rng) * 2000, 1500 + u(rng) * 500, u(rng) * M_PI;
    x.speed = 40 + 20 * u(rng);
    const int stage = trial % 20, age = trial % 3;
    const Reach reach = neighbour_reach(x, lim, 1.0, stage, age);
    const double d = 40, r = 2500;
    // Every other trial just outside the reach, where the away guard applies.
    const double distance = trial % 2 ? 3000 * std::abs(u(rng)) : reach.radius + (d + 10) * std::abs(u(rng));
    const Eigen::Vector3d own = reach.centre + random_unit() * distance;
    for (CouplingKind kind : {CouplingKind::kCollision, CouplingKind::kLink}) {
      const GuardRow g = guard_stage(kind, own, reach, kind == CouplingKind::kCollision ? d : r);
      // The guard contains this UAV's previous plan (so a solve can start there) ...
      switch (g.mode) {
        case GuardMode::kPin: ++pinned; continue;
        case GuardMode::kOutside: EXPECT_GE(g.normal.dot(own), g.bound); ++outside; break;
        case GuardMode::kInside: EXPECT_LE((own - reach.centre).norm(), g.bound); ++inside; break;
        case GuardMode::kAway: EXPECT_TRUE(meets_away(g, own, own)); ++away; break;
      }
      EXPECT_EQ(g.mode == GuardMode::kInside, kind == CouplingKind::kLink) << "a link is guarded inside or pinned";
      // ... and any position meeting it is safe against any position the
      // neighbour can fly to, whatever it plans: outside the grown ball,
      // inside the link's, or (away) no nearer to any of them than the
      // previous plan along the line between the two, up to kPinRadius: on
      // the previous plan's side of every collision split through a
      // neighbour plan.
      for (int probe = 0; probe < 20; ++probe) {
        const Eigen::Vector3d q = fly_randomly(x, lim, stage + 1 + age, rng);
        Eigen::Vector3d p = own + random_unit() * 300 * std::abs(u(rng));
        if (g.mode == GuardMode::kOutside) {
          const double excess = g.bound - g.normal.dot(p);
          if (excess > 0) p += g.normal * excess;  // onto the row's boundary
          EXPECT_GE((p - q).norm(), d - 1e-9);
        } else if (g.mode == GuardMode::kInside) {
          if ((p - reach.centre).norm() > g.bound) p = reach.centre + (p - reach.centre).normalized() * g.bound;
          EXPECT_LE((p - q).norm(), r + 1e-9);
        } else {
          if (!meets_away(g, own, p)) continue;
          ++away_probes;
          const Eigen::Vector3d toward = (q - own).normalized();
          EXPECT_LE(toward.dot(p - own), kPinRadius + 1e-9);
        }
      }
    }
  }
  EXPECT_GT(outside, 100);
  EXPECT_GT(inside, 100);
  EXPECT_GT(away, 100);
  EXPECT_GT(away_probes, 200);
  EXPECT_GT(pinned, 100);
}

TEST(CouplingGuard, PinsOnlyAStageTheGuardCannotContain) {
  const Reach reach{Eigen::Vector3d(0, 0, 1000), 200};
  const auto mode = [&](CouplingKind kind, double x, double requirement) {
    return guard_stage(kind, reach.centre + Eigen::Vector3d(x, 0, 0), reach, requirement).mode;
  };
  EXPECT_EQ(mode(CouplingKind::kCollision, 100, 40), GuardMode::kPin) << "inside the neighbour's reach";
  EXPECT_EQ(mode(CouplingKind::kCollision, 215, 40), GuardMode::kPin) << "all but inside it";
  EXPECT_EQ(mode(CouplingKind::kCollision, 230, 40), GuardMode::kAway);
  EXPECT_EQ(mode(CouplingKind::kCollision, 300, 40), GuardMode::kOutside);
  EXPECT_EQ(mode(CouplingKind::kLink, 900, 1000), GuardMode::kPin);
  EXPECT_EQ(mode(CouplingKind::kLink, 700, 1000), GuardMode::kInside);
  const GuardRow away = guard_stage(CouplingKind::kCollision, reach.centre + Eigen::Vector3d(230, 0, 0), reach, 40);
  EXPECT_NEAR(away.normal.x(), -1, 1e-12) << "toward the ball";
  EXPECT_NEAR(away.sin_angle, 200.0 / 230, 1e-12);
}

// A guarded stage in conflict takes the whole repair (repair_stage): against
// a neighbour that split from the same two plans, with any share, or that
// repaired against them too, the pair ends at least the requirement apart.
// Two UAVs that guard each other round after round, each flying the point
// of its guard row nearest the other (the apex of a cone, the edge of a pin
// or a half-space), from d_min + R + 0.5 m apart (a cone's distance, R the
// reach): with cones alone they close by 2 kPinRadius a round and pass
// below d_min within a dozen rounds; with the repair near d_min
// (repairs_instead) they never do.
TEST(CouplingGuard, TwoSidesGuardingEachOtherRoundAfterRoundStayApart) {
  const double d_min = 150, radius = 5;
  const auto worst = [](const GuardRow& g, const Eigen::Vector3d& own, const Eigen::Vector3d& other) {
    const Eigen::Vector3d toward = (other - own).normalized();
    switch (g.mode) {
      case GuardMode::kAway: return Eigen::Vector3d(own + kPinRadius * g.normal);
      case GuardMode::kPin: return Eigen::Vector3d(own + kPinRadius * toward);
      case GuardMode::kOutside: return Eigen::Vector3d(own + (g.bound - g.normal.dot(own)) * g.normal);
      case GuardMode::kInside: break;
    }
    return own;
  };
  for (const bool repair : {false, true}) {
    Eigen::Vector3d a(0, 0, 1500), b(d_min + radius + 0.5, 3, 1500);
    double closest = (a - b).norm();
    for (int round = 0; round < 40; ++round) {
      const auto next = [&](const Eigen::Vector3d& own, const Eigen::Vector3d& other) {
        GuardRow g = guard_stage(CouplingKind::kCollision, own, Reach{other, radius}, d_min);
        const double d = (own - other).norm();
        if (repair && repairs_instead(g.mode, d, d_min)) g = repair_stage(own, other, d_min + kRepairMargin);
        return worst(g, own, other);
      };
      const Eigen::Vector3d a_next = next(a, b), b_next = next(b, a);
      a = a_next;
      b = b_next;
      closest = std::min(closest, (a - b).norm());
    }
    if (repair)
      EXPECT_GE(closest, d_min - 1e-9);
    else
      EXPECT_LT(closest, d_min - 1) << "the mechanism the repair closes";
  }
  EXPECT_FALSE(repairs_instead(GuardMode::kOutside, 10, d_min)) << "a row outside the reach holds as it is";
  EXPECT_FALSE(repairs_instead(GuardMode::kAway, d_min + kRepairMargin, d_min));
}

TEST(CouplingGuard, ARepairKeepsThePairApartWhateverTheNeighboursShare) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> share(kShareMin, kShareMax), sep(20.0, 300.0), u(0, 1);
  for (int trial = 0; trial < 20000; ++trial) {
    const double d = sep(rng);
    const Eigen::Vector3d q = random_point(rng, 500);
    // The two plans in conflict: nearer than the requirement.
    const Eigen::Vector3d own = q + u(rng) * d * random_point(rng, 1).normalized();
    const GuardRow repair = repair_stage(own, q, d);
    ASSERT_EQ(repair.mode, GuardMode::kOutside);
    EXPECT_TRUE(repair.normal.dot(own) < repair.bound) << "a conflict asks the stage to move";
    const Eigen::Vector3d p = into_half_space(own + random_point(rng, 300), repair.normal, repair.bound, true);
    // The neighbour split from (own, q), whichever of the two has the lower id.
    const bool self_is_lo = trial % 2 == 0;
    const CollisionSplit split =
        self_is_lo ? split_collision(own, q, d, share(rng)) : split_collision(q, own, d, share(rng));
    const Eigen::Vector3d moved = q + random_point(rng, 300);
    const Eigen::Vector3d q_split = self_is_lo ? into_half_space(moved, split.normal, split.plane + split.separation, true)
                                               : into_half_space(moved, split.normal, split.plane, false);
    ASSERT_GE((p - q_split).norm(), d - 1e-9) << "trial " << trial;
    // Or it repaired against this UAV's plan too.
    const GuardRow theirs = repair_stage(q, own, d);
    const Eigen::Vector3d q_repaired = into_half_space(moved, theirs.normal, theirs.bound, true);
    ASSERT_GE((p - q_repaired).norm(), d - 1e-9) << "trial " << trial;
  }
}

}  // namespace
}  // namespace formation::planning
