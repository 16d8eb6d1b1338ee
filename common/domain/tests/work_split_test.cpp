// How a batch is split over panel workers of unequal speed
// (domain::split_by_speed) and how their speeds are learnt
// (domain::WorkerSpeeds).
#include "flexmdo/domain/panel.hpp"
#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace flexmdo::domain {
namespace {

// The split by speed against two independent oracles: the plain
// longest-processing-time rule (each panel, costliest first, to the unit
// with the least load so far) that the split must reproduce when the
// workers are alike, and the optimal makespan by exhaustive search, which
// the split's (load / speed) may exceed by at most the factor 2 - 2 / (m + 1)
// that Gonzalez, Ibarra and Sahni (1977) prove for this rule on machines of
// unequal speed.
std::vector<std::vector<std::size_t>> plain_lpt(const std::vector<long>& cost, std::size_t units) {
  std::vector<std::size_t> order(cost.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  std::vector<std::vector<std::size_t>> out(units);
  std::vector<long> load(units, 0);
  for (std::size_t i : order) {
    const std::size_t u = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    out[u].push_back(i);
    load[u] += cost[i];
  }
  return out;
}

double makespan(const std::vector<std::vector<std::size_t>>& units, const std::vector<long>& cost,
                const std::vector<double>& speed) {
  double worst = 0;
  for (std::size_t u = 0; u < units.size(); ++u) {
    double load = 0;
    for (std::size_t i : units[u]) load += static_cast<double>(cost[i]);
    worst = std::max(worst, load / speed[u]);
  }
  return worst;
}

double optimal_makespan(const std::vector<long>& cost, const std::vector<double>& speed) {
  const std::size_t n = cost.size(), m = speed.size();
  std::size_t combinations = 1;
  for (std::size_t i = 0; i < n; ++i) combinations *= m;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t code = 0; code < combinations; ++code) {
    std::vector<double> load(m, 0.0);
    std::size_t c = code;
    for (std::size_t i = 0; i < n; ++i, c /= m) load[c % m] += static_cast<double>(cost[i]);
    double worst = 0;
    for (std::size_t u = 0; u < m; ++u) worst = std::max(worst, load[u] / speed[u]);
    best = std::min(best, worst);
  }
  return best;
}

TEST(SplitBySpeed, AlikeWorkersGetThePlainLongestFirstSplit) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const std::size_t n = 1 + rng() % 45, m = 1 + rng() % 4;
    std::vector<long> cost(n);
    for (long& c : cost) c = 1 + static_cast<long>(rng() % 900);
    EXPECT_EQ(split_by_speed(cost, std::vector<double>(m, 1.0)), plain_lpt(cost, m)) << "trial " << trial;
  }
}

TEST(SplitBySpeed, SharesFollowTheSpeedsWithinTheBoundOfTheOptimum) {
  // Equal panels: a worker twice as fast takes twice as many.
  const std::vector<long> thirty(30, 5);
  const auto two_to_one = split_by_speed(thirty, {2.0, 1.0});
  EXPECT_EQ(two_to_one[0].size(), 20u);
  EXPECT_EQ(two_to_one[1].size(), 10u);
  // A worker so slow that the other finishes everything sooner gets nothing.
  const auto lopsided = split_by_speed(std::vector<long>(7, 10), {1.0, 0.125});
  EXPECT_EQ(lopsided[0].size(), 7u);
  EXPECT_TRUE(lopsided[1].empty());
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t m = 2 + rng() % 2, n = 1 + rng() % (m == 2 ? 12 : 8);
    std::vector<long> cost(n);
    for (long& c : cost) c = 1 + static_cast<long>(rng() % 500);
    std::vector<double> speed(m);
    for (double& s : speed) s = 0.1 + 0.9 * static_cast<double>(rng() % 1000) / 1000.0;
    const auto units = split_by_speed(cost, speed);
    ASSERT_EQ(units.size(), m);
    std::vector<int> seen(n, 0);
    for (const auto& u : units) {
      for (std::size_t i : u) seen[i]++;
    }
    EXPECT_EQ(seen, std::vector<int>(n, 1)) << "trial " << trial << ": every position exactly once";
    const double opt = optimal_makespan(cost, speed);
    EXPECT_LE(makespan(units, cost, speed), (2.0 - 2.0 / (static_cast<double>(m) + 1)) * opt * (1 + 1e-12))
        << "trial " << trial;
  }
}

TEST(SplitBySpeed, RejectsNoUnitAndSpeedsThatAreNotPositive) {
  EXPECT_THROW(split_by_speed({1, 2}, {}), InvalidInput);
  EXPECT_THROW(split_by_speed({1, 2}, {1.0, 0.0}), InvalidInput);
  EXPECT_THROW(split_by_speed({1, 2}, {1.0, std::nan("")}), InvalidInput);
  EXPECT_EQ(split_by_speed({}, {1.0, 1.0}), (std::vector<std::vector<std::size_t>>(2)));
}

TEST(WorkerSpeedsMemory, LearnsEachWorkersSpeedAndTreatsAlikeOnesAsEqual) {
  WorkerSpeeds speeds;  // alike within 15 %
  // Nothing heard yet: all alike.
  EXPECT_EQ(speeds.relative({"a", "b"}), (std::vector<double>{1.0, 1.0}));
  for (int k = 0; k < 5; ++k) {
    speeds.record("a", 100, 4, 0.010);  // 10 000 a second
    speeds.record("b", 100, 3, 0.040);  //  2 500 a second
  }
  auto r = speeds.relative({"a", "b", "new"});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r[0], 1.0);
  EXPECT_NEAR(r[1], 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(r[2], 1.0) << "a worker not heard from counts as the fastest";
  // Within 15 % of each other: equal.
  WorkerSpeeds alike;
  alike.record("a", 100, 4, 0.010);
  alike.record("b", 100, 4, 0.011);
  EXPECT_EQ(alike.relative({"a", "b"}), (std::vector<double>{1.0, 1.0}));
  // The estimate follows a worker that slows down: older units weigh less.
  for (int k = 0; k < 60; ++k) speeds.record("a", 100, 4, 0.080);
  r = speeds.relative({"a", "b"});
  EXPECT_DOUBLE_EQ(r[1], 1.0);
  EXPECT_NEAR(r[0], 0.5, 0.02);
  // Units with nothing to learn from are not counted; the tally is not decayed.
  speeds.record("a", 100, 4, 0.0);
  speeds.record("a", 0, 4, 1.0);
  const auto t = speeds.tally("a");
  EXPECT_EQ(t.units, 65u);
  EXPECT_EQ(t.panels, 260u);
  EXPECT_EQ(t.predicted_cost, 6500);
  EXPECT_NEAR(t.wall_s, 5 * 0.010 + 60 * 0.080, 1e-12);
  EXPECT_EQ(speeds.tally("nobody").units, 0u);
  // A resent unit is counted, not timed: the speed stays as it was.
  const std::vector<double> before = speeds.relative({"a", "b"});
  speeds.record_resent("a", 3);
  const auto r2 = speeds.tally("a");
  EXPECT_EQ(r2.units, 66u);
  EXPECT_EQ(r2.resent_units, 1u);
  EXPECT_EQ(r2.panels, 263u);
  EXPECT_EQ(r2.predicted_cost, 6500);
  EXPECT_EQ(speeds.relative({"a", "b"}), before);
  // The fastest first; alike ones keep their order.
  EXPECT_EQ(speeds.fastest_first({"b", "new", "a"}), (std::vector<std::string>{"b", "new", "a"}));
  WorkerSpeeds three;
  three.record("slow", 100, 4, 0.04);
  three.record("fast", 100, 4, 0.01);
  three.record("mid", 100, 4, 0.02);
  EXPECT_EQ(three.fastest_first({"slow", "mid", "fast", "unheard"}),
            (std::vector<std::string>{"fast", "unheard", "mid", "slow"}));
  EXPECT_THROW(WorkerSpeeds(1.0), InvalidInput);
  EXPECT_THROW(WorkerSpeeds(0.1, 1.0), InvalidInput);
}

TEST(WorkerSpeedsMemory, AWorkerTooSlowForAShareIsProbedLessAndLessOften) {
  WorkerSpeeds speeds;
  speeds.record("a", 100, 4, 0.001);
  speeds.record("b", 100, 4, 1.000);  // a thousand times slower: no share of 7 panels
  const std::vector<long> seven(7, 10);
  std::vector<int> probes;  // the batches in which b got a panel
  for (int batch = 1; batch <= 8 + 16 + 32 + 64; ++batch) {
    const auto units = speeds.split(seven, {"a", "b"}, 2);
    ASSERT_EQ(units[0].size() + units[1].size(), 7u);
    if (!units[1].empty()) {
      EXPECT_EQ(units[1].size(), 1u) << "a probe is one panel";
      probes.push_back(batch);
    }
  }
  EXPECT_EQ(probes, (std::vector<int>{8, 24, 56, 120}));
  // Found fast again: a share at once, and the probes start over.
  for (int k = 0; k < 100; ++k) speeds.record("b", 100, 4, 0.001);
  const auto units = speeds.split(seven, {"a", "b"}, 2);
  EXPECT_EQ(units[1].size(), 3u);
  // Units beyond the workers are split as equals; a batch of one panel has
  // none to spare.
  EXPECT_EQ(speeds.split(seven, {"a"}, 3), split_by_speed(seven, {1.0, 1.0, 1.0}));
  WorkerSpeeds lone;
  lone.record("a", 100, 1, 0.001);
  lone.record("b", 100, 1, 1.0);
  for (int k = 0; k < 20; ++k) EXPECT_TRUE(lone.split({5}, {"a", "b"}, 2)[1].empty());
  EXPECT_THROW(lone.split({5}, {"a"}, 0), InvalidInput);
}

}  // namespace
}  // namespace flexmdo::domain
