// The study folder's files: results.json, the CSVs, the matrices, the SVG
// plots and report.html (docs/orchestrator.md lists them).
#include "plots.hpp"
#include "study.hpp"

#include "flexmdo/translate/idl.hpp"
#include "flexmdo/util/matrix_market.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace flexmdo::orchestrator {

namespace {

namespace fs = std::filesystem;

const flexmdo::ComponentLoads* aft_component(const flexmdo::LoadSet& set) {
  for (const auto& c : set.components()) if (c.role() == BEAM_AFT_FUSELAGE) return &c;
  return nullptr;
}

// Per station: static value, envelope max and min of each quantity.
struct AlongFuselage {
  std::vector<double> station_m;
  std::vector<domain::InternalLoads> static_loads, maximum, minimum;
};

AlongFuselage along(const flexmdo::ComponentLoads& c) {
  AlongFuselage a;
  for (const auto& s : c.static_loads()) {
    a.station_m.push_back(s.station_m());
    const domain::InternalLoads v = translate::from_idl(s);
    a.static_loads.push_back(v);
    a.maximum.push_back(v);
    a.minimum.push_back(v);
  }
  for (const auto& e : c.envelope()) {
    for (std::size_t i = 0; i < a.station_m.size(); ++i) {
      if (a.station_m[i] != e.station_m()) continue;
      const domain::LoadComponent q = translate::from_idl(e.quantity(), "envelope quantity");
      const double v = translate::from_idl(e.correlated())[q];
      if (e.is_maximum()) a.maximum[i][q] = std::max(a.maximum[i][q], v);
      else a.minimum[i][q] = std::min(a.minimum[i][q], v);
    }
  }
  return a;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("could not write " + path);
}

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

// The paper's Table 3 (Baluch & van Tooren; frames not included in its masses).
struct PaperRow {
  const char* concept;
  int sections;
  const char* lengths_m;
  const char* weight_per_length;
  double total_kg;
};
const PaperRow kPaper[] = {
    {"sandwich", 2, "3.6282, 3.4783", "238.27, 215.6", 453.87},
    {"stiffened", 5, "1.2237, 1.6119, 1.8059, 2.000, 0.465", "115.13, 66.46, 62.79, 62.56, 32.31", 339.25},
};

void write_concept(const std::string& dir, const ConceptStudy& cs, std::vector<std::string>& plots) {
  fs::create_directories(dir);
  if (cs.has_design) section::write_outputs(dir, {section::to_json(cs.section_request, cs.design)});
  const auto* aft = aft_component(cs.loads.load_set());
  if (cs.has_design && aft) {
    const AlongFuselage a = along(*aft);
    // A load that is round-off of its group (a vertical gust on a symmetric
    // aircraft leaves Fy, Mx and Mz there) is reported as zero, not plotted.
    double group_scale[2] = {0, 0};
    std::array<std::vector<double>, 6> values;
    for (std::size_t i = 0; i < a.station_m.size(); ++i) {
      for (int c = 0; c < domain::kLoadComponents; ++c) {
        const auto q = static_cast<domain::LoadComponent>(c);
        for (double v : {a.static_loads[i][q], a.maximum[i][q], a.minimum[i][q]}) {
          values[c].push_back(v);
          group_scale[c / 3] = std::max(group_scale[c / 3], std::abs(v));
        }
      }
    }
    std::array<bool, 6> zero{};
    for (int c = 0; c < domain::kLoadComponents; ++c) zero[c] = is_round_off(values[c], group_scale[c / 3]);
    std::ofstream f(dir + "/aft_fuselage_loads.csv");
    f << "station_m";
    for (const char* q : domain::kLoadKey) f << ",static_" << q << ",max_" << q << ",min_" << q;
    f << "\n" << std::setprecision(10);
    for (std::size_t i = 0; i < a.station_m.size(); ++i) {
      f << a.station_m[i];
      for (int c = 0; c < domain::kLoadComponents; ++c) {
        const auto q = static_cast<domain::LoadComponent>(c);
        if (zero[c]) f << ",0,0,0";  // round-off: reported as zero
        else f << "," << a.static_loads[i][q] << "," << a.maximum[i][q] << "," << a.minimum[i][q];
      }
      f << "\n";
    }
    using domain::Fy, domain::Fz, domain::Mx, domain::My, domain::Mz;
    const std::array<std::string, 6> titles = {"axial force", "lateral shear force Fy", "vertical shear force Fz",
                                                "torsion Mx", "bending moment My", "bending moment Mz"};
    std::vector<domain::LoadComponent> shown;
    for (const domain::LoadComponent q : {Fz, My, Fy, Mz, Mx}) {
      if (!zero[q]) shown.push_back(q);
    }
    for (const domain::LoadComponent q : shown) {
      Series st{"1 g static", a.station_m, {}}, mx{"gust max", a.station_m, {}, true}, mn{"gust min", a.station_m, {}, true};
      for (std::size_t i = 0; i < a.station_m.size(); ++i) {
        st.y.push_back(a.static_loads[i][q]);
        mx.y.push_back(a.maximum[i][q]);
        mn.y.push_back(a.minimum[i][q]);
      }
      const std::string name = std::string("aft_fuselage_") + domain::kLoadKey[q] + ".svg";
      write_text(dir + "/" + name, svg_line_plot(cs.concept + ": " + titles[q] + " along the aft fuselage",
                                                 "station from the aft fuselage root [m]",
                                                 titles[q] + " [" + domain::kLoadUnit[q] + "]", {st, mx, mn}));
      plots.push_back(fs::path(dir).filename().string() + "/" + name);
    }
    // Root time histories: static + dynamic increment.
    std::ofstream h(dir + "/aft_root_histories.csv");
    h << "gust_gradient_m,gust_sign,time_s";
    for (const char* q : domain::kLoadKey) h << "," << q;
    h << "\n" << std::setprecision(10);
    std::vector<Series> my;
    const auto& root = aft->static_loads().front();
    for (const auto& r : cs.loads.aft_root_histories()) {
      Series s{"H " + fixed(r.gust_gradient_m(), 1) + " m " + (r.gust_sign() > 0 ? "up" : "down"), r.time_s(), {}};
      for (std::size_t t = 0; t < r.time_s().size(); ++t) {
        h << r.gust_gradient_m() << "," << r.gust_sign() << "," << r.time_s()[t];
        const domain::LoadVector total = translate::from_idl(root).vector() + translate::from_idl(r.increments()[t]).vector();
        for (int q = 0; q < domain::kLoadComponents; ++q) h << "," << total[q];
        h << "\n";
        s.y.push_back(root.bending_moment_y_N_m() + r.increments()[t].bending_moment_y_N_m());
      }
      my.push_back(std::move(s));
    }
    // The part of the time span where the response happens (2 % of the
    // largest excursion and a margin); the csv has the whole span.
    const double span = active_span_s(my);
    double whole = 0;
    for (const auto& s : my) whole = std::max(whole, s.x.empty() ? 0.0 : s.x.back());
    const std::string x_label = span < whole ? "time [s] (the first " + fixed(span, 2) + " s of " + fixed(whole, 1) +
                                                   " s; after it every gust is within 2 % of its rest)"
                                             : std::string("time [s]");
    write_text(dir + "/aft_root_bending_y_history.svg",
               svg_line_plot(cs.concept + ": bending moment My at the aft fuselage root", x_label,
                             "My, 1 g + gust [N m]", my, 640, 380, span));
    plots.push_back(fs::path(dir).filename().string() + "/aft_root_bending_y_history.svg");
  }
  if (cs.has_condensation) {
    condensation::Implementation impl = cs.condensation.matrices().implementation() ==
                                                condensation::implementation_name(condensation::Implementation::Beam)
                                            ? condensation::Implementation::Beam
                                            : condensation::Implementation::Shell;
    condensation::write_outputs(dir + "/condensation", cs.condensation_request, cs.condensation, impl);
    write_matrix_market(dir + "/condensation/mass_for_loads.mtx", cs.mass_for_loads,
                        "aft fuselage mass the loads model gets: the beam's non-structural share + the condensed "
                        "structure (labels: dof_labels.csv)");
  }
}

std::string report_html(const StudyCase& c, const StudyResult& r, const std::vector<std::string>& plots) {
  std::ostringstream o;
  const Verdict v = r.verdict();
  const char* color = v == Verdict::Converged ? "#2a7" : "#c33";
  o << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>flexmdo study " << xml_escape(r.study_id)
    << "</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:4px 8px;text-align:right}"
       "th{background:#eee}td.l{text-align:left}.v{font-size:1.3em;font-weight:bold}img{max-width:100%}</style>"
       "</head><body>\n";
  o << "<h1>flexmdo study <code>" << xml_escape(r.study_id) << "</code></h1>\n<p>Case <code>"
    << xml_escape(c.path) << "</code> (" << xml_escape(c.aircraft.name) << "), disciplines "
    << (r.transport == "dds" ? "over DDS" : "in-process") << ", " << fixed(r.wall_time_s, 1) << " s.</p>\n";
  o << "<p class=\"v\" style=\"color:" << color << "\">Verdict: " << verdict_name(v) << "</p><ul>\n";
  for (const auto& cs : r.concepts) {
    o << "<li><b>" << cs.concept << "</b>: " << verdict_name(cs.verdict) << " &mdash; " << xml_escape(cs.message)
      << "</li>\n";
  }
  o << "</ul>\n<h2>Section layout against the paper's Table 3</h2>\n<table><tr><th>concept</th><th>source</th>"
       "<th>sections</th><th class=l>lengths [m]</th><th class=l>weight per length [kg/m]</th><th>total [kg]</th></tr>\n";
  for (const auto& cs : r.concepts) {
    if (cs.has_design) {
      std::string lengths, wpl;
      for (const auto& s : cs.design.sections()) {
        lengths += (lengths.empty() ? "" : ", ") + fixed(s.frame_pitch_m(), 4);
        wpl += (wpl.empty() ? "" : ", ") + fixed(s.mass_per_length_kg_per_m(), 2);
      }
      if (cs.design.sections().size() > 12) {
        // Too many to list: their range (sections.csv has each).
        double lmin = 1e300, lmax = 0, wmin = 1e300, wmax = 0;
        for (const auto& s : cs.design.sections()) {
          lmin = std::min(lmin, s.frame_pitch_m());
          lmax = std::max(lmax, s.frame_pitch_m());
          wmin = std::min(wmin, s.mass_per_length_kg_per_m());
          wmax = std::max(wmax, s.mass_per_length_kg_per_m());
        }
        lengths = fixed(lmin, 3) + " to " + fixed(lmax, 3) + " (each in sections.csv)";
        wpl = fixed(wmin, 2) + " to " + fixed(wmax, 2);
      }
      o << "<tr><td class=l>" << cs.concept << "</td><td class=l>flexmdo</td><td>" << cs.design.sections().size()
        << "</td><td class=l>" << lengths << "</td><td class=l>" << wpl << "</td><td>"
        << fixed(cs.design.total_mass_kg(), 2) << "</td></tr>\n";
    }
    for (const auto& p : kPaper) {
      if (cs.concept != p.concept) continue;
      o << "<tr><td class=l>" << p.concept << "</td><td class=l>paper (no frames)</td><td>" << p.sections
        << "</td><td class=l>" << p.lengths_m << "</td><td class=l>" << p.weight_per_length << "</td><td>"
        << fixed(p.total_kg, 2) << "</td></tr>\n";
    }
  }
  o << "</table>\n<p>The differences are explained in docs/section.md (assumed outline and loads of the example; "
       "flexmdo's masses include the frames).</p>\n";
  o << "<h2>Iterations</h2>\n<table><tr><th>concept</th><th>it</th><th class=l>loads</th><th>root My [N m]</th>"
       "<th>sections</th><th>mass [kg]</th><th>first freq. [Hz]</th><th>stable</th><th>mass change</th>"
       "<th>root-load change</th><th class=l>served by</th></tr>\n";
  for (const auto& cs : r.concepts) {
    for (const auto& it : cs.iterations) {
      auto num = [&](const nlohmann::json& j, const char* key, int digits) {
        return j.contains(key) && j[key].is_number() ? fixed(j[key].get<double>(), digits) : std::string("&ndash;");
      };
      // A member is an object, or missing (a step that failed, or never ran).
      auto member = [&](const char* key) {
        return it.contains(key) && it[key].is_object() ? it[key] : nlohmann::json::object();
      };
      const auto l = member("loads");
      const auto s = member("sections");
      const auto cd = member("condensation");
      const auto cv = member("convergence");
      std::string served = s.value("served_by", "") + "; " + cd.value("served_by", "");
      std::string loads = l.value("reused", false) ? "reused from it " + std::to_string(l.value("reused_from_iteration", 0))
                                                   : l.value("source", "") + " (" + l.value("aft_fuselage_matrices_source", "") + ")";
      const auto f = cd.value("frequencies_hz", std::vector<double>{});
      o << "<tr><td class=l>" << cs.concept << "</td><td>" << it.value("iteration", 0) << "</td><td class=l>"
        << xml_escape(loads) << "</td><td>"
        << (l.contains("design_root_loads") ? fixed(l["design_root_loads"].value("bending_moment_y_N_m", 0.0), 0) : "")
        << "</td><td>" << s.value("count", 0) << "</td><td>" << num(s, "total_mass_kg", 2) << "</td><td>"
        << (f.empty() ? std::string("&ndash;") : fixed(f[0], 2)) << "</td><td>"
        << (it.contains("stability") ? (it["stability"].value("stable", false) ? "yes" : "NO") : "&ndash;")
        << "</td><td>" << (cv.contains("mass_change") ? fixed(cv["mass_change"].get<double>() * 100, 3) + " %" : "&ndash;")
        << "</td><td>"
        << (cv.contains("root_load_change") ? fixed(cv["root_load_change"].get<double>() * 100, 3) + " %" : "&ndash;")
        << "</td><td class=l>" << xml_escape(served) << "</td></tr>\n";
    }
  }
  const auto& k = r.counters;
  o << "</table>\n<p>Loads analyses: " << k.loads_calls << " called, " << k.loads_reused
    << " reused (they are reused when the structure changes by less than study.loads_reuse_tolerance = "
    << c.options.loads_reuse_tolerance << "). Steps: " << k.steps_computed << " computed, " << k.steps_recorded << " from the study record, "
    << k.steps_repeated << " repeats of an earlier request. Panels sized: " << k.panels_sized << ".</p>\n";
  o << "<h2>Plots</h2>\n";
  for (const auto& p : plots) o << "<p><img src=\"" << p << "\" alt=\"" << p << "\"></p>\n";
  o << "<h2>Files</h2><p><code>results.json</code> (every iteration), <code>sections.csv</code> (Table 3 layout, "
       "every concept), per concept <code>sections.csv</code>, <code>aft_fuselage_loads.csv</code>, "
       "<code>aft_root_histories.csv</code> and <code>condensation/</code> (stiffness.mtx, mass.mtx, "
       "mass_for_loads.mtx, dof_labels.csv); <code>study.sqlite</code>, the study record.</p>\n</body></html>\n";
  return o.str();
}

}  // namespace

void write_study_outputs(const StudyCase& c, const StudySettings& s, const StudyResult& r) {
  const std::string& dir = s.study_dir;
  fs::create_directories(dir);
  write_text(dir + "/results.json", r.results.dump(1) + "\n");
  std::vector<nlohmann::json> runs;
  std::vector<std::string> plots = {"convergence_mass.svg", "convergence_root_loads.svg", "layout.svg"};
  std::vector<Series> mass, root;
  std::vector<LayoutRow> rows;
  for (const auto& cs : r.concepts) {
    if (cs.has_design) runs.push_back(section::to_json(cs.section_request, cs.design));
    write_concept(dir + "/" + cs.concept, cs, plots);
    Series m{cs.concept, {}, {}, false, true}, my{cs.concept + " My", {}, {}, false, true};
    for (const auto& it : cs.iterations) {
      const double k = it.value("iteration", 0);
      if (it.contains("sections") && it["sections"].contains("total_mass_kg")) {
        m.x.push_back(k);
        m.y.push_back(it["sections"]["total_mass_kg"].get<double>());
      }
      if (it.contains("loads") && it["loads"].contains("design_root_loads")) {
        my.x.push_back(k);
        my.y.push_back(it["loads"]["design_root_loads"]["bending_moment_y_N_m"].get<double>());
      }
    }
    mass.push_back(m);
    root.push_back(my);
    if (cs.has_design) {
      LayoutRow row{cs.concept, {0.0}};
      for (const auto& x : cs.design.sections()) row.boundaries_m.push_back(x.start_station_m() + x.frame_pitch_m());
      rows.push_back(row);
    }
  }
  if (!runs.empty()) section::write_outputs(dir, runs);
  write_text(dir + "/convergence_mass.svg",
             svg_line_plot("aft fuselage structural mass per iteration", "outer iteration", "mass [kg]", mass));
  write_text(dir + "/convergence_root_loads.svg",
             svg_line_plot("design root bending moment per iteration", "outer iteration", "|My| at the aft root [N m]",
                           root));
  write_text(dir + "/layout.svg", svg_layout("sections along the aft fuselage", c.sections.outline.profile_station_m,
                                             c.sections.outline.half_height_m, rows));
  write_text(dir + "/report.html", report_html(c, r, plots));
}

}  // namespace flexmdo::orchestrator
