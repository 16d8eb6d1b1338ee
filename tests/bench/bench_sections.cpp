// flexmdo-bench-sections: the whole section loop of examples/bizjet.yaml for
// each concept of the case, with the panels sized in this process, by 1 and
// 2 flexmdo-panel-sizer workers of 1 thread and by 1 worker of 2 threads
// over DDS (started here, loopback only).
// Prints wall time, panels sized, DDS round trips, the DDS overhead ratio
// and, for a layout on 2 cores, what each batch costs beyond in-process;
// writes build/bench/sections.json. Not a test.
//   flexmdo-bench-sections [--concept sandwich|stiffened] [--frame none|shanley]
//                          [--layouts local,1x1,2x1,1x2] [--repeat N]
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
#include <map>

using namespace flexmdo;

int main(int argc, char** argv) {
  flexmdo::keep_freed_memory();  // as every service (flexmdo/util/memory.hpp)
  std::string only, frame, layouts = "local,1x1,2x1,1x2";
  int repeat = 1;
  const char* usage =
      "usage: flexmdo-bench-sections [--concept sandwich|stiffened] [--frame none|shanley] [--layouts LIST] [--repeat N]\n"
      "  --layouts: comma-separated, of local (in-process, 2 threads), localN (in-process, N threads)\n"
      "             and WxT (W DDS workers of T threads each);\n"
      "             'vs local' is against the latest in-process run on 2 threads (the first run without one);\n"
      "             '+ms/batch' against the latest in-process run on as many threads as the layout has in all\n"
      "             default local,1x1,2x1,1x2\n"
      "  --repeat: the layouts N times in turn (alternated runs), 1 to 20\n";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("%s", usage);
      return 0;
    }
    if ((a != "--concept" && a != "--frame" && a != "--layouts" && a != "--repeat") || i + 1 >= argc) {
      std::fprintf(stderr, "flexmdo-bench-sections: %s '%s'\n%s", a == "--concept" || a == "--frame" || a == "--layouts" || a == "--repeat" ? "no value for" : "unknown option",
                   a.c_str(), usage);
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--concept") only = v;
    else if (a == "--frame") frame = v;
    else if (a == "--layouts") layouts = v;
    else repeat = std::atoi(v.c_str());
  }
  if (repeat < 1 || repeat > 20) {
    std::fprintf(stderr, "flexmdo-bench-sections: --repeat %d is outside [1, 20]\n", repeat);
    return 2;
  }
  std::vector<std::pair<int, int>> plan;  // (workers, threads of each); (0, 2) in-process
  for (std::size_t at = 0; at <= layouts.size();) {
    const std::size_t end = std::min(layouts.find(',', at), layouts.size());
    const std::string l = layouts.substr(at, end - at);
    int w = 0, t = 0;
    char tail = 0;
    if (l == "local") {
      plan.push_back({0, 2});
    } else if (std::sscanf(l.c_str(), "local%d%c", &t, &tail) == 1 && t >= 1 && t <= 64) {
      plan.push_back({0, t});
    } else if (std::sscanf(l.c_str(), "%dx%d%c", &w, &t, &tail) == 2 && w >= 1 && w <= 8 && t >= 1 && t <= 64) {
      plan.push_back({w, t});
    } else {
      std::fprintf(stderr, "flexmdo-bench-sections: layout '%s' is neither local nor WxT (W in [1, 8], T in [1, 64])\n%s",
                   l.c_str(), usage);
      return 2;
    }
    at = end + 1;
  }
  std::vector<std::pair<int, int>> rounds;
  for (int k = 0; k < repeat; ++k) rounds.insert(rounds.end(), plan.begin(), plan.end());
  const std::string case_path = std::string(FLEXMDO_SOURCE_DIR) + "/examples/bizjet.yaml";
  const auto aircraft = loads::read_case_file(case_path);
  const auto analysis = loads::analyze(aircraft, 2);
  const LoadSet set = translate::to_idl(aircraft, analysis, "bench", 0);
  const section::LoadTable table = section::load_table_of(set, "the example's load set");
  const section::SectionCase c = section::read_section_case(case_path);
  if (!getenv("FLEXMDO_BIN_DIR")) setenv("FLEXMDO_BIN_DIR", FLEXMDO_BIN_DIR, 0);
  std::printf("flexmdo-bench-sections: %s, aft fuselage %.2f m\n\n", case_path.c_str(), c.outline.length_m);
  std::printf("%-10s %-7s %-20s %8s %9s %9s %8s %10s %9s %13s\n", "concept", "frames", "panels sized by", "wall [s]",
              "sections", "panels", "batches", "round trips", "vs local", "+ms/batch");
  nlohmann::json results = nlohmann::json::array();
  for (section::SectionOptions o : c.runs) {
    if (!only.empty() && only != section::concept_name(o.concept)) continue;
    if (frame == "none") o.frame.model = section::FrameModel::None;
    double first_wall = 0;
    std::map<int, double> local_wall_by_threads;  // the latest in-process run on each number of threads
    // (workers, threads of each), by default: in-process on 2 threads; 1 and
    // 2 workers of 1 thread (how the loop scales with workers); 1 worker of
    // 2 threads (deploy/run's default on 2 cores: the host's cores in one worker).
    for (const auto& [workers, worker_threads] : rounds) {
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
      if (first_wall == 0) first_wall = wall;
      if (workers == 0) local_wall_by_threads[worker_threads] = wall;
      // 'vs local': against the latest in-process run on 2 threads (the
      // first run when there is none).
      const double local_wall = local_wall_by_threads.count(2) ? local_wall_by_threads[2] : first_wall;
      const std::string by = workers == 0 ? "in-process (" + std::to_string(worker_threads) + " thr)"
                                          : std::to_string(workers) + " DDS worker" + (workers > 1 ? "s" : "") +
                                                (worker_threads > 1 ? ", " + std::to_string(worker_threads) + " thr" : "");
      // What each batch costs beyond the latest in-process run on as many
      // threads in all (the DDS round trip, and with several workers the split).
      const int cores = workers * worker_threads;
      const bool comparable = workers > 0 && local_wall_by_threads.count(cores) != 0;
      const double extra_ms = comparable && r.batches > 0
                                  ? 1e3 * (wall - local_wall_by_threads[cores]) / static_cast<double>(r.batches)
                                  : 0;
      char extra[32] = "-";
      if (comparable) std::snprintf(extra, sizeof extra, "%.3f", extra_ms);
      std::printf("%-10s %-7s %-20s %8.2f %9zu %9ld %8ld %10ld %8.2fx %13s\n", section::concept_name(o.concept),
                  section::frame_model_name(o.frame.model), by.c_str(), wall, r.sections.size(), r.panels_sized,
                  r.batches, trips, wall / local_wall, extra);
      std::fflush(stdout);
      results.push_back({{"concept", section::concept_name(o.concept)}, {"frames", section::frame_model_name(o.frame.model)},
                         {"panel_sizers", workers == 0 ? "in-process, " + std::to_string(worker_threads) + " threads" : std::to_string(workers) + " over DDS"},
                         {"threads_per_worker", worker_threads},
                         {"wall_time_s", wall}, {"sections", r.sections.size()}, {"total_mass_kg", r.total_mass_kg},
                         {"panels_sized", r.panels_sized}, {"batches", r.batches}, {"dds_round_trips", trips},
                         {"ratio_to_in_process", wall / local_wall}, {"feasible", r.feasible}});
      if (comparable) results.back()["extra_ms_per_batch_vs_in_process"] = extra_ms;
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
