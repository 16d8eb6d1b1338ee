#pragma once
// What the multi-process study tests share: the example case with a study
// of their own, a study folder's results.json, and the comparison of two
// designs number by number (timing and provenance aside).
#include "same_numbers.hpp"

#include "flexmdo/util/yaml_reader.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <string>

namespace flexmdo::testing {

/// DIR/case.in.yaml: examples/bizjet.yaml with its `study:` replaced by
/// `study` and, when given, the first `edit_from` replaced by `edit_to`.
inline std::string write_example_case(const std::string& dir, const std::string& study,
                                      const std::string& edit_from = "", const std::string& edit_to = "") {
  std::string text = read_text_file(std::string(std::getenv("FLEXMDO_SOURCE_DIR")) + "/examples/bizjet.yaml");
  text = text.substr(0, text.find("\nstudy:")) + "\nstudy:\n" + study;
  if (!edit_from.empty()) {
    const auto at = text.find(edit_from);
    EXPECT_NE(at, std::string::npos) << edit_from;
    text.replace(at, edit_from.size(), edit_to);
  }
  const std::string path = dir + "/case.in.yaml";
  std::ofstream(path) << text;
  return path;
}

/// The example's two concepts on a coarse pitch search (Lmin 0.8 m, three
/// pitches a scan, no refinement, two stiffness sets a section): both
/// closed loops converge in about two seconds in-process (2-core VM).
inline std::string write_two_concept_case(const std::string& dir) {
  return write_example_case(dir, "  concepts: [sandwich, stiffened]\n  structural_mass_in_beam_kg: 100\n",
                            "\n  min_frame_pitch_m: 0.1\n",
                            "\n  min_frame_pitch_m: 0.8\n"
                            "  search: {scan_points: 3, refine_evaluations: 0, max_stiffness_iterations: 2}\n");
}

/// DIR/case.in.yaml: examples/stick-aircraft.yaml (the Nastran aircraft)
/// with its `study:` replaced by `study`, naming its deck where it is.
inline std::string write_stick_case(const std::string& dir, const std::string& study) {
  const std::string examples = std::string(std::getenv("FLEXMDO_SOURCE_DIR")) + "/examples/";
  std::string text = read_text_file(examples + "stick-aircraft.yaml");
  text = text.substr(0, text.find("\nstudy:")) + "\nstudy:\n" + study;
  const std::string key = "nastran_bulk_data: stick-aircraft.bdf";
  const auto at = text.find(key);
  EXPECT_NE(at, std::string::npos) << key;
  text.replace(at, key.size(), "nastran_bulk_data: " + examples + "stick-aircraft.bdf");
  const std::string path = dir + "/case.in.yaml";
  std::ofstream(path) << text;
  return path;
}

inline nlohmann::json results(const std::string& dir) {
  return nlohmann::json::parse(read_text_file(dir + "/results.json"));
}

/// Every number of two results.json equal to 1e-12, timing and provenance aside.
inline void expect_same_design(const nlohmann::json& a, const nlohmann::json& b) {
  expect_same_numbers(a, b, {"served_by", "wall_time_s", "source", "transport", "study_id", "case", "checks",
                             "counters", "implementation", "aft_fuselage_matrices_source"});
}

}  // namespace flexmdo::testing
