// The frame-pitch loop: the optimiser against brute force on an analytic
// mass model, the loop's invariants (lengths sum to Lf, no sliver shorter
// than Lmin, a lower Lmax never gives fewer sections), infeasible sections
// reported with their cause, bad input, the Shanley frame against the worked
// number of the physics notes, and a real sandwich loop whose panels are all
// feasible and whose load distribution matches the designed stiffnesses.
#include "flexmdo/panel/batch.hpp"
#include "flexmdo/section/section_sizing.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/hull.hpp"

#include <gtest/gtest.h>

#include <set>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace flexmdo::section {
namespace {

domain::PlyMaterial fabric() {
  return {"carbon fabric", 45e9, 45e9, 4e9, 0.03, 1561, 0.25e-3, 600e6, 600e6, 600e6, 600e6, 90e6};
}
domain::CoreMaterial foam() { return {"foam", 75e6, 24e6, 52, 1.0e6, 0.8e6}; }

FuselageOutline outline(double length = 7.1, double end_radius = 0.5) {
  FuselageOutline o;
  o.length_m = length;
  o.profile_station_m = {0, length};
  o.half_width_m = {0.8, end_radius};
  o.half_height_m = {0.8, end_radius};
  return o;
}

/// Root loads falling linearly to zero at the end (a tail load), 1 g and a gust.
LoadTable cantilever_loads(double length, double moment_root) {
  LoadTable t;
  t.source = "test";
  for (int i = 0; i <= 10; ++i) t.station_m.push_back(length * i / 10);
  for (double factor : {1.0, 2.2, -0.4}) {
    LoadCaseTable c;
    c.name = factor == 1.0 ? "1g" : factor > 0 ? "gust up" : "gust down";
    for (double x : t.station_m) {
      InternalLoads l;
      l.my_N_m = factor * moment_root * (1 - x / length);
      l.fz_N = -factor * moment_root / length;
      c.at_station.push_back(l);
    }
    t.cases.push_back(c);
  }
  return t;
}

SectionOptions options() {
  SectionOptions o;
  o.ply = fabric();
  o.core = foam();
  o.frame.model = FrameModel::None;
  return o;
}

domain::EquivalentPanel some_equivalent() {
  domain::EquivalentPanel e;
  e.skin_thickness_m = 1e-3;
  e.core_thickness_m = 10e-3;
  e.skin_e1_Pa = e.skin_e2_Pa = 40e9;
  e.skin_g12_Pa = 4e9;
  e.skin_nu12 = 0.05;
  e.core_e1_Pa = e.core_e2_Pa = 1e6;
  e.core_g12_Pa = 4e5;
  e.core_nu12 = 0.2;
  return e;
}

/// Analytic panels: mass per length m0 f(Ls), f flat to a knee then
/// quadratic (buckling taking over), feasible up to `infeasible_above`.
PanelBatchSizer analytic_sizer(double m0, double knee, double curvature, double infeasible_above, long* calls = nullptr) {
  return [=](const std::vector<domain::PanelSpec>& specs) {
    if (calls) ++*calls;
    std::vector<SizedPanel> out;
    for (const auto& s : specs) {
      SizedPanel p;
      p.design.id = s.id;
      const double l = s.frame_pitch_m;
      if (l > infeasible_above) {
        p.design.status = domain::SizingStatus::Infeasible;
        p.design.message = "panel '" + s.id + "' cannot be carried; best: panel_buckling (RF 0.7)";
        p.design.limiting = "panel_buckling";
      } else {
        p.design.status = domain::SizingStatus::Feasible;
        const double excess = std::max(0.0, l - knee);
        p.design.mass_per_length_kg_per_m = m0 * (1 + curvature * excess * excess);
        p.design.mass_per_area_kg_per_m2 = p.design.mass_per_length_kg_per_m / s.width_m;
        p.design.reserve_factors = {{"tsai_hill", 1.0 + excess, "1g"}};
      }
      p.design.equivalent = some_equivalent();
      out.push_back(p);
    }
    return out;
  };
}

TEST(SectionLoop, PlateauIsLeftTowardsTheLongestPitch) {
  // No frames: the mass per length is flat up to the knee (1.5 m) and rises
  // after; the paper's choice is the longest pitch of least mass, the knee.
  const auto r = size_sections(outline(), cantilever_loads(7.1, 1e5), options(), analytic_sizer(1.0, 1.5, 10, 1e9));
  ASSERT_TRUE(r.feasible) << r.message;
  const double tie = std::sqrt(options().tie_tolerance / 10);  // where f exceeds 1 + tie
  EXPECT_NEAR(r.sections[0].frame_pitch_m, 1.5 + tie / 2, tie / 2 + 2 * options().pitch_tolerance_m);
}

TEST(SectionLoop, APreferredPitchIsKeptOnlyWithinTheTieTolerance) {
  // Prismatic, no frames: the mass per length is exactly flat up to the knee.
  SectionOptions o = options();
  o.preferred_frame_pitch_m = {1.2, 1.2};
  const auto kept = size_sections(outline(7.1, 0.8), cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 1.5, 10, 1e9));
  ASSERT_TRUE(kept.feasible) << kept.message;
  EXPECT_DOUBLE_EQ(kept.sections[0].frame_pitch_m, 1.2);
  EXPECT_TRUE(kept.sections[0].kept_preferred_pitch);
  EXPECT_DOUBLE_EQ(kept.sections[1].frame_pitch_m, 1.2);
  // Past the knee the preferred pitch weighs 10 x 0.5^2 = 2.5 times more: the optimum wins.
  o.preferred_frame_pitch_m = {2.0};
  const auto moved = size_sections(outline(7.1, 0.8), cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 1.5, 10, 1e9));
  EXPECT_FALSE(moved.sections[0].kept_preferred_pitch);
  EXPECT_NEAR(moved.sections[0].frame_pitch_m, 1.5, 0.02);
  // A 3 % tolerance keeps 1.55 m (1 + 10 x 0.05^2 = 1.025 of the least), 1 % does not.
  o.preferred_frame_pitch_m = {1.55};
  o.preferred_pitch_tolerance = 0.03;
  EXPECT_DOUBLE_EQ(
      size_sections(outline(7.1, 0.8), cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 1.5, 10, 1e9)).sections[0].frame_pitch_m,
      1.55);
  o.preferred_pitch_tolerance = 0.01;
  EXPECT_FALSE(size_sections(outline(7.1, 0.8), cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 1.5, 10, 1e9))
                   .sections[0]
                   .kept_preferred_pitch);
  o.preferred_frame_pitch_m = {-1};
  EXPECT_THROW(validate(o), InvalidInput);
  o.preferred_frame_pitch_m = {};
  o.preferred_pitch_tolerance = 0.1;
  EXPECT_THROW(validate(o), InvalidInput);
}

// keep_preferred_layout: each section that starts where the preferred
// layout put it takes its pitch without a search (one pitch evaluated, a
// batch per stiffness step), even past the knee where a search would move
// it; a preferred pitch that cannot carry the loads is searched, and so is
// every section after it (they no longer start where the layout put them).
TEST(SectionLoop, AKeptLayoutTakesThePreferredPitchesWithoutASearch) {
  SectionOptions o = options();
  o.preferred_frame_pitch_m = {1.6, 1.2, 1.0, 2.3, 1.0};  // 7.1 m
  o.keep_preferred_layout = true;
  long calls = 0;
  const auto kept = size_sections(outline(7.1, 0.8), cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 1.5, 10, 1e9, &calls));
  ASSERT_TRUE(kept.feasible) << kept.message;
  ASSERT_EQ(kept.sections.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(kept.sections[i].frame_pitch_m, o.preferred_frame_pitch_m[i]) << "section " << i + 1;
    EXPECT_FALSE(kept.sections[i].pitch_searched) << "section " << i + 1;
    EXPECT_TRUE(kept.sections[i].kept_preferred_pitch);
    EXPECT_EQ(kept.sections[i].pitch_evaluations, kept.sections[i].stiffness_iterations) << "one pitch a stiffness step";
  }
  EXPECT_EQ(kept.batches, calls);
  // Searched, the first section leaves 1.6 m (1.1 times heavier per length) for the knee.
  o.keep_preferred_layout = false;
  long searched_calls = 0;
  const auto searched =
      size_sections(outline(7.1, 0.8), cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 1.5, 10, 1e9, &searched_calls));
  EXPECT_TRUE(searched.sections[0].pitch_searched);
  EXPECT_NEAR(searched.sections[0].frame_pitch_m, 1.5, 0.02);
  EXPECT_GT(searched_calls, 3 * calls);
  // 2.3 m (section 4) cannot be carried (infeasible above 2 m): searched,
  // and the sections after it (they no longer start where the layout put them).
  o.keep_preferred_layout = true;
  const auto broken = size_sections(outline(7.1, 0.8), cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 1.5, 10, 2.0));
  ASSERT_TRUE(broken.feasible) << broken.message;
  for (std::size_t i = 0; i < 3; ++i) EXPECT_FALSE(broken.sections[i].pitch_searched) << "section " << i + 1;
  EXPECT_TRUE(broken.sections[3].pitch_searched);
  EXPECT_LE(broken.sections[3].frame_pitch_m, 2.0);
  for (std::size_t i = 4; i < broken.sections.size(); ++i) EXPECT_TRUE(broken.sections[i].pitch_searched);
}

// load_table_change: 0 for the same loads; a change of 1 % of every load,
// 1 %; a change of 3 % of the tail's small moments counts against 5 % of the
// root's, not against their own size.
TEST(LoadTables, ChangeIsTheLargestRelativeChangeOfTheDesignLoadsAlongTheLength) {
  const LoadTable before = cantilever_loads(7.1, 1e5);
  EXPECT_EQ(load_table_change(before, before), 0.0);
  LoadTable after = before;
  for (auto& c : after.cases) {
    for (auto& l : c.at_station) l = InternalLoads::from(1.01 * l.vector());
  }
  EXPECT_NEAR(load_table_change(before, after), 0.01 / 1.01, 1e-12);
  after = before;
  for (auto& c : after.cases) c.at_station[9].my_N_m *= 1.03;  // 0.9 of the length: 22 kN m of the root's 220
  const double tail = 2.2e5 * 0.1, root = 2.2e5;
  EXPECT_NEAR(load_table_change(before, after), 0.03 * tail / std::max(1.03 * tail, 0.05 * root), 1e-12);
  // On other stations: interpolated.
  LoadTable coarse = before;
  coarse.station_m = {0, 7.1};
  for (auto& c : coarse.cases) c.at_station = {c.at_station.front(), c.at_station.back()};
  EXPECT_LT(load_table_change(before, coarse), 1e-12);
}

TEST(SectionLoop, OptimumWithFramesMatchesBruteForce) {
  // Fixed frames: w(L) = 12 m0 f(L) + F / L has an interior minimum.
  SectionOptions o = options();
  o.frame.model = FrameModel::FixedMass;
  o.frame.fixed_mass_kg = 6;
  o.max_frame_pitch_m = 4;
  const double m0 = 1.0, knee = 0.8, c = 0.5;
  // A prismatic outline: the panel mass per length is 12 m0 f(L) exactly.
  const auto r = size_sections(outline(7.1, 0.8), cantilever_loads(7.1, 1e5), o, analytic_sizer(m0, knee, c, 1e9));
  ASSERT_TRUE(r.feasible) << r.message;
  double best = 1e300, best_l = 0;
  for (int i = 0; i <= 200000; ++i) {
    const double l = 0.1 + (4 - 0.1) * i / 200000.0;
    const double e = std::max(0.0, l - knee);
    const double w = 12 * m0 * (1 + c * e * e) + 6 / l;
    if (w < best) best = w, best_l = l;
  }
  const auto& s = r.sections[0];
  EXPECT_NEAR(s.mass_per_length_kg_per_m, best, 2e-3 * best) << "brute force Ls " << best_l << ", found " << s.frame_pitch_m;
  EXPECT_NEAR(s.frame_pitch_m, best_l, 0.05);
  EXPECT_NEAR(s.mass_kg, s.mass_per_length_kg_per_m * s.frame_pitch_m, 1e-9 * s.mass_kg);
}

TEST(SectionLoop, PanelsWeighTheirTaperingArea) {
  // Sized for the root loads, but a panel of a tapering section weighs its
  // own trapezoid: mean width over the section (linear taper: exact).
  SectionOptions o = options();
  o.max_frame_pitch_m = 2.0;
  const auto fo = outline(7.1, 0.4);
  const auto r = size_sections(fo, cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 10, 0, 1e9));
  ASSERT_TRUE(r.feasible) << r.message;
  const double sin_half = std::sin(M_PI / 12);
  for (const auto& s : r.sections) {
    const double x0 = s.start_station_m, x1 = x0 + s.frame_pitch_m;
    const double r0 = 0.8 + (0.4 - 0.8) * x0 / 7.1, r1 = 0.8 + (0.4 - 0.8) * x1 / 7.1;
    // m0 per root width on each of 12 panels of width 2 r sin(pi/12).
    const double expected = 12 * (1.0 / (2 * r0 * sin_half)) * (r0 + r1) * sin_half;
    EXPECT_NEAR(s.panel_mass_per_length_kg_per_m, expected, 1e-12 * expected) << "section " << s.index;
    EXPECT_LT(s.panel_mass_per_length_kg_per_m, 12.0);
  }
}

TEST(SectionLoop, LengthsSumToLfWithoutSlivers) {
  for (double lf : {7.1, 3.05, 0.15, 1.55}) {
    SCOPED_TRACE("Lf " + std::to_string(lf));
    const auto r = size_sections(outline(lf), cantilever_loads(lf, 1e5), options(), analytic_sizer(1.0, 1.5, 10, 1e9));
    ASSERT_TRUE(r.feasible) << r.message;
    double sum = 0;
    for (const auto& s : r.sections) {
      EXPECT_GE(s.frame_pitch_m, options().min_frame_pitch_m - 1e-12);
      EXPECT_NEAR(s.start_station_m, sum, 1e-12);
      sum += s.frame_pitch_m;
    }
    EXPECT_NEAR(sum, lf, 1e-12);
    EXPECT_DOUBLE_EQ(r.covered_length_m, lf);
  }
}

TEST(SectionLoop, LowerLmaxNeverGivesFewerSections) {
  std::size_t previous = 0;
  for (double lmax : {0.0, 3.0, 2.0, 1.2, 0.7, 0.3}) {
    SectionOptions o = options();
    o.max_frame_pitch_m = lmax;
    const auto r = size_sections(outline(), cantilever_loads(7.1, 1e5), o, analytic_sizer(1.0, 1.5, 10, 1e9));
    ASSERT_TRUE(r.feasible);
    EXPECT_GE(r.sections.size(), previous) << "Lmax " << lmax;
    for (const auto& s : r.sections) {
      if (lmax > 0) {
        EXPECT_LE(s.frame_pitch_m, lmax + 1e-12);
      }
    }
    previous = r.sections.size();
  }
}

TEST(SectionLoop, SectionInfeasibleAtLminIsReportedWithItsCause) {
  const auto r = size_sections(outline(), cantilever_loads(7.1, 1e5), options(), analytic_sizer(1.0, 1.5, 10, 0.05));
  EXPECT_FALSE(r.feasible);
  ASSERT_EQ(r.sections.size(), 1u);
  EXPECT_FALSE(r.sections[0].feasible);
  EXPECT_NE(r.message.find("section 1"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("panel 1"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("panel_buckling"), std::string::npos) << r.message;
  EXPECT_DOUBLE_EQ(r.total_mass_kg, 0);
}

TEST(SectionLoop, PitchesBeyondTheFeasibleRangeAreNeverChosen) {
  // Feasible only up to 0.9 m although lighter beyond: every section <= 0.9 m.
  const auto r = size_sections(outline(), cantilever_loads(7.1, 1e5), options(), analytic_sizer(1.0, 5, 1, 0.9));
  ASSERT_TRUE(r.feasible) << r.message;
  for (const auto& s : r.sections) EXPECT_LE(s.frame_pitch_m, 0.9);
  EXPECT_GE(r.sections.size(), 8u);
}

TEST(SectionLoop, BadInputIsNamed) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto sizer = analytic_sizer(1.0, 1.5, 10, 1e9);
  SectionOptions o = options();
  o.min_frame_pitch_m = 2.5;
  o.max_frame_pitch_m = 2.0;
  EXPECT_NE(message([&] { size_sections(outline(), cantilever_loads(7.1, 1e5), o, sizer); }).find("exceeds max_frame_pitch_m"),
            std::string::npos);
  o = options();
  o.min_frame_pitch_m = 0.5;
  EXPECT_NE(message([&] { size_sections(outline(0.3), cantilever_loads(0.3, 1e5), o, sizer); }).find("shorter than min_frame_pitch_m"),
            std::string::npos);
  EXPECT_NE(message([&] { size_sections(outline(), cantilever_loads(5.0, 1e5), options(), sizer); }).find("another case"),
            std::string::npos);
  auto nan_loads = cantilever_loads(7.1, 1e5);
  nan_loads.cases[1].at_station[3].my_N_m = std::nan("");
  const std::string nan_message = message([&] { size_sections(outline(), nan_loads, options(), sizer); });
  EXPECT_NE(nan_message.find("'gust up' at station 2.13 m: bending_moment_y_N_m = NaN"), std::string::npos) << nan_message;
  auto bad_outline = outline();
  bad_outline.half_width_m[1] = -1;
  EXPECT_NE(message([&] { size_sections(bad_outline, cantilever_loads(7.1, 1e5), options(), sizer); }).find("half_width_m[1]"),
            std::string::npos);
  // A sizer that fails: the error says which section it was working on.
  const PanelBatchSizer broken = [](const std::vector<domain::PanelSpec>&) -> std::vector<SizedPanel> {
    throw std::runtime_error("no panel-sizer answered within 5 s");
  };
  try {
    size_sections(outline(), cantilever_loads(7.1, 1e5), options(), broken);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("section 1 at station 0 m: the panel sizer failed: no panel-sizer"), std::string::npos)
        << e.what();
  }
}

TEST(SectionLoop, LoadsAreInterpolatedLinearly) {
  const auto t = cantilever_loads(7.1, 1e5);
  const auto at = loads_at(t, 1.0);
  ASSERT_EQ(at.size(), 3u);
  EXPECT_NEAR(at[1].loads.my_N_m, 2.2e5 * (1 - 1.0 / 7.1), 1e-6);
  EXPECT_EQ(at[2].name, "gust down");
}

TEST(SectionLoop, MergedLoadTablesInterpolateEveryCaseAsItsOwnTable) {
  // Two tables on different stations (11 and 8, three in common), with a
  // kinked moment line in the second: the merged table has the union of the
  // stations, every case of both under its own or suffixed name, and at any
  // station each case's loads are what its own table gives.
  const LoadTable a = cantilever_loads(7.1, 1e5);
  LoadTable b;
  b.source = "the loads of iteration 4";
  for (double x : {0.0, 0.5, 1.3, 2.0, 3.55, 4.9, 6.0, 7.1}) b.station_m.push_back(x);
  for (const char* name : {"1g", "max My"}) {
    LoadCaseTable c;
    c.name = name;
    for (double x : b.station_m) {
      InternalLoads l;
      l.my_N_m = (name[0] == '1' ? 1.0 : 1.7) * 9e4 * (1 - x / 7.1) * (1 - x / 7.1);
      l.fz_N = 4e4 * (1 - x / 7.1) + (x > 3 ? 1e3 : 0.0);
      l.mx_N_m = 1e-9 * x;
      c.at_station.push_back(l);
    }
    b.cases.push_back(c);
  }
  const LoadTable m = merge_load_tables(a, b);
  EXPECT_NO_THROW(validate(m, 7.1));
  EXPECT_EQ(m.station_m.size(), 11u + 8u - 3u);
  ASSERT_EQ(m.cases.size(), 5u);
  EXPECT_EQ(m.cases[0].name, "1g");
  EXPECT_EQ(m.cases[3].name, "1g (the loads of iteration 4)");
  EXPECT_EQ(m.cases[4].name, "max My (the loads of iteration 4)");
  for (int k = 0; k <= 200; ++k) {
    const double x = 7.1 * k / 200;
    const auto merged = loads_at(m, x), own_a = loads_at(a, x), own_b = loads_at(b, x);
    for (std::size_t c = 0; c < 5; ++c) {
      const auto& own = c < 3 ? own_a[c] : own_b[c - 3];
      const domain::LoadVector d = merged[c].loads.vector() - own.loads.vector();
      EXPECT_LE(d.cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, own.loads.vector().cwiseAbs().maxCoeff()))
          << m.cases[c].name << " at " << x << " m";
    }
  }
}

TEST(Frames, ShanleyMatchesTheWorkedNumber) {
  // physics-notes: M = 500 kN m, D = 2 m, L = 0.5 m -> (EI)_f = 250 N m^2.
  FrameOptions f;
  f.model = FrameModel::Shanley;
  const auto d = frame_for(f, 500e3, 2.0, 6.0, 0.5);
  EXPECT_NEAR(d.required_ei_N_m2, 250, 1e-9);
  // The web alone gives E t h^3 / 12; the caps the rest at (h/2)^2 each.
  const double web = f.modulus_Pa * f.web_thickness_m * std::pow(f.depth_m, 3) / 12;
  const double caps = d.cap_area_m2 * f.modulus_Pa * f.depth_m * f.depth_m / 2;
  EXPECT_NEAR(std::max(web, web + caps), std::max(web, 250.0), 1e-9 * 250);
  EXPECT_NEAR(d.mass_kg, f.density_kg_per_m3 * (2 * d.cap_area_m2 + f.web_thickness_m * f.depth_m) * 6.0, 1e-12);
  // A large moment needs caps, and their stiffness is exactly the shortfall.
  const auto big = frame_for(f, 5e8, 2.0, 6.0, 0.5);
  EXPECT_GT(big.cap_area_m2, 0);
  EXPECT_NEAR(web + big.cap_area_m2 * f.modulus_Pa * f.depth_m * f.depth_m / 2, big.required_ei_N_m2, 1e-9 * big.required_ei_N_m2);
  f.model = FrameModel::None;
  EXPECT_EQ(frame_for(f, 5e8, 2, 6, 0.5).mass_kg, 0);
}

// The least reserve factor of a section's designs under the running loads
// that the designs' own axial stiffnesses draw (the panel analysis, each
// panel's own cases), and the count of panels below 1.
double least_reserve_under_own_loads(const FuselageOutline& fo, const SectionResult& s, const SectionOptions& o,
                                     int* below = nullptr) {
  std::vector<double> k;
  for (const auto& p : s.panels) k.push_back(p.axial_stiffness_N_per_m);
  const auto geometry = panels_at(fo, s.start_station_m, k);
  std::vector<std::vector<domain::LoadCase>> own(geometry.size());
  for (const auto& c : s.root_loads) {
    const auto pl = panel_loads(geometry, c.loads);
    for (std::size_t i = 0; i < pl.size(); ++i) own[i].push_back(panel_load_case(c.name, pl[i]));
  }
  panel::SizingOptions so;
  so.safety_factor = 1.5;
  double least = 1e300;
  if (below) *below = 0;
  for (std::size_t i = 0; i < s.panels.size(); ++i) {
    domain::PanelSpec spec;
    spec.id = "own";
    spec.width_m = s.panels[i].width_m;
    spec.frame_pitch_m = s.frame_pitch_m;
    spec.load_cases = own[i];
    spec.ply = o.ply;
    spec.core = o.core;
    const auto& sized = s.panels[i].sized;
    const auto rf = sized.stiffened ? panel::stiffened_reserve_factors(spec, sized.geometry, so)
                                    : panel::sandwich_reserve_factors(spec, sized.design.facing_layup_deg,
                                                                      sized.design.core_thickness_m, so);
    double m = 1e300;
    for (const auto& r : rf) m = std::min(m, r.value);
    least = std::min(least, m);
    if (below && m < 1) ++*below;
  }
  return least;
}

TEST(SectionLoop, RealSandwichPanelsAreAllFeasibleAndStiffnessConsistent) {
  SectionOptions o = options();
  o.frame.model = FrameModel::Shanley;
  const auto fo = outline();
  const auto loads = cantilever_loads(7.1, 1.5e5);
  const auto r = size_sections(fo, loads, o, panel::batch_sizer(PanelConcept::Sandwich, 1.5, 2));
  ASSERT_TRUE(r.feasible) << r.message;
  double sum = 0;
  for (const auto& s : r.sections) {
    sum += s.frame_pitch_m;
    ASSERT_EQ(s.panels.size(), 12u);
    std::vector<double> k;
    for (const auto& p : s.panels) {
      EXPECT_EQ(p.sized.design.status, domain::SizingStatus::Feasible) << p.sized.design.message;
      for (const auto& rf : p.sized.design.reserve_factors) EXPECT_GE(rf.value, 1.0 - 1e-9) << rf.constraint;
      // Its own 3 cases, and those of its mirror image that differ (the
      // shear flow of the crown and keel, the tension edge of a side panel),
      // for each stiffness distribution of the envelope.
      EXPECT_GE(p.load_cases.size(), 3u);
      EXPECT_LE(p.load_cases.size(), 6u * static_cast<std::size_t>(s.stiffness_iterations));
      k.push_back(p.axial_stiffness_N_per_m);
    }
    EXPECT_GT(s.frame_mass_kg, 0);
    // The designs carry the loads their own stiffnesses draw.
    EXPECT_TRUE(s.stiffness_converged) << "section " << s.index << ": " << s.stiffness_mismatch;
    EXPECT_GE(least_reserve_under_own_loads(fo, s, o), 0.95) << "section " << s.index;
  }
  EXPECT_NEAR(sum, 7.1, 1e-12);
  EXPECT_GT(r.panels_sized, 12);
  // A mirror-symmetric structure: panel i (numbered from the crown, y > 0
  // first) and its mirror image 14 - i have the same design.
  for (const auto& s : r.sections) {
    for (int i = 2; i <= 6; ++i) {
      const auto& a = s.panels[i - 1].sized.design;
      const auto& b = s.panels[13 - i].sized.design;
      EXPECT_EQ(a.mass_per_area_kg_per_m2, b.mass_per_area_kg_per_m2) << "panels " << i << " and " << 14 - i;
      EXPECT_EQ(a.equivalent.skin_e1_Pa, b.equivalent.skin_e1_Pa);
      EXPECT_EQ(s.panels[i - 1].axial_stiffness_N_per_m, s.panels[13 - i].axial_stiffness_N_per_m);
    }
  }
}

// Stiffened panels draw load with the stiffness their design gives them,
// and their designs jump between layups: an iteration on the stiffnesses
// alone alternates, and left panels sized for loads that are not theirs
// (on the example down to a reserve factor of 0.24 under their own loads).
// Every section must converge to designs that carry their own loads.
TEST(SectionLoop, StiffenedDesignsCarryTheLoadsTheirOwnStiffnessesDraw) {
  SectionOptions o = options();
  o.concept = PanelConcept::Stiffened;
  o.frame.model = FrameModel::Shanley;
  o.max_frame_pitch_m = 0.6;
  const auto fo = outline(1.8, 0.7);
  LoadTable loads = cantilever_loads(1.8, 1.5e5);
  for (auto& c : loads.cases) {
    for (auto& l : c.at_station) l.mx_N_m = 0.2 * l.my_N_m;  // and some torsion
  }
  const auto r = size_sections(fo, loads, o, panel::batch_sizer(PanelConcept::Stiffened, 1.5, 2));
  ASSERT_TRUE(r.feasible) << r.message;
  for (const auto& s : r.sections) {
    int below = 0;
    const double least = least_reserve_under_own_loads(fo, s, o, &below);
    EXPECT_TRUE(s.stiffness_converged) << "section " << s.index << ": " << s.stiffness_mismatch;
    EXPECT_LE(s.stiffness_mismatch, o.stiffness_tolerance);
    EXPECT_GE(least, 0.95) << "section " << s.index << ": " << below << " of 12 panels below 1 after "
                           << s.stiffness_iterations << " stiffness updates";
    EXPECT_LE(s.stiffness_iterations, o.max_stiffness_iterations);
  }
}

// convex_hull and distance_to_convex against brute force: a point is in
// the hull of a set when it is in a triangle of three of its points, and
// its distance from the hull outside is the least over all segments
// between two of them (the nearest point lies on an edge, and every such
// segment lies in the hull).
TEST(Hull, CornersAndDistanceMatchBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  auto segment = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q) {
    const Eigen::Vector2d ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (a + t * ab - q).norm();
  };
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    std::vector<Eigen::Vector2d> p;
    for (int i = 0; i < n; ++i) p.emplace_back(trial % 5 == 0 ? u(rng) : 1e5 * u(rng), trial % 7 == 0 ? 0.0 : 1e5 * u(rng));
    if (n > 3 && trial % 3 == 0) p.push_back(p[1]);                // a repeat
    if (n > 3 && trial % 4 == 0) p.push_back(0.5 * (p[0] + p[2]));  // a point on a chord
    const auto hull = convex_hull(p);
    std::vector<Eigen::Vector2d> corners;
    for (std::size_t i : hull) corners.push_back(p[i]);
    // Counter-clockwise and strictly convex; every point inside.
    for (std::size_t i = 0; corners.size() >= 3 && i < corners.size(); ++i) {
      EXPECT_GT(cross(corners[i], corners[(i + 1) % corners.size()], corners[(i + 2) % corners.size()]), 0) << trial;
    }
    for (const auto& q : p) EXPECT_LE(distance_to_convex(corners, q), 1e-9 * 1e5) << trial;
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector2d q(2e5 * u(rng), 2e5 * u(rng));
      bool inside = false;
      double brute = std::numeric_limits<double>::infinity();
      for (std::size_t a = 0; a < p.size(); ++a) {
        brute = std::min(brute, (q - p[a]).norm());
        for (std::size_t b = 0; b < p.size(); ++b) {
          brute = std::min(brute, segment(p[a], p[b], q));
          for (std::size_t c = 0; c < p.size(); ++c) {
            const double d1 = cross(p[a], p[b], q), d2 = cross(p[b], p[c], q), d3 = cross(p[c], p[a], q);
            if (std::abs(cross(p[a], p[b], p[c])) > 0 && ((d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0))) {
              inside = true;
            }
          }
        }
      }
      EXPECT_NEAR(distance_to_convex(corners, q), inside ? 0.0 : brute, 1e-9 * 2e5) << "trial " << trial << ", " << n << " points";
    }
  }
  EXPECT_THROW(convex_hull({{0, 0}, {std::nan(""), 1}}), std::invalid_argument);
}

TEST(SectionLoop, EachMirrorPairOfPanelsIsSizedOnce) {
  // 12 panels: the crown and keel are their own mirrors, five pairs: 7 sized per pitch.
  std::vector<std::size_t> batch_sizes;
  std::size_t pitches = 0;
  const PanelBatchSizer counting = [&](const std::vector<domain::PanelSpec>& specs) {
    batch_sizes.push_back(specs.size());
    std::set<double> p;
    for (const auto& s : specs) p.insert(s.frame_pitch_m);
    pitches += p.size();
    return panel::batch_sizer(PanelConcept::Sandwich, 1.5, 1)(specs);
  };
  SectionOptions o = options();
  o.max_stiffness_iterations = 1;
  size_sections(outline(), cantilever_loads(7.1, 1.5e5), o, counting);
  std::size_t total = 0;
  for (auto n : batch_sizes) total += n;
  EXPECT_EQ(total, 7 * pitches);
}

}  // namespace
}  // namespace flexmdo::section
