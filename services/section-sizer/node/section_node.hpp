#pragma once
// The section sizer's node: case and loads files, the DDS panel sizer, the
// request handler and the outputs (sections.json, sections.csv); the IDL
// translators are flexmdo::translate's.
//   reads:  flexmdo/section-sizer/request (SectionRequest),
//           flexmdo/panel-sizer/reply (PanelBatchReply), flexmdo/status
//   writes: flexmdo/section-sizer/reply (SectionDesign),
//           flexmdo/panel-sizer/request (PanelBatchRequest), flexmdo/status
#include "flexmdo/loads/model.hpp"
#include "flexmdo/section/section_sizing.hpp"

#include <yaml-cpp/yaml.h>

#include <memory>

#include "flexmdo/dds/request_reply.hpp"

#include "loadsPubSubTypes.h"
#include "panelPubSubTypes.h"
#include "sectionPubSubTypes.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace flexmdo::section {

/// The section-sizing part of a case file (docs/section.md): the outline,
/// the materials and, per concept to run, the options.
struct SectionCase {
  std::string path;
  FuselageOutline outline;
  std::vector<SectionOptions> runs;   ///< one per concept, in the file's order
  double safety_factor = 1.5;
};

/// Reads `materials` and `sections` of a case file, and the aft fuselage
/// length from its aircraft. Strict: names file, line, key and allowed values.
SectionCase read_section_case(const std::string& path);
/// The same from a case already parsed (its YAML root and its aircraft).
SectionCase read_section_case(const YAML::Node& root, const loads::Aircraft& aircraft, const std::string& path);

/// The aft fuselage loads of a loads file: flexmdo-loads' loads.json
/// (offline) or a load set as JSON (load_set.json, the DDS sample).
LoadTable read_loads_file(const std::string& path);
/// The same from a LoadSet sample.
LoadTable load_table_of(const flexmdo::LoadSet& set, const std::string& source);

using PanelClient = dds::RequestClient<flexmdo::PanelBatchRequestPubSubType, flexmdo::PanelBatchReplyPubSubType>;

/// Sizes panel batches over DDS: splits each batch into units
/// (kUnitsPerWorker per live panel-sizer worker, at least `min_chunks`),
/// one for each live worker with a share of the batch's predicted cost
/// (what each panel id took when last sized) by that worker's speed so far
/// (`speeds`, domain::split_by_speed; equal while the workers are alike),
/// and hands them out, at most kInFlightPerWorker per live worker at a
/// time. `speeds` is shared by every sizer of a process so that what one
/// section loop learnt serves the next; null: this sizer's own. Throws
/// naming the worker's answer when a worker reports an error, and
/// ServiceUnavailable when none answers within the call options.
inline constexpr std::size_t kUnitsPerWorker = 1;
inline constexpr std::size_t kInFlightPerWorker = 2;
PanelBatchSizer dds_sizer(PanelClient& client, dds::StatusTracker& tracker, PanelConcept concept, double safety_factor,
                          dds::CallOptions call = {}, int min_chunks = 1,
                          std::shared_ptr<domain::WorkerSpeeds> speeds = nullptr);


/// The one handler of a SectionRequest, for `flexmdo-section-sizer serve`
/// and the orchestrator's in-process transport alike: translate, march
/// along the aft fuselage with the panel sizer `make_sizer(concept,
/// safety_factor)` gives (in-process threads or DDS workers), `on_section`
/// told of each designed section, fill the reply. An infeasible section
/// throws Infeasible with the feasible part kept in `reply`.
void handle_request(const flexmdo::SectionRequest& request, flexmdo::SectionDesign& reply,
                    const std::function<PanelBatchSizer(PanelConcept, double)>& make_sizer,
                    const std::function<void(const SectionResult&)>& on_section);

/// One line on a designed section, for progress: "section 2: 3.628 to
/// 7.100 m, Ls 3.472 m, 20.31 kg/m".
std::string progress_phase(const SectionResult& section);

/// sections.json content for one run: its options (not the load table)
/// and the design, whether computed here or received over DDS.
nlohmann::json to_json(const flexmdo::SectionRequest& request, const flexmdo::SectionDesign& design);

/// Writes DIR/sections.json (every run) and DIR/sections.csv (the paper's
/// Table 3 columns: concept, section, start, length, weight per length,
/// mass, then a total row per concept).
void write_outputs(const std::string& dir, const std::vector<nlohmann::json>& runs);

}  // namespace flexmdo::section
