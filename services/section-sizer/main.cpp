// flexmdo-section-sizer: the frame-pitch loop along the aft fuselage (layer 2).
//
//   flexmdo-section-sizer size CASE.yaml --loads LOADS.json --out DIR
//       no DDS: panels sized in this process; writes DIR/sections.json, .csv
//   flexmdo-section-sizer size ... --panel-sizers dds
//       the same, with the panels sized by flexmdo-panel-sizer workers over DDS
//   flexmdo-section-sizer serve
//       SectionRequest on flexmdo/section-sizer/request, panels sized by the
//       panel-sizer workers it finds (in parallel)
//   flexmdo-section-sizer request CASE.yaml --loads LOADS.json --out DIR
//       a client of a running serve (one request per concept)
#include "section_node.hpp"
#include "flexmdo/translate/idl.hpp"
#include "flexmdo/translate/section.hpp"

#include "flexmdo/panel/batch.hpp"

#include "flexmdo/dds/cli.hpp"
#include "flexmdo/dds/entities.hpp"
#include "flexmdo/dds/service_main.hpp"
#include "flexmdo/dds/shutdown.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/util/clock.hpp"
#include "flexmdo/util/errors.hpp"

#include "statusPubSubTypes.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

namespace flexmdo::section {

namespace {

struct Overrides {
  std::string concept, frame;
  double max_frame_pitch_m = -1;
};

std::vector<SectionJob> jobs_of(const std::string& case_path, const std::string& loads_path, const Overrides& ov) {
  const SectionCase c = read_section_case(case_path);
  const LoadTable table = read_loads_file(loads_path);
  validate(table, c.outline.length_m);
  std::vector<SectionJob> jobs;
  for (SectionOptions o : c.runs) {
    if (!ov.concept.empty() && ov.concept != concept_name(o.concept)) continue;
    if (ov.frame == "none") o.frame.model = FrameModel::None;
    if (ov.frame == "shanley") o.frame.model = FrameModel::Shanley;
    if (ov.frame == "fixed_mass") o.frame.model = FrameModel::FixedMass;
    if (ov.max_frame_pitch_m >= 0) o.max_frame_pitch_m = ov.max_frame_pitch_m;
    validate(o);
    jobs.push_back({c.outline, table, o, c.safety_factor});
  }
  if (jobs.empty()) {
    throw InvalidInput(case_path + ": sections.concepts has no run of concept '" + ov.concept + "'");
  }
  return jobs;
}

void print_section(const SectionResult& s) {
  std::printf("    section %d: start %6.3f m, Ls %6.3f m, %8.3f kg/m (panels %.3f, frame %.3f kg)%s  %s\n", s.index,
              s.start_station_m, s.frame_pitch_m, s.mass_per_length_kg_per_m, s.panel_mass_per_length_kg_per_m,
              s.frame_mass_kg, s.feasible ? "" : "  INFEASIBLE", s.limiting.c_str());
  std::fflush(stdout);
}

int report(const std::string& out_dir, const std::vector<nlohmann::json>& runs) {
  write_outputs(out_dir, runs);
  int bad = 0;
  for (const auto& r : runs) {
    std::printf("  %s: %zu sections, %.2f kg, %llu panels sized in %.2f s%s\n", r["concept"].get<std::string>().c_str(),
                r.value("sections", nlohmann::json::array()).size(), r["total_mass_kg"].get<double>(),
                r["panels_sized"].get<unsigned long long>(), r["wall_time_s"].get<double>(),
                r["feasible"].get<bool>() ? "" : ("  NOT FEASIBLE: " + r["message"].get<std::string>()).c_str());
    bad += r["feasible"].get<bool>() ? 0 : 1;
  }
  std::printf("  wrote %s/sections.json and sections.csv\n", out_dir.c_str());
  return bad == 0 ? 0 : 3;
}

}  // namespace

int run_size(const dds::ParticipantOptions& popts, const std::string& case_path, const std::string& loads_path,
             const std::string& out_dir, const Overrides& ov, int threads, const std::string& panel_sizers) {
  const auto jobs = jobs_of(case_path, loads_path, ov);
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::StatusTracker> tracker;
  std::unique_ptr<PanelClient> client;
  if (panel_sizers == "dds") {
    participant = std::make_unique<dds::Participant>(popts);
    tracker = std::make_unique<dds::StatusTracker>(*participant);
    client = std::make_unique<PanelClient>(*participant, dds::service_topics("panel-sizer"),
                                           dds::make_identity("section-sizer", "flexmdo-section-sizer"), *tracker);
    tracker->wait_for("panel-sizer", 1, 10);
  }
  std::printf("flexmdo-section-sizer size %s with %s (panels %s)\n", case_path.c_str(), loads_path.c_str(),
              panel_sizers == "dds" ? "over DDS" : ("in-process, " + std::to_string(threads) + " threads").c_str());
  std::vector<nlohmann::json> runs;
  const auto speeds = std::make_shared<domain::WorkerSpeeds>();  // what each run learns of the workers serves the next
  for (const auto& job0 : jobs) {
    const flexmdo::SectionRequest request = translate::to_idl(job0);
    const SectionJob job = translate::from_idl(request);  // the same path as serve
    std::printf("  %s, Lmin %.3f m, Lmax %s, frames %s:\n", concept_name(job.options.concept), job.options.min_frame_pitch_m,
                job.options.max_frame_pitch_m > 0 ? (std::to_string(job.options.max_frame_pitch_m) + " m").c_str()
                                                  : "the length left",
                frame_model_name(job.options.frame.model));
    const PanelBatchSizer sizer = client ? dds_sizer(*client, *tracker, job.options.concept, job.safety_factor, {}, 1, speeds)
                                         : panel::batch_sizer(job.options.concept, job.safety_factor, threads);
    const SectionLoopResult result = size_sections(job.outline, job.loads, job.options, sizer, print_section);
    runs.push_back(to_json(request, translate::to_idl(result)));
  }
  return report(out_dir, runs);
}

int run_serve(const dds::ParticipantOptions& popts, const dds::ServerOptions& sopts, double panel_timeout_s,
              double stall_s) {
  dds::CallOptions call;
  call.timeout_s = panel_timeout_s;
  call.discovery_timeout_s = std::min(30.0, panel_timeout_s);
  call.stall_s = stall_s;
  return dds::run_service<SectionRequestPubSubType, SectionDesignPubSubType>(
      popts, "section-sizer", "flexmdo-section-sizer",
      [call](dds::Participant& participant, dds::StatusPublisher& status) {
        // The panel-sizer client: its workers are found on flexmdo/status.
        auto tracker = std::make_shared<dds::StatusTracker>(participant);
        auto client = std::make_shared<PanelClient>(participant, dds::service_topics("panel-sizer"), status.identity(),
                                                    *tracker);
        // Within a study, one progress sample per section designed.
        auto progress = std::make_shared<dds::Writer<StudyProgressPubSubType>>(participant, dds::kStudyProgressTopic,
                                                                             dds::profile::kStateWriter);
        // How fast each panel sizer answers, learnt by every request's
        // section loop for the next (dds_sizer): a slow worker gets its share.
        auto speeds = std::make_shared<domain::WorkerSpeeds>();
        return [tracker, client, call, progress, speeds](const SectionRequest& req, SectionDesign& rep) {
          const auto t0 = std::chrono::steady_clock::now();
          auto on_section = [&](const SectionResult& s) {
            if (req.header().study_id().empty()) return;
            StudyProgress p;
            p.study_id(req.header().study_id());
            p.outer_iteration(req.header().outer_iteration());
            p.discipline("section-sizer");
            // "<concept>: section N: ...", as the orchestrator's own samples
            // name their concept: a study's concepts run at once.
            p.phase(std::string(domain::concept_name(translate::from_idl(req.concept(), "SectionRequest.concept"))) +
                    ": " + progress_phase(s));
            p.sections_done(s.index);
            p.sections_total(-1);
            p.elapsed_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            p.time_stamp_unix_ns(unix_time_ns());
            try {
              progress->write(p);
            } catch (const dds::DdsError&) {
              // progress is for monitors only
            }
          };
          handle_request(
              req, rep,
              [&](PanelConcept concept, double safety_factor) {
                return dds_sizer(*client, *tracker, concept, safety_factor, call, 1, speeds);
              },
              on_section);
        };
      },
      "", sopts);
}

int run_request(const dds::ParticipantOptions& popts, const std::string& case_path, const std::string& loads_path,
                const std::string& out_dir, const Overrides& ov, double timeout_s) {
  const auto jobs = jobs_of(case_path, loads_path, ov);
  dds::ServiceClient<SectionRequestPubSubType, SectionDesignPubSubType> client(popts, "section-sizer", "section-client",
                                                                              "flexmdo-section-sizer");
  std::vector<nlohmann::json> runs;
  for (const auto& job : jobs) {
    const flexmdo::SectionRequest req = translate::to_idl(job);
    const SectionDesign rep = client.call(req, timeout_s, std::min(20.0, timeout_s));
    if (rep.status().code() != REPLY_OK && rep.status().code() != REPLY_INFEASIBLE) {
      std::fprintf(stderr, "flexmdo-section-sizer request: the service answered: %s\n", rep.status().message().c_str());
      return 2;
    }
    std::printf("  %s sized by %s\n", concept_name(job.options.concept), rep.header().sender_instance().c_str());
    runs.push_back(to_json(req, rep));
  }
  return report(out_dir, runs);
}

}  // namespace flexmdo::section

int main(int argc, char** argv) {
  CLI::App app{"flexmdo-section-sizer: frame pitch and panels of every aft fuselage section"};
  app.require_subcommand(1);
  flexmdo::dds::ParticipantOptions popts;
  flexmdo::dds::add_participant_options(app, popts);
  std::string case_path, loads_path, out_dir = "sections-out", panel_sizers = "in-process";
  flexmdo::section::Overrides ov;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  double timeout_s = 600;
  auto add_case = [&](CLI::App* s) {
    s->add_option("case", case_path, "case file (YAML) with materials and sections")->required();
    s->add_option("--loads", loads_path, "loads.json of flexmdo-loads analyze, or load_set.json")->required();
    s->add_option("--out", out_dir, "output folder");
    s->add_option("--concept", ov.concept, "run only this concept of the case")->check(CLI::IsMember({"sandwich", "stiffened"}));
    s->add_option("--frame", ov.frame, "override the frame model")->check(CLI::IsMember({"none", "shanley", "fixed_mass"}));
    s->add_option("--max-frame-pitch", ov.max_frame_pitch_m, "override Lmax [m]; 0: the length left");
  };
  auto* size = app.add_subcommand("size", "size the sections of a case without DDS (or with --panel-sizers dds)");
  add_case(size);
  size->add_option("--threads", threads, "in-process panel sizing threads")->check(CLI::Range(1, 256));
  size->add_option("--panel-sizers", panel_sizers, "in-process, or dds (flexmdo-panel-sizer workers)")
      ->check(CLI::IsMember({"in-process", "dds"}));
  auto* serve = app.add_subcommand("serve", "serve section requests over DDS until SIGINT/SIGTERM");
  serve->add_option("--panel-timeout-s", timeout_s, "how long to wait for a panel batch [s]")->check(CLI::Range(1.0, 86400.0));
  flexmdo::dds::ServerOptions sopts;
  flexmdo::dds::add_server_options(*serve, sopts);
  // A section request mostly waits on the panel sizers: several at once
  // (a study's concepts, several studies) share them instead of queueing.
  sopts.concurrent_requests = 4;
  flexmdo::dds::add_concurrency_option(*serve, sopts, ": section loops sharing the panel sizers");
  double stall_s = 10.0;
  serve->add_option("--stall-s", stall_s,
                    "a panel-sizer worker that sends no progress this long is stalled: its batch goes to another [s]")
      ->check(CLI::Range(0.05, 3600.0));
  auto* request = app.add_subcommand("request", "send the case's runs to a running serve");
  add_case(request);
  request->add_option("--timeout-s", timeout_s, "how long to wait for each run [s]")->check(CLI::Range(1.0, 86400.0));
  CLI11_PARSE(app, argc, argv);
  return flexmdo::dds::run_reporting_errors("flexmdo-section-sizer", [&] {
    if (*size) return flexmdo::section::run_size(popts, case_path, loads_path, out_dir, ov, threads, panel_sizers);
    if (*serve) return flexmdo::section::run_serve(popts, sopts, timeout_s, stall_s);
    if (*request) return flexmdo::section::run_request(popts, case_path, loads_path, out_dir, ov, timeout_s);
    return 0;
  });
}
