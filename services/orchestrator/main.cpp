// flexmdo-orchestrator: the closed design loop of the paper (layer 0):
// loads -> section sizer (-> panel sizers) -> condensation -> loads, until
// the design and its loads converge (docs/orchestrator.md).
//
//   flexmdo-orchestrator run CASE.yaml --out STUDY_DIR        disciplines over DDS
//   flexmdo-orchestrator run CASE.yaml --out DIR --in-process no DDS: the same cores in this process
//   flexmdo-orchestrator resume STUDY_DIR                     continue a stopped study from its record
//   flexmdo-orchestrator serve                                run studies asked for on flexmdo/orchestrator/request
//   flexmdo-orchestrator submit CASE.yaml --out STUDY_DIR     a client of serve
//   flexmdo-orchestrator check CASE.yaml                      read and check every part of a case, build
//                                                             its loads model; compute nothing else
//
// Exit status: 0 every concept converged and stable; 3 a concept did not
// converge, is unstable or infeasible; 2 bad input; 1 a failure (e.g. a
// service missing after the discovery timeout).
#include "orchestrator_node.hpp"

#include "flexmdo/dds/cli.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <thread>

int main(int argc, char** argv) {
  using namespace flexmdo::orchestrator;
  CLI::App app{"flexmdo-orchestrator: the closed loop loads -> sections -> condensation -> loads of a flexible aircraft"};
  app.require_subcommand(1);
  RunOptions o;
  flexmdo::dds::add_participant_options(app, o.dds.participant);
  std::string condensation = "shell";
  auto add_transport = [&](CLI::App* s) {
    s->add_flag("--in-process", o.in_process, "run the disciplines in this process (no DDS)");
    s->add_option("--threads", o.in_process_options.threads, "in-process: panel sizing and gust threads")
        ->check(CLI::Range(1, 256));
    s->add_option("--condensation", condensation, "in-process: shell (flexmdo-condensation) or beam "
                                                  "(flexmdo-condensation-beam)")
        ->check(CLI::IsMember({"shell", "beam"}));
    s->add_option("--discovery-timeout-s", o.dds.discovery_timeout_s,
                  "DDS: seconds to wait for a worker of each service before failing")
        ->check(CLI::Range(1.0, 3600.0));
    s->add_option("--section-timeout-s", o.dds.section_timeout_s, "DDS: seconds one concept's section loop may take")
        ->check(CLI::Range(1.0, 86400.0));
    s->add_option("--stall-s", o.dds.stall_s,
                  "DDS: a worker that accepted a request and then sends no progress this long is stalled; "
                  "the request goes to another worker [s]")
        ->check(CLI::Range(0.05, 3600.0));
    s->add_flag("--quiet", o.quiet, "no progress lines");
    s->add_flag("--one-concept-at-a-time", o.one_concept_at_a_time,
                "run the concepts' loops one after the other (default: at once, one thread each)");
  };
  o.in_process_options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto* run = app.add_subcommand("run", "run the study of a case");
  run->add_option("case", o.case_path, "case file (YAML): aircraft, sections, optional condensation and study")->required();
  run->add_option("--out", o.study_dir, "study folder (must not hold a study yet)")->required();
  run->add_option("--study-id", o.study_id, "study id on the topics (default: the folder's name)");
  add_transport(run);
  auto* resume = app.add_subcommand("resume", "continue a stopped study from its study record (STUDY_DIR/study.sqlite)");
  resume->add_option("study_dir", o.study_dir, "study folder")->required();
  add_transport(resume);
  auto* check = app.add_subcommand("check", "read and check every part of a case (aircraft, sections, condensation, "
                                            "study) and build its loads model, without running anything");
  check->add_option("case", o.case_path, "case file (YAML)")->required();
  double submit_timeout_s = 3600;
  auto* submit = app.add_subcommand("submit", "send a case to a running serve and wait for its study");
  submit->add_option("case", o.case_path, "case file (YAML)")->required();
  submit->add_option("--out", o.study_dir,
                     "study folder on the serve's host: relative to its --studies-root, or absolute below it")
      ->required();
  submit->add_option("--study-id", o.study_id, "study id (default: the folder's name)");
  submit->add_option("--timeout-s", submit_timeout_s, "how long to wait for the study [s]")->check(CLI::Range(1.0, 604800.0));
  auto* serve = app.add_subcommand("serve", "run the studies asked for on flexmdo/orchestrator/request until SIGINT/SIGTERM");
  add_transport(serve);
  flexmdo::dds::add_server_options(*serve, o.server);
  serve->add_option("--studies-root", o.studies_root,
                    "the folder every study of this serve goes below (default: ./studies); others are refused");
  CLI11_PARSE(app, argc, argv);
  o.in_process_options.condensation =
      condensation == "beam" ? flexmdo::condensation::Implementation::Beam : flexmdo::condensation::Implementation::Shell;
  return flexmdo::dds::run_reporting_errors("flexmdo-orchestrator", [&] {
    if (*run) return run_study_command(o);
    if (*resume) {
      o.resume = true;
      o.case_path = o.study_dir + "/case.yaml";
      return run_study_command(o);
    }
    if (*serve) return serve_studies(o);
    if (*submit) return submit_study(o, submit_timeout_s);
    if (*check) return check_case(o.case_path);
    return 0;
  });
}
