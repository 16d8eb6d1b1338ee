// The dashboard's view without DDS or HTTP: samples become page parts and
// events; a late browser's snapshot holds everything; an older iteration's
// load set does not replace a newer one; the numbers the page shows are
// the monitor's (one formatting, watch.hpp).
#include "view.hpp"
#include "watch.hpp"

#include <gtest/gtest.h>

namespace flexmdo::dashboard {
namespace {

nlohmann::json loads_at(double station, double my, double fz) {
  return {{"station_m", station}, {"shear_x_N", 0.0},           {"shear_y_N", 0.0},
          {"shear_z_N", fz},      {"bending_moment_y_N_m", my}, {"bending_moment_z_N_m", 0.0},
          {"torsion_N_m", -4e-8}};
}

nlohmann::json a_load_set(int iteration) {
  nlohmann::json comp = {{"beam", "aft_fuselage"}, {"role", "aft_fuselage"}};
  comp["static"] = {loads_at(0.0, 120000.0, 30000.0), loads_at(2.0, 40000.0, 15000.0)};
  auto point = [](double station, const char* q, const char* side, double my, double fz, double h, double sign) {
    return nlohmann::json{{"station_m", station}, {"quantity", q}, {"extreme", side},
                          {"correlated", loads_at(station, my, fz)}, {"gust_gradient_m", h},
                          {"gust_sign", sign}, {"time_s", 0.42}};
  };
  comp["envelope"] = {point(0.0, "bending_moment_y_N_m", "max", 208600.0, 51000.0, 9, 1),
                      point(0.0, "bending_moment_y_N_m", "min", 31400.0, 9000.0, 107, -1),
                      point(0.0, "shear_z_N", "max", 200000.0, 54926.6, 30, 1),
                      point(2.0, "bending_moment_y_N_m", "max", 70000.0, 20000.0, 9, 1)};
  return {{"study_id", "s1"}, {"outer_iteration", iteration}, {"aircraft", "bizjet"}, {"stable", true},
          {"max_real_eigenvalue_per_s", -1.13}, {"aft_fuselage_matrices_source", "beam sections"},
          {"components", {comp}}};
}

TEST(Watch, OneFormattingOfEachQuantity) {
  EXPECT_EQ(watch::force_text(54926.6), "54.93 kN");
  EXPECT_EQ(watch::moment_text(208600.0), "208.6 kN m");
  EXPECT_EQ(watch::moment_text(1234567.0), "1235 kN m");
  EXPECT_EQ(watch::moment_text(-5e-8), "0.000 kN m");  // round-off is no negative load
  EXPECT_EQ(watch::force_text(-1500.0), "-1.500 kN");
  EXPECT_EQ(watch::mass_text(79.4625), "79.46 kg");
  EXPECT_EQ(watch::load_text("torsion_N_m", 2000.0), "2.000 kN m");
  EXPECT_EQ(watch::load_text("shear_z_N", 2000.0), "2.000 kN");
  EXPECT_EQ(watch::gust_text(107, -1, 0.4), "H 107 m down at 0.40 s");
}

TEST(View, TheLoadSetViewCarriesTheEnvelopeWithItsGustsAndTheMonitorsTexts) {
  const auto set = a_load_set(1);
  const auto v = load_set_view(set);
  ASSERT_EQ(v["components"].size(), 1u);
  const auto& c = v["components"][0];
  EXPECT_EQ(c["station_m"], (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(c["max"]["bending_moment_y_N_m"], (std::vector<double>{208600.0, 70000.0}));
  EXPECT_EQ(c["min"]["bending_moment_y_N_m"][0], 31400.0);
  EXPECT_EQ(c["min"]["bending_moment_y_N_m"][1], 40000.0);  // no envelope point there: its 1 g value
  EXPECT_EQ(c["static"]["shear_z_N"], (std::vector<double>{30000.0, 15000.0}));
  EXPECT_EQ(c["max_gust"]["bending_moment_y_N_m"][0], "H 9 m up at 0.42 s");
  EXPECT_EQ(c["min_gust"]["bending_moment_y_N_m"][0], "H 107 m down at 0.42 s");
  EXPECT_EQ(c["max_text"]["shear_z_N"][0], "54.93 kN");
  // The roots table and the monitor's line show the same strings.
  const auto& root = v["roots"][0];
  EXPECT_EQ(root["max"]["bending_moment_y_N_m"]["text"], "208.6 kN m");
  EXPECT_EQ(root["static"]["bending_moment_y_N_m"]["text"], "120.0 kN m");
  const std::string line = watch::load_set_text(set);
  for (const std::string s : {"208.6 kN m", "31.40 kN m", "120.0 kN m", "54.93 kN", "H 9 m up at 0.42 s"}) {
    EXPECT_NE(line.find(s), std::string::npos) << s << " not in\n" << line;
  }
  EXPECT_EQ(v["header"], line.substr(0, line.find('\n')));
}

TEST(View, EventsSnapshotAndTheLatestIterationWin) {
  View view;
  EXPECT_EQ(view.sequence(), 0u);
  view.apply_load_set(a_load_set(2));
  view.apply_load_set(a_load_set(1));  // older: ignored
  EXPECT_EQ(view.sequence(), 1u);
  EXPECT_TRUE(view.apply_any({{"study_id", "s1"}, {"outer_iteration", 2}, {"discipline", "loads"}, {"phase", "p"},
                              {"sections_done", 3}, {"sections_total", -1}, {"elapsed_s", 12.04}, {"finished", false},
                              {"verdict", ""}}));
  EXPECT_TRUE(view.apply_any({{"study_id", "s1"}, {"concepts", nlohmann::json::array()}}));
  EXPECT_TRUE(view.apply_any({{"instance_id", "h/1/a"}, {"service_kind", "loads"}}));
  EXPECT_FALSE(view.apply_any({{"something", 1}}));
  EXPECT_EQ(part_of(a_load_set(1)), "load_set");
  EXPECT_EQ(part_of({{"service_kind", "loads"}}), "services");
  EXPECT_EQ(part_of(nlohmann::json::array()), "");
  const auto snap = view.snapshot();
  ASSERT_EQ(snap.size(), 4u);
  bool stale = true;
  const auto after = view.wait_after(1, 0.01, stale);
  EXPECT_FALSE(stale);
  ASSERT_EQ(after.size(), 3u);
  EXPECT_EQ(after[0].part, "progress");
  EXPECT_EQ(after[0].data["text"], "study 's1' iteration 2: loads, p (3 sections) at 12.0 s");
  EXPECT_EQ(watch::progress_text(after[0].data), after[0].data["text"]);
  // Nothing new: waits, then returns empty.
  EXPECT_TRUE(view.wait_after(view.sequence(), 0.05, stale).empty());
  // Same services again: no event.
  view.set_services(nlohmann::json::array({{{"instance_id", "x"}}}));
  const auto n = view.sequence();
  view.set_services(nlohmann::json::array({{{"instance_id", "x"}}}));
  EXPECT_EQ(view.sequence(), n);
  EXPECT_EQ(sse_text(after[0]).rfind("event: change\ndata: {", 0), 0u);
}

TEST(View, ABrowserFarBehindIsToldToTakeASnapshot) {
  View view;
  for (int i = 0; i < 2100; ++i) view.apply_progress({{"study_id", "s" + std::to_string(i % 3)}, {"phase", "p"}});
  bool stale = false;
  EXPECT_TRUE(view.wait_after(5, 0.0, stale).empty());
  EXPECT_TRUE(stale);
  EXPECT_EQ(view.snapshot().size(), 3u);  // one per study: the current state is whole
  EXPECT_EQ(view.counts().at("progress"), 2100u);
}

}  // namespace
}  // namespace flexmdo::dashboard
