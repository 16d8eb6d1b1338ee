// Panel analysis formulas against published numbers (physics notes,
// section 3: Kassapoglou / saullocastro-composites cases, Hoff-Mautner).
#include "flexmdo/panel/batch.hpp"
#include "flexmdo/panel/buckling.hpp"
#include "flexmdo/panel/laminate.hpp"
#include "flexmdo/panel/sizing.hpp"
#include "flexmdo/panel/trust_region.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/thread_pool.hpp"

#include <gtest/gtest.h>
#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <thread>

namespace flexmdo::panel {
namespace {

PlyMaterial material(double e1, double e2, double nu, double g, double t) {
  PlyMaterial m;
  m.name = "test";
  m.e1_Pa = e1;
  m.e2_Pa = e2;
  m.nu12 = nu;
  m.g12_Pa = g;
  m.ply_thickness_m = t;
  m.density_kg_per_m3 = 1561;
  m.xt_Pa = m.xc_Pa = m.yt_Pa = m.yc_Pa = 600e6;
  m.s12_Pa = 90e6;
  return m;
}

PlyMaterial baluch_fabric() { return material(45e9, 45e9, 0.03, 4e9, 0.25e-3); }

TEST(Laminate, AbdOfZero45NinetyMatchesTheReferenceCase) {
  // Physics notes C1: [0/45/90], 0.125 mm, E1 71 GPa, E2 7 GPa, nu12 0.28, G12 7 GPa.
  const PlyMaterial m = material(71e9, 7e9, 0.28, 7e9, 0.125e-3);
  const Abd s = abd(make_laminate(m, {0, 45, 90}));
  EXPECT_NEAR(s.a(0, 0), 13280892.31, 0.01);
  EXPECT_NEAR(s.a(1, 1), 13280892.31, 0.01);
  EXPECT_NEAR(s.a(0, 1), 2198758.86, 0.01);
  EXPECT_NEAR(s.a(0, 2), 2015579.58, 0.01);
  EXPECT_NEAR(s.a(2, 2), 4083033.36, 0.01);
  EXPECT_NEAR(std::abs(s.b(0, 0)), 1007.79, 0.005);
  EXPECT_NEAR(s.b(0, 0), -s.b(1, 1), 1e-9);
  EXPECT_NEAR(s.d(0, 0), 0.1708233, 5e-8);
  EXPECT_NEAR(s.d(0, 1), 0.01057886, 5e-9);
  EXPECT_NEAR(s.d(0, 2), 0.00262445, 5e-9);
  EXPECT_NEAR(s.d(2, 2), 0.0326602, 5e-8);
}

TEST(Laminate, BaluchFabricLaminatesMatchHandCalculations) {
  const PlyMaterial f = baluch_fabric();
  const Eigen::Matrix3d q = reduced_stiffness(f);
  EXPECT_NEAR(q(0, 0) / 1e6, 45040.54, 0.01);
  EXPECT_NEAR(q(0, 1) / 1e6, 1351.22, 0.01);
  const Eigen::Matrix3d q45 = rotated_stiffness(f, M_PI / 4);
  EXPECT_NEAR(q45(0, 0) / 1e6, 27195.88, 0.01);
  EXPECT_NEAR(q45(0, 1) / 1e6, 19195.88, 0.01);
  EXPECT_NEAR(q45(2, 2) / 1e6, 21844.66, 0.01);
  const Laminate l = make_laminate(f, {45, 0, 0, 45});
  const Abd s = abd(l);
  EXPECT_NEAR(s.a(0, 0) / 1e3, 36118.2, 0.1);  // N/mm
  EXPECT_NEAR(s.a(0, 1) / 1e3, 10273.6, 0.1);
  EXPECT_NEAR(s.a(2, 2) / 1e3, 12922.3, 0.1);
  EXPECT_NEAR(s.d(0, 0) * 1e3, 2452.21, 0.01);  // N mm
  EXPECT_NEAR(s.d(0, 1) * 1e3, 1413.77, 0.01);
  EXPECT_NEAR(s.d(2, 2) * 1e3, 1634.51, 0.01);
  EXPECT_NEAR(l.mass_per_area_kg_per_m2(), 1.561, 1e-9);
  EXPECT_LT(s.b.norm(), 1e-9);
}

TEST(TsaiHill, HandCalculationsWithAssumedStrengths) {
  const PlyMaterial f = baluch_fabric();
  EXPECT_NEAR(tsai_hill_index(f, {300e6, 0, 0}), 0.25, 1e-12);
  EXPECT_NEAR(tsai_hill_index(f, {300e6, 300e6, 0}), 0.25, 1e-12);
  EXPECT_NEAR(tsai_hill_index(f, {0, 0, 45e6}), 0.25, 1e-12);
  EXPECT_NEAR(tsai_hill_index(f, {200e6, -100e6, 50e6}), 0.5031, 5e-5);
}

TEST(TsaiHill, PlyStressesOfFortyFiveZeroUnderNx) {
  // [45/0]s under Nx = 100 N/mm: strains 3.0124e-3, -8.569e-4; 0 deg ply
  // (134.52, -34.52, 0) MPa, FI 0.0665; 45 deg ply (50, 50, -15.48) MPa, FI 0.0365.
  const PlyMaterial f = baluch_fabric();
  const Laminate l = make_laminate(f, {45, 0, 0, 45});
  Eigen::Matrix<double, 6, 1> loads = Eigen::Matrix<double, 6, 1>::Zero();
  loads(0) = 100e3;
  const auto e = midplane_strains(l, loads);
  EXPECT_NEAR(e(0), 3.0124e-3, 5e-8);
  EXPECT_NEAR(e(1), -8.569e-4, 5e-8);
  const auto s = ply_stresses(l, loads);
  EXPECT_NEAR(s[1].top_Pa(0) / 1e6, 134.52, 0.01);
  EXPECT_NEAR(s[1].top_Pa(1) / 1e6, -34.52, 0.01);
  EXPECT_NEAR(tsai_hill_index(f, s[1].top_Pa), 0.0665, 5e-5);
  EXPECT_NEAR(s[0].top_Pa(0) / 1e6, 50.0, 0.01);
  EXPECT_NEAR(s[0].top_Pa(1) / 1e6, 50.0, 0.01);
  EXPECT_NEAR(std::abs(s[0].top_Pa(2)) / 1e6, 15.48, 0.01);
  EXPECT_NEAR(tsai_hill_index(f, s[0].top_Pa), 0.0365, 5e-5);
}

TEST(Buckling, OrthotropicPlateInCompressionMatchesKassapoglou) {
  // Physics notes C2: D11 = D22 = 0.66, D12 = 0.47, D66 = 0.49 N m, b = 0.254 m.
  const PlateD d{0.66, 0.47, 0.66, 0.49};
  const double b = 0.254;
  const double ar[4] = {0.6, 1.0, 1.4, 2.8};
  const double n[4] = {760.449, 645.572, 693.047, 647.498};
  const int m[4] = {1, 1, 1, 3};
  for (int i = 0; i < 4; ++i) {
    const auto r = compression_buckling(d, ar[i] * b, b);
    EXPECT_NEAR(r.n_cr_N_per_m, n[i], 5e-4) << "a/b = " << ar[i];
    EXPECT_EQ(r.half_waves, m[i]) << "a/b = " << ar[i];
  }
  // The long-plate limit is the infimum over lengths.
  EXPECT_LE(long_plate_compression_buckling(d, b), compression_buckling(d, 2.8 * b, b).n_cr_N_per_m);
}

TEST(Buckling, BaluchFabricPanelBetweenStringers) {
  // [45/0]s, 1 mm, a = 500 mm, b = 200 mm: Nx,cr = 3.602 N/mm (m = 3), long plate 3.521 N/mm,
  // Nxy,cr (long plate, width 200 mm) = 4.375 N/mm.
  const Abd s = abd(make_laminate(baluch_fabric(), {45, 0, 0, 45}));
  const PlateD d{s.d(0, 0), s.d(0, 1), s.d(1, 1), s.d(2, 2)};
  const auto r = compression_buckling(d, 0.5, 0.2);
  EXPECT_NEAR(r.n_cr_N_per_m / 1e3, 3.602, 5e-4);
  EXPECT_EQ(r.half_waves, 3);
  EXPECT_NEAR(long_plate_compression_buckling(d, 0.2) / 1e3, 3.521, 5e-4);
  EXPECT_NEAR(shear_buckling(d, 0.2) / 1e3, 4.375, 5e-3);
}

TEST(Buckling, ShearBucklingOfALongPlateMatchesKassapoglou) {
  // Physics notes C3: (68.9, 68.0 GPa, nu 0.05, G 4.83 GPa), [0/90] x 8, ply 0.09525 mm.
  const PlyMaterial m = material(68.9e9, 68.0e9, 0.05, 4.83e9, 0.09525e-3);
  std::vector<double> angles;
  for (int k = 0; k < 8; ++k) {
    angles.push_back(0);
    angles.push_back(90);
  }
  const Abd s = abd(make_laminate(m, angles));
  const PlateD d{s.d(0, 0), s.d(0, 1), s.d(1, 1), s.d(2, 2)};
  EXPECT_NEAR(shear_buckling(d, 0.1), 79688.56, 0.1);
  EXPECT_NEAR(shear_buckling(d, 0.3), 8854.28, 0.05);
  EXPECT_NEAR(shear_buckling(d, 0.5), 3187.54, 0.05);
  // Isotropic check: k_s = N b^2 / (pi^2 D) = 4 sqrt(2) for this single-term formula.
  const PlateD iso{1.0, 0.3, 1.0, 0.35};
  EXPECT_NEAR(shear_buckling(iso, 1.0) / (M_PI * M_PI), 4 * std::sqrt(2.0), 1e-6);
}

TEST(Buckling, ShearBucklingLowerBoundIsBelowTheSearchAndUsefullyClose) {
  // The stiffened sizer skips the shear buckling search where this bound
  // clears the other reserves: it must never exceed the search's value.
  double tightest = 0, loosest = 1;
  for (double ratio : {1e-3, 1e-2, 0.1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5}) {      // D11 / D22
    for (double h_ratio : {0.0, 0.05, 0.3, 1.0, 3.0}) {                        // H / sqrt(D11 D22)
      for (double b : {0.05, 0.4, 2.0}) {
        const double d22 = 7.0, d11 = ratio * d22, h = h_ratio * std::sqrt(d11 * d22);
        const PlateD d{d11, 0.4 * h, d22, 0.3 * h};
        const double n = shear_buckling(d, b), bound = shear_buckling_lower_bound(d, b);
        EXPECT_LE(bound, n) << "D11/D22 " << ratio << " H " << h_ratio << " b " << b;
        tightest = std::max(tightest, bound / n);
        loosest = std::min(loosest, bound / n);
      }
    }
  }
  // Isotropic (D11 = D22 = H = D): k_s = N b^2 / (pi^2 D) is sqrt((6 + sqrt 2)(sqrt 2 + 2)) = 5.03
  // for the bound, 4 sqrt(2) = 5.66 for the search.
  const PlateD iso{1.0, 0.3, 1.0, 0.35};
  EXPECT_NEAR(shear_buckling_lower_bound(iso, 1.0) / (M_PI * M_PI),
              std::sqrt((6 + std::sqrt(2.0)) * (std::sqrt(2.0) + 2)), 1e-9);
  // Negative H (not a laminate's): no bound.
  EXPECT_EQ(shear_buckling_lower_bound(PlateD{1.0, -0.5, 1.0, 0.1}, 1.0), 0.0);
  // Within 17 % over eight decades of D11 / D22 (0.84 to 0.91 of the search; the two parts bounded
  // each at its own minimum were down to 0.36): most evaluations that cannot be limited by it skip it.
  EXPECT_GT(loosest, 0.83);
  EXPECT_LT(tightest, 1.0);
}

TEST(Buckling, ShearBucklingLeastD11IsNecessaryAndClose) {
  // Below the least D11 the search cannot reach the load; 2 % above it, it
  // does for D11 / D22 in (1e-3, 1e6) (the search's grid is fine enough
  // that the bound is close; outside, the optimum wave angle lies beyond
  // the grid and the bound is up to 22 % low).
  int cases = 0;
  for (double d22 : {0.5, 7.0, 80.0}) {
    for (double h_ratio : {0.0, 0.3, 1.0, 3.0}) {  // H / D22
      for (double b : {0.05, 0.4, 2.0}) {
        for (double load : {1e3, 3e4, 1e6}) {
          const double h = h_ratio * d22;
          const PlateD skin{0.0, 0.4 * h, d22, 0.3 * h};
          const double d11 = shear_buckling_least_d11(skin, b, load);
          if (d11 == 0) {
            EXPECT_GE(shear_buckling({1e-12 * d22, skin.d12, d22, skin.d66}, b), 0.97 * load);
            continue;
          }
          cases++;
          EXPECT_LT(shear_buckling({d11, skin.d12, d22, skin.d66}, b), load) << d22 << " " << h_ratio << " " << b;
          // Close where the search's optimum wave angle is inside its grid.
          if (d11 / d22 > 1e-3 && d11 / d22 < 1e6) {
            EXPECT_GE(shear_buckling({1.02 * d11, skin.d12, d22, skin.d66}, b), load) << d22 << " " << h_ratio << " " << b;
          }
        }
      }
    }
  }
  EXPECT_GT(cases, 60);
}

TEST(Sandwich, WrinklingAndCrimpingMatchHandCalculations) {
  EXPECT_NEAR(wrinkling_stress_Pa(45e9, 75e6, 24e6) / 1e6, 216.34, 0.005);
  EXPECT_NEAR(shear_crimping_N_per_m(24e6, 10e-3, 0.5e-3) / 1e3, 264.6, 1e-9);
  EXPECT_NEAR(shear_crimping_N_per_m(24e6, 5e-3, 0.5e-3) / 1e3, 145.2, 1e-9);
  EXPECT_NEAR(sandwich_buckling_N_per_m(100.0, 100.0), 50.0, 1e-12);
  EXPECT_NEAR(crippling_ratio_one_edge_free(10), 0.313, 5e-4);
  EXPECT_DOUBLE_EQ(crippling_ratio_one_edge_free(1), 1.0);
}

TEST(Buckling, CombinedInteractionReserveFactor) {
  EXPECT_NEAR(combined_reserve_factor(50, 100, 0, 100), 2.0, 1e-12);
  EXPECT_NEAR(combined_reserve_factor(0, 100, 50, 100), 2.0, 1e-12);
  const double l = combined_reserve_factor(30, 100, 40, 100);
  EXPECT_NEAR(l * 0.3 + (l * 0.4) * (l * 0.4), 1.0, 1e-12);
}

TEST(Materials, BadValuesAreNamed) {
  PlyMaterial f = baluch_fabric();
  f.name = "carbon fabric";
  f.g12_Pa = -1;
  try {
    validate(f);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "ply material 'carbon fabric': g12_Pa = -1 must be greater than 0");
  }
}

PanelSpec sandwich_panel(double nx, double nxy, double pitch) {
  PanelSpec p;
  p.id = "P3";
  p.width_m = 0.42;
  p.frame_pitch_m = pitch;
  p.load_cases = {{"1g", nx / 2.5, 0, nxy / 2.5}, {"gust up", nx, 0, nxy}, {"gust down", -0.4 * nx, 0, -nxy}};
  p.ply = baluch_fabric();
  p.core = {"foam", 75e6, 24e6, 52.0, 1.0e6, 0.8e6};
  return p;
}

double min_rf(const std::vector<ReserveFactor>& rf) {
  double m = 1e300;
  for (const auto& r : rf) m = std::min(m, r.value);
  return m;
}

TEST(SandwichSizing, OptimumIsFeasibleActiveAndLocallyLightest) {
  const PanelSpec p = sandwich_panel(-150e3, 40e3, 1.5);
  const PanelDesign d = size_sandwich(p);
  ASSERT_EQ(d.status, SizingStatus::Feasible) << d.message;
  EXPECT_GE(min_rf(d.reserve_factors), 1.0 - 1e-9);
  // Active: a thinner core breaks a constraint, a thicker one is heavier.
  const double dt = 1e-5;
  if (d.core_thickness_m > SizingOptions{}.min_core_thickness_m + dt) {
    EXPECT_LT(min_rf(sandwich_reserve_factors(p, d.facing_layup_deg, d.core_thickness_m - dt, {})), 1.0) << d.message;
  }
  // No other layup with a feasible core is lighter (sampled over cores).
  for (int k = 1; k <= 8; ++k) {
    for (double tc = 2e-3; tc <= 80e-3; tc += 1e-3) {
      std::vector<double> layup(k, 0.0);
      const Laminate f = make_laminate(p.ply, layup);
      const double mass = 2 * f.mass_per_area_kg_per_m2() + tc * p.core.density_kg_per_m3;
      if (mass < d.mass_per_area_kg_per_m2 - 1e-6) {
        EXPECT_LT(min_rf(sandwich_reserve_factors(p, layup, tc, {})), 1.0) << k << " plies, core " << tc;
      }
    }
  }
  EXPECT_NEAR(d.mass_per_length_kg_per_m, d.mass_per_area_kg_per_m2 * p.width_m, 1e-12);
}

TEST(SandwichSizing, MoreLoadOrLongerFramePitchIsNeverLighter) {
  const PanelDesign base = size_sandwich(sandwich_panel(-150e3, 40e3, 1.5));
  const PanelDesign doubled = size_sandwich(sandwich_panel(-300e3, 80e3, 1.5));
  ASSERT_EQ(doubled.status, SizingStatus::Feasible) << doubled.message;
  EXPECT_GE(doubled.mass_per_area_kg_per_m2, base.mass_per_area_kg_per_m2);
  const PanelDesign longer = size_sandwich(sandwich_panel(-150e3, 40e3, 3.0));
  ASSERT_EQ(longer.status, SizingStatus::Feasible) << longer.message;
  if (base.limiting == "panel_buckling") {
    EXPECT_GT(longer.mass_per_area_kg_per_m2, base.mass_per_area_kg_per_m2);
  }
  EXPECT_GE(longer.mass_per_area_kg_per_m2, base.mass_per_area_kg_per_m2);
}

TEST(SandwichSizing, EquivalentPanelReproducesStiffnessAndMass) {
  const PanelSpec p = sandwich_panel(-150e3, 40e3, 1.5);
  const PanelDesign d = size_sandwich(p);
  ASSERT_EQ(d.status, SizingStatus::Feasible);
  const Laminate f = make_laminate(p.ply, d.facing_layup_deg);
  const Abd face = abd(f);
  const double dd = d.core_thickness_m + d.facing_thickness_m;
  const Eigen::Matrix3d a = 2 * face.a, dm = 2 * face.d + face.a * (dd * dd / 2);
  const Abd e = abd_of(d.equivalent);
  EXPECT_LT((e.a - a).norm(), 1e-9 * a.norm());
  EXPECT_LT((e.d - dm).norm(), 1e-9 * dm.norm());
  const double mass = 2 * d.equivalent.skin_thickness_m * d.equivalent.skin_density_kg_per_m3 +
                      d.equivalent.core_thickness_m * d.equivalent.core_density_kg_per_m3;
  EXPECT_NEAR(mass, d.mass_per_area_kg_per_m2, 1e-9 * mass);
}

TEST(SandwichSizing, AnOverloadedPanelIsInfeasibleWithItsLimit) {
  const PanelDesign d = size_sandwich(sandwich_panel(-5e7, 1e6, 1.5));
  EXPECT_EQ(d.status, SizingStatus::Infeasible);
  EXPECT_FALSE(d.limiting.empty());
  EXPECT_NE(d.message.find("cannot be carried within the bounds"), std::string::npos) << d.message;
  EXPECT_LT(min_rf(d.reserve_factors), 1.0);
}

TEST(Sizing, AStrengthOf1e300thOrLoadsOf1e300AreNeverFeasible) {
  // Issue 15: xt = 1e-300 squared to 0, the Tsai-Hill index became NaN and
  // max() dropped it: the panel passed, lighter than with the real material.
  PanelSpec weak = sandwich_panel(-150e3, 40e3, 1.5);
  weak.ply.xt_Pa = weak.ply.xc_Pa = 1e-300;
  EXPECT_TRUE(std::isinf(tsai_hill_index(weak.ply, Eigen::Vector3d(-1e6, 0, 0))));
  const PanelDesign d = size_sandwich(weak);
  EXPECT_EQ(d.status, SizingStatus::Infeasible) << d.message;
  EXPECT_NE(d.message.find("cannot be carried within the bounds"), std::string::npos) << d.message;
  const StiffenedDesign st = size_stiffened(weak);
  EXPECT_EQ(st.design.status, SizingStatus::Infeasible) << st.design.message;
  for (double load : {1e154, 1e300}) {
    const PanelSpec huge = sandwich_panel(-load, load, 1.5);
    const PanelDesign h = size_sandwich(huge);
    EXPECT_EQ(h.status, SizingStatus::Infeasible) << load << ": " << h.message;
    for (const auto& rf : sandwich_reserve_factors(huge, {0, 45, -45, 90}, 0.02, {})) {
      EXPECT_FALSE(std::isnan(rf.value)) << rf.constraint;
      EXPECT_LT(rf.value, 1.0) << rf.constraint << " at " << load << " N/m";
    }
    EXPECT_EQ(size_stiffened(huge).design.status, SizingStatus::Infeasible) << load;
  }
}

TEST(SandwichSizing, BadInputIsNamed) {
  PanelSpec p = sandwich_panel(-150e3, 40e3, 1.5);
  p.load_cases[1].nxy_N_per_m = std::nan("");
  try {
    size_sandwich(p);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "panel 'P3' load_cases[1] 'gust up': nxy_N_per_m = NaN is not a finite number; give a finite value");
  }
  p = sandwich_panel(-150e3, 40e3, 1.5);
  p.width_m = 0;
  try {
    size_sandwich(p);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "panel 'P3': width_m = 0 must be greater than 0");
  }
}

TEST(StiffenedSizing, OptimumIsFeasibleAndNeverLighterUnderMoreLoad) {
  const PanelSpec p = sandwich_panel(-80e3, 20e3, 1.5);
  const StiffenedDesign d = size_stiffened(p);
  ASSERT_EQ(d.design.status, SizingStatus::Feasible) << d.design.message;
  EXPECT_GE(min_rf(d.design.reserve_factors), 1.0 - 1e-9);
  EXPECT_LT(min_rf(d.design.reserve_factors), 1.05) << "no constraint is near active: " << d.design.message;
  EXPECT_NEAR(stiffened_mass_per_area(p, d.geometry), d.design.mass_per_area_kg_per_m2, 1e-12);
  EXPECT_LE(d.geometry.flange_width_m, 0.5 * d.geometry.spacing_m + 1e-9);
  // Locally lightest: shrinking any continuous variable by 2 % that saves
  // mass breaks a constraint.
  for (int v = 0; v < 3; ++v) {
    StiffenedGeometry g = d.geometry;
    double* x = v == 0 ? &g.web_height_m : v == 1 ? &g.spacing_m : &g.flange_width_m;
    for (double f : {0.98, 1.02}) {
      StiffenedGeometry h = g;
      double* y = v == 0 ? &h.web_height_m : v == 1 ? &h.spacing_m : &h.flange_width_m;
      *y = *x * f;
      if (stiffened_mass_per_area(p, h) < d.design.mass_per_area_kg_per_m2 - 1e-9 && h.flange_width_m <= 0.5 * h.spacing_m &&
          h.web_height_m >= 5e-3 && h.spacing_m >= 60e-3 && h.flange_width_m >= 10e-3) {
        EXPECT_LT(min_rf(stiffened_reserve_factors(p, h, {})), 1.0) << "variable " << v << " x " << f;
      }
    }
  }
  const StiffenedDesign doubled = size_stiffened(sandwich_panel(-160e3, 40e3, 1.5));
  ASSERT_EQ(doubled.design.status, SizingStatus::Feasible) << doubled.design.message;
  EXPECT_GE(doubled.design.mass_per_area_kg_per_m2, d.design.mass_per_area_kg_per_m2);
  const StiffenedDesign longer = size_stiffened(sandwich_panel(-80e3, 20e3, 2.0));
  ASSERT_EQ(longer.design.status, SizingStatus::Feasible) << longer.design.message;
  EXPECT_GT(longer.design.mass_per_area_kg_per_m2, d.design.mass_per_area_kg_per_m2);
}

// A panel of the example's stiffened section loop (section 13, panel 6, its
// 11 cases).
PanelSpec section_loop_panel() {
  PanelSpec p = sandwich_panel(0, 0, 0.86);
  p.id = "S13-P6";
  p.width_m = 0.35811961610167575;
  const double cases[11][2] = {{-18239.99080115675, 4173.648756672369},  {-13392.86723623798, 588.0634250383489},
                               {-23087.114366075515, 7759.2340883063898}, {-8485.0927152684544, -737.32709627003533},
                               {-27994.888887045043, 9084.6246096147734}, {-22714.919056255101, 8486.6548215295952},
                               {-13765.062546058396, -139.35730818485496}, {-37995.498872671378, 6499.6604711275095},
                               {1515.5172703578842, 1847.6370422172297},  {-17091.966729640084, 2943.7146538924026},
                               {-19388.014872673419, 5403.5828594523346}};
  p.load_cases.clear();
  for (const auto& c : cases) p.load_cases.push_back({"case " + std::to_string(p.load_cases.size() + 1), c[0], 0, c[1]});
  return p;
}

// Panels with random loads and pitches like a section loop's.
std::vector<PanelSpec> random_panels(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<PanelSpec> panels;
  for (int i = 0; i < count; ++i) {
    panels.push_back(sandwich_panel(-90e3 + 180e3 * unit(rng), 36e3 * unit(rng), 0.5 + 1.5 * unit(rng)));
  }
  return panels;
}

// The search's constraint skips the panel's shear buckling search and the
// skin's Tsai-Hill index where closed-form bounds clear the other reserves:
// its least reserve must still be the full report's least, bit for bit.
// Random geometries of random combinations on random panels, the loads
// scaled over three decades so that strength, buckling and shear each limit.
TEST(StiffenedSizing, TheLeastReserveIsTheFullReportsBitForBit) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(0, 1);
  const StiffenedOptions so;
  std::map<std::string, int> limits;  // the constraint that limits, over the samples
  int samples = 0;
  for (PanelSpec p : random_panels(7, 6)) {
    for (int k = 0; k < 40; ++k) {
      // Every fourth sample in tension with little shear (the skin's
      // strength limits), every fourth mostly in shear on low webs (the
      // panel's shear buckling).
      PanelSpec q = p;
      const int mode = k % 4;
      const double scale = std::pow(10.0, -1.5 + 3 * unit(rng));
      for (auto& c : q.load_cases) {
        c.nx_N_per_m = mode == 1 ? 4 * scale * std::abs(c.nx_N_per_m) : c.nx_N_per_m * scale * (mode == 2 ? 0.02 : 1.0);
        c.nxy_N_per_m *= scale * (mode == 1 ? 0.05 : mode == 2 ? 3.0 : 0.2 + 2 * unit(rng));
      }
      StiffenedGeometry g;
      const int plies = 1 + static_cast<int>(unit(rng) * 6), n45 = static_cast<int>(unit(rng) * (plies + 1));
      for (int i = 0; i < plies; ++i) g.skin_layup_deg.push_back(i < n45 ? 45.0 : 0.0);
      g.stiffener_plies = 1 + static_cast<int>(unit(rng) * 8);
      g.web_height_m = so.min_web_height_m + unit(rng) * (mode == 2 ? 0.2 : 1.0) * (so.max_web_height_m - so.min_web_height_m);
      g.spacing_m = so.min_spacing_m + unit(rng) * (q.width_m - so.min_spacing_m);
      g.flange_width_m = so.min_flange_width_m + unit(rng) * (0.5 * g.spacing_m - so.min_flange_width_m);
      const auto rf = stiffened_reserve_factors(q, g, {});
      double least = std::numeric_limits<double>::infinity();
      std::string limit;
      for (const auto& r : rf) {
        const double v = std::isnan(r.value) ? 0.0 : r.value;
        if (v < least) {
          least = v;
          limit = r.constraint;
        }
      }
      EXPECT_EQ(stiffened_least_reserve(q, g, {}), least) << "panel " << p.id << " sample " << k;
      limits[limit]++;
      ++samples;
    }
  }
  EXPECT_EQ(samples, 240);
  for (const char* c : {"tsai_hill_skin", "skin_buckling", "panel_shear_buckling", "column_buckling"}) {
    EXPECT_GE(limits[c], 5) << c << " limits too few samples to test its skip";
  }
}

// On section_loop_panel COBYLA's loose stage ends with the flanges wider
// than half the stiffener spacing: the design must still keep every bound.
TEST(StiffenedSizing, TheDesignKeepsTheFlangeLimitAndBoundsWhereCobylaEndsOutside) {
  const PanelSpec p = section_loop_panel();
  for (const auto inner : {StiffenedOptions::Inner::Cobyla, StiffenedOptions::Inner::TrustRegion}) {
  StiffenedOptions so;
  so.inner = inner;
  const StiffenedDesign d = size_stiffened(p, {}, so);
  ASSERT_EQ(d.design.status, SizingStatus::Feasible) << d.design.message;
  const auto& g = d.geometry;
  EXPECT_LE(g.flange_width_m, 0.5 * g.spacing_m) << "flange " << g.flange_width_m << " m on spacing " << g.spacing_m << " m";
  EXPECT_GE(g.flange_width_m, so.min_flange_width_m);
  EXPECT_GE(g.spacing_m, so.min_spacing_m);
  EXPECT_LE(g.spacing_m, p.width_m);
  EXPECT_GE(g.web_height_m, so.min_web_height_m);
  EXPECT_LE(g.web_height_m, so.max_web_height_m);
  EXPECT_GE(min_rf(stiffened_reserve_factors(p, g, {})), 1.0);
  }
}

// solve_box_lp against every vertex: for random linear programmes in three
// variables (random objective, box and 0 to 7 random half-spaces, some
// through the box's inside, some beyond it), the least objective over every
// point where three of the planes (the box's faces among them) meet and
// that satisfies everything; none such exactly when solve_box_lp finds the
// programme infeasible. It fails with the q = 2 candidates left out.
TEST(TrustRegion, TheBoxLinearProgrammeIsItsLeastFeasibleVertex) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  int feasible = 0, infeasible = 0, binding = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vector3 g{u(rng), u(rng), u(rng)};
    Vector3 lo, hi;
    for (int i = 0; i < 3; ++i) {
      lo[i] = -unit(rng);
      hi[i] = unit(rng);
    }
    std::vector<HalfSpace> hs;
    const int k = trial % 8;
    for (int j = 0; j < k; ++j) hs.push_back({{u(rng), u(rng), u(rng)}, 0.6 * u(rng) + (trial % 3 == 0 ? 0.5 : 0.0)});
    // Every plane, the box's faces as half-spaces, and the brute force.
    std::vector<HalfSpace> all = hs;
    for (int i = 0; i < 3; ++i) {
      HalfSpace a, b;
      a.n[i] = 1;
      a.b = lo[i];
      b.n[i] = -1;
      b.b = -hi[i];
      all.push_back(a);
      all.push_back(b);
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < all.size(); ++a) {
      for (std::size_t b = a + 1; b < all.size(); ++b) {
        for (std::size_t c = b + 1; c < all.size(); ++c) {
          Eigen::Matrix3d m;
          Eigen::Vector3d r;
          for (int i = 0; i < 3; ++i) {
            m(0, i) = all[a].n[i];
            m(1, i) = all[b].n[i];
            m(2, i) = all[c].n[i];
          }
          r << all[a].b, all[b].b, all[c].b;
          if (std::abs(m.determinant()) < 1e-9) continue;
          const Eigen::Vector3d x = m.partialPivLu().solve(r);
          bool ok = true;
          for (const auto& h : all) ok = ok && h.n[0] * x(0) + h.n[1] * x(1) + h.n[2] * x(2) >= h.b - 1e-9;
          if (ok) best = std::min(best, g[0] * x(0) + g[1] * x(1) + g[2] * x(2));
        }
      }
    }
    Vector3 d;
    const bool found = solve_box_lp(g, hs, lo, hi, d);
    ASSERT_EQ(found, std::isfinite(best)) << "trial " << trial;
    if (!found) {
      ++infeasible;
      continue;
    }
    ++feasible;
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(d[i], lo[i]);
      EXPECT_LE(d[i], hi[i]);
    }
    bool any_binding = false;
    for (const auto& h : hs) {
      const double slack = h.n[0] * d[0] + h.n[1] * d[1] + h.n[2] * d[2] - h.b;
      EXPECT_GE(slack, -1e-9) << "trial " << trial;
      any_binding = any_binding || std::abs(slack) < 1e-9;
    }
    binding += any_binding;
    EXPECT_NEAR(g[0] * d[0] + g[1] * d[1] + g[2] * d[2], best, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(infeasible, 100);
  EXPECT_GT(binding, 500) << "the half-spaces hardly ever limit";
}

// minimise_trust_region on problems whose optimum is known in closed form.
// First min sum a_i x_i subject to prod x_i >= K (x_i = u_i + 0.1, the
// constraint as its logarithm, curved in u), optimum x_i = (K prod
// a_j)^(1/3) / a_i: one constraint active, where a linear method only
// creeps along the curve (docs/panel.md): feasible and within 2 % of the
// optimum in 100 evaluations from three starts, one of them infeasible.
// Then with a linear constraint u_0 >= u_1 + 0.3 and a second product, the
// optimum where both products and the plane are active, a vertex (solved
// here by Newton on the three equations, and checked against a grid): to
// 1e-4 of the variables.
TEST(TrustRegion, FindsTheClosedFormOptimaOfSmoothProblems) {
  const Vector3 a{1.0, 2.0, 3.0};
  const double k = 0.05;
  TrustRegionProblem p;
  p.objective = [&](const double* u) { return a[0] * (u[0] + 0.1) + a[1] * (u[1] + 0.1) + a[2] * (u[2] + 0.1); };
  p.constraints = [&](const double* u, bool, std::vector<double>& c) {
    c.assign(1, std::log((u[0] + 0.1) * (u[1] + 0.1) * (u[2] + 0.1) / k));
    return true;
  };
  const double scale = std::cbrt(k * a[0] * a[1] * a[2]);
  TrustRegionOptions o;
  o.tolerance = 1e-6;
  for (const Vector3 start : {Vector3{1, 1, 1}, Vector3{0, 0, 0}, Vector3{0.9, 0.05, 0.5}}) {
    const TrustRegionResult r = minimise_trust_region(p, start, o);
    ASSERT_TRUE(r.feasible) << start[0];
    std::vector<double> c;
    p.constraints(r.u.data(), false, c);
    EXPECT_GE(c[0], 0);
    EXPECT_LT(p.objective(r.u.data()), 1.02 * 3 * scale) << start[0];
    EXPECT_GE(p.objective(r.u.data()), 3 * scale * (1 - 1e-9));
    EXPECT_LE(r.evaluations, o.max_evaluations);
  }
  // Three products, x0 x1 >= 0.12, x1 x2 >= 0.06, x0 x2 >= 0.08, all active
  // at x = (0.4, 0.3, 0.2) with multipliers 0.2, 0.4, 0.2 (a_i x_i = the
  // sum of the multipliers of the products x_i is in): a convex problem
  // (each logarithm is concave), so that is its optimum; with a plane
  // x0 - x2 >= 0.1 that does not limit there.
  p.constraints = [&](const double* u, bool, std::vector<double>& c) {
    const double x0 = u[0] + 0.1, x1 = u[1] + 0.1, x2 = u[2] + 0.1;
    c = {std::log(x0 * x1 / 0.12), std::log(x1 * x2 / 0.06), std::log(x0 * x2 / 0.08)};
    return true;
  };
  p.linear = {{{1, 0, -1}, 0.1}};
  for (const Vector3 start : {Vector3{1, 1, 1}, Vector3{0.05, 0.05, 0.05}, Vector3{0.9, 0.05, 0.5}}) {
    const TrustRegionResult r = minimise_trust_region(p, start, o);
    ASSERT_TRUE(r.feasible) << start[0];
    EXPECT_NEAR(r.u[0] + 0.1, 0.4, 1e-4) << start[0];
    EXPECT_NEAR(r.u[1] + 0.1, 0.3, 1e-4) << start[0];
    EXPECT_NEAR(r.u[2] + 0.1, 0.2, 1e-4) << start[0];
    EXPECT_GE(r.u[0] - r.u[2], 0.1 - 1e-12);
    EXPECT_LE(r.evaluations, o.max_evaluations);
  }
}

// The trust region's designs against COBYLA's (the method before): on 40
// random panels like a section loop's and the 11-case section-loop panel,
// every design is feasible by the full report and none is heavier than
// COBYLA's by more than 0.2 %; their sum is lighter.
TEST(StiffenedSizing, TheTrustRegionsDesignsAreNoHeavierThanCobylas) {
  std::vector<PanelSpec> panels = random_panels(41, 40);
  panels.push_back(section_loop_panel());
  StiffenedOptions cobyla;
  cobyla.inner = StiffenedOptions::Inner::Cobyla;
  double sum_tr = 0, sum_cobyla = 0;
  int lighter = 0;
  for (const PanelSpec& p : panels) {
    const StiffenedDesign t = size_stiffened(p), c = size_stiffened(p, {}, cobyla);
    ASSERT_EQ(t.design.status, c.design.status) << p.id;
    if (t.design.status != SizingStatus::Feasible) continue;
    EXPECT_GE(min_rf(stiffened_reserve_factors(p, t.geometry, {})), 1.0) << p.id;
    EXPECT_LE(t.design.mass_per_area_kg_per_m2, 1.002 * c.design.mass_per_area_kg_per_m2) << p.id;
    lighter += t.design.mass_per_area_kg_per_m2 < c.design.mass_per_area_kg_per_m2;
    sum_tr += t.design.mass_per_area_kg_per_m2;
    sum_cobyla += c.design.mass_per_area_kg_per_m2;
  }
  EXPECT_LT(sum_tr, sum_cobyla);
  std::printf("trust region %.6f kg/m2 against COBYLA's %.6f (%+.3f %%), lighter on %d of %zu panels\n", sum_tr,
              sum_cobyla, 100 * (sum_tr / sum_cobyla - 1), lighter, panels.size());
}

// The stiffened concept's mass lower bound against the full analysis: for
// every combination of skin and stiffener plies of several panels, no
// feasible geometry found (on segments from the stiffest corner to random
// points of the bounds, bisected towards the boundary of the feasible set)
// nor the sized optimum is lighter than the bound. A combination the bound
// rules out (+inf) has no feasible point.
TEST(StiffenedSizing, TheMassLowerBoundIsBelowEveryFeasibleGeometry) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<PanelSpec> panels = random_panels(11, 4);
  panels.push_back(sandwich_panel(-80e3, 20e3, 1.5));
  panels.push_back(sandwich_panel(20e3, 45e3, 1.2));  // shear: the panel's shear buckling limits
  panels.push_back(section_loop_panel());
  const StiffenedOptions so;
  long feasible_points = 0, ruled_out = 0;
  double closest = 0;  // the largest bound / mass of a feasible point
  for (const PanelSpec& p : panels) {
    const double w1_max = std::max(so.min_spacing_m * 1.0001, p.width_m);
    for (int k1 = 1; k1 <= so.max_skin_plies; ++k1) {
      for (int n45 = 0; n45 <= k1; ++n45) {
        std::vector<double> skin(k1, 0.0);
        for (int j = 0; j < n45; ++j) skin[j % 2 == 0 ? j / 2 : k1 - 1 - j / 2] = 45.0;
        for (int k2 = 1; k2 <= so.max_stiffener_plies; ++k2) {
          const double bound = stiffened_mass_lower_bound(p, skin, k2);
          if (!std::isfinite(bound)) ruled_out++;
          StiffenedGeometry corner;
          corner.skin_layup_deg = skin;
          corner.stiffener_plies = k2;
          corner.web_height_m = so.max_web_height_m;
          corner.spacing_m = so.min_spacing_m;
          corner.flange_width_m = 0.5 * so.min_spacing_m;
          auto check = [&](const StiffenedGeometry& g) {
            if (min_rf(stiffened_reserve_factors(p, g, {})) < 1) return false;
            const double mass = stiffened_mass_per_area(p, g);
            feasible_points++;
            closest = std::max(closest, bound / mass);
            EXPECT_LE(bound, mass) << p.frame_pitch_m << " m pitch, " << k1 << " skin plies (" << n45 << " at 45), "
                                   << k2 << " stiffener plies: h " << g.web_height_m << ", w1 " << g.spacing_m
                                   << ", w2 " << g.flange_width_m;
            return true;
          };
          if (!check(corner)) continue;
          for (int ray = 0; ray < 6; ++ray) {
            StiffenedGeometry far = corner;
            far.web_height_m = so.min_web_height_m + (so.max_web_height_m - so.min_web_height_m) * unit(rng);
            far.spacing_m = so.min_spacing_m + (w1_max - so.min_spacing_m) * unit(rng);
            far.flange_width_m = so.min_flange_width_m + (0.5 * far.spacing_m - so.min_flange_width_m) * unit(rng);
            double lo = 0, hi = 1;  // feasible at lo (the corner)
            for (int step = 0; step < 14; ++step) {
              const double u = 0.5 * (lo + hi);
              StiffenedGeometry g = corner;
              g.web_height_m += u * (far.web_height_m - corner.web_height_m);
              g.spacing_m += u * (far.spacing_m - corner.spacing_m);
              g.flange_width_m += u * (far.flange_width_m - corner.flange_width_m);
              (check(g) ? lo : hi) = u;
            }
          }
        }
      }
    }
    const StiffenedDesign d = size_stiffened(p);
    ASSERT_EQ(d.design.status, SizingStatus::Feasible) << d.design.message;
    const double bound = stiffened_mass_lower_bound(p, d.geometry.skin_layup_deg, d.geometry.stiffener_plies);
    EXPECT_LE(bound, d.design.mass_per_area_kg_per_m2);
    EXPECT_GE(bound, 0.85 * d.design.mass_per_area_kg_per_m2) << "the bound is of no use at the optimum";
  }
  EXPECT_GT(feasible_points, 10000);
  EXPECT_GT(ruled_out, 0) << "no combination ruled out: the test does not see that case";
  EXPECT_GT(closest, 0.97) << "no feasible point near the bound: the test would not see a bound a little too high";
}

// Pruning by the bound only leaves out combinations that could not change
// the design: over a spread of panels like a section loop's (and one of its
// 11-case panels), every design is the same, bit for bit, with and without,
// in fewer evaluations.
TEST(StiffenedSizing, BoundPruningLeavesEveryDesignTheSame) {
  std::vector<PanelSpec> panels = random_panels(5, 24);
  panels.push_back(section_loop_panel());
  StiffenedOptions exhaustive;
  exhaustive.bound_pruning = false;
  long with = 0, without = 0;
  for (const PanelSpec& p : panels) {
    const StiffenedDesign a = size_stiffened(p), b = size_stiffened(p, {}, exhaustive);
    with += a.design.evaluations;
    without += b.design.evaluations;
    ASSERT_EQ(a.design.status, b.design.status);
    EXPECT_EQ(a.design.mass_per_area_kg_per_m2, b.design.mass_per_area_kg_per_m2) << p.frame_pitch_m;
    EXPECT_EQ(a.geometry.skin_layup_deg, b.geometry.skin_layup_deg);
    EXPECT_EQ(a.geometry.stiffener_plies, b.geometry.stiffener_plies);
    EXPECT_EQ(a.geometry.web_height_m, b.geometry.web_height_m);
    EXPECT_EQ(a.geometry.spacing_m, b.geometry.spacing_m);
    EXPECT_EQ(a.geometry.flange_width_m, b.geometry.flange_width_m);
    ASSERT_EQ(a.design.reserve_factors.size(), b.design.reserve_factors.size());
    for (std::size_t i = 0; i < a.design.reserve_factors.size(); ++i) {
      EXPECT_EQ(a.design.reserve_factors[i].value, b.design.reserve_factors[i].value);
    }
  }
  EXPECT_LT(with, 0.8 * without) << "the bound leaves almost nothing out";
}

// The search (warm-started loose runs, the lightest refined) against an
// independent reference: every combination of skin and stiffener plies the
// search may take, each optimised from the stiffest corner by a tight
// single-stage COBYLA of its own (1e-4, 400 evaluations) on the public least
// reserve from four starts, its end point brought within the bounds and
// rechecked. The search is within 2 % of the reference's lightest on every
// panel and no heavier on their sum (it is 4.2 % lighter: the reference's
// tight runs stall where the search's refined loose ones do not); it fails
// with loose runs of 5 evaluations (a panel 12 % heavier).
TEST(StiffenedSizing, TheSearchIsWithinTwoPercentOfATightOptimumOfEveryCombination) {
  std::vector<PanelSpec> panels = random_panels(31, 8);
  panels.push_back(section_loop_panel());
  const SizingOptions o;
  const StiffenedOptions so;
  double searched_sum = 0, reference_sum = 0;
  for (const PanelSpec& p : panels) {
    const StiffenedDesign d = size_stiffened(p);
    ASSERT_EQ(d.design.status, SizingStatus::Feasible) << d.design.message;
    const double max_spacing = std::max(so.min_spacing_m * 1.0001, p.width_m);
    double reference = std::numeric_limits<double>::infinity();
    for (int k1 = 1; k1 <= so.max_skin_plies; ++k1) {
      for (int n45 = 0; n45 <= k1; ++n45) {
        for (int k2 = 1; k2 <= so.max_stiffener_plies; ++k2) {
          StiffenedGeometry g;
          for (int i = 0; i < k1; ++i) g.skin_layup_deg.push_back(0.0);
          for (int i = 0; i < n45; ++i) g.skin_layup_deg[i % 2 == 0 ? i / 2 : k1 - 1 - i / 2] = 45.0;
          g.stiffener_plies = k2;
          struct Data {
            const PanelSpec* p;
            StiffenedGeometry* g;
            const SizingOptions* o;
          } data{&p, &g, &o};
          auto at = [](const double* x, Data* dd) {
            dd->g->web_height_m = x[0];
            dd->g->spacing_m = x[1];
            dd->g->flange_width_m = x[2];
          };
          nlopt::opt opt(nlopt::LN_COBYLA, 3);
          opt.set_lower_bounds({so.min_web_height_m, so.min_spacing_m, so.min_flange_width_m});
          opt.set_upper_bounds({so.max_web_height_m, max_spacing, 0.5 * max_spacing});
          opt.set_min_objective(
              [](unsigned, const double* x, double*, void* v) {
                auto* dd = static_cast<Data*>(v);
                StiffenedGeometry at_x = *dd->g;
                at_x.web_height_m = x[0], at_x.spacing_m = x[1], at_x.flange_width_m = x[2];
                return stiffened_mass_per_area(*dd->p, at_x);
              },
              &data);
          opt.add_inequality_constraint(
              [](unsigned, const double* x, double*, void* v) {
                auto* dd = static_cast<Data*>(v);
                StiffenedGeometry at_x = *dd->g;
                at_x.web_height_m = x[0], at_x.spacing_m = x[1], at_x.flange_width_m = x[2];
                try {
                  return 1.0 - stiffened_least_reserve(*dd->p, at_x, *dd->o);
                } catch (const InvalidInput&) {
                  return 1.0;
                }
              },
              &data, 1e-9);
          opt.add_inequality_constraint([](unsigned, const double* x, double*, void*) { return x[2] - 0.5 * x[1]; },
                                        nullptr, 1e-12);
          opt.set_xtol_rel(1e-4);
          opt.set_maxeval(400);
          opt.set_initial_step({0.1 * (so.max_web_height_m - so.min_web_height_m), 0.1 * (max_spacing - so.min_spacing_m),
                                0.05 * max_spacing});
          const std::vector<double> corner = {so.max_web_height_m, so.min_spacing_m, 0.5 * so.min_spacing_m};
          at(corner.data(), &data);
          if (stiffened_least_reserve(p, g, o) < 1) continue;  // nothing of this combination is feasible
          // From the stiffest corner and from points across the web heights
          // at the narrowest spacing: the lightest feasible end point.
          for (const double h : {1.0, 0.75, 0.5, 0.25}) {
            std::vector<double> x = {so.min_web_height_m + h * (so.max_web_height_m - so.min_web_height_m),
                                     so.min_spacing_m, h == 1.0 ? 0.5 * so.min_spacing_m : so.min_flange_width_m};
            double f = 0;
            try {
              opt.optimize(x, f);
            } catch (const std::exception&) {
            }
            x[0] = std::clamp(x[0], so.min_web_height_m, so.max_web_height_m);
            x[1] = std::clamp(x[1], so.min_spacing_m, max_spacing);
            x[2] = std::clamp(x[2], so.min_flange_width_m, 0.5 * x[1]);  // COBYLA may end a hair outside
            at(x.data(), &data);
            if (stiffened_least_reserve(p, g, o) < 1) continue;
            reference = std::min(reference, stiffened_mass_per_area(p, g));
          }
        }
      }
    }
    ASSERT_TRUE(std::isfinite(reference)) << p.id;
    EXPECT_LT(d.design.mass_per_area_kg_per_m2, 1.02 * reference) << p.id << " at pitch " << p.frame_pitch_m;
    searched_sum += d.design.mass_per_area_kg_per_m2;
    reference_sum += reference;
  }
  EXPECT_LE(searched_sum, reference_sum);
  std::printf("searched %.6f kg/m2 against the reference's %.6f (%+.3f %%)\n", searched_sum, reference_sum,
              100 * (searched_sum / reference_sum - 1));
}

// governing_cases against the full analysis: over clouds of cases (with
// repeats, cases on one line through the unloaded state, both signs), every
// constraint's least reserve factor over the governing cases is its least
// over all, for both concepts and many geometries.
TEST(GoverningCases, EveryConstraintsLeastReserveIsTheSameAsOverAllCases) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  int reduced = 0, total = 0, checks = 0;
  for (int trial = 0; trial < 60; ++trial) {
    PanelSpec p = sandwich_panel(0, 0, 0.3 + 2.5 * unit(rng));
    p.load_cases.clear();
    const double nx = 20e3 + 130e3 * unit(rng), nxy = 5e3 + 50e3 * unit(rng);
    const int n = 3 + trial % 20;
    for (int i = 0; i < n; ++i) {
      LoadCase c{"case " + std::to_string(i), nx * u(rng), 0, nxy * u(rng)};
      if (i % 5 == 4) c = {c.name, 0.5 * p.load_cases[0].nx_N_per_m, 0, 0.5 * p.load_cases[0].nxy_N_per_m};  // on a ray
      if (i % 7 == 6) c = {c.name, p.load_cases[1].nx_N_per_m, 0, p.load_cases[1].nxy_N_per_m};  // a repeat
      if (trial % 3 == 0) c.nx_N_per_m = -std::abs(c.nx_N_per_m);  // compression only
      p.load_cases.push_back(c);
    }
    PanelSpec q = p;
    q.load_cases = governing_cases(p);
    total += n;
    reduced += static_cast<int>(q.load_cases.size());
    ASSERT_GE(q.load_cases.size(), 1u);
    auto compare = [&](const std::vector<ReserveFactor>& all, const std::vector<ReserveFactor>& some, const std::string& what) {
      ASSERT_EQ(all.size(), some.size());
      for (std::size_t k = 0; k < all.size(); ++k) {
        EXPECT_NEAR(some[k].value, all[k].value, 1e-12 * std::max(1.0, std::abs(all[k].value)))
            << what << ", " << all[k].constraint << ", trial " << trial;
        ++checks;
      }
    };
    for (int k = 1; k <= 4; ++k) {
      for (double tc : {3e-3, 12e-3, 40e-3}) {
        const std::vector<double> layup(k, k % 2 ? 0.0 : 45.0);
        compare(sandwich_reserve_factors(p, layup, tc, {}), sandwich_reserve_factors(q, layup, tc, {}), "sandwich");
      }
    }
    for (int v = 0; v < 12; ++v) {
      StiffenedGeometry g;
      g.skin_layup_deg = std::vector<double>(1 + v % 4, v % 3 ? 45.0 : 0.0);
      g.stiffener_plies = 1 + v % 6;
      g.web_height_m = 5e-3 + 55e-3 * unit(rng);
      g.spacing_m = 0.06 + 0.3 * unit(rng);
      g.flange_width_m = 0.01 + (0.5 * g.spacing_m - 0.01) * unit(rng);
      compare(stiffened_reserve_factors(p, g, {}), stiffened_reserve_factors(q, g, {}), "stiffened");
    }
  }
  EXPECT_GT(checks, 5000);
  EXPECT_LT(reduced, total) << "no case of any cloud was left out";
}

TEST(GoverningCases, KeepsTheHullsCornersAndEveryCaseWhereTheCriterionIsNotConvex) {
  PanelSpec p = sandwich_panel(0, 0, 1.0);
  p.load_cases = {{"a", -100e3, 0, 20e3}, {"b", 50e3, 0, 20e3}, {"c", -100e3, 0, -20e3}, {"d", 50e3, 0, -20e3},
                  {"inside", -10e3, 0, 5e3}, {"half of a", -50e3, 0, 10e3}, {"on edge ab", 0, 0, 20e3}};
  std::vector<std::string> names;
  for (const auto& c : governing_cases(p)) names.push_back(c.name);
  // The corners; a case on an edge is kept too (it may tie), one inside is not.
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b", "c", "d", "on edge ab"}));
  PanelSpec q = p;
  q.ply.xc_Pa = 0.8 * q.ply.xt_Pa;  // Tsai-Hill with xt != xc is not convex: nothing may be left out
  EXPECT_EQ(governing_cases(q).size(), p.load_cases.size());
  q = p;
  q.load_cases[4].ny_N_per_m = 1e3;  // transverse loads: not the (Nx, Nxy) plane
  EXPECT_EQ(governing_cases(q).size(), p.load_cases.size());
}

}  // namespace
}  // namespace flexmdo::panel

namespace flexmdo::panel {
namespace {

// The equivalent panel must be physical for the shell model (positive
// moduli and densities) whatever the design: thin facings (a 1 mm skin would
// need a negative core) and the stiffened concept (transverse D of the skin
// alone). A stays exact in both.
TEST(EquivalentPanel, ModuliArePositiveAndMembraneExact) {
  auto check = [](const PanelDesign& d, const Eigen::Matrix3d& a_design) {
    const auto& e = d.equivalent;
    for (double v : {e.skin_e1_Pa, e.skin_e2_Pa, e.skin_g12_Pa, e.core_e1_Pa, e.core_e2_Pa, e.core_g12_Pa,
                     e.skin_density_kg_per_m3, e.core_density_kg_per_m3, e.skin_thickness_m, e.core_thickness_m}) {
      EXPECT_TRUE(std::isfinite(v) && v > 0) << d.id << ": " << v;
    }
    EXPECT_LE(e.skin_thickness_m, 1e-3 + 1e-15);
    EXPECT_LT((abd_of(e).a - a_design).norm(), 1e-9 * a_design.norm()) << d.id;
  };
  for (double nx : {-20e3, -60e3, -150e3}) {
    PanelSpec p = sandwich_panel(nx, 5e3, 2.0);
    p.id = "sandwich " + std::to_string(nx);
    const PanelDesign d = size_sandwich(p);
    ASSERT_EQ(d.status, SizingStatus::Feasible) << d.message;
    check(d, 2 * abd(make_laminate(p.ply, d.facing_layup_deg)).a);
  }
  PanelSpec p = sandwich_panel(-80e3, 20e3, 1.0);
  p.id = "stiffened";
  const StiffenedDesign s = size_stiffened(p);
  ASSERT_EQ(s.design.status, SizingStatus::Feasible) << s.design.message;
  const auto& e = s.design.equivalent;
  for (double v : {e.skin_e1_Pa, e.skin_e2_Pa, e.skin_g12_Pa, e.core_e1_Pa, e.core_e2_Pa, e.core_g12_Pa}) {
    EXPECT_TRUE(std::isfinite(v) && v > 0) << "stiffened: " << v;
  }
}

// The skin of the equivalent panel is the first of the 10 % thinning steps
// from the requested thickness at which both Qs and Qc are positive definite
// (Qc's least eigenvalue at least 1e-6 of Qs's largest), by eigenvalues
// alone: the oracle of equivalent_of's shortcut on the diagonals.
TEST(EquivalentPanel, TheSkinIsTheFirstThinningStepWithDefiniteSkinAndCore) {
  // Whether thickness ts of a panel of height h reproduces A and D with
  // definite Qs and Qc, without the transverse clamp.
  auto definite_at = [](const Abd& s, double h, double ts) {
    const double tc = h - 2 * ts;
    const double alpha = 2.0 / 3.0 * (std::pow(tc / 2 + ts, 3) - std::pow(tc / 2, 3));
    const double beta = tc * tc * tc / 12.0;
    const double det = 2 * ts * beta - tc * alpha;
    const Eigen::Matrix3d qs = (beta * s.a - tc * s.d) / det, qc = (2 * ts * s.d - alpha * s.a) / det;
    const Eigen::Vector3d ls = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(qs).eigenvalues();
    const Eigen::Vector3d lc = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(qc).eigenvalues();
    return ls.minCoeff() >= 0 && lc.minCoeff() >= 1e-6 * ls.maxCoeff();
  };
  // The A and D of sandwich designs (their own facings' bending included),
  // each asked for skins of 0.05 to 3 mm: from no thinning to tens of steps.
  std::vector<std::pair<Abd, double>> panels;  // stiffness, height
  for (const PanelSpec& p : random_panels(12, 23)) {
    const PanelDesign d = size_sandwich(p);
    if (d.status != SizingStatus::Feasible) continue;
    panels.emplace_back(abd_of(d.equivalent), d.height_m);
  }
  ASSERT_GE(panels.size(), 10u);
  std::map<int, int> steps_seen;
  for (const auto& [s, h] : panels) {
    for (double requested : {0.05e-3, 0.2e-3, 0.5e-3, 1e-3, 3e-3}) {
      if (!(h > 2 * requested)) continue;
      const EquivalentPanel e = equivalent_of(s, 10.0, 0.5, h, requested, 1e7);
      const double ts = e.skin_thickness_m;
      const int steps = static_cast<int>(std::lround(std::log(ts / requested) / std::log(0.9)));
      ASSERT_NEAR(ts, requested * std::pow(0.9, steps), 1e-9 * requested);
      ASSERT_TRUE(definite_at(s, h, ts)) << "the skin of " << ts << " m leaves Qs or Qc indefinite";
      for (int k = 0; k < steps; ++k) {
        EXPECT_FALSE(definite_at(s, h, requested * std::pow(0.9, k)))
            << "step " << k << " of " << steps << " was definite already (requested " << requested << " m)";
      }
      steps_seen[std::min(steps, 20)]++;
    }
  }
  EXPECT_GE(steps_seen[0], 5) << "no panel kept its requested skin";
  int between = 0;
  for (const auto& [k, n] : steps_seen) between += (k > 0 && k < 20) ? n : 0;
  EXPECT_GE(between, 20) << "too few panels whose skin thinned by 1 to 19 steps";
}

// The threads kept from batch to batch: every item of a job done exactly
// once whatever the thread count, the threads reused (not one more per
// job), and a job never held behind another one running at the same time.
TEST(ThreadPool, EveryItemOnceThreadsReusedAndNoJobWaitsForAnother) {
  for (int threads = 1; threads <= 6; ++threads) {
    for (int rep = 0; rep < 50; ++rep) {
      const std::size_t n = static_cast<std::size_t>(rep % 9);  // 0 to 8 items, fewer than the threads too
      std::vector<std::atomic<int>> done(n);
      std::atomic<std::size_t> next{0};
      parallel_run(threads, [&] {
        for (std::size_t k = next++; k < n; k = next++) done[k]++;
      });
      for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(done[k].load(), 1) << threads << " threads, item " << k;
    }
  }
  EXPECT_LE(pool_threads(), 5u) << "the pool did not reuse its threads";
  // A job of two calls that each hold for 1.5 s; a second job started
  // while it runs returns, its own items done, before the first ends.
  std::atomic<bool> long_done{false}, short_returned_first{false};
  std::thread long_job([&] {
    parallel_run(2, [] { std::this_thread::sleep_for(std::chrono::milliseconds(1500)); });
    long_done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::atomic<int> items{0};
  std::atomic<int> next{0};
  parallel_run(2, [&] {
    for (int k = next++; k < 1000; k = next++) items++;
  });
  short_returned_first = !long_done;
  long_job.join();
  EXPECT_EQ(items.load(), 1000);
  EXPECT_TRUE(short_returned_first) << "a short job waited for a long one";
  EXPECT_THROW(parallel_run(0, [] {}), InvalidInput);
}

// A batch on several threads, its costliest panels first (by what each id
// took when last sized), gives the one-thread designs bit for bit, each at
// its own spec's place in the batch; a failing panel is rethrown.
TEST(BatchSizer, ThreadsInCostOrderGiveTheOneThreadDesignsInTheBatchsOrder) {
  std::vector<PanelSpec> specs = random_panels(31, 9);
  for (std::size_t i = 0; i < specs.size(); ++i) specs[i].id = "P" + std::to_string(i + 1);
  const PanelBatchSizer one = batch_sizer(domain::PanelConcept::Stiffened, 1.5, 1);
  const PanelBatchSizer three = batch_sizer(domain::PanelConcept::Stiffened, 1.5, 3);
  auto expect_same = [](const std::vector<domain::SizedPanel>& a, const std::vector<domain::SizedPanel>& b,
                        const std::vector<PanelSpec>& order) {
    ASSERT_EQ(a.size(), order.size());
    ASSERT_EQ(b.size(), order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      EXPECT_EQ(a[i].design.id, order[i].id);
      EXPECT_EQ(b[i].design.id, order[i].id);
      EXPECT_EQ(a[i].design.mass_per_area_kg_per_m2, b[i].design.mass_per_area_kg_per_m2) << order[i].id;
      EXPECT_EQ(a[i].design.evaluations, b[i].design.evaluations) << order[i].id;
      EXPECT_EQ(a[i].geometry.spacing_m, b[i].geometry.spacing_m) << order[i].id;
      EXPECT_EQ(a[i].geometry.web_height_m, b[i].geometry.web_height_m) << order[i].id;
      EXPECT_EQ(a[i].geometry.skin_layup_deg, b[i].geometry.skin_layup_deg) << order[i].id;
      ASSERT_EQ(a[i].design.reserve_factors.size(), b[i].design.reserve_factors.size());
      for (std::size_t k = 0; k < a[i].design.reserve_factors.size(); ++k) {
        EXPECT_EQ(a[i].design.reserve_factors[k].value, b[i].design.reserve_factors[k].value) << order[i].id;
      }
    }
  };
  // First call: no cost known yet (the batch's order); second: the costs
  // known, the batch reversed.
  expect_same(one(specs), three(specs), specs);
  std::reverse(specs.begin(), specs.end());
  const auto reversed = three(specs);
  expect_same(one(specs), reversed, specs);
  int least = reversed.front().design.evaluations, most = least;
  for (const auto& d : reversed) {
    least = std::min(least, d.design.evaluations);
    most = std::max(most, d.design.evaluations);
  }
  EXPECT_GT(most, 2 * least) << "panels of one cost: the order is not exercised";
  specs[4].width_m = -1;
  try {
    three(specs);
    FAIL() << "a panel of negative width was sized";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("width_m"), std::string::npos) << e.what();
  }
}

// size_panels, what a panel-sizer worker of several threads runs per
// request: each spec's design at its spec's position whatever the order the
// threads take them in and whatever the concept of each; a failing panel
// is reported by its position (the lowest when several fail) with the
// other panels sized all the same; bad options are refused.
TEST(SizePanels, ThreadsInAnyOrderGiveEachSpecItsOwnConceptsOneThreadDesign) {
  std::vector<PanelSpec> specs = random_panels(47, 8);
  std::vector<PanelConcept> concepts;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    specs[i].id = "Q" + std::to_string(i + 1);
    concepts.push_back(i % 3 == 1 ? PanelConcept::Sandwich : PanelConcept::Stiffened);
  }
  BatchOptions serial;
  const BatchResult one = size_panels(specs, concepts, serial);
  ASSERT_FALSE(one.failure);
  BatchOptions threaded;
  threaded.threads = 3;
  threaded.order = {7, 0, 5, 2, 6, 1, 4, 3};
  const BatchResult three = size_panels(specs, concepts, threaded);
  ASSERT_FALSE(three.failure);
  ASSERT_EQ(three.sized.size(), specs.size());
  ASSERT_EQ(three.solve_time_s.size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto& a = one.sized[i];
    const auto& b = three.sized[i];
    EXPECT_EQ(b.design.id, specs[i].id);
    EXPECT_EQ(b.stiffened, concepts[i] == PanelConcept::Stiffened) << specs[i].id;
    // The independent reference: the concept's own sizer called directly.
    const double direct = concepts[i] == PanelConcept::Stiffened ? size_stiffened(specs[i]).design.mass_per_area_kg_per_m2
                                                                  : size_sandwich(specs[i]).mass_per_area_kg_per_m2;
    EXPECT_EQ(b.design.mass_per_area_kg_per_m2, direct) << specs[i].id;
    EXPECT_EQ(a.design.mass_per_area_kg_per_m2, b.design.mass_per_area_kg_per_m2) << specs[i].id;
    EXPECT_EQ(a.design.evaluations, b.design.evaluations) << specs[i].id;
    EXPECT_EQ(a.geometry.spacing_m, b.geometry.spacing_m) << specs[i].id;
    EXPECT_EQ(a.design.facing_layup_deg, b.design.facing_layup_deg) << specs[i].id;
    EXPECT_GT(three.solve_time_s[i], 0.0) << specs[i].id;
  }

  // Panels 6 and 3 (positions 5 and 2) fail; 3 is reported, the rest are sized.
  specs[5].width_m = -1;
  specs[2].load_cases[0].nx_N_per_m = std::nan("");
  const BatchResult failing = size_panels(specs, concepts, threaded);
  ASSERT_TRUE(failing.failure);
  EXPECT_EQ(failing.failed, 2u);
  try {
    std::rethrow_exception(failing.failure);
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("Q3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nx_N_per_m"), std::string::npos) << e.what();
  }
  for (std::size_t i : {0u, 1u, 3u, 4u, 6u, 7u}) {
    EXPECT_EQ(failing.sized[i].design.mass_per_area_kg_per_m2, one.sized[i].design.mass_per_area_kg_per_m2) << i;
  }

  BatchOptions bad = threaded;
  bad.order = {0, 1, 2, 3, 4, 5, 6, 6};
  EXPECT_THROW(size_panels(specs, concepts, bad), InvalidInput);
  bad.order = {0, 1, 2};
  EXPECT_THROW(size_panels(specs, concepts, bad), InvalidInput);
  bad = threaded;
  bad.threads = 0;
  EXPECT_THROW(size_panels(specs, concepts, bad), InvalidInput);
  EXPECT_THROW(size_panels(specs, std::vector<PanelConcept>(3, PanelConcept::Sandwich), serial), InvalidInput);
}

}  // namespace
}  // namespace flexmdo::panel
