#pragma once
// Reads the aircraft of a case file (YAML). Strict: an unknown key, a
// missing one, or a value of the wrong kind is an InvalidInput that names
// the file, the line, the key path and what is allowed. The format is in
// docs/case-file.md; examples/bizjet.yaml is a complete example.
#include "flexmdo/loads/model.hpp"

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace flexmdo::loads {

/// The aircraft, flight, gust and loads options of a case file.
Aircraft read_case_file(const std::string& path);
/// The same from YAML text; `source` names it in messages.
Aircraft read_case_text(const std::string& yaml, const std::string& source);
/// The same from a parsed document (a study parses its case once).
Aircraft read_case_yaml(const YAML::Node& root, const std::string& source);

/// The case that reads an exported deck back (flexmdo-loads export-bdf):
/// the original case text with its aircraft replaced by
/// {name, nastran_bulk_data: deck_file, reference_grid: 1, beams with their
/// GRID chains, incidence, downwash and every strip}; the other keys as
/// they were. Numbers to full precision.
std::string deck_case_yaml(const Aircraft& aircraft, const std::vector<std::vector<int>>& chains,
                           const std::string& deck_file, const std::string& case_text, const std::string& source);

}  // namespace flexmdo::loads
