// flexmdo-bench-sections: the whole section loop of examples/bizjet.yaml for
// each concept of the case, with the panels sized in this process, by 1 and
// 2 flexmdo-panel-sizer workers of 1 thread and by 1 worker of 2 threads
// over DDS (started here, loopback only).
// Prints wall time, panels sized, DDS round trips and the DDS overhead ratio;
// writes build/bench/sections.json. Not a test.
//   flexmdo-bench-sections [--concept sandwich|stiffened] [--frame none|shanley]
#include "flexmdo/translate/loads.hpp"
#include "flexmdo/panel/batch.hpp"
#include "flexmdo/loads/analysis.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/util/memory.hpp"
#include "loads_node.hpp"
#include "process.hpp"
#include "section_node.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

using namespace flexmdo;

int main(int argc, char** argv) {
  flexmdo::keep_freed_memory();  // as every service (flexmdo/util/memory.hpp)
  std::string only, frame;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--concept")) only = argv[i + 1];
    if (!std::strcmp(argv[i], "--frame")) frame = argv[i + 1];
  }
  const std::string case_path = std::string(FLEXMDO_SOURCE_DIR) + "/examples/bizjet.yaml";
  const auto aircraft = loads::read_case_file(case_path);
  const auto analysis = loads::analyze(aircraft, 2);
  const LoadSet set = translate::to_idl(aircraft, analysis, "bench", 0);
  const section::LoadTable table = section::load_table_of(set, "the example's load set");
  const section::SectionCase c = section::read_section_case(case_path);
  if (!getenv("FLEXMDO_BIN_DIR")) setenv("FLEXMDO_BIN_DIR", FLEXMDO_BIN_DIR, 0);
  std::printf("flexmdo-bench-sections: %s, aft fuselage %.2f m\n\n", case_path.c_str(), c.outline.length_m);
  std::printf("%-10s %-7s %-20s %8s %9s %9s %8s %10s %9s\n", "concept", "frames", "panels sized by", "wall [s]",
              "sections", "panels", "batches", "round trips", "vs local");
  nlohmann::json results = nlohmann::json::array();
  for (section::SectionOptions o : c.runs) {
    if (!only.empty() && only != section::concept_name(o.concept)) continue;
    if (frame == "none") o.frame.model = section::FrameModel::None;
    double local_wall = 0;
    // (workers, threads of each): in-process on 2 threads; 1 and 2 workers of
    // 1 thread (how the loop scales with workers); 1 worker of 2 threads
    // (deploy/run's default on 2 cores: the host's cores in one worker).
    for (const auto& [workers, worker_threads] : std::vector<std::pair<int, int>>{{0, 2}, {1, 1}, {2, 1}, {1, 2}}) {
      std::vector<std::unique_ptr<testing::ChildProcess>> procs;
      std::unique_ptr<flexmdo::dds::Participant> participant;
      std::unique_ptr<flexmdo::dds::StatusTracker> tracker;
      std::unique_ptr<section::PanelClient> client;
      section::PanelBatchSizer sizer;
      if (workers == 0) {
        sizer = panel::batch_sizer(o.concept, c.safety_factor, worker_threads);
      } else {
        for (int w = 0; w < workers; ++w) {
          procs.push_back(std::make_unique<testing::ChildProcess>(
              std::vector<std::string>{testing::bin("flexmdo-panel-sizer"), "serve", "--threads",
                                       std::to_string(worker_threads)}));
          procs.back()->wait_for_output("serving as", 20);
        }
        participant = std::make_unique<flexmdo::dds::Participant>();
        tracker = std::make_unique<flexmdo::dds::StatusTracker>(*participant);
        client = std::make_unique<section::PanelClient>(*participant, flexmdo::dds::service_topics("panel-sizer"),
                                                        flexmdo::dds::make_identity("bench", "flexmdo-bench-sections"), *tracker);
        tracker->wait_for("panel-sizer", workers, 20);
        flexmdo::dds::CallOptions call;
        call.timeout_s = 600;
        sizer = section::dds_sizer(*client, *tracker, o.concept, c.safety_factor, call);
      }
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = section::size_sections(c.outline, table, o, sizer);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const long trips = workers == 0 ? 0 : static_cast<long>(client->stats().replies);
      if (workers == 0) local_wall = wall;
      const std::string by = workers == 0 ? "in-process (2 thr)"
                                          : std::to_string(workers) + " DDS worker" + (workers > 1 ? "s" : "") +
                                                (worker_threads > 1 ? ", " + std::to_string(worker_threads) + " thr" : "");
      std::printf("%-10s %-7s %-20s %8.2f %9zu %9ld %8ld %10ld %8.2fx\n", section::concept_name(o.concept),
                  section::frame_model_name(o.frame.model), by.c_str(), wall, r.sections.size(), r.panels_sized,
                  r.batches, trips, wall / local_wall);
      std::fflush(stdout);
      results.push_back({{"concept", section::concept_name(o.concept)}, {"frames", section::frame_model_name(o.frame.model)},
                         {"panel_sizers", workers == 0 ? "in-process, 2 threads" : std::to_string(workers) + " over DDS"},
                         {"threads_per_worker", worker_threads},
                         {"wall_time_s", wall}, {"sections", r.sections.size()}, {"total_mass_kg", r.total_mass_kg},
                         {"panels_sized", r.panels_sized}, {"batches", r.batches}, {"dds_round_trips", trips},
                         {"ratio_to_in_process", wall / local_wall}, {"feasible", r.feasible}});
      client.reset();
      tracker.reset();
      participant.reset();
      for (auto& p : procs) p->stop();
    }
  }
  std::filesystem::create_directories(FLEXMDO_BENCH_DIR);
  std::ofstream(std::string(FLEXMDO_BENCH_DIR) + "/sections.json") << nlohmann::json{{"runs", results}}.dump(1) << "\n";
  std::printf("\nwrote %s/sections.json\n", FLEXMDO_BENCH_DIR);
  return 0;
}
