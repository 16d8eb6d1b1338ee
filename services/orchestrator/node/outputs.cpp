// The study folder's files: results.json, the CSVs, the matrices, the SVG
// plots and report.html (docs/orchestrator.md lists them).
#include "plots.hpp"
#include "study.hpp"

#include "loads_node.hpp"
#include "watch.hpp"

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

// Correlated loads at the aft root (a loads department's "potato"): every
// gust's trajectory of (x, y) = (load a, load b), static + increment; the
// envelope points at the root with their correlated pairs; the hull of it all.
std::string correlated_plot(const ConceptStudy& cs, const flexmdo::ComponentLoads& aft, domain::LoadComponent a,
                            domain::LoadComponent b, const std::string& a_name, const std::string& b_name) {
  const domain::InternalLoads root = translate::from_idl(aft.static_loads().front());
  std::vector<Series> series;
  std::vector<double> all_x = {root[a]}, all_y = {root[b]};
  for (const auto& r : cs.loads.aft_root_histories()) {
    Series s{"H " + fixed(r.gust_gradient_m(), 1) + " m " + (r.gust_sign() > 0 ? "up" : "down"), {}, {}};
    for (const auto& inc : r.increments()) {
      const domain::InternalLoads d = translate::from_idl(inc);
      s.x.push_back(root[a] + d[a]);
      s.y.push_back(root[b] + d[b]);
    }
    all_x.insert(all_x.end(), s.x.begin(), s.x.end());
    all_y.insert(all_y.end(), s.y.begin(), s.y.end());
    series.push_back(std::move(s));
  }
  Series points{"envelope points", {}, {}};
  points.line = false;
  for (const auto& e : aft.envelope()) {
    if (e.station_m() != aft.static_loads().front().station_m()) continue;
    const domain::InternalLoads c = translate::from_idl(e.correlated());
    points.x.push_back(c[a]);
    points.y.push_back(c[b]);
  }
  Series one_g{"1 g", {root[a]}, {root[b]}};
  one_g.line = false;
  series.push_back(convex_hull("hull of all", all_x, all_y));
  series.push_back(points);
  series.push_back(one_g);
  return svg_line_plot(cs.concept + ": correlated " + b_name + " against " + a_name + " at the aft root",
                       a_name + " [" + domain::kLoadUnit[a] + "]", b_name + " [" + domain::kLoadUnit[b] + "]", series,
                       700, 460);
}

void write_concept(const std::string& dir, const ConceptStudy& cs, std::vector<std::string>& plots,
                   std::vector<std::string>& notes) {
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
    // The load factor at the c.g. in each of those gusts, over the same span.
    std::vector<Series> nz;
    for (const auto& r : cs.loads.aft_root_histories()) {
      if (r.load_factor().size() != r.time_s().size()) continue;
      nz.push_back({"H " + fixed(r.gust_gradient_m(), 1) + " m " + (r.gust_sign() > 0 ? "up" : "down"), r.time_s(),
                    r.load_factor()});
    }
    if (!nz.empty()) {
      write_text(dir + "/load_factor_history.svg",
                 svg_line_plot(cs.concept + ": load factor n_z at the c.g.", x_label, "n_z, 1 g + gust [-]", nz, 640,
                               380, span));
      plots.push_back(fs::path(dir).filename().string() + "/load_factor_history.svg");
    }
    // Correlated loads at the aft root; a pair whose second load is round-off is not plotted.
    double moments = 0;
    std::vector<double> mx_values;
    const domain::InternalLoads root_static = translate::from_idl(root);
    for (const auto& r : cs.loads.aft_root_histories()) {
      for (const auto& inc : r.increments()) {
        const domain::InternalLoads d = translate::from_idl(inc);
        mx_values.push_back(root_static[Mx] + d[Mx]);
        moments = std::max({moments, std::abs(root_static[My] + d[My]), std::abs(root_static[Mx] + d[Mx])});
      }
    }
    write_text(dir + "/aft_root_correlated_My_Fz.svg", correlated_plot(cs, *aft, Fz, My, "Fz", "My"));
    plots.push_back(fs::path(dir).filename().string() + "/aft_root_correlated_My_Fz.svg");
    if (!is_round_off(mx_values, moments)) {
      write_text(dir + "/aft_root_correlated_My_Mx.svg", correlated_plot(cs, *aft, Mx, My, "Mx", "My"));
      plots.push_back(fs::path(dir).filename().string() + "/aft_root_correlated_My_Mx.svg");
    } else {
      notes.push_back(cs.concept + ": no My against Mx plot at the aft root: Mx there is round-off in these gusts "
                      "(every value below 1e-6 of the largest moment; a vertical gust on a symmetric aircraft).");
    }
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

// The component roots of a concept's last load set (the wings' and tails'
// among them), in the watchers' formatting (watch.hpp).
std::string root_loads_table(const ConceptStudy& cs) {
  if (cs.loads.load_set().components().empty()) return "";
  std::ostringstream o;
  const nlohmann::json roots = watch::root_loads(loads::to_json(cs.loads.load_set()));
  o << "<table><tr><th class=l>" << cs.concept << ": component root</th><th class=l>load</th><th>1 g</th>"
       "<th>max</th><th class=l>set by</th><th>min</th><th class=l>set by</th></tr>\n";
  const std::pair<const char*, const char*> shown[] = {
      {"shear_z_N", "Fz"}, {"bending_moment_y_N_m", "My"}, {"torsion_N_m", "Mx"}};
  for (const auto& r : roots) {
    for (const auto& [key, name] : shown) {
      auto cell = [&](const char* side, const char* what) {
        return r.contains(side) && r[side].contains(key) ? xml_escape(r[side][key][what].get<std::string>())
                                                         : std::string("&ndash;");
      };
      o << "<tr><td class=l>" << xml_escape(r.value("beam", "")) << "</td><td class=l>" << name << "</td><td>"
        << xml_escape(r["static"][key]["text"].get<std::string>()) << "</td><td>" << cell("max", "text")
        << "</td><td class=l>" << cell("max", "gust") << "</td><td>" << cell("min", "text") << "</td><td class=l>"
        << cell("min", "gust") << "</td></tr>\n";
    }
  }
  o << "</table>\n";
  return o.str();
}

std::string iteration_file(const std::string& concept, int iteration) {
  return "iterations/" + concept + "-" + std::to_string(iteration) + ".json";
}

std::string report_html(const StudyCase& c, const StudyResult& r, const std::vector<std::string>& plots,
                        const std::vector<std::string>& notes) {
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
      o << "<tr><td class=l>" << cs.concept << "</td><td><a href=\"" << iteration_file(cs.concept, it.value("iteration", 0))
        << "\">" << it.value("iteration", 0) << "</a></td><td class=l>"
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
  o << "<p>Each iteration's number links to its entry of results.json (iterations/).</p>\n";
  o << "<h2>Loads at the component roots</h2>\n<p>The last loads analysis of each concept: the 1 g loads and the "
       "gust envelope at each component's root, with the gust that set each extreme.</p>\n";
  for (const auto& cs : r.concepts) o << root_loads_table(cs);
  o << "<h2>Plots</h2>\n";
  for (const auto& n : notes) o << "<p>" << xml_escape(n) << "</p>\n";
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
  std::vector<std::string> plots = {"convergence_mass.svg", "convergence_root_loads.svg", "layout.svg"}, notes;
  fs::create_directories(dir + "/iterations");
  std::vector<Series> mass, root;
  std::vector<LayoutRow> rows;
  for (const auto& cs : r.concepts) {
    if (cs.has_design) runs.push_back(section::to_json(cs.section_request, cs.design));
    write_concept(dir + "/" + cs.concept, cs, plots, notes);
    for (const auto& it : cs.iterations) {
      write_text(dir + "/" + iteration_file(cs.concept, it.value("iteration", 0)), it.dump(1) + "\n");
    }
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
  write_text(dir + "/report.html", report_html(c, r, plots, notes));
}

}  // namespace flexmdo::orchestrator
