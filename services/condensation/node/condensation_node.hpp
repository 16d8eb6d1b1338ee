#pragma once
// The condensation services' node (shared by flexmdo-condensation and
// flexmdo-condensation-beam): requests from files, the request handler,
// Nastran bulk data and the output files (the IDL translators are
// flexmdo::translate's).
//   reads:  flexmdo/condensation/request (CondensationRequest)
//   writes: flexmdo/condensation/reply (CondensationReply), flexmdo/status
#include "flexmdo/condensation/condense.hpp"

#include <yaml-cpp/yaml.h>

#include "condensationPubSubTypes.h"
#include "sectionPubSubTypes.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace flexmdo::condensation {

enum class Implementation { Shell, Beam };
/// The executable's name: flexmdo-condensation or flexmdo-condensation-beam.
const char* implementation_name(Implementation implementation);

/// The request for a case and the section sizer's sections.json (one
/// concept's run): outline and mesh options from the case (`sections.outline`,
/// optional `condensation: {elements_across_panel, max_element_length_m}`),
/// the master stations (the loads model's aft fuselage stations, 0 .. Lf),
/// equivalent panels and frame masses from the sections.
flexmdo::CondensationRequest request_from_files(const std::string& case_path, const std::vector<double>& master_station_m,
                                                const std::string& sections_path, const std::string& concept);

/// The request's case part from a parsed case (its YAML root): outline,
/// mesh options and the master stations given (no sections yet).
flexmdo::CondensationRequest request_from_case(const YAML::Node& root, const std::vector<double>& master_station_m,
                                               const std::string& case_path);
/// Sets the request's sections from one run of sections.json (the section
/// sizer's to_json of a design); `source` names it in errors.
void set_sections(flexmdo::CondensationRequest& request, const nlohmann::json& run, const std::string& source);
/// The same from the section sizer's reply itself (what the orchestrator
/// does: no JSON between the two); `source` names it in errors.
void set_sections(flexmdo::CondensationRequest& request, const flexmdo::SectionDesign& design,
                  const std::string& source);

/// Runs the implementation and fills the reply (matrices labelled, checks).
void condense(const flexmdo::CondensationRequest& request, Implementation implementation,
              flexmdo::CondensationReply& reply);

/// Nastran bulk data of the shell model: GRID, CQUAD4, PCOMP + MAT8 (the
/// equivalent sandwich: skin, core, skin), RBE2 rings at the master
/// stations, CONM2 frame masses, SPC1 at the root master (docs/condensation.md).
std::string bulk_data(const flexmdo::CondensationRequest& request);

/// DIR/stiffness.mtx, mass.mtx (Matrix Market), dof_labels.csv,
/// condensation.json (sizes, checks, frequencies, time) and, for the shell
/// implementation, aft_fuselage.bdf.
void write_outputs(const std::string& dir, const flexmdo::CondensationRequest& request,
                   const flexmdo::CondensationReply& reply, Implementation implementation);

nlohmann::json to_json(const flexmdo::CondensationReply& reply);

}  // namespace flexmdo::condensation
