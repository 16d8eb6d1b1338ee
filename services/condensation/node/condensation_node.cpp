#include "condensation_node.hpp"

#include "flexmdo/condensation/beam.hpp"
#include "flexmdo/translate/condensation.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/matrix_market.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace flexmdo::condensation {

namespace {

domain::EquivalentPanel equivalent_from_json(const nlohmann::json& j, const std::string& where) {
  auto num = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw InvalidInput(where + ": equivalent." + key + " missing or not a number");
    return j[key].get<double>();
  };
  domain::EquivalentPanel e;
  e.skin_thickness_m = num("skin_thickness_m");
  e.core_thickness_m = num("core_thickness_m");
  e.skin_e1_Pa = num("skin_e1_Pa");
  e.skin_e2_Pa = num("skin_e2_Pa");
  e.skin_g12_Pa = num("skin_g12_Pa");
  e.skin_nu12 = num("skin_nu12");
  e.skin_density_kg_per_m3 = num("skin_density_kg_per_m3");
  e.core_e1_Pa = num("core_e1_Pa");
  e.core_e2_Pa = num("core_e2_Pa");
  e.core_g12_Pa = num("core_g12_Pa");
  e.core_nu12 = num("core_nu12");
  e.core_transverse_shear_Pa = num("core_g13_Pa");
  e.core_density_kg_per_m3 = num("core_density_kg_per_m3");
  e.mass_per_area_kg_per_m2 = num("mass_per_area_kg_per_m2");
  return e;
}

}  // namespace

const char* implementation_name(Implementation i) {
  return i == Implementation::Shell ? "flexmdo-condensation" : "flexmdo-condensation-beam";
}

flexmdo::CondensationRequest request_from_case(const YAML::Node& root, const std::vector<double>& master_station_m,
                                               const std::string& case_path) {
  flexmdo::CondensationRequest r;
  if (master_station_m.size() < 2) throw InvalidInput(case_path + ": the aircraft's aft_fuselage beam has no stations");
  r.master_station_m(master_station_m);
  if (!root["sections"]) throw InvalidInput(case_path + ": missing top-level key sections (the outline, docs/section.md)");
  {
    YAML::Node outline = root["sections"]["outline"];
    if (!outline) throw InvalidInput(case_path + ": missing sections.outline");
    MapReader o(outline, "sections.outline", case_path);
    auto& g = r.geometry();
    g.length_m(master_station_m.back());
    g.panel_count(static_cast<int>(o.number("panel_count", 12)));
    g.profile_station_m(o.numbers("station_m"));
    g.half_width_m(o.numbers("half_width_m"));
    g.half_height_m(o.numbers("half_height_m"));
  }
  r.elements_across_panel(2);
  r.max_element_length_m(0.1);
  if (root["condensation"]) {
    MapReader c(root["condensation"], "condensation", case_path);
    r.elements_across_panel(static_cast<int>(c.number("elements_across_panel", 2)));
    r.max_element_length_m(c.number("max_element_length_m", 0.1));
  }
  return r;
}

void set_sections(flexmdo::CondensationRequest& r, const nlohmann::json& run, const std::string& source) {
  if (!run.value("feasible", false)) {
    throw InvalidInput(source + ": the " + run.value("concept", "?") + " run is not feasible: " +
                       run.value("message", ""));
  }
  r.sections().clear();
  for (const auto& s : run.at("sections")) {
    flexmdo::SectionPanels p;
    const int index = s.at("section").get<int>();
    p.start_station_m(s.at("start_station_m").get<double>());
    p.frame_pitch_m(s.at("length_m").get<double>());
    p.frame_mass_kg(s.at("frame").at("mass_kg").get<double>());
    int k = 0;
    for (const auto& panel : s.at("panels")) {
      ++k;
      const std::string where = source + ": section " + std::to_string(index) + " panel " + std::to_string(k);
      if (!panel.contains("equivalent")) throw InvalidInput(where + ": no equivalent panel");
      p.panels().push_back(translate::to_idl(equivalent_from_json(panel["equivalent"], where), panel.value("id", "")));
    }
    r.sections().push_back(p);
  }
}

void set_sections(flexmdo::CondensationRequest& r, const flexmdo::SectionDesign& design, const std::string& source) {
  if (!design.feasible()) throw InvalidInput(source + ": the design is not feasible: " + design.message());
  r.sections().clear();
  for (const auto& s : design.sections()) {
    flexmdo::SectionPanels p;
    p.start_station_m(s.start_station_m());
    p.frame_pitch_m(s.frame_pitch_m());
    p.frame_mass_kg(s.frame_mass_kg());
    for (const auto& panel : s.panels()) {
      flexmdo::EquivalentPanel q = panel.equivalent();
      q.panel_id(panel.panel_id());
      p.panels().push_back(q);
    }
    r.sections().push_back(p);
  }
}

flexmdo::CondensationRequest request_from_files(const std::string& case_path, const std::vector<double>& master_station_m,
                                                const std::string& sections_path, const std::string& concept) {
  flexmdo::CondensationRequest r =
      request_from_case(load_yaml(read_text_file(case_path), case_path), master_station_m, case_path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text_file(sections_path));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(sections_path + ": not a sections.json: " + e.what());
  }
  const nlohmann::json* run = nullptr;
  if (!j.contains("runs") || !j["runs"].is_array()) throw InvalidInput(sections_path + ": no 'runs' list");
  for (const auto& x : j["runs"]) {
    if (concept.empty() || x.value("concept", "") == concept) {
      run = &x;
      break;
    }
  }
  if (!run) throw InvalidInput(sections_path + ": no run of concept '" + concept + "' (flexmdo-section-sizer's sections.json)");
  set_sections(r, *run, sections_path);
  return r;
}


void condense(const flexmdo::CondensationRequest& request, Implementation impl, flexmdo::CondensationReply& reply) {
  const auto t0 = std::chrono::steady_clock::now();
  const ShellModelSpec spec = translate::from_idl(request);
  const CondensedMatrices c = impl == Implementation::Shell ? condense_shell(spec) : condense_beam(spec);
  domain::StructuralMatrices m = c;  // the labels and matrices of the condensed result
  m.component = "aft_fuselage";
  m.source = implementation_name(impl);
  reply.matrices(translate::to_idl(m));
  const std::size_t nf = std::min<std::size_t>(10, c.checks.frequencies_hz.size());
  reply.frequencies_hz(std::vector<double>(c.checks.frequencies_hz.begin(), c.checks.frequencies_hz.begin() + nf));
  reply.checks_passed(c.checks.positive_definite && c.checks.frequencies_real && c.checks.symmetry_error < 1e-8);
  char report[400];
  std::snprintf(report, sizeof report,
                "symmetric to %.2g; positive definite (root held), eigenvalues of K in [%.3g, %.3g]; eig(K - w^2 M) "
                "real and >= 0; %d DOFs condensed to %d in %.2f s",
                c.checks.symmetry_error, c.checks.min_stiffness_eigenvalue, c.checks.max_stiffness_eigenvalue,
                c.size.full_dofs, c.size.retained_dofs, c.assembly_s + c.factorisation_s + c.condensation_s);
  reply.checks_report(report);
  reply.structural_mass_kg(c.checks.structural_mass_kg);
  reply.held_root_mass_kg(c.checks.held_root_mass_kg);
  reply.full_dofs(static_cast<unsigned>(c.size.full_dofs));
  reply.solve_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

std::string bulk_data(const flexmdo::CondensationRequest& request) {
  const ShellModelSpec spec = translate::from_idl(request);
  const ShellMesh mesh = build_mesh(spec);
  std::ostringstream out;
  auto f = [](double v) {  // 16-character large-field value
    char b[32];
    std::snprintf(b, sizeof b, "%-16.9E", v);
    return std::string(b).substr(0, 16);
  };
  out << "$ flexmdo-condensation: shell model of the aft fuselage (SI: m, N, kg, s)\n"
      << "$ equivalent sandwich panels as PCOMP (skin, core, skin) of MAT8; RBE2 rings at the master stations\n"
      << "BEGIN BULK\n";
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const auto& p = mesh.nodes[i];
    out << "GRID*   " << std::string(16 - std::to_string(i + 1).size(), ' ') << i + 1 << std::string(16, ' ') << f(p.x())
        << f(p.y()) << "\n*       " << f(p.z()) << "\n";
  }
  const int masters0 = static_cast<int>(mesh.nodes.size());
  for (std::size_t m = 0; m < spec.master_station_m.size(); ++m) {
    const int id = masters0 + static_cast<int>(m) + 1;
    out << "GRID*   " << std::string(16 - std::to_string(id).size(), ' ') << id << std::string(16, ' ')
        << f(spec.master_station_m[m]) << f(0.0) << "\n*       " << f(0.0) << "\n";
  }
  // One PCOMP (and two MAT8) per section and panel.
  for (std::size_t s = 0; s < request.sections().size(); ++s) {
    for (std::size_t p = 0; p < request.sections()[s].panels().size(); ++p) {
      const auto& e = request.sections()[s].panels()[p];
      const int pid = static_cast<int>(s * 1000 + p + 1), skin = 2 * pid, core = 2 * pid + 1;
      out << "$ section " << s + 1 << " panel " << p + 1 << " " << e.panel_id() << "\n";
      out << "MAT8*   " << std::string(16 - std::to_string(skin).size(), ' ') << skin << f(e.skin_e1_Pa()) << f(e.skin_e2_Pa())
          << f(e.skin_nu12()) << "\n*       " << f(e.skin_g12_Pa()) << f(e.core_g13_Pa()) << f(e.core_g13_Pa())
          << f(e.skin_density_kg_per_m3()) << "\n";
      out << "MAT8*   " << std::string(16 - std::to_string(core).size(), ' ') << core << f(e.core_e1_Pa()) << f(e.core_e2_Pa())
          << f(e.core_nu12()) << "\n*       " << f(e.core_g12_Pa()) << f(e.core_g13_Pa()) << f(e.core_g23_Pa())
          << f(e.core_density_kg_per_m3()) << "\n";
      out << "PCOMP*  " << std::string(16 - std::to_string(pid).size(), ' ') << pid << std::string(48, ' ') << "\n*       "
          << std::string(64, ' ') << "\n*       " << std::string(16 - std::to_string(skin).size(), ' ') << skin
          << f(e.skin_thickness_m()) << f(0.0) << std::string(8, ' ') << "YES     " << "\n*       "
          << std::string(16 - std::to_string(core).size(), ' ') << core << f(e.core_thickness_m()) << f(0.0)
          << std::string(8, ' ') << "YES     " << "\n*       " << std::string(16 - std::to_string(skin).size(), ' ') << skin
          << f(e.skin_thickness_m()) << f(0.0) << std::string(8, ' ') << "YES     " << "\n";
    }
  }
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    const auto& e = mesh.quads[q];
    const int pid = e.section * 1000 + e.panel + 1;
    char line[128];
    // Material axis along the element's 1-2 edge (the fuselage axis): THETA 0.
    std::snprintf(line, sizeof line, "CQUAD4  %8zu%8d%8d%8d%8d%8d%8.1f\n", q + 1, pid, e.nodes[0] + 1, e.nodes[1] + 1,
                  e.nodes[2] + 1, e.nodes[3] + 1, 0.0);
    out << line;
  }
  for (std::size_t m = 0; m < mesh.master_ring.size(); ++m) {
    const int id = masters0 + static_cast<int>(m) + 1;
    out << "RBE2    " << std::string(8 - std::to_string(900000 + m).size(), ' ') << 900000 + m
        << std::string(8 - std::to_string(id).size(), ' ') << id << "  123456";
    int field = 4;  // the last field used: EID 2, GN 3, CM 4
    for (int c = 0; c < mesh.nodes_per_ring; ++c) {
      if (field == 9) {
        out << "\n        ";
        field = 1;
      }
      const int g = mesh.master_ring[m] * mesh.nodes_per_ring + c + 1;
      out << std::string(8 - std::to_string(g).size(), ' ') << g;
      ++field;
    }
    out << "\n";
  }
  int conm = 800000;
  for (std::size_t s = 0; s < request.sections().size(); ++s) {
    const double mass = request.sections()[s].frame_mass_kg();
    if (mass <= 0) continue;
    const double x = request.sections()[s].start_station_m();
    const int ring = nearest_station(mesh.ring_station_m, x);
    out << "$ frame of section " << s + 1 << " lumped on its ring\n";
    for (int c = 0; c < mesh.nodes_per_ring; ++c) {
      char line[96];
      std::snprintf(line, sizeof line, "CONM2   %8d%8d%8d%8.2E\n", ++conm, ring * mesh.nodes_per_ring + c + 1, 0,
                    mass / mesh.nodes_per_ring);
      out << line;
    }
  }
  out << "SPC1    " << std::setw(8) << 1 << "  123456" << std::setw(8) << masters0 + 1 << "\n";
  out << "ENDDATA\n";
  return out.str();
}

nlohmann::json to_json(const flexmdo::CondensationReply& r) {
  return {{"implementation", r.matrices().implementation()},
          {"dof_count", r.matrices().dof_count()},
          {"full_dofs", r.full_dofs()},
          {"root_held", r.matrices().root_held()},
          {"frequencies_hz", r.frequencies_hz()},
          {"checks_passed", r.checks_passed()},
          {"checks", r.checks_report()},
          {"structural_mass_kg", r.structural_mass_kg()},
          {"held_root_mass_kg", r.held_root_mass_kg()},
          {"solve_time_s", r.solve_time_s()}};
}

void write_outputs(const std::string& dir, const flexmdo::CondensationRequest& request,
                   const flexmdo::CondensationReply& reply, Implementation impl) {
  std::filesystem::create_directories(dir);
  const auto& m = reply.matrices();
  const int n = static_cast<int>(m.dof_count());
  const Eigen::MatrixXd k = Eigen::Map<const Eigen::MatrixXd>(m.stiffness_si().data(), n, n);
  const Eigen::MatrixXd mass = Eigen::Map<const Eigen::MatrixXd>(m.mass_si().data(), n, n);
  write_matrix_market(dir + "/stiffness.mtx", k, "aft fuselage stiffness [SI], root held, " + m.implementation());
  write_matrix_market(dir + "/mass.mtx", mass, "aft fuselage mass [SI], root held, " + m.implementation());
  std::ofstream labels(dir + "/dof_labels.csv");
  labels << "row,station_id,station_m,kind\n";
  for (int i = 0; i < n; ++i) {
    const auto& l = m.dof_labels()[i];
    labels << i + 1 << ',' << l.station_id() << ',' << l.station_m() << ','
           << to_string(translate::from_idl(l.kind(), "dof label kind")) << '\n';
  }
  std::ofstream(dir + "/condensation.json") << to_json(reply).dump(1) << "\n";
  if (impl == Implementation::Shell) std::ofstream(dir + "/aft_fuselage.bdf") << bulk_data(request);
}

}  // namespace flexmdo::condensation
