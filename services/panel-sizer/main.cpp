// flexmdo-panel-sizer: sizes composite fuselage panels for minimum mass per
// length and gives their equivalent sandwich properties.
//
//   flexmdo-panel-sizer size PANELS.yaml --out DIR [--threads N]  (no DDS; writes DIR/panels.json)
//   flexmdo-panel-sizer serve [--threads N]          (batches on flexmdo/panel-sizer/request)
//
// Concepts: foam-filled sandwich and foam-filled blade-stiffened (docs/panel.md).
#include "panel_node.hpp"

#include "flexmdo/dds/cli.hpp"
#include "flexmdo/dds/service_main.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/shutdown.hpp"
#include "flexmdo/util/errors.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace flexmdo::panel {

int run_size(const std::string& path, const std::string& out_dir, int threads) {
  const PanelBatch batch = read_panels_file(path);
  nlohmann::json all;
  std::printf("flexmdo-panel-sizer size %s (offline, no DDS): %zu panels on %d thread(s)\n", path.c_str(),
              batch.panels.size(), threads);
  BatchOptions o;
  o.sizing = batch.options;
  o.threads = threads;
  const std::vector<flexmdo::PanelDesign> designs =
      designs_of(batch.panels, size_panels(batch.panels, batch.concepts, o),
                 [&](std::size_t i) { return path + ": panel '" + batch.panels[i].id + "'"; });
  int infeasible = 0;
  for (const auto& d : designs) {
    auto j = to_json(d);
    j["solve_time_s"] = d.solve_time_s();
    all["panels"].push_back(j);
    infeasible += d.design_status() == flexmdo::DESIGN_FEASIBLE ? 0 : 1;
    std::printf("  %-18s %-9s %-10s %7.3f kg/m  %s  (%.1f ms)\n", d.panel_id().c_str(), j["concept"].get<std::string>().c_str(),
                d.design_status() == flexmdo::DESIGN_FEASIBLE ? "feasible" : "INFEASIBLE", d.mass_per_length_kg_per_m(),
                d.message().c_str(), 1e3 * d.solve_time_s());
  }
  std::filesystem::create_directories(out_dir);
  std::ofstream(out_dir + "/panels.json") << all.dump(1) << "\n";
  std::printf("  wrote %s/panels.json\n", out_dir.c_str());
  return infeasible == 0 ? 0 : 3;
}

int run_serve(const dds::ParticipantOptions& popts, const dds::ServerOptions& sopts, int threads) {
  return dds::run_service<PanelBatchRequestPubSubType, PanelBatchReplyPubSubType>(
      popts, "panel-sizer", "flexmdo-panel-sizer", [threads](dds::Participant&, dds::StatusPublisher&) {
        return [threads](const PanelBatchRequest& req, PanelBatchReply& rep) { rep.designs(size_batch(req, threads)); };
      },
      "", sopts);
}

}  // namespace flexmdo::panel

int main(int argc, char** argv) {
  CLI::App app{"flexmdo-panel-sizer: composite panel sizing and equivalent panel properties"};
  app.require_subcommand(1);
  flexmdo::dds::ParticipantOptions popts;
  flexmdo::dds::add_participant_options(app, popts);
  std::string path, out_dir = "panels-out";
  auto* size = app.add_subcommand("size", "size the panels of a file without DDS");
  size->add_option("panels", path, "panels file (YAML)")->required();
  size->add_option("--out", out_dir, "output folder");
  int threads = 1;
  const char* threads_help = "panels sized at once (threads); deploy/run gives each worker its share of the host's cores";
  size->add_option("--threads", threads, threads_help)->check(CLI::Range(1, 256));
  auto* serve = app.add_subcommand("serve", "size panel batches over DDS until SIGINT/SIGTERM");
  flexmdo::dds::ServerOptions sopts;
  serve->add_option("--threads", threads, threads_help)->check(CLI::Range(1, 256));
  flexmdo::dds::add_server_options(*serve, sopts);
  CLI11_PARSE(app, argc, argv);
  return flexmdo::dds::run_reporting_errors("flexmdo-panel-sizer", [&] {
    if (*size) return flexmdo::panel::run_size(path, out_dir, threads);
    if (*serve) return flexmdo::panel::run_serve(popts, sopts, threads);
    return 0;
  });
}
