// flexmdo-bench-study: the example study end to end, in-process and over
// DDS with 1 and 2 panel-sizer workers (each service its own process on
// this host, the host's cores shared among the workers as deploy/run does:
// 1 worker of 2 threads or 2 of 1 on 2 cores), and with 1 worker under DDS
// Security (deploy/security init: every process its own certified
// identity, everything encrypted): wall time, loads calls made and saved,
// panels sized, and the DDS / in-process time ratio; and with
// flexmdo-dashboard and one browser's event stream beside the 1-worker run
// (its samples and CPU time). Prints a table and writes
// build/bench/study.json. Not a test.
//
//   flexmdo-bench-study [--case CASE.yaml] [--concept sandwich|stiffened]
//                       [--rows in-process,dds1,dds2,dashboard,secure] [--repeat N]
// The concepts' loops run at once (StudySettings::concepts_at_once); the
// rows in-process-serial and dds2-serial (not run unless named) run them
// one after the other.
// --repeat runs the rows N times in turn (A, B, A, B...): on a VM whose speed
// drifts, the with/without comparisons are then taken side by side.
#include "orchestrator_node.hpp"
#include "process.hpp"

#include "flexmdo/util/yaml_reader.hpp"
#include "flexmdo/util/memory.hpp"

#include <nlohmann/json.hpp>

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace flexmdo;
using namespace flexmdo::orchestrator;

int main(int argc, char** argv) {
  flexmdo::keep_freed_memory();  // as every service (flexmdo/util/memory.hpp)
  std::string case_path = std::string(FLEXMDO_SOURCE_DIR) + "/examples/bizjet.yaml", concept;
  std::string rows = "in-process,dds1,dds2,dashboard,secure";
  int repeat = 1;
  bool keep = false;
  const char* usage =
      "usage: flexmdo-bench-study [--case FILE] [--concept sandwich|stiffened] [--rows LIST] [--repeat N] [--keep]\n"
      "  --rows: comma-separated, of in-process, in-process-serial, dds1, dds2, dds2-serial, dashboard, secure\n"
      "  --keep: leave each run's study directory (its study.sqlite: every step, its wall time, who served it)\n"
      "          and print where\n";
  for (int i = 1; i < argc; ++i) {
    const bool valued = !std::strcmp(argv[i], "--case") || !std::strcmp(argv[i], "--concept") ||
                        !std::strcmp(argv[i], "--rows") || !std::strcmp(argv[i], "--repeat");
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf("%s", usage);
      return 0;
    } else if (!std::strcmp(argv[i], "--keep")) {
      keep = true;
    } else if (valued && i + 1 >= argc) {
      std::fprintf(stderr, "flexmdo-bench-study: %s needs a value\n%s", argv[i], usage);
      return 2;
    } else if (!std::strcmp(argv[i], "--case")) {
      case_path = argv[++i];
    } else if (!std::strcmp(argv[i], "--concept")) {
      concept = argv[++i];
    } else if (!std::strcmp(argv[i], "--rows")) {
      rows = argv[++i];
    } else if (!std::strcmp(argv[i], "--repeat")) {
      repeat = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "flexmdo-bench-study: unknown option '%s'\n%s", argv[i], usage);
      return 2;
    }
  }
  if (repeat < 1 || repeat > 20) {
    std::fprintf(stderr, "flexmdo-bench-study: --repeat %d is outside [1, 20]\n", repeat);
    return 2;
  }
  const auto wanted = [&rows](const std::string& row) { return ("," + rows + ",").find("," + row + ",") != std::string::npos; };
  if (!getenv("FLEXMDO_BIN_DIR")) setenv("FLEXMDO_BIN_DIR", FLEXMDO_BIN_DIR, 0);
  if (!getenv("FLEXMDO_DOMAIN_ID")) setenv("FLEXMDO_DOMAIN_ID", "91", 0);
  const std::string work = (fs::temp_directory_path() / ("flexmdo-bench-study-" + std::to_string(::getpid()))).string();
  fs::remove_all(work);
  // The case, restricted to one concept when asked.
  std::string text = read_text_file(case_path);
  if (!concept.empty()) {
    const auto at = text.find("\nstudy:");
    const auto line = text.find("concepts:", at);
    if (at == std::string::npos || line == std::string::npos) {
      std::fprintf(stderr, "flexmdo-bench-study: %s has no study.concepts to restrict\n", case_path.c_str());
      return 2;
    }
    text.replace(line, text.find('\n', line) - line, "concepts: [" + concept + "]");
  }
  // Each row: (panel workers, DDS Security, a dashboard with one browser's
  // event stream, the concepts one after the other).
  std::vector<std::tuple<int, bool, bool, bool>> rows_plan;
  if (wanted("in-process")) rows_plan.push_back({0, false, false, false});
  if (wanted("in-process-serial")) rows_plan.push_back({0, false, false, true});
  if (wanted("dds1")) rows_plan.push_back({1, false, false, false});
  if (wanted("dds2")) rows_plan.push_back({2, false, false, false});
  if (wanted("dds2-serial")) rows_plan.push_back({2, false, false, true});
  if (wanted("dashboard")) rows_plan.push_back({1, false, true, false});
  if (wanted("secure")) rows_plan.push_back({1, true, false, false});
  if (rows_plan.empty()) {
    std::fprintf(stderr, "flexmdo-bench-study: --rows '%s' names none of in-process, in-process-serial, dds1, dds2, "
                 "dds2-serial, dashboard, secure\n",
                 rows.c_str());
    return 2;
  }
  fs::create_directories(work);
  const std::string bench_case = work + "/case.yaml";
  std::ofstream(bench_case) << text;
  const unsigned threads = std::max(2u, std::thread::hardware_concurrency());
  std::printf("flexmdo-bench-study: %s%s, %u hardware threads\n\n", case_path.c_str(),
              concept.empty() ? "" : (" (" + concept + " only)").c_str(), threads);
  std::printf("%-42s %9s %8s %8s %7s %10s %10s %9s  %s\n", "disciplines", "wall [s]", "loads", "reused", "steps",
              "panels", "iterations", "vs local", "verdict");
  nlohmann::json runs = nlohmann::json::array();
  double local_s = 0;
  const std::string sec = work + "/security";
  const bool have_security = wanted("secure") &&
      std::system((std::string(FLEXMDO_SOURCE_DIR) + "/deploy/security init " + sec + " >/dev/null").c_str()) == 0;
  const std::string secure_files = std::string(FLEXMDO_SOURCE_DIR) + "/deploy/profiles/qos.xml:" + sec + "/profiles.xml";
  if (!have_security && wanted("secure")) {
    std::printf("the secure row is left out: '%s/deploy/security init %s' failed\n\n", FLEXMDO_SOURCE_DIR, sec.c_str());
    rows_plan.erase(std::remove_if(rows_plan.begin(), rows_plan.end(), [](const auto& r) { return std::get<1>(r); }),
                    rows_plan.end());
  }
  std::vector<std::tuple<int, bool, bool, bool>> plan;
  for (int k = 0; k < repeat; ++k) plan.insert(plan.end(), rows_plan.begin(), rows_plan.end());
  for (const auto& [workers, secure, dashboard, serial] : plan) {
    // As deploy/run: the host's cores shared among the panel sizers.
    const unsigned per_worker = workers > 0 ? std::max(1u, threads / static_cast<unsigned>(workers)) : threads;
    std::vector<std::unique_ptr<testing::ChildProcess>> services;
    std::vector<std::string> service_names;
    RunOptions o;
    o.case_path = bench_case;
    o.study_dir = work + "/study-" + std::to_string(runs.size()) + "-" + std::to_string(workers) + (secure ? "-secure" : "") +
                  (dashboard ? "-dashboard" : "");
    if (secure) {
      o.dds.participant.profiles_file = secure_files;
      o.dds.participant.participant_profile = "flexmdo_secure_orchestrator";
    }
    o.quiet = true;
    o.in_process = workers == 0;
    o.in_process_options.threads = static_cast<int>(threads);
    if (workers > 0) {
      auto start = [&](std::vector<std::string> command) {
        std::vector<std::string> env;
        if (secure) {
          const std::string who = fs::path(command[0]).filename().string().substr(std::strlen("flexmdo-"));
          env = {"FLEXMDO_DDS_PROFILES=" + secure_files, "FLEXMDO_DDS_PROFILE=flexmdo_secure_" + who};
        }
        service_names.push_back(fs::path(command[0]).filename().string());
        services.push_back(std::make_unique<testing::ChildProcess>(std::move(command), env));
        if (!services.back()->wait_for_output("serving as", 30)) {
          std::fprintf(stderr, "a service did not start:\n%s\n", services.back()->output().c_str());
          std::exit(1);
        }
      };
      start({testing::bin("flexmdo-loads"), "serve", "--threads", std::to_string(threads)});
      for (int w = 0; w < workers; ++w) start({testing::bin("flexmdo-panel-sizer"), "serve", "--threads", std::to_string(per_worker)});
      start({testing::bin("flexmdo-section-sizer"), "serve"});
      start({testing::bin("flexmdo-condensation"), "serve"});
    }
    // The dashboard and a client that reads its event stream as a browser does.
    std::unique_ptr<testing::ChildProcess> dash;
    std::unique_ptr<httplib::Client> browser;
    std::thread stream;
    std::atomic<long> event_bytes{0};
    std::atomic<bool> done{false};
    int port = 0;
    if (dashboard) {
      dash = std::make_unique<testing::ChildProcess>(
          std::vector<std::string>{testing::bin("flexmdo-dashboard"), "serve", "--listen", "127.0.0.1:0"});
      if (!dash->wait_for_output("serving on http://127.0.0.1:", 30)) {
        std::fprintf(stderr, "the dashboard did not start:\n%s\n", dash->output().c_str());
        std::exit(1);
      }
      const std::string out = dash->output();
      port = std::stoi(out.substr(out.find("http://127.0.0.1:") + 17));
      browser = std::make_unique<httplib::Client>("127.0.0.1", port);
      browser->set_read_timeout(5, 0);
      stream = std::thread([&] {
        while (!done) {
          browser->Get("/events", [&](const char*, std::size_t n) {
            event_bytes += static_cast<long>(n);
            return !done.load();
          });
        }
      });
    }
    // The dashboard's CPU from here to the study's end: what it costs the
    // study (joining the domain before is not part of it).
    const double dashboard_cpu_before_s = dashboard ? testing::cpu_seconds(dash->pid()) : 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<Disciplines> d = o.in_process ? in_process_disciplines(o.in_process_options) : dds_disciplines(o.dds);
    const StudyCase c = read_study_case(o.case_path);
    StudySettings s;
    s.study_dir = o.study_dir;
    s.print = false;
    s.concepts_at_once = !serial;
    const StudyResult r = run_study(c, s, *d);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double dashboard_cpu_during_s = dashboard ? testing::cpu_seconds(dash->pid()) - dashboard_cpu_before_s : 0.0;
    if (workers == 0 && !serial) local_s = wall;
    std::string iterations, verdicts;
    for (const auto& cs : r.concepts) {
      iterations += (iterations.empty() ? "" : "+") + std::to_string(cs.iterations.size());
      verdicts += (verdicts.empty() ? "" : ", ") + cs.concept + " " + verdict_name(cs.verdict);
    }
    const auto& k = r.counters;
    std::string name = workers == 0 ? "in-process"
                                    : std::string(secure ? "secure " : "") + "DDS, " + std::to_string(workers) +
                                          " panel sizer" + (workers > 1 ? "s" : "") + " (" +
                                          std::to_string(per_worker) + " thread" + (per_worker > 1 ? "s" : "") +
                                          (workers > 1 ? " each)" : ")");
    nlohmann::json dashboard_stats;
    if (serial) name += ", one concept at a time";
    if (dashboard) {
      name += " + dashboard";
      std::this_thread::sleep_for(std::chrono::seconds(1));  // the last samples reach it
      httplib::Client stats_client("127.0.0.1", port);
      if (auto res = stats_client.Get("/stats")) dashboard_stats = nlohmann::json::parse(res->body);
      done = true;
      stream.join();
      dashboard_stats["cpu_s"] = testing::cpu_seconds(dash->pid());
      dashboard_stats["cpu_during_study_s"] = dashboard_cpu_during_s;
      dashboard_stats["event_stream_bytes"] = event_bytes.load();
      dash->stop();
    }
    std::printf("%-42s %9.2f %8d %8d %7d %10llu %10s %9.3f  %s\n", name.c_str(), wall, k.loads_calls, k.loads_reused,
                k.steps_computed, static_cast<unsigned long long>(k.panels_sized), iterations.c_str(),
                local_s > 0 ? wall / local_s : std::nan(""), verdicts.c_str());
    if (dashboard) {
      std::printf("%42s the dashboard: %s samples, %.2f s of CPU during the study (%.2f %% of its wall time on "
                  "one core, %.2f %% of the machine's %u), %.2f s in all with joining the domain, %.1f MB streamed\n",
                  "", dashboard_stats["samples"].dump().c_str(), dashboard_cpu_during_s,
                  100 * dashboard_cpu_during_s / wall, 100 * dashboard_cpu_during_s / (wall * threads), threads,
                  dashboard_stats["cpu_s"].get<double>(), event_bytes.load() / 1e6);
    }
    // Peak memory of each process of the run (in-process: this one, so far).
    nlohmann::json memory;
    std::string memory_line;
    if (workers == 0) {
      memory["flexmdo-bench-study (in-process)"] = testing::peak_memory_mib(::getpid());
    }
    for (std::size_t i = 0; i < services.size(); ++i) {
      std::string who = service_names[i];
      if (memory.contains(who)) who += " #2";
      memory[who] = testing::peak_memory_mib(services[i]->pid());
    }
    for (const auto& [who, mib] : memory.items()) {
      memory_line += (memory_line.empty() ? "" : ", ") + who + " " + std::to_string(static_cast<int>(mib.get<double>() + 0.5)) + " MiB";
    }
    std::printf("%42s peak memory: %s\n", "", memory_line.c_str());
    std::fflush(stdout);
    runs.push_back({{"disciplines", name}, {"dashboard", dashboard_stats}, {"peak_memory_mib", memory}, {"panel_sizer_workers", workers}, {"dds_security", secure}, {"concepts_at_once", !serial}, {"wall_time_s", wall},
                    {"loads_calls", k.loads_calls}, {"loads_reused", k.loads_reused},
                    {"steps_computed", k.steps_computed}, {"panels_sized", k.panels_sized},
                    {"ratio_to_in_process", local_s > 0 ? wall / local_s : 0.0}, {"verdict", verdict_name(r.verdict())},
                    {"iterations", iterations}});
  }
  if (keep) {
    std::printf("\nthe study directories are under %s\n", work.c_str());
  } else {
    fs::remove_all(work);
  }
  fs::create_directories(FLEXMDO_BENCH_DIR);
  std::ofstream(std::string(FLEXMDO_BENCH_DIR) + "/study.json")
      << nlohmann::json{{"case", case_path}, {"concept", concept.empty() ? "all" : concept},
                        {"hardware_threads", threads}, {"runs", runs}}
             .dump(1)
      << "\n";
  std::printf("\nwrote %s/study.json\n", FLEXMDO_BENCH_DIR);
  return 0;
}
