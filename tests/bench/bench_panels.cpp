// flexmdo-bench-panels: sandwich panels sized per second on one core, for a
// spread of load intensities and frame pitches like a section loop's.
// Prints a table and writes build/bench/panels.json. Not a test.
#include "flexmdo/panel/sizing.hpp"
#include "flexmdo/util/memory.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

int main() {
  flexmdo::keep_freed_memory();  // as every service (flexmdo/util/memory.hpp)
  using namespace flexmdo::panel;
  PanelSpec base;
  base.width_m = 0.42;
  base.ply = {"carbon fabric", 45e9, 45e9, 4e9, 0.03, 1561, 0.25e-3, 600e6, 600e6, 600e6, 600e6, 90e6};
  base.core = {"foam", 75e6, 24e6, 52, 1e6, 0.8e6};
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> nx(-150e3, 150e3), nxy(0, 60e3), pitch(0.5, 3.5);
  const int count = 1000;
  std::vector<double> ms;
  int feasible = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    PanelSpec p = base;
    p.id = "P" + std::to_string(i);
    p.frame_pitch_m = pitch(rng);
    const double x = nx(rng), s = nxy(rng);
    p.load_cases = {{"1g", x / 2.5, 0, s / 2.5}, {"up", x, 0, s}, {"down", -0.4 * x, 0, -s}};
    const auto a = std::chrono::steady_clock::now();
    const PanelDesign d = size_sandwich(p);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    feasible += d.status == SizingStatus::Feasible ? 1 : 0;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::sort(ms.begin(), ms.end());
  const double rate = count / wall;
  std::printf("flexmdo-bench-panels (1 core)\n\n%-20s %8s %10s %12s %12s %10s\n", "concept", "panels", "panels/s",
              "median [ms]", "worst [ms]", "feasible");
  std::printf("%-20s %8d %10.0f %12.3f %12.3f %10d\n", "sandwich", count, rate, ms[ms.size() / 2], ms.back(), feasible);
  nlohmann::json j = {{"sandwich", {{"panels", count}, {"panels_per_s", rate}, {"median_ms", ms[ms.size() / 2]},
                                    {"worst_ms", ms.back()}, {"feasible", feasible}}}};
  // The stiffened mix, with the trust-region inner optimiser (the default)
  // and with COBYLA (the reference, the method before): the same panels, their
  // rates side by side and how their designs compare.
  std::vector<double> masses[2];
  const char* rows[2] = {"stiffened", "stiffened (COBYLA)"};
  const char* keys[2] = {"stiffened", "stiffened_cobyla"};
  for (int inner = 0; inner < 2; ++inner) {
    StiffenedOptions so;
    so.inner = inner == 0 ? StiffenedOptions::Inner::TrustRegion : StiffenedOptions::Inner::Cobyla;
    std::mt19937 rng2(12345);
    const int n = 100;
    std::vector<double> ts;
    int ok = 0;
    long evaluations = 0;
    const auto s0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      PanelSpec p = base;
      p.id = "S" + std::to_string(i);
      p.frame_pitch_m = 0.5 + 1.5 * std::uniform_real_distribution<double>(0, 1)(rng2);
      const double x = 0.6 * nx(rng2), s = 0.6 * nxy(rng2);
      p.load_cases = {{"1g", x / 2.5, 0, s / 2.5}, {"up", x, 0, s}, {"down", -0.4 * x, 0, -s}};
      const auto a = std::chrono::steady_clock::now();
      const StiffenedDesign d = size_stiffened(p, {}, so);
      ts.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
      ok += d.design.status == SizingStatus::Feasible ? 1 : 0;
      evaluations += d.design.evaluations;
      masses[inner].push_back(d.design.mass_per_area_kg_per_m2);
    }
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    std::sort(ts.begin(), ts.end());
    std::printf("%-20s %8d %10.0f %12.3f %12.3f %10d\n", rows[inner], n, n / w, ts[ts.size() / 2], ts.back(), ok);
    double sum = 0;
    for (double m : masses[inner]) sum += m;
    j[keys[inner]] = {{"panels", n}, {"panels_per_s", n / w}, {"median_ms", ts[ts.size() / 2]}, {"worst_ms", ts.back()},
                      {"feasible", ok}, {"evaluations_per_panel", double(evaluations) / n}, {"mass_sum_kg_per_m2", sum},
                      {"loads", "0.6 x the sandwich spread, frame pitch 0.5 to 2 m"}};
  }
  int lighter = 0, heavier = 0;
  double worst = 0;
  for (std::size_t i = 0; i < masses[0].size(); ++i) {
    const double change = masses[0][i] / masses[1][i] - 1;
    lighter += change < -1e-12;
    heavier += change > 1e-12;
    worst = std::max(worst, change);
  }
  const double sum0 = j["stiffened"]["mass_sum_kg_per_m2"], sum1 = j["stiffened_cobyla"]["mass_sum_kg_per_m2"];
  std::printf("\nstiffened, trust region against COBYLA: %d designs lighter, %d heavier (at most %+.3f %%), "
              "mass sum %+.3f %%; %.0f against %.0f evaluations per panel\n",
              lighter, heavier, 100 * worst, 100 * (sum0 / sum1 - 1), double(j["stiffened"]["evaluations_per_panel"]),
              double(j["stiffened_cobyla"]["evaluations_per_panel"]));
  j["stiffened_against_cobyla"] = {{"lighter", lighter}, {"heavier", heavier}, {"most_heavier_fraction", worst},
                                   {"mass_sum_change", sum0 / sum1 - 1}};
  std::filesystem::create_directories(FLEXMDO_BENCH_DIR);
  std::ofstream(std::string(FLEXMDO_BENCH_DIR) + "/panels.json") << j.dump(2) << "\n";
  std::printf("\nwrote %s/panels.json\n", FLEXMDO_BENCH_DIR);
  return 0;
}
