#include "orchestrator_node.hpp"

#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/service_main.hpp"
#include "flexmdo/dds/status.hpp"
#include "flexmdo/dds/topics.hpp"
#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/loads/structure.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include "orchestratorPubSubTypes.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

namespace flexmdo::orchestrator {

int exit_status(Verdict v) { return v == Verdict::Converged ? 0 : v == Verdict::Failed ? 1 : 3; }

namespace {

std::unique_ptr<Disciplines> make_disciplines(const RunOptions& o) {
  return o.in_process ? in_process_disciplines(o.in_process_options) : dds_disciplines(o.dds);
}

StudyResult study(const RunOptions& o, Disciplines& disciplines) {
  const StudyCase c = read_study_case(o.case_path);
  StudySettings s;
  s.study_dir = o.study_dir;
  s.study_id = o.study_id;
  s.resume = o.resume;
  s.print = !o.quiet;
  s.concepts_at_once = !o.one_concept_at_a_time;
  StudyResult r = run_study(c, s, disciplines);
  write_study_outputs(c, s, r);
  return r;
}

}  // namespace

int run_study_command(const RunOptions& o) {
  if (o.resume && !std::filesystem::exists(o.case_path)) {
    throw InvalidInput(o.study_dir + ": no case.yaml here; is it a study folder of flexmdo-orchestrator run?");
  }
  auto disciplines = make_disciplines(o);
  const StudyResult r = study(o, *disciplines);
  const auto& k = r.counters;
  std::printf("flexmdo-orchestrator: study '%s' %s in %.1f s\n", r.study_id.c_str(), verdict_name(r.verdict()),
              r.wall_time_s);
  for (const auto& c : r.concepts) {
    std::printf("  %-9s %s: %s\n", c.concept.c_str(), verdict_name(c.verdict), c.message.c_str());
  }
  std::printf("  loads: %d called, %d reused; steps: %d computed, %d from the study record, %d repeats; %llu panels sized\n",
              k.loads_calls, k.loads_reused, k.steps_computed, k.steps_recorded, k.steps_repeated,
              static_cast<unsigned long long>(k.panels_sized));
  std::printf("  report: %s/report.html (results.json, sections.csv, plots beside it)\n", o.study_dir.c_str());
  return exit_status(r.verdict());
}

std::string study_dir_below(const std::string& studies_root, const std::string& requested) {
  namespace fs = std::filesystem;
  const fs::path root = fs::weakly_canonical(fs::absolute(studies_root));
  const fs::path asked(requested);
  const fs::path dir = fs::weakly_canonical(asked.is_absolute() ? asked : root / asked);
  const fs::path inside = dir.lexically_relative(root);
  if (requested.empty() || inside.empty() || inside == "." || *inside.begin() == "..") {
    throw InvalidInput("StudyRequest.study_dir = '" + requested + "' is not a folder below this serve's studies root " +
                       root.string() + " (flexmdo-orchestrator serve --studies-root); give a folder name below it");
  }
  return dir.string();
}

int serve_studies(const RunOptions& o) {
  return dds::run_service<StudyRequestPubSubType, StudyReplyPubSubType>(
      o.dds.participant, "orchestrator", "flexmdo-orchestrator",
      [o](dds::Participant&, dds::StatusPublisher&) {
        std::shared_ptr<Disciplines> disciplines = make_disciplines(o);
        return [o, disciplines](const StudyRequest& req, StudyReply& rep) {
          if (req.study_dir().empty()) throw InvalidInput("StudyRequest.study_dir is empty; give the study folder");
          if (req.case_yaml().empty()) throw InvalidInput("StudyRequest.case_yaml is empty; give the case's text");
          RunOptions run = o;
          run.study_dir = study_dir_below(o.studies_root, req.study_dir());  // before anything is written
          run.resume = req.resume();
          run.study_id = req.header().study_id();
          std::filesystem::create_directories(run.study_dir);
          run.case_path = run.study_dir + "/case.yaml";
          if (!run.resume) {
            if (std::filesystem::exists(run.study_dir + "/study.sqlite")) {
              throw InvalidInput("StudyRequest.study_dir = " + run.study_dir + " already holds a study; set resume");
            }
            // A Nastran case's deck travels in the request; the case reads it
            // from the study folder, never a path of this host the case names.
            std::string text = req.case_yaml();
            if (case_names_deck(text)) {
              if (req.nastran_bulk_data().empty()) {
                throw InvalidInput("StudyRequest.nastran_bulk_data is empty, but case_yaml names a nastran_bulk_data "
                                   "deck; the deck travels in the request (flexmdo-orchestrator submit sends it)");
              }
              std::ofstream(run.study_dir + "/" + kStudyDeckFile) << req.nastran_bulk_data();
              text = case_text_naming_deck(text, kStudyDeckFile, "StudyRequest.case_yaml");
            }
            std::ofstream(run.case_path) << text;
          }
          const StudyResult r = study(run, *disciplines);
          rep.study_id(r.study_id);
          rep.verdict(verdict_name(r.verdict()));
          rep.study_dir(run.study_dir);
          rep.results_json(r.results.dump());
        };
      },
      ", studies on 'flexmdo/orchestrator/request'", o.server);
}

int check_case(const std::string& case_path) {
  const StudyCase c = read_study_case(case_path);
  const loads::LinearModel model(c.aircraft);
  std::printf("flexmdo-orchestrator check: %s is a valid case: aircraft '%s', %zu beams, %d model DOFs, "
              "%zu concept(s), %zu condensation master stations\n",
              case_path.c_str(), c.aircraft.name.c_str(), c.aircraft.beams.size(), model.size(),
              c.sections.runs.size(), c.condensation.master_station_m().size());
  return 0;
}

int submit_study(const RunOptions& o, double timeout_s) {
  StudyRequest req;
  std::string text = read_text_file(o.case_path);
  if (case_names_deck(text)) {
    // The deck as the loads service gets it too: written back, one text.
    const loads::Aircraft aircraft = loads::read_case_file(o.case_path);
    if (aircraft.stick) {
      req.nastran_bulk_data(loads::write_bulk_data(aircraft.stick->model));
      text = case_text_naming_deck(text, kStudyDeckFile, o.case_path);
    }
  }
  req.case_yaml(text);
  req.case_name(o.case_path);
  req.study_dir(o.study_dir);  // the serve takes a relative folder below its studies root
  req.resume(o.resume);
  req.header().study_id(o.study_id);
  dds::ServiceClient<StudyRequestPubSubType, StudyReplyPubSubType> client(o.dds.participant, "orchestrator",
                                                                          "study-client", "flexmdo-orchestrator");
  const StudyReply rep = client.call(req, timeout_s, o.dds.discovery_timeout_s);
  if (rep.status().code() != REPLY_OK) {
    std::fprintf(stderr, "flexmdo-orchestrator submit: the orchestrator answered: %s\n", rep.status().message().c_str());
    return 2;
  }
  std::printf("flexmdo-orchestrator submit: study '%s' %s; report %s/report.html (on %s)\n", rep.study_id().c_str(),
              rep.verdict().c_str(), rep.study_dir().c_str(), rep.header().sender_instance().c_str());
  return rep.verdict() == "converged" ? 0 : 3;
}

}  // namespace flexmdo::orchestrator
