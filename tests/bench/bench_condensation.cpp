// flexmdo-bench-condensation: assembly, factorisation and condensation time
// and peak memory of the shell model against its size (about 1k, 5k, 20k,
// 50k DOFs), on a 12-panel aft fuselage like the example's with the loads
// model's 11 stations; the beam implementation for comparison. Prints a
// table and writes build/bench/condensation.json. Not a test.
#include "flexmdo/condensation/beam.hpp"
#include "flexmdo/util/memory.hpp"

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace flexmdo::condensation;

static double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

/// The example's outline, the loads model's 11 stations, one section of
/// quasi-isotropic 1.5 mm panels.
static ShellModelSpec example_spec() {
  ShellModelSpec s;
  s.outline.length_m = 7.1;
  s.outline.profile_station_m = {0, 2.0, 7.1};
  s.outline.half_width_m = {0.8, 0.8, 0.35};
  s.outline.half_height_m = {0.8, 0.8, 0.35};
  for (int i = 0; i <= 10; ++i) s.master_station_m.push_back(0.71 * i);
  SectionProperties q;
  q.start_m = 0;
  q.end_m = 7.1;
  q.panels.assign(12, isotropic_section(45e9, 0.05, 1.5e-3, 1561));
  s.sections = {q};
  return s;
}

int main() {
  flexmdo::keep_freed_memory();  // as every service (flexmdo/util/memory.hpp)
  struct Size {
    int per_panel;
    double element_m;
  };
  const Size sizes[] = {{1, 0.71}, {1, 0.1}, {2, 0.05}, {5, 0.05}};
  std::printf("flexmdo-bench-condensation (12 panels, 11 master stations, 50 retained DOFs)\n\n");
  std::printf("%-14s %10s %12s %14s %16s %12s %14s\n", "model", "DOFs", "assembly [s]", "factorise [s]",
              "condensation [s]", "total [s]", "peak RSS [MB]");
  nlohmann::json out = nlohmann::json::array();
  for (const auto& z : sizes) {
    ShellModelSpec s = example_spec();
    s.elements_per_panel = z.per_panel;
    s.max_element_length_m = z.element_m;
    const auto t0 = std::chrono::steady_clock::now();
    const CondensedMatrices c = condense_shell(s);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rss = peak_rss_mb();
    std::printf("%-14s %10d %12.3f %14.3f %16.3f %12.3f %14.1f\n", "shell", c.size.full_dofs, c.assembly_s,
                c.factorisation_s, c.condensation_s, total, rss);
    out.push_back({{"implementation", "shell"}, {"full_dofs", c.size.full_dofs}, {"assembly_s", c.assembly_s},
                   {"factorisation_s", c.factorisation_s}, {"condensation_s", c.condensation_s}, {"total_s", total},
                   {"peak_rss_mb", rss}, {"first_frequency_hz", c.checks.frequencies_hz[0]}});
  }
  {
    ShellModelSpec s = example_spec();
    const auto t0 = std::chrono::steady_clock::now();
    const CondensedMatrices c = condense_beam(s);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-14s %10d %12.3f %14.3f %16.3f %12.3f %14s\n", "beam", c.size.full_dofs, c.assembly_s,
                c.factorisation_s, c.condensation_s, total, "-");
    out.push_back({{"implementation", "beam"}, {"full_dofs", c.size.full_dofs}, {"total_s", total}});
  }
  std::filesystem::create_directories(FLEXMDO_BENCH_DIR);
  std::ofstream(std::string(FLEXMDO_BENCH_DIR) + "/condensation.json") << out.dump(1) << "\n";
  std::printf("\nwrote %s/condensation.json\n", FLEXMDO_BENCH_DIR);
  return 0;
}
