#pragma once
// The study: the case, the closed loop of each concept over the
// disciplines, the study record, and the study folder's outputs
// (docs/orchestrator.md).
#include "disciplines.hpp"
#include "section_node.hpp"
#include "study_record.hpp"

#include "flexmdo/loads/model.hpp"
#include "flexmdo/orchestrator/loop.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace flexmdo::orchestrator {

/// Everything a study reads from its case file, checked.
struct StudyCase {
  std::string path;                          ///< where it was read from
  std::string text;                          ///< its text, copied into the study folder
  loads::Aircraft aircraft;
  section::SectionCase sections;             ///< outline, materials, runs of the concepts studied
  flexmdo::CondensationRequest condensation; ///< outline, mesh and master stations; no sections yet
  StudyOptions options;
};

/// Reads the case: aircraft, sections, condensation and `study:` (optional;
/// the defaults of StudyOptions). Strict: names file, line, key and range.
StudyCase read_study_case(const std::string& path);

/// A Nastran aircraft's deck in a study folder, beside case.yaml: written
/// there (INCLUDEs resolved) when the study starts, and sent in a
/// StudyRequest, so the folder resumes and a remote serve runs it alone.
inline constexpr const char* kStudyDeckFile = "aircraft.bdf";
/// Whether the case's text has the key aircraft.nastran_bulk_data.
bool case_names_deck(const std::string& text);
/// The case's text with the value of its nastran_bulk_data key replaced by
/// `deck_file` (comments and layout kept). InvalidInput naming `where` if
/// the key is not there exactly once.
std::string case_text_naming_deck(const std::string& text, const std::string& deck_file, const std::string& where);

struct StudySettings {
  std::string study_dir;
  std::string study_id;  ///< default: the study folder's name
  bool resume = false;   ///< false: the folder must not hold a study yet
  bool print = true;     ///< progress lines on stdout
  /// The concepts' loops at once, one thread each (their steps are
  /// independent; a request both make, such as the first loads, is computed
  /// once). false: one concept after the other, in the case's order.
  bool concepts_at_once = true;
};

/// One concept's closed loop.
struct ConceptStudy {
  std::string concept;
  Verdict verdict = Verdict::Running;
  std::string message;
  nlohmann::json iterations = nlohmann::json::array();  ///< results.json's per-iteration entries
  // The last iteration's exchanges, for the outputs.
  flexmdo::LoadsReply loads;
  flexmdo::SectionRequest section_request;
  flexmdo::SectionDesign design;
  flexmdo::CondensationRequest condensation_request;
  flexmdo::CondensationReply condensation;
  Eigen::MatrixXd mass_for_loads;  ///< the aft fuselage mass the loads get (own non-structural + condensed)
  bool has_design = false, has_condensation = false;
};

struct StudyCounters {
  int loads_calls = 0;         ///< loads analyses asked of the loads service (or taken from the record on resume)
  int loads_reused = 0;        ///< iterations that reused the last loads (structure changed too little)
  int steps_computed = 0;      ///< calls served in this run
  int steps_recorded = 0;      ///< steps taken from the study record (resume)
  int steps_repeated = 0;      ///< requests equal to an earlier one of this study (e.g. the first loads of a
                               ///< second concept): its reply reused, no call
  std::uint64_t panels_sized = 0;
};

struct StudyResult {
  std::string study_id, transport;
  std::vector<ConceptStudy> concepts;
  StudyCounters counters;
  double wall_time_s = 0;
  nlohmann::json results;  ///< results.json
  /// converged when every concept converged stable; else the worst verdict.
  Verdict verdict() const;
};

/// Runs the study: for each concept the loop loads -> sections ->
/// condensation -> loads until converged, unstable, infeasible, failed or
/// out of iterations. Every completed step is recorded in
/// STUDY_DIR/study.sqlite before the next starts. Throws InvalidInput for a
/// study folder that holds another study (or, with resume, none).
StudyResult run_study(const StudyCase& study_case, const StudySettings& settings, Disciplines& disciplines);

/// The study folder: case.yaml, results.json, sections.json/.csv (every
/// concept, the paper's Table 3), per concept: sections.csv, loads CSV
/// (along the aft fuselage, root time histories), condensed matrices (.mtx),
/// plots (SVG); convergence.svg, layout.svg and report.html.
void write_study_outputs(const StudyCase& study_case, const StudySettings& settings, const StudyResult& result);

/// The six design root loads of the aft fuselage of a load set: the largest
/// magnitude of each over 1 g and the gust envelope.
domain::InternalLoads design_root_loads(const flexmdo::LoadSet& set);

}  // namespace flexmdo::orchestrator
