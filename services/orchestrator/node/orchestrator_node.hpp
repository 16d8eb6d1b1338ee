#pragma once
// The orchestrator's commands: run or resume a study (and write its folder),
// serve studies over DDS, and submit one to a serve.
#include "disciplines.hpp"
#include "study.hpp"

#include <string>

namespace flexmdo::orchestrator {

struct RunOptions {
  std::string case_path, study_dir, study_id;
  /// serve: every study folder lies below this one (relative study_dir: below it).
  std::string studies_root = "studies";
  bool resume = false;
  bool in_process = false;
  bool quiet = false;
  bool one_concept_at_a_time = false;  ///< StudySettings::concepts_at_once = false
  InProcessOptions in_process_options;
  DdsDisciplineOptions dds;
  /// serve: progress period and handler deadline (a whole study is one request).
  dds::ServerOptions server = [] {
    dds::ServerOptions s;
    s.handler_deadline_s = 7 * 86400.0;
    return s;
  }();
};

/// Exit status of a study's verdict: 0 converged, 1 failed (a service missing or failing), 3 otherwise.
int exit_status(Verdict verdict);

/// Runs (or resumes) the study, writes the study folder, prints where the
/// report is. Returns exit_status of the verdict.
int run_study_command(const RunOptions& options);

/// The folder a StudyRequest names, inside `studies_root`: a relative path
/// is taken below it, an absolute one must lie below it. Throws InvalidInput
/// (naming both) for a folder outside it, before anything is written.
std::string study_dir_below(const std::string& studies_root, const std::string& requested);

/// Serves StudyRequest on flexmdo/orchestrator/request until SIGINT/SIGTERM;
/// writes only below options.studies_root.
int serve_studies(const RunOptions& options);

/// Sends a case to a serve and waits for its reply.
int submit_study(const RunOptions& options, double timeout_s);

/// Reads every part of a case as a study would and builds its loads model
/// (structure, modes, aerodynamics); prints a summary. Bad input throws
/// InvalidInput naming file, line and key (exit 2). Returns 0.
int check_case(const std::string& case_path);

}  // namespace flexmdo::orchestrator
