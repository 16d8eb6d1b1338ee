// flexmdo-bench-loads: cost of the loads analysis of examples/bizjet.yaml.
//  - one analysis: model, trim, state space, one 10 s gust;
//  - a sweep of 10 gust gradients (CS-25 range), on 1 and 2 threads;
//  - the same single analysis with 10, 20, 40, 80 sections per beam.
// Each case runs in a child process so that its peak memory is its own.
// Prints a table and writes build/bench/loads.json. Not a test.
#include "flexmdo/loads/analysis.hpp"
#include "flexmdo/loads/case_file.hpp"

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

namespace {

using namespace flexmdo::loads;
using Clock = std::chrono::steady_clock;

struct Case {
  std::string name;
  int sections_per_beam = 0;  // 0: as in the file
  int gusts = 1;
  int threads = 1;
  bool lattice = false;       // aerodynamics: vortex lattice at its defaults
  bool unsteady = false;      // aerodynamics: unsteady strips (Wagner lag states, Kussner gust)
};

nlohmann::json run_case(const std::string& text, const Case& c) {
  std::string yaml = text;
  if (c.sections_per_beam > 0) {
    yaml = std::regex_replace(yaml, std::regex("element_count: [0-9]+"),
                              "element_count: " + std::to_string(c.sections_per_beam));
  }
  Aircraft a = read_case_text(yaml, "bizjet.yaml");
  if (c.lattice) a.aerodynamics.method = AeroMethod::VortexLattice;
  a.aerodynamics.unsteady = c.unsteady;
  a.gust.up_and_down = false;
  a.gust.gradients_m.clear();
  for (int g = 0; g < c.gusts; ++g) a.gust.gradients_m.push_back(c.gusts == 1 ? 60.0 : 9.0 + 98.0 * g / (c.gusts - 1));
  const auto t0 = Clock::now();
  const AnalysisResult r = analyze(a, c.threads);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  long steps = 0;
  for (const auto& s : r.cvode) steps += s.steps;
  const auto b0 = Clock::now();
  const LinearModel model(a);
  const double build = std::chrono::duration<double>(Clock::now() - b0).count();
  return {{"case", c.name}, {"sections_per_beam", c.sections_per_beam}, {"gusts", c.gusts},
          {"threads", c.threads}, {"model_dofs", model.size()}, {"states", r.state_space.a.rows()},
          {"aerodynamics", r.state_space.aerodynamics}, {"aero_elements", static_cast<int>(model.strips().size())},
          {"wall_s", wall}, {"model_build_s", build}, {"cvode_steps", steps}, {"stable", r.stability.stable}};
}

// Runs a case in a child and returns its result with the child's peak RSS.
nlohmann::json in_child(const std::string& text, const Case& c) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::string out;
    try {
      out = run_case(text, c).dump();
    } catch (const std::exception& e) {
      out = nlohmann::json{{"case", c.name}, {"error", e.what()}}.dump();
    }
    (void)!write(fds[1], out.data(), out.size());
    _exit(0);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  auto j = nlohmann::json::parse(out);
  j["peak_rss_MiB"] = usage.ru_maxrss / 1024.0;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(FLEXMDO_SOURCE_DIR) + "/examples/bizjet.yaml";
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "flexmdo-bench-loads: cannot read %s\n", path.c_str());
    return 1;
  }
  std::stringstream text;
  text << in.rdbuf();
  const std::vector<Case> cases = {{"one gust (example)", 0, 1, 1},   {"sweep of 10 gusts, 1 thread", 0, 10, 1},
                                   {"sweep of 10 gusts, 2 threads", 0, 10, 2}, {"one gust, 10 sections/beam", 10, 1, 1},
                                   {"one gust, 20 sections/beam", 20, 1, 1},   {"one gust, 40 sections/beam", 40, 1, 1},
                                   {"one gust, 80 sections/beam", 80, 1, 1},
                                   {"one gust, vortex lattice", 0, 1, 1, true},
                                   {"sweep of 10 gusts, 1 thread, lattice", 0, 10, 1, true},
                                   {"one gust, unsteady strips", 0, 1, 1, false, true},
                                   {"sweep of 10 gusts, 1 thread, unsteady", 0, 10, 1, false, true}};
  nlohmann::json all;
  all["case_file"] = path;
  all["machine"] = {{"cores", std::thread::hardware_concurrency()}};
  std::printf("flexmdo-bench-loads: %s (30 elastic modes in the dynamic model)\n\n", path.c_str());
  std::printf("%-38s %6s %7s %9s %10s %10s %12s %11s\n", "case", "DOFs", "states", "elements", "wall [s]",
              "build [s]", "CVODE steps", "peak [MiB]");
  for (const auto& c : cases) {
    const auto j = in_child(text.str(), c);
    all["cases"].push_back(j);
    if (j.contains("error")) {
      std::printf("%-38s error: %s\n", c.name.c_str(), j["error"].get<std::string>().c_str());
      continue;
    }
    std::printf("%-38s %6d %7d %9d %10.3f %10.4f %12ld %11.1f\n", c.name.c_str(), j["model_dofs"].get<int>(),
                j["states"].get<int>(), j["aero_elements"].get<int>(), j["wall_s"].get<double>(),
                j["model_build_s"].get<double>(), j["cvode_steps"].get<long>(), j["peak_rss_MiB"].get<double>());
  }
  std::filesystem::create_directories(FLEXMDO_BENCH_DIR);
  const std::string out = std::string(FLEXMDO_BENCH_DIR) + "/loads.json";
  std::ofstream(out) << all.dump(2) << "\n";
  std::printf("\nwrote %s\n", out.c_str());
  return 0;
}
