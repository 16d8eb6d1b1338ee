// flexmdo-loads: trim, discrete-gust response and internal loads of a
// flexible aircraft (the paper's DARLoads).
//
//   flexmdo-loads analyze CASE.yaml --out DIR [--export-state-space] [--threads 2]
//   flexmdo-loads serve [--threads 2]
//   flexmdo-loads request CASE.yaml --out DIR   (a client of a running serve)
//   flexmdo-loads stick-modes DECK.bdf [--count 10]  (a Nastran stick model's modes)
//   flexmdo-loads export-bdf CASE.yaml --out FILE.bdf  (the case's aircraft as bulk data, and FILE.yaml)
//
// serve reads flexmdo/loads/request, answers on flexmdo/loads/reply and
// publishes each load set on flexmdo/loads/load_set (durable, for monitors).
#include "loads_node.hpp"
#include "flexmdo/translate/loads.hpp"

#include "flexmdo/dds/cli.hpp"
#include "flexmdo/dds/service_main.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/shutdown.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/loads/bulk_data_export.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/loads/stick_fe.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace flexmdo::loads {

int run_analyze(const std::string& case_path, const std::string& out_dir, bool export_ss, int threads) {
  const Aircraft aircraft = read_case_file(case_path);
  const AnalysisResult r = analyze(aircraft, threads);
  const LinearModel model(aircraft);
  std::printf("flexmdo-loads analyze %s (offline, no DDS)\n", case_path.c_str());
  std::printf("  aircraft %s: %zu beams, %d DOFs, mass %.1f kg, %zu strips\n", aircraft.name.c_str(),
              aircraft.beams.size(), model.size(), model.total_mass_kg(), model.strips().size());
  std::printf("  trim: alpha %.3f deg, elevator %.3f deg, thrust %.0f N, lift %.1f N, weight %.1f N, residual %.1e\n",
              r.trim.angle_of_attack_rad * 180 / M_PI, r.trim.elevator_rad * 180 / M_PI, r.trim.thrust_N,
              r.trim.lift_N, r.trim.weight_N, r.trim.residual_norm);
  std::printf("  root equilibrium (spring forces vs force summation): %.1e relative\n", r.max_trim_equilibrium_error);
  std::printf("  first wing bending %.2f Hz (expected 3 to 8), first fuselage bending %.2f Hz (expected 5 to 15)\n",
              r.first_wing_bending_hz, r.first_fuselage_bending_hz);
  int shown = 0;
  for (const auto& m : r.free_modes) {
    if (m.frequency_hz < 0.05 || shown++ >= 8) continue;
    std::printf("    %7.2f Hz  %s\n", m.frequency_hz, m.description.c_str());
  }
  std::printf("  dynamic model: %s aerodynamics, elastic modes: %s, highest %.1f Hz\n",
              r.state_space.aerodynamics.c_str(), r.state_space.mode_selection.c_str(),
              r.state_space.highest_retained_hz);
  std::printf("  stability: %s (max real part %.3g 1/s)\n", r.stability.message.c_str(), r.stability.max_real_part_per_s);
  if (!r.motions.empty()) {
    std::size_t up = 0, down = 0;
    for (std::size_t g = 0; g < r.motions.size(); ++g) {
      if (r.motions[g].load_factor_max > r.motions[up].load_factor_max) up = g;
      if (r.motions[g].load_factor_min < r.motions[down].load_factor_min) down = g;
    }
    std::printf("  load factor n_z at the c.g.: %.3f (H = %g m, %s gust) to %.3f (H = %g m, %s gust)\n",
                r.motions[up].load_factor_max, r.gusts[up].gradient_m, r.gusts[up].sign > 0 ? "up" : "down",
                r.motions[down].load_factor_min, r.gusts[down].gradient_m, r.gusts[down].sign > 0 ? "up" : "down");
  }
  long steps = 0;
  for (const auto& c : r.cvode) steps += c.steps;
  std::printf("  %zu gust cases, %s %ld steps in all; wall time %.2f s\n", r.gusts.size(),
              aircraft.options.integrator == loads::Integrator::Cvode ? "CVODE" : "discrete (e^{A h})", steps, r.wall_time_s);
  for (std::size_t b = 0; b < r.force_summation_difference.size(); ++b) {
    std::printf("  force summation vs spring forces at the %s root: %.2e of the largest root load\n",
                aircraft.beams[b].name.c_str(), r.force_summation_difference[b]);
  }
  write_outputs(out_dir, aircraft, r, export_ss);
  std::printf("  wrote %s/loads.json, static_loads.csv, envelope.csv, root_histories.csv, motions.csv%s%s%s\n",
              out_dir.c_str(), r.monitoring.empty() ? "" : ", monitoring_histories.csv",
              r.fixed_controls ? ", motions_fixed_controls.csv" : "", export_ss ? ", state space (*.mtx)" : "");
  return r.stability.stable ? 0 : 3;
}

int run_serve(const dds::ParticipantOptions& popts, const dds::ServerOptions& sopts, int threads) {
  return dds::run_service<LoadsRequestPubSubType, LoadsReplyPubSubType>(
      popts, "loads", "flexmdo-loads",
      [threads](dds::Participant& participant, dds::StatusPublisher&) {
        auto live = std::make_shared<dds::Writer<LoadSetPubSubType>>(participant, dds::kLoadSetTopic,
                                                                     dds::profile::kStateWriter);
        return [live, threads](const LoadsRequest& req, LoadsReply& rep) {
          handle_request(req, rep, threads);
          live->write(rep.load_set());
        };
      },
      std::string(", load sets on '") + dds::kLoadSetTopic + "'", sopts);
}

int run_request(const dds::ParticipantOptions& popts, const std::string& case_path, const std::string& out_dir,
                double timeout_s) {
  const Aircraft aircraft = read_case_file(case_path);
  dds::ServiceClient<LoadsRequestPubSubType, LoadsReplyPubSubType> client(popts, "loads", "loads-client", "flexmdo-loads");
  LoadsRequest req = translate::to_idl(aircraft);
  req.header().study_id("flexmdo-loads-request");
  const auto t0 = std::chrono::steady_clock::now();
  const LoadsReply rep = client.call(req, timeout_s, std::min(20.0, timeout_s));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rep.status().code() != REPLY_OK) {
    std::fprintf(stderr, "flexmdo-loads request: the service answered: %s\n", rep.status().message().c_str());
    return 2;
  }
  std::filesystem::create_directories(out_dir);
  std::ofstream(out_dir + "/load_set.json") << to_json(rep.load_set()).dump(1) << "\n";
  const auto& set = rep.load_set();
  std::printf("flexmdo-loads request: %s analysed by %s in %.2f s over DDS\n", case_path.c_str(),
              rep.header().sender_instance().c_str(), s);
  for (const auto& c : set.components()) {
    if (c.beam_name() != "aft_fuselage" && c.beam_name() != "right_wing") continue;
    double mmax = -1e300, mmin = 1e300;
    for (const auto& e : c.envelope()) {
      if (e.station_m() != 0 || e.quantity() != LOAD_BENDING_Y) continue;
      (e.is_maximum() ? mmax : mmin) = e.correlated().bending_moment_y_N_m();
    }
    std::printf("  %s root bending moment y: 1 g %.0f N m, gust envelope [%.0f, %.0f] N m\n", c.beam_name().c_str(),
                c.static_loads()[0].bending_moment_y_N_m(), mmin, mmax);
  }
  std::printf("  closed loop %s; wrote %s/load_set.json\n", set.stable() ? "stable" : "UNSTABLE", out_dir.c_str());
  return set.stable() ? 0 : 3;
}

// Reads a Nastran stick model, assembles it and prints what it holds and
// its lowest modes (to compare with the deck's own SOL 103).
int run_stick_modes(const std::string& path, int count) {
  const auto t0 = std::chrono::steady_clock::now();
  const StickModel model = read_bulk_data(path);
  const StickMatrices m = assemble_stick(model);
  const double assembly_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("flexmdo-loads stick-modes %s: %zu GRIDs, %zu beams, %zu properties, %zu CONM2, %zu RBE2, %zu SPC1\n",
              path.c_str(), model.nodes.size(), model.beams.size(), model.properties.size(), model.masses.size(),
              model.rigid_links.size(), model.constraints.size());
  if (!model.ignored_cards.empty()) {
    std::printf("  not read:");
    for (const auto& [card, n] : model.ignored_cards) std::printf(" %s x%d", card.c_str(), n);
    std::printf("\n");
  }
  if (!m.unused_nodes.empty()) {
    std::printf("  %zu GRIDs used by no element, mass or rigid link are left out (first: %d)\n", m.unused_nodes.size(),
                m.unused_nodes.front());
  }
  std::printf("  %zu DOFs after rigid links and constraints, total mass %.6g kg, assembled in %.3f s\n", m.dofs.size(),
              m.total_mass_kg, assembly_s);
  const auto t1 = std::chrono::steady_clock::now();
  const StickModes modes = stick_modes(m, std::min<int>(count, static_cast<int>(m.dofs.size()) - 1));
  std::printf("  lowest %zu modes (%.3f s):\n", modes.frequencies_hz.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
  for (std::size_t k = 0; k < modes.frequencies_hz.size(); ++k) std::printf("  %4zu %14.6f Hz\n", k + 1, modes.frequencies_hz[k]);
  return 0;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw InvalidInput("cannot write " + path + " (is its folder writable?)");
}

// Writes the case's aircraft as bulk data (FILE) and the case that reads it
// back (FILE with .yaml), and says how far the deck's modes are from the
// case's own (the deck's axial and in-plane stiffness is finite).
int run_export_bdf(const std::string& case_path, const std::string& out_path, double rigid_factor) {
  const Aircraft aircraft = read_case_file(case_path);
  const LinearModel model(aircraft);
  BulkDataExportOptions options;
  options.rigid_factor = rigid_factor;
  const BulkDataExport exported = export_bulk_data(model, options);
  namespace fs = std::filesystem;
  const fs::path deck(out_path);
  if (deck.has_parent_path()) fs::create_directories(deck.parent_path());
  fs::path yaml = deck;
  yaml.replace_extension(".yaml");
  if (yaml == deck) throw InvalidInput("export-bdf: --out " + out_path + " would be overwritten by its case; give it a .bdf name");
  write_file(deck.string(), exported.deck);
  write_file(yaml.string(), deck_case_yaml(aircraft, exported.chains, deck.filename().string(), read_text_file(case_path), case_path));
  const LinearModel back(read_case_file(yaml.string()));
  std::printf("flexmdo-loads export-bdf %s: wrote %s and %s (rigid factor %.3g)\n", case_path.c_str(),
              deck.string().c_str(), yaml.string().c_str(), rigid_factor);
  const auto original = free_modes(model), read_back = free_modes(back);
  std::printf("  read back: %d DOFs, mass %.6g kg (the case's %.6g kg); lowest elastic modes, case / deck [Hz]:\n",
              back.size(), back.total_mass_kg(), model.total_mass_kg());
  std::vector<double> fa, fb;
  for (const auto& m : original) if (m.frequency_hz > 0.05) fa.push_back(m.frequency_hz);
  for (const auto& m : read_back) if (m.frequency_hz > 0.05) fb.push_back(m.frequency_hz);
  for (std::size_t k = 0; k < std::min<std::size_t>(8, std::min(fa.size(), fb.size())); ++k) {
    std::printf("  %2zu %10.4f %10.4f  %+.2e\n", k + 1, fa[k], fb[k], fb[k] / fa[k] - 1);
  }
  return 0;
}

}  // namespace flexmdo::loads

int main(int argc, char** argv) {
  CLI::App app{"flexmdo-loads: flexible-aircraft trim, discrete gust response and internal loads"};
  app.require_subcommand(1);
  flexmdo::dds::ParticipantOptions popts;
  flexmdo::dds::add_participant_options(app, popts);
  int threads = 1;
  auto* analyze = app.add_subcommand("analyze", "analyze a case file without DDS");
  std::string case_path, out_dir = "loads-out";
  bool export_ss = false;
  analyze->add_option("case", case_path, "case file (YAML)")->required();
  analyze->add_option("--out", out_dir, "output folder");
  analyze->add_flag("--export-state-space", export_ss, "also write A, B, C in Matrix Market");
  analyze->add_option("--threads", threads, "gust cases integrated in parallel")->check(CLI::Range(1, 64));
  auto* serve = app.add_subcommand("serve", "answer loads requests over DDS until SIGINT/SIGTERM");
  serve->add_option("--threads", threads, "gust cases integrated in parallel")->check(CLI::Range(1, 64));
  flexmdo::dds::ServerOptions sopts;
  flexmdo::dds::add_server_options(*serve, sopts);
  auto* request = app.add_subcommand("request", "send a case to a running flexmdo-loads serve and save its load set");
  double timeout_s = 300;
  request->add_option("case", case_path, "case file (YAML)")->required();
  request->add_option("--out", out_dir, "output folder");
  request->add_option("--timeout-s", timeout_s, "how long to wait for the answer [s]")->check(CLI::PositiveNumber);
  auto* stick = app.add_subcommand("stick-modes", "read a Nastran stick model (bulk data) and print its lowest modes (no DDS)");
  std::string deck;
  int count = 10;
  stick->add_option("deck", deck, "bulk data file (GRID, CBAR/CBEAM, PBAR/PBARL/PBEAM, MAT1, CONM2, RBE2, SPC1, INCLUDE)")
      ->required();
  stick->add_option("--count", count, "modes to compute")->check(CLI::Range(1, 500));
  auto* exporter = app.add_subcommand("export-bdf", "write a case's aircraft as Nastran bulk data, and the case that reads it back (no DDS)");
  std::string bdf_out;
  double rigid_factor = 1e6;
  exporter->add_option("case", case_path, "case file (YAML)")->required();
  exporter->add_option("--out", bdf_out, "bulk data file to write (its case beside it, .yaml)")->required();
  exporter->add_option("--rigid-factor", rigid_factor,
                       "axial and in-plane stiffness (rigid in the case) as this many times the bending stiffness")
      ->check(CLI::Range(1e2, 1e8));
  CLI11_PARSE(app, argc, argv);
  return flexmdo::dds::run_reporting_errors("flexmdo-loads", [&] {
    if (*stick) return flexmdo::loads::run_stick_modes(deck, count);
    if (*exporter) return flexmdo::loads::run_export_bdf(case_path, bdf_out, rigid_factor);
    if (*analyze) return flexmdo::loads::run_analyze(case_path, out_dir, export_ss, threads);
    if (*serve) return flexmdo::loads::run_serve(popts, sopts, threads);
    if (*request) return flexmdo::loads::run_request(popts, case_path, out_dir, timeout_s);
    return 0;
  });
}
