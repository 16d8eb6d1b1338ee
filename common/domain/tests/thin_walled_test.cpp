// Thin-walled section analysis against closed forms: bending M y t / I,
// torsion T / 2A, the shear flow of a circle in the many-panel limit, and
// equilibrium of the panel loads with every mix of the six root loads.
#include "flexmdo/domain/panel.hpp"
#include "flexmdo/domain/thin_walled.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flexmdo::domain {
namespace {

TEST(Section, PureBendingOfEqualPanelsIsMyOverI) {
  const double r = 0.9, k = 5e7;  // K = E t
  const auto p = regular_polygon(12, r, k);
  const auto s = properties(p);
  // Thin-walled polygon: I = sum K (l/3)(z1^2 + z1 z2 + z2^2).
  double i_exact = 0;
  for (const auto& q : p) {
    const double l = (q.end_m - q.start_m).norm(), z1 = q.start_m.y(), z2 = q.end_m.y();
    i_exact += k * l / 3 * (z1 * z1 + z1 * z2 + z2 * z2);
  }
  EXPECT_NEAR(s.iyy, i_exact, 1e-9 * i_exact);
  EXPECT_NEAR(s.centroid_m.norm(), 0, 1e-12);
  InternalLoads l;
  l.my_N_m = 2.5e5;
  const auto out = panel_loads(p, l);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = 0.5 * (p[i].start_m.y() + p[i].end_m.y());
    const double expected = l.my_N_m * z * k / i_exact;
    EXPECT_NEAR(out[i].nx_mid_N_per_m, expected, 1e-9 * std::abs(l.my_N_m * r * k / i_exact)) << "panel " << i + 1;
    EXPECT_NEAR(out[i].nxy_max_abs_N_per_m, 0, 1e-9);
  }
  EXPECT_GT(out[0].nx_mid_N_per_m, 0);  // positive M_y (about +y) stretches the crown
}

TEST(Section, PureTorsionIsTOverTwoA) {
  const auto p = elliptic_polygon(12, 0.9, 1.0, 5e7);
  const double area = properties(p).enclosed_area_m2;
  InternalLoads l;
  l.mx_N_m = 8e4;
  const auto out = panel_loads(p, l);
  for (const auto& q : out) {
    EXPECT_NEAR(std::abs(q.nxy_mean_N_per_m), l.mx_N_m / (2 * area), 1e-9 * l.mx_N_m / (2 * area));
    EXPECT_NEAR(q.nxy_max_abs_N_per_m, std::abs(q.nxy_mean_N_per_m), 1e-6);
  }
}

TEST(Section, ShearFlowApproachesTheThinCircleClosedForm) {
  // Thin circular tube under S_z: q = S_z sin(theta) / (pi R) around the wall,
  // zero on the crown and keel, largest at the sides.
  const double r = 1.0, sz = 1e5;
  const auto p = regular_polygon(360, r, 5e7);
  InternalLoads l;
  l.fz_N = sz;
  const auto out = panel_loads(p, l);
  double peak = 0;
  for (const auto& q : out) peak = std::max(peak, std::abs(q.nxy_mean_N_per_m));
  EXPECT_NEAR(peak, sz / (M_PI * r), 1e-4 * sz / (M_PI * r));
  EXPECT_NEAR(out[0].nxy_mean_N_per_m, 0, 1e-3 * peak);
}

TEST(Section, PanelLoadsReproduceEveryMixOfRootLoads) {
  const auto p = [] {
    auto q = elliptic_polygon(12, 0.85, 1.0, 4e7);
    for (std::size_t i = 0; i < q.size(); ++i) q[i].axial_stiffness_N_per_m *= 1.0 + 0.3 * std::sin(1.7 * i);  // unequal panels
    return q;
  }();
  const InternalLoads mixes[3] = {{1e4, -2e4, 3e4, 5e3, -6e4, 7e4}, {-3e5, 0, 1e4, -2e4, 1e5, 0}, {0, 5e4, -5e4, 1e4, 2e5, -1e5}};
  for (const auto& l : mixes) {
    const InternalLoads r = resultants(p, panel_loads(p, l));
    const double scale = 1e-9 * 3e5;
    EXPECT_NEAR(r.fx_N, l.fx_N, scale);
    EXPECT_NEAR(r.fy_N, l.fy_N, scale);
    EXPECT_NEAR(r.fz_N, l.fz_N, scale);
    EXPECT_NEAR(r.mx_N_m, l.mx_N_m, scale);
    EXPECT_NEAR(r.my_N_m, l.my_N_m, scale);
    EXPECT_NEAR(r.mz_N_m, l.mz_N_m, scale);
  }
}

// The batch sizers' cost memory: what each id took last, an unknown id the
// costliest of the batch's known ones (1 when none is), the costliest first
// with ties in batch order; remembering replaces an id's cost.
TEST(PanelCostsMemory, PredictsEachIdsLastCostAndOrdersTheCostliestFirst) {
  PanelCosts costs;
  std::vector<PanelSpec> specs(4);
  for (std::size_t i = 0; i < specs.size(); ++i) specs[i].id = "P" + std::to_string(i + 1);
  EXPECT_EQ(costs.predict(specs), (std::vector<long>{1, 1, 1, 1}));
  std::vector<SizedPanel> sized(3);
  sized[0].design.evaluations = 40;
  sized[1].design.evaluations = 0;  // counts as 1
  sized[2].design.evaluations = 900;
  costs.remember({specs[0], specs[1], specs[2]}, sized);
  const std::vector<long> predicted = costs.predict(specs);
  EXPECT_EQ(predicted, (std::vector<long>{40, 1, 900, 900}));
  EXPECT_EQ(PanelCosts::costliest_first(predicted), (std::vector<std::size_t>{2, 3, 0, 1}));
  sized[0].design.evaluations = 7;
  costs.remember({specs[2]}, {sized[0]});
  EXPECT_EQ(costs.predict({specs[2], specs[3]}), (std::vector<long>{7, 7}));
}

}  // namespace
}  // namespace flexmdo::domain
