// flexmdo-bench-study: the example study end to end, in-process and over
// DDS with 1 and 2 panel-sizer workers (each service its own process on
// this host), and with 2 workers under DDS Security (deploy/security init:
// every process its own certified identity, everything encrypted): wall time, loads calls made and saved, panels sized, and the
// DDS / in-process time ratio. Prints a table and writes
// build/bench/study.json. Not a test.
//
//   flexmdo-bench-study [--case CASE.yaml] [--concept sandwich|stiffened]
#include "orchestrator_node.hpp"
#include "process.hpp"

#include "flexmdo/util/yaml_reader.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace flexmdo;
using namespace flexmdo::orchestrator;

int main(int argc, char** argv) {
  std::string case_path = std::string(FLEXMDO_SOURCE_DIR) + "/examples/bizjet.yaml", concept;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--case")) case_path = argv[i + 1];
    if (!std::strcmp(argv[i], "--concept")) concept = argv[i + 1];
  }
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
  fs::create_directories(work);
  const std::string bench_case = work + "/case.yaml";
  std::ofstream(bench_case) << text;
  const unsigned threads = std::max(2u, std::thread::hardware_concurrency());
  std::printf("flexmdo-bench-study: %s%s, %u hardware threads\n\n", case_path.c_str(),
              concept.empty() ? "" : (" (" + concept + " only)").c_str(), threads);
  std::printf("%-22s %9s %8s %8s %7s %10s %10s %9s  %s\n", "disciplines", "wall [s]", "loads", "reused", "steps",
              "panels", "iterations", "vs local", "verdict");
  nlohmann::json runs = nlohmann::json::array();
  double local_s = 0;
  const std::string sec = work + "/security";
  const bool have_security =
      std::system((std::string(FLEXMDO_SOURCE_DIR) + "/deploy/security init " + sec + " >/dev/null").c_str()) == 0;
  const std::string secure_files = std::string(FLEXMDO_SOURCE_DIR) + "/deploy/profiles/qos.xml:" + sec + "/profiles.xml";
  std::vector<std::pair<int, bool>> plan = {{0, false}, {1, false}, {2, false}};
  if (have_security) plan.push_back({2, true});
  for (const auto& [workers, secure] : plan) {
    std::vector<std::unique_ptr<testing::ChildProcess>> services;
    RunOptions o;
    o.case_path = bench_case;
    o.study_dir = work + "/study-" + std::to_string(workers) + (secure ? "-secure" : "");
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
        services.push_back(std::make_unique<testing::ChildProcess>(std::move(command), env));
        if (!services.back()->wait_for_output("serving as", 30)) {
          std::fprintf(stderr, "a service did not start:\n%s\n", services.back()->output().c_str());
          std::exit(1);
        }
      };
      start({testing::bin("flexmdo-loads"), "serve", "--threads", std::to_string(threads)});
      for (int w = 0; w < workers; ++w) start({testing::bin("flexmdo-panel-sizer"), "serve"});
      start({testing::bin("flexmdo-section-sizer"), "serve"});
      start({testing::bin("flexmdo-condensation"), "serve"});
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<Disciplines> d = o.in_process ? in_process_disciplines(o.in_process_options) : dds_disciplines(o.dds);
    const StudyCase c = read_study_case(o.case_path);
    StudySettings s;
    s.study_dir = o.study_dir;
    s.print = false;
    const StudyResult r = run_study(c, s, *d);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (workers == 0) local_s = wall;
    std::string iterations, verdicts;
    for (const auto& cs : r.concepts) {
      iterations += (iterations.empty() ? "" : "+") + std::to_string(cs.iterations.size());
      verdicts += (verdicts.empty() ? "" : ", ") + cs.concept + " " + verdict_name(cs.verdict);
    }
    const auto& k = r.counters;
    const std::string name = workers == 0 ? "in-process"
                                          : std::string(secure ? "secure " : "") + "DDS, " + std::to_string(workers) +
                                                " panel sizer" + (workers > 1 ? "s" : "");
    std::printf("%-22s %9.2f %8d %8d %7d %10llu %10s %9.3f  %s\n", name.c_str(), wall, k.loads_calls, k.loads_reused,
                k.steps_computed, static_cast<unsigned long long>(k.panels_sized), iterations.c_str(),
                wall / local_s, verdicts.c_str());
    std::fflush(stdout);
    runs.push_back({{"disciplines", name}, {"panel_sizer_workers", workers}, {"dds_security", secure}, {"wall_time_s", wall},
                    {"loads_calls", k.loads_calls}, {"loads_reused", k.loads_reused},
                    {"steps_computed", k.steps_computed}, {"panels_sized", k.panels_sized},
                    {"ratio_to_in_process", wall / local_s}, {"verdict", verdict_name(r.verdict())},
                    {"iterations", iterations}});
  }
  fs::remove_all(work);
  fs::create_directories(FLEXMDO_BENCH_DIR);
  std::ofstream(std::string(FLEXMDO_BENCH_DIR) + "/study.json")
      << nlohmann::json{{"case", case_path}, {"concept", concept.empty() ? "all" : concept},
                        {"hardware_threads", threads}, {"runs", runs}}
             .dump(1)
      << "\n";
  std::printf("\nwrote %s/study.json\n", FLEXMDO_BENCH_DIR);
  return 0;
}
