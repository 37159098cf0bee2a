// The pair split of common/planning/coupling.h: the safety invariant as a
// property over random plans, the allowances, the direction of the share
// update, and the coupling gradient.
#include "formation/planning/coupling.h"

#include <gtest/gtest.h>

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

Eigen::Vector3d into_ball(Eigen::Vector3d p, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d d = p - centre;
  if (d.norm() > radius) p = centre + d * (radius / d.norm());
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

TEST(CouplingSplit, AnyTwoPositionsMeetingTheirLinkRowsAreInRange) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> share(kShareMin, kShareMax), range(100.0, 3000.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const double r = range(rng), s = share(rng);
    // Previous plans inside, at and beyond the range (a link being recovered).
    const Eigen::Vector3d q_lo = random_point(rng, 1000), q_hi = q_lo + random_point(rng, r * 0.8);
    const LinkSplit split = split_link(q_lo, q_hi, r, s);
    ASSERT_GT(split.radius_lo, 0);
    ASSERT_GT(split.radius_hi, 0);
    ASSERT_NEAR(split.radius_lo + split.radius_hi, r, 1e-9 * r);
    const Eigen::Vector3d p_lo = into_ball(q_lo + random_point(rng, r), split.centre, split.radius_lo);
    const Eigen::Vector3d p_hi = into_ball(q_hi + random_point(rng, r), split.centre, split.radius_hi);
    ASSERT_LE((p_hi - p_lo).norm(), r * (1 + 1e-12)) << "trial " << trial;
  }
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
      const LinkSplit l = split_link(q_lo, q_hi, D + 50, s);
      EXPECT_LE((q_lo - l.centre).norm(), l.radius_lo + 1e-9);
      EXPECT_LE((q_hi - l.centre).norm(), l.radius_hi + 1e-9);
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
    // The link: lo's ball reaches further toward hi.
    const double range = room_sign > 0 ? 150.0 : 80.0;
    const auto reach_lo = [&](double s) {
      const LinkSplit l = split_link(q_lo, q_hi, range, s);
      return l.centre.x() + l.radius_lo;
    };
    EXPECT_GT(reach_lo(after), reach_lo(before));
    EXPECT_GT(split_link(q_lo, q_hi, range, after).radius_lo, split_link(q_lo, q_hi, range, before).radius_lo);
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
