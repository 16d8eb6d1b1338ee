// flexmdo-bench-loads: cost of the loads analysis of examples/bizjet.yaml.
//  - one analysis: model, trim, state space, one 10 s gust;
//  - a sweep of 10 gust gradients (CS-25 range), on 1 and 2 threads;
//  - the same single analysis with 10, 20, 40, 80 sections per beam.
//  - Nastran stick models (bulk data) of 216 to 4000 nodes: import and
//    sparse assembly, and their 20 lowest modes (shift-invert Lanczos).
// Each case runs in a child process so that its peak memory is its own.
// Prints a table and writes build/bench/loads.json. Not a test.
#include "flexmdo/loads/analysis.hpp"
#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/loads/stick_fe.hpp"
#include "flexmdo/util/memory.hpp"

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

// The example's whole loads analysis as the study calls it (trim, every
// gust up and down) by each integrator, and the discrete one's envelope
// against CVODE's: the largest difference at any station and quantity,
// relative to that station's largest |value| of the quantity.
nlohmann::json run_integrator(const std::string& text, Integrator integrator, int threads) {
  Aircraft a = read_case_text(text, "bizjet.yaml");
  a.options.integrator = integrator;
  nlohmann::json j = {{"integrator", integrator == Integrator::Cvode ? "cvode" : "discrete"}, {"threads", threads}};
  {
    const auto t0 = Clock::now();
    const AnalysisResult r = analyze(a, threads);
    j["wall_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
    long steps = 0;
    for (const auto& s : r.cvode) steps += s.steps;
    j["gust_cases"] = r.gusts.size();
    j["steps"] = steps;
    nlohmann::json values = nlohmann::json::array();
    for (const auto& st : r.envelope) {
      for (const auto& p : st.points) values.push_back(p.value);
    }
    j["envelope"] = values;
  }
  // The same call again in this process, as a serving flexmdo-loads sees it
  // from its second request on (the first one's memory freed, kept in the process).
  const auto t1 = Clock::now();
  analyze(a, threads);
  j["wall_again_s"] = std::chrono::duration<double>(Clock::now() - t1).count();
  return j;
}

// One example case file (its structure from sections, a polyline, or a
// Nastran deck), one 60 m up gust: model build and whole analysis.
nlohmann::json run_example(const std::string& path) {
  Aircraft a = read_case_file(path);
  a.gust.up_and_down = false;
  a.gust.gradients_m = {60.0};
  const auto b0 = Clock::now();
  const LinearModel model(a);
  const double build = std::chrono::duration<double>(Clock::now() - b0).count();
  const auto t0 = Clock::now();
  const AnalysisResult r = analyze(a, 1);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  return {{"case", std::filesystem::path(path).filename().string()}, {"structure", a.stick ? "Nastran deck" : "sections"},
          {"model_dofs", model.size()}, {"model_build_s", build}, {"wall_s", wall},
          {"first_wing_bending_hz", r.first_wing_bending_hz}, {"stable", r.stability.stable}};
}

// A transport-like stick deck of `nodes` GRIDs: a fuselage chain with two
// swept, dihedralled wings and a tail as branches, a CONM2 on every node and
// the engines on RBE2-tied pylons; free-free (no SPC).
std::string stick_deck(int nodes) {
  std::ostringstream d;
  d << "BEGIN BULK\nMAT1,1,7.+10,2.7+10,,2700.\nPBARL,1,1,,TUBE\n,1.0,0.99\nPBARL,2,1,,BOX\n,1.2,0.3,0.01,0.008\n";
  const int per = std::max(4, nodes / 4);
  int id = 0;
  auto chain = [&](double x0, double y0, double z0, double dx, double dy, double dz, int n, int pid, int attach,
                   const char* v = "0.,0.,1.") {
    int first = id + 1;
    for (int i = 0; i < n; ++i) {
      ++id;
      d << "GRID," << id << ",," << x0 + dx * (i + 1) << "," << y0 + dy * (i + 1) << "," << z0 + dz * (i + 1) << "\n";
      d << "CONM2," << id << "," << id << ",0,50.,0.,0.,0.05\n,1.,0.,1.,0.,0.,1.\n";
      const int from = i == 0 ? attach : id - 1;
      if (from > 0) d << "CBAR," << id << "," << pid << "," << from << "," << id << "," << v << "\n";
    }
    return first;
  };
  chain(0, 0, 0, 30.0 / per, 0, 0, per, 1, 0);  // fuselage
  const int wing_root = per / 2;
  chain(15, 0, 0, 0.3 * 17.0 / per, 17.0 / per, 0.07 * 17.0 / per, per, 2, wing_root);
  chain(15, 0, 0, 0.3 * 17.0 / per, -17.0 / per, 0.07 * 17.0 / per, per, 2, wing_root);
  chain(28, 0, 0, 0.1 * 5.0 / per, 0, 5.0 / per, nodes - 3 * per, 2, per - 1, "0.,1.,0.");  // fin
  ++id;  // an engine on a pylon tied to a wing node
  d << "GRID," << id << ",,14.0,5.0,-1.5\nRBE2," << id << "," << per + per / 3 << ",123456," << id << "\n";
  d << "CONM2," << id << "," << id << ",0,2500.\n,400.,0.,2000.,0.,0.,2000.\nENDDATA\n";
  return d.str();
}

nlohmann::json run_stick(int nodes) {
  const std::string deck = stick_deck(nodes);
  const auto t0 = Clock::now();
  const StickModel m = read_bulk_data_text(deck, "bench.bdf");
  const StickMatrices mats = assemble_stick(m);
  const double assemble = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto t1 = Clock::now();
  const StickModes modes = stick_modes(mats, 20);
  const double eig = std::chrono::duration<double>(Clock::now() - t1).count();
  return {{"case", "stick " + std::to_string(m.nodes.size()) + " nodes"}, {"nodes", m.nodes.size()},
          {"dofs", mats.dofs.size()}, {"stiffness_nonzeros", mats.stiffness.nonZeros()}, {"import_assembly_s", assemble},
          {"modes_20_s", eig}, {"first_elastic_hz", modes.frequencies_hz[6]}};
}

// Runs a case in a child and returns its result with the child's peak RSS.
template <class Run>
nlohmann::json in_child_run(const std::string& name, Run run) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::string out;
    try {
      out = run().dump();
    } catch (const std::exception& e) {
      out = nlohmann::json{{"case", name}, {"error", e.what()}}.dump();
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
  flexmdo::keep_freed_memory();  // as every service (flexmdo/util/memory.hpp)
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
    const auto j = in_child_run(c.name, [&] { return run_case(text.str(), c); });
    all["cases"].push_back(j);
    if (j.contains("error")) {
      std::printf("%-38s error: %s\n", c.name.c_str(), j["error"].get<std::string>().c_str());
      continue;
    }
    std::printf("%-38s %6d %7d %9d %10.3f %10.4f %12ld %11.1f\n", c.name.c_str(), j["model_dofs"].get<int>(),
                j["states"].get<int>(), j["aero_elements"].get<int>(), j["wall_s"].get<double>(),
                j["model_build_s"].get<double>(), j["cvode_steps"].get<long>(), j["peak_rss_MiB"].get<double>());
  }
  std::printf("\nThe example's loads analysis (trim, 8 gradients up and down; the study's call) by integrator\n");
  std::printf("%-34s %8s %10s %10s %10s %22s %11s\n", "integrator", "threads", "wall [s]", "again [s]", "steps",
              "envelope vs CVODE", "peak [MiB]");
  nlohmann::json reference;
  for (const auto& [integrator, threads] : std::vector<std::pair<Integrator, int>>{
           {Integrator::Cvode, 1}, {Integrator::Cvode, 2}, {Integrator::Discrete, 1}, {Integrator::Discrete, 2}}) {
    const std::string name = integrator == Integrator::Cvode ? "CVODE (rtol 1e-6, the default)" : "discrete (e^{A h}, cubic hold)";
    auto j = in_child_run(name, [&] { return run_integrator(text.str(), integrator, threads); });
    if (j.contains("error")) {
      std::printf("%-34s error: %s\n", name.c_str(), j["error"].get<std::string>().c_str());
      continue;
    }
    if (reference.is_null()) reference = j["envelope"];
    // Per station and quantity (12 points each: 6 quantities x max, min), relative to its largest.
    double worst = 0;
    const auto& e = j["envelope"];
    for (std::size_t s = 0; s + 12 <= e.size() && e.size() == reference.size(); s += 12) {
      for (int q = 0; q < 6; ++q) {
        const double scale = std::max({1.0, std::abs(reference[s + 2 * q].get<double>()),
                                       std::abs(reference[s + 2 * q + 1].get<double>())});
        for (int k = 0; k < 2; ++k) {
          worst = std::max(worst, std::abs(e[s + 2 * q + k].get<double>() - reference[s + 2 * q + k].get<double>()) / scale);
        }
      }
    }
    j["envelope_difference_vs_cvode"] = worst;
    j.erase("envelope");
    all["integrators"].push_back(j);
    std::printf("%-34s %8d %10.3f %10.3f %10ld %22.2e %11.1f\n", name.c_str(), threads, j["wall_s"].get<double>(),
                j["wall_again_s"].get<double>(), j["steps"].get<long>(), worst, j["peak_rss_MiB"].get<double>());
  }
  std::printf("\nNastran stick models (free-free, a CONM2 on every node, one RBE2 engine)\n");
  std::printf("%-24s %7s %8s %12s %18s %14s %11s\n", "case", "nodes", "DOFs", "K nonzeros", "import+assembly [s]",
              "20 modes [s]", "peak [MiB]");
  for (int nodes : {216, 500, 2000, 4000}) {
    const auto j = in_child_run("stick", [&] { return run_stick(nodes); });
    all["stick_models"].push_back(j);
    if (j.contains("error")) {
      std::printf("stick %d nodes: error: %s\n", nodes, j["error"].get<std::string>().c_str());
      continue;
    }
    std::printf("%-24s %7d %8d %12ld %18.3f %14.3f %11.1f\n", j["case"].get<std::string>().c_str(), j["nodes"].get<int>(),
                j["dofs"].get<int>(), j["stiffness_nonzeros"].get<long>(), j["import_assembly_s"].get<double>(),
                j["modes_20_s"].get<double>(), j["peak_rss_MiB"].get<double>());
  }
  std::printf("\nThe example aircraft by its three structures (one 60 m gust, 1 thread)\n");
  std::printf("%-24s %14s %6s %10s %10s %12s %11s\n", "case", "structure", "DOFs", "build [s]", "wall [s]",
              "wing f1 [Hz]", "peak [MiB]");
  for (const char* name : {"bizjet.yaml", "kinked-wing.yaml", "stick-aircraft.yaml"}) {
    const std::string example = std::string(FLEXMDO_SOURCE_DIR) + "/examples/" + name;
    const auto j = in_child_run(name, [&] { return run_example(example); });
    all["example_structures"].push_back(j);
    if (j.contains("error")) {
      std::printf("%-24s error: %s\n", name, j["error"].get<std::string>().c_str());
      continue;
    }
    std::printf("%-24s %14s %6d %10.4f %10.3f %12.3f %11.1f\n", name, j["structure"].get<std::string>().c_str(),
                j["model_dofs"].get<int>(), j["model_build_s"].get<double>(), j["wall_s"].get<double>(),
                j["first_wing_bending_hz"].get<double>(), j["peak_rss_MiB"].get<double>());
  }
  std::filesystem::create_directories(FLEXMDO_BENCH_DIR);
  const std::string out = std::string(FLEXMDO_BENCH_DIR) + "/loads.json";
  std::ofstream(out) << all.dump(2) << "\n";
  std::printf("\nwrote %s\n", out.c_str());
  return 0;
}
