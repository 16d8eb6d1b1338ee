// flexmdo-bench-sections: the whole section loop of examples/bizjet.yaml for
// each concept of the case, with the panels sized in this process, by 1 and
// 2 flexmdo-panel-sizer workers of 1 thread and by 1 worker of 2 threads
// over DDS (started here, loopback only).
// Prints wall time, panels sized, DDS round trips, the DDS overhead ratio
// and what each batch costs beyond the in-process run on as many threads;
// writes build/bench/sections.json. Not a test.
//   flexmdo-bench-sections [--concept sandwich|stiffened] [--frame none|shanley]
//                          [--layouts local,1x1,2x1,1x2] [--repeat N]
// (layouts also localN, WxTslow and WxTslow-equal: a slow worker beside fast
// ones, its shares by speed or equal; --help lists them).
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
#include <memory>

using namespace flexmdo;

namespace {

int run(int argc, char** argv) {
  std::string only, frame, layouts = "local,1x1,2x1,1x2";
  int repeat = 1;
  const char* usage =
      "usage: flexmdo-bench-sections [--concept sandwich|stiffened] [--frame none|shanley] [--layouts LIST] [--repeat N]\n"
      "  --layouts: comma-separated, of local (in-process, 2 threads), localN (in-process, N threads)\n"
      "             and WxT (W DDS workers of T threads each); WxTslow: the last worker on a core shared\n"
      "             with a busy process (half a core; the others on a core of their own), WxTslow-equal: the same with equal shares\n"
      "             of each batch instead of shares by the workers' speeds;\n"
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
  // A way to size the panels: in-process (no workers) or over DDS; with
  // `slow`, the last worker on a core shared with a busy process (half that
  // core; the others on a core of their own), its batches' shares by the
  // workers' speeds (the default) or, with `equal`, halves as before.
  struct Layout {
    int workers = 0, threads = 2;
    bool slow = false, equal = false;
  };
  std::vector<Layout> plan;
  for (std::size_t at = 0; at <= layouts.size();) {
    const std::size_t end = std::min(layouts.find(',', at), layouts.size());
    const std::string l = layouts.substr(at, end - at);
    int w = 0, t = 0, n = 0;
    char tail = 0;
    if (l == "local") {
      plan.push_back({0, 2});
    } else if (std::sscanf(l.c_str(), "local%d%c", &t, &tail) == 1 && t >= 1 && t <= 64) {
      plan.push_back({0, t});
    } else if (std::sscanf(l.c_str(), "%dx%d%n", &w, &t, &n) == 2 && w >= 1 && w <= 8 && t >= 1 && t <= 64 &&
               (l.substr(n).empty() || (w >= 2 && (l.substr(n) == "slow" || l.substr(n) == "slow-equal")))) {
      plan.push_back({w, t, l.substr(n).rfind("slow", 0) == 0, l.substr(n) == "slow-equal"});
    } else {
      std::fprintf(stderr,
                   "flexmdo-bench-sections: layout '%s' is none of local, localN (N in [1, 64]), WxT, WxTslow and "
                   "WxTslow-equal (W in [1, 8], 2 or more with slow; T in [1, 64])\n%s",
                   l.c_str(), usage);
      return 2;
    }
    at = end + 1;
  }
  std::vector<Layout> rounds;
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
    for (const Layout& layout : rounds) {
      const int workers = layout.workers, worker_threads = layout.threads;
      std::vector<std::unique_ptr<testing::ChildProcess>> procs;
      std::unique_ptr<flexmdo::dds::Participant> participant;
      std::unique_ptr<flexmdo::dds::StatusTracker> tracker;
      std::unique_ptr<section::PanelClient> client;
      section::PanelBatchSizer sizer;
      std::shared_ptr<domain::WorkerSpeeds> speeds;
      if (workers == 0) {
        sizer = panel::batch_sizer(o.concept, c.safety_factor, worker_threads);
      } else {
        // The slow layouts' two cores: the first two this process may run on.
        const std::vector<std::string> core = testing::allowed_cores();
        if (layout.slow && core.size() < 2) {
          std::fprintf(stderr, "flexmdo-bench-sections: the slow layouts need two cores to pin to\n");
          return 1;
        }
        if (layout.slow) {
          procs.push_back(std::make_unique<testing::ChildProcess>(
              std::vector<std::string>{"/usr/bin/taskset", "-c", core[1], "/usr/bin/timeout", "900", "/bin/sh", "-c",
                                       "while :; do :; done"}));  // ends by itself should this run not stop it
        }
        const std::string panel_sizer = std::filesystem::absolute(testing::bin("flexmdo-panel-sizer")).string();
        for (int w = 0; w < workers; ++w) {
          std::vector<std::string> command{panel_sizer, "serve", "--threads", std::to_string(worker_threads)};
          if (layout.slow && w + 1 == workers) {
            command.insert(command.begin(), {"/usr/bin/taskset", "-c", core[1]});
          } else if (layout.slow) {
            command.insert(command.begin(), {"/usr/bin/taskset", "-c", core[0]});
          }
          procs.push_back(std::make_unique<testing::ChildProcess>(command));
          if (!procs.back()->wait_for_output("serving as", 60)) {
            std::fprintf(stderr, "flexmdo-bench-sections: a panel sizer did not start:\n%s\n", procs.back()->output().c_str());
            return 1;
          }
        }
        participant = std::make_unique<flexmdo::dds::Participant>();
        tracker = std::make_unique<flexmdo::dds::StatusTracker>(*participant);
        client = std::make_unique<section::PanelClient>(*participant, flexmdo::dds::service_topics("panel-sizer"),
                                                        flexmdo::dds::make_identity("bench", "flexmdo-bench-sections"), *tracker);
        tracker->wait_for("panel-sizer", workers, 20);
        flexmdo::dds::CallOptions call;
        call.timeout_s = 600;
        // Equal shares whatever the speeds: everything counts as alike.
        speeds = std::make_shared<domain::WorkerSpeeds>(layout.equal ? 0.999 : 0.15);
        sizer = section::dds_sizer(*client, *tracker, o.concept, c.safety_factor, call, 1, speeds);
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
                                                (worker_threads > 1 ? ", " + std::to_string(worker_threads) + " thr" : "") +
                                                (layout.slow ? (layout.equal ? ", 1 slow, =" : ", 1 slow") : "");
      // What each batch costs beyond the latest in-process run on as many
      // threads in all (the DDS round trip, and with several workers the split).
      const int cores = workers * worker_threads;
      const bool comparable = workers > 0 && !layout.slow && local_wall_by_threads.count(cores) != 0;
      const double extra_ms = comparable && r.batches > 0
                                  ? 1e3 * (wall - local_wall_by_threads[cores]) / static_cast<double>(r.batches)
                                  : 0;
      char extra[32] = "-";
      if (comparable) std::snprintf(extra, sizeof extra, "%.3f", extra_ms);
      std::printf("%-10s %-7s %-20s %8.2f %9zu %9ld %8ld %10ld %8.2fx %13s\n", section::concept_name(o.concept),
                  section::frame_model_name(o.frame.model), by.c_str(), wall, r.sections.size(), r.panels_sized,
                  r.batches, trips, wall / local_wall, extra);
      // What the sizer learnt of the workers: each one's share of the
      // panels and its speed over the fastest's (shares follow speeds only
      // when they differ by more than 15 %).
      nlohmann::json learnt = nlohmann::json::array();
      if (workers > 0) {
        std::vector<std::string> ids;
        for (std::size_t w = 0; w < procs.size(); ++w) {
          for (const auto& st : tracker->live("panel-sizer")) {
            if (st.pid() == procs[w]->pid()) ids.push_back(st.instance_id());
          }
        }
        const std::vector<double> used = speeds->relative(ids);
        double fastest = 0;  // over the whole loop, not decayed: predicted cost a second of round trip
        for (const auto& id : ids) {
          const auto t = speeds->tally(id);
          if (t.wall_s > 0) fastest = std::max(fastest, static_cast<double>(t.predicted_cost) / t.wall_s);
        }
        std::string line;
        for (std::size_t k = 0; k < ids.size(); ++k) {
          const auto t = speeds->tally(ids[k]);
          const double measured = t.wall_s > 0 && fastest > 0 ? static_cast<double>(t.predicted_cost) / t.wall_s / fastest : 0;
          char part[128];
          std::snprintf(part, sizeof part, "%sworker %zu: %zu panels, speed %.2f (as split: %.2f)", k ? "; " : "", k + 1,
                        t.panels, measured, used[k]);
          line += part;
          learnt.push_back({{"panels", t.panels}, {"units", t.units}, {"relative_speed", measured},
                            {"relative_speed_as_split", used[k]}});
        }
        std::printf("%42s %s\n", "", line.c_str());
      }
      std::fflush(stdout);
      results.push_back({{"concept", section::concept_name(o.concept)}, {"frames", section::frame_model_name(o.frame.model)},
                         {"panel_sizers", workers == 0 ? "in-process, " + std::to_string(worker_threads) + " threads" : std::to_string(workers) + " over DDS"},
                         {"threads_per_worker", worker_threads}, {"one_slow_worker", layout.slow},
                         {"shares", layout.equal ? "equal" : "by speed"},
                         {"wall_time_s", wall}, {"sections", r.sections.size()}, {"total_mass_kg", r.total_mass_kg},
                         {"panels_sized", r.panels_sized}, {"batches", r.batches}, {"dds_round_trips", trips},
                         {"ratio_to_in_process", wall / local_wall}, {"feasible", r.feasible}});
      if (comparable) results.back()["extra_ms_per_batch_vs_in_process"] = extra_ms;
      if (workers > 0) results.back()["workers"] = learnt;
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

}  // namespace

int main(int argc, char** argv) {
  flexmdo::keep_freed_memory();  // as every service (flexmdo/util/memory.hpp)
  // Caught here so that the workers and the busy process this run started
  // are stopped (their owners destroyed) whatever went wrong.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexmdo-bench-sections: %s\n", e.what());
    return 1;
  }
}
