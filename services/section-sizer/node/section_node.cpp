#include "section_node.hpp"

#include "flexmdo/util/csv.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/yaml_reader.hpp"
#include "flexmdo/translate/idl.hpp"
#include "panel_io.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <set>

namespace flexmdo::section {

namespace {

PanelConcept concept_from(const std::string& name, MapReader& r, const YAML::Node& at) {
  if (name == "sandwich") return PanelConcept::Sandwich;
  if (name == "stiffened") return PanelConcept::Stiffened;
  r.fail(at, r.path("concept") + " = '" + name + "' is not a concept; allowed: sandwich, stiffened");
}

FrameModel frame_model_from(const std::string& name, MapReader& r, const YAML::Node& at) {
  if (name == "none") return FrameModel::None;
  if (name == "shanley") return FrameModel::Shanley;
  if (name == "fixed_mass") return FrameModel::FixedMass;
  r.fail(at, r.path("model") + " = '" + name + "' is not a frame model; allowed: none, shanley, fixed_mass");
}

flexmdo::FrameModel to_idl(FrameModel m) {
  switch (m) {
    case FrameModel::None: return flexmdo::FRAME_NONE;
    case FrameModel::Shanley: return flexmdo::FRAME_SHANLEY;
    case FrameModel::FixedMass: return flexmdo::FRAME_FIXED_MASS;
  }
  return flexmdo::FRAME_NONE;
}

InternalLoads root_loads_of(const nlohmann::json& j, const std::string& where) {
  auto get = [&](const char* key) {
    if (!j.contains(key)) throw InvalidInput(where + ": missing " + key);
    const auto& v = j.at(key);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();  // JSON writes NaN as null
    if (!v.is_number()) throw InvalidInput(where + ": " + key + " must be a number");
    return v.get<double>();
  };
  InternalLoads l;
  for (int c = 0; c < domain::kLoadComponents; ++c) {
    const auto q = static_cast<domain::LoadComponent>(c);
    l[q] = get(domain::kLoadKey[q]);
  }
  return l;
}


/// Builds the table from (station, case name, loads) triples, cases in first-seen order.
class TableBuilder {
 public:
  explicit TableBuilder(std::string source) { table_.source = std::move(source); }
  void add(double station, const std::string& name, const InternalLoads& l) {
    if (!std::count(order_.begin(), order_.end(), name)) order_.push_back(name);
    values_[name][station] = l;
    stations_.insert(station);
  }
  LoadTable finish() {
    table_.station_m.assign(stations_.begin(), stations_.end());
    for (const auto& name : order_) {
      LoadCaseTable c;
      c.name = name;
      for (double s : table_.station_m) {
        const auto it = values_[name].find(s);
        if (it == values_[name].end()) {
          throw InvalidInput("loads " + table_.source + ": case '" + name + "' has no value at station " + format_value(s) + " m");
        }
        c.at_station.push_back(it->second);
      }
      table_.cases.push_back(std::move(c));
    }
    return table_;
  }

 private:
  LoadTable table_;
  std::vector<std::string> order_;
  std::map<std::string, std::map<double, InternalLoads>> values_;
  std::set<double> stations_;
};

}  // namespace

SectionCase read_section_case(const std::string& path) {
  const YAML::Node root = load_yaml(read_text_file(path), path);
  return read_section_case(root, loads::read_case_file(path), path);
}

SectionCase read_section_case(const YAML::Node& root, const loads::Aircraft& aircraft, const std::string& path) {
  SectionCase c;
  c.path = path;
  const auto aft = std::find_if(aircraft.beams.begin(), aircraft.beams.end(),
                                [](const auto& b) { return b.role == loads::BeamRole::AftFuselage; });
  if (aft == aircraft.beams.end()) {
    throw InvalidInput(locate_message(root, path, "aircraft.beams: the aircraft has no beam with role aft_fuselage to size"));
  }
  c.outline.length_m = aft->sections.back().station_m;

  if (!root["materials"]) throw InvalidInput(path + ":1: missing top-level key materials (ply and core, docs/section.md)");
  if (!root["sections"]) throw InvalidInput(path + ":1: missing top-level key sections (docs/section.md)");
  domain::PlyMaterial ply;
  domain::CoreMaterial core;
  {
    MapReader m(root["materials"], "materials", path);
    MapReader p(m.child("ply"), "materials.ply", path);
    ply = panel::read_ply(p);
    MapReader k(m.child("core"), "materials.core", path);
    core = panel::read_core(k);
  }
  MapReader s(root["sections"], "sections", path);
  {
    MapReader o(s.child("outline"), "sections.outline", path);
    c.outline.panel_count = static_cast<int>(o.number("panel_count", 12));
    c.outline.profile_station_m = o.numbers("station_m");
    c.outline.half_width_m = o.numbers("half_width_m");
    c.outline.half_height_m = o.numbers("half_height_m");
  }
  try {
    validate(c.outline);
  } catch (const InvalidInput& e) {
    throw InvalidInput(locate_message(root["sections"], path, e.what()));
  }
  SectionOptions base;
  base.ply = ply;
  base.core = core;
  base.min_frame_pitch_m = s.number("min_frame_pitch_m", base.min_frame_pitch_m);
  c.safety_factor = s.number("safety_factor", c.safety_factor);
  if (s.has("frame")) {
    MapReader f(s.child("frame"), "sections.frame", path);
    auto& fr = base.frame;
    fr.model = frame_model_from(f.text("model"), f, f.child("model"));
    fr.fixed_mass_kg = f.number("mass_kg", fr.fixed_mass_kg);
    fr.shanley_coefficient = f.number("shanley_coefficient", fr.shanley_coefficient);
    fr.depth_m = f.number("depth_m", fr.depth_m);
    fr.web_thickness_m = f.number("web_thickness_m", fr.web_thickness_m);
    fr.modulus_Pa = f.number("modulus_Pa", fr.modulus_Pa);
    fr.density_kg_per_m3 = f.number("density_kg_per_m3", fr.density_kg_per_m3);
  }
  if (s.has("search")) {
    MapReader q(s.child("search"), "sections.search", path);
    base.scan_points = static_cast<int>(q.number("scan_points", base.scan_points));
    base.refine_evaluations = static_cast<int>(q.number("refine_evaluations", base.refine_evaluations));
    base.pitch_tolerance_m = q.number("pitch_tolerance_m", base.pitch_tolerance_m);
    base.tie_tolerance = q.number("tie_tolerance", base.tie_tolerance);
    base.max_stiffness_iterations = static_cast<int>(q.number("max_stiffness_iterations", base.max_stiffness_iterations));
    base.stiffness_tolerance = q.number("stiffness_tolerance", base.stiffness_tolerance);
  }
  const YAML::Node runs = s.child("concepts");
  if (!runs.IsSequence() || runs.size() == 0) s.fail(runs, "sections.concepts must be a list such as [{concept: sandwich}]");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    MapReader r(runs[i], "sections.concepts[" + std::to_string(i) + "]", path);
    SectionOptions o = base;
    o.concept = concept_from(r.text("concept"), r, r.child("concept"));
    o.max_frame_pitch_m = r.number("max_frame_pitch_m", 0);
    try {
      validate(o);
    } catch (const InvalidInput& e) {
      throw InvalidInput(locate_message(runs[i], path, e.what()));
    }
    c.runs.push_back(o);
  }
  require_in_range(path + ": sections", "safety_factor", c.safety_factor, 1.0, 5.0);
  return c;
}

LoadTable read_loads_file(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(path + ": not a JSON loads file: " + e.what());
  }
  if (!j.contains("components") || !j["components"].is_array()) {
    throw InvalidInput(path + ": no 'components' list; expected flexmdo-loads' loads.json or load_set.json");
  }
  const nlohmann::json* aft = nullptr;
  for (const auto& c : j["components"]) {
    if (c.value("role", "") == "aft_fuselage") aft = &c;
  }
  if (!aft) throw InvalidInput(path + ": no component with role aft_fuselage");
  TableBuilder b(path);
  if (aft->contains("stations")) {  // loads.json
    for (const auto& s : (*aft)["stations"]) {
      const double x = s.at("station_m").get<double>();
      const std::string where = path + ": aft_fuselage station " + format_value(x) + " m";
      b.add(x, "1g", root_loads_of(s.at("static"), where + " static"));
      for (const char* extreme : {"max", "min"}) {
        for (const char* q : domain::kLoadKey) {
          const auto& e = s.at(extreme).at(q);
          b.add(x, std::string(extreme) + " " + q, root_loads_of(e.at("correlated"), where + " " + extreme + " " + q));
        }
      }
    }
  } else if (aft->contains("static")) {  // load_set.json
    for (const auto& s : (*aft)["static"]) {
      const double x = s.at("station_m").get<double>();
      b.add(x, "1g", root_loads_of(s, path + ": aft_fuselage static at " + format_value(x) + " m"));
    }
    for (const auto& e : aft->value("envelope", nlohmann::json::array())) {
      const double x = e.at("station_m").get<double>();
      const std::string name = e.at("extreme").get<std::string>() + " " + e.at("quantity").get<std::string>();
      b.add(x, name, root_loads_of(e.at("correlated"), path + ": aft_fuselage " + name + " at " + format_value(x) + " m"));
    }
  } else {
    throw InvalidInput(path + ": the aft_fuselage component has neither 'stations' (loads.json) nor 'static' (load_set.json)");
  }
  return b.finish();
}

LoadTable load_table_of(const flexmdo::LoadSet& set, const std::string& source) {
  TableBuilder b(source);
  bool found = false;
  for (const auto& c : set.components()) {
    if (c.role() != flexmdo::BEAM_AFT_FUSELAGE) continue;
    found = true;
    for (const auto& s : c.static_loads()) b.add(s.station_m(), "1g", translate::from_idl(s));
    for (const auto& e : c.envelope()) {
      const domain::LoadComponent q = translate::from_idl(e.quantity(), source + ": envelope quantity");
      b.add(e.station_m(), std::string(e.is_maximum() ? "max " : "min ") + domain::kLoadKey[q],
            translate::from_idl(e.correlated()));
    }
  }
  if (!found) throw InvalidInput(source + ": the load set has no aft_fuselage component");
  return b.finish();
}

PanelBatchSizer dds_sizer(PanelClient& client, dds::StatusTracker& tracker, PanelConcept concept, double safety_factor,
                          dds::CallOptions call, int min_chunks) {
  return [&client, &tracker, concept, safety_factor, call, min_chunks](const std::vector<domain::PanelSpec>& specs) {
    const std::size_t workers = std::max<std::size_t>(1, tracker.live("panel-sizer").size());
    const std::size_t chunks = std::min(specs.size(), std::max<std::size_t>(workers, static_cast<std::size_t>(min_chunks)));
    std::vector<std::future<flexmdo::PanelBatchReply>> replies;
    std::vector<std::pair<std::size_t, std::size_t>> ranges;
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t from = specs.size() * c / chunks, to = specs.size() * (c + 1) / chunks;
      flexmdo::PanelBatchRequest r;
      r.safety_factor(safety_factor);
      for (std::size_t i = from; i < to; ++i) {
        r.panels().push_back(translate::to_idl(specs[i], concept));
      }
      ranges.emplace_back(from, to);
      replies.push_back(client.call_async(std::move(r), call));
    }
    std::vector<SizedPanel> out(specs.size());
    for (std::size_t c = 0; c < chunks; ++c) {
      const flexmdo::PanelBatchReply rep = replies[c].get();
      const auto& st = rep.status();
      if (st.code() != flexmdo::REPLY_OK) {
        const std::string what = "panel-sizer " + rep.header().sender_instance() + " answered " +
                                 (st.code() == flexmdo::REPLY_INVALID_REQUEST ? "INVALID_REQUEST" : "FAILED") + ": " +
                                 st.message();
        if (st.code() == flexmdo::REPLY_INVALID_REQUEST) throw InvalidInput(what);
        throw std::runtime_error(what);
      }
      const auto [from, to] = ranges[c];
      if (rep.designs().size() != to - from) {
        throw std::runtime_error("panel-sizer " + rep.header().sender_instance() + " returned " +
                                 std::to_string(rep.designs().size()) + " designs for " + std::to_string(to - from) +
                                 " panels");
      }
      for (std::size_t i = from; i < to; ++i) {
        out[i] = translate::from_idl(rep.designs()[i - from], "PanelBatchReply.designs[" + std::to_string(i - from) + "]");
        if (out[i].stiffened != (concept == PanelConcept::Stiffened)) {
          throw std::runtime_error("panel-sizer " + rep.header().sender_instance() + " returned a " +
                                   (out[i].stiffened ? "stiffened" : "sandwich") + " design for a " +
                                   domain::concept_name(concept) + " panel");
        }
      }
    }
    return out;
  };
}

// ------------------------------------------------------------------- IDL

flexmdo::SectionRequest to_request(const SectionJob& job) {
  flexmdo::SectionRequest r;
  r.geometry(translate::to_idl(job.outline, 0.0));
  for (const auto& c : job.loads.cases) {
    for (std::size_t i = 0; i < job.loads.station_m.size(); ++i) {
      r.load_cases().push_back(translate::to_idl(c.at_station[i], c.name, job.loads.station_m[i]));
    }
  }
  const SectionOptions& o = job.options;
  r.concept(translate::to_idl(o.concept));
  r.ply(translate::to_idl(o.ply));
  r.core(translate::to_idl(o.core));
  r.min_frame_pitch_m(o.min_frame_pitch_m);
  r.max_frame_pitch_m(o.max_frame_pitch_m);
  r.frame_model(to_idl(o.frame.model));
  r.frame_mass_kg(o.frame.fixed_mass_kg);
  r.shanley_coefficient(o.frame.shanley_coefficient);
  r.frame_depth_m(o.frame.depth_m);
  r.frame_web_thickness_m(o.frame.web_thickness_m);
  r.frame_modulus_Pa(o.frame.modulus_Pa);
  r.frame_density_kg_per_m3(o.frame.density_kg_per_m3);
  r.safety_factor(job.safety_factor);
  r.scan_points(o.scan_points);
  r.refine_evaluations(o.refine_evaluations);
  r.pitch_tolerance_m(o.pitch_tolerance_m);
  r.tie_tolerance(o.tie_tolerance);
  r.max_stiffness_iterations(o.max_stiffness_iterations);
  r.stiffness_tolerance(o.stiffness_tolerance);
  r.preferred_frame_pitch_m(o.preferred_frame_pitch_m);
  r.preferred_pitch_tolerance(o.preferred_pitch_tolerance);
  return r;
}

SectionJob from_request(const flexmdo::SectionRequest& r) {
  SectionJob job;
  const std::string who = "SectionRequest";
  try {
    job.outline = translate::from_idl(r.geometry());
    validate(job.outline);
    TableBuilder b("in the request");
    for (const auto& c : r.load_cases()) b.add(c.station_m(), c.load_case_name(), translate::from_idl(c));
    job.loads = b.finish();
    SectionOptions& o = job.options;
    o.concept = translate::from_idl(r.concept(), "concept");
    o.ply = translate::from_idl(r.ply());
    o.core = translate::from_idl(r.core());
    o.min_frame_pitch_m = r.min_frame_pitch_m();
    o.max_frame_pitch_m = r.max_frame_pitch_m();
    const int frame = static_cast<int>(r.frame_model());
    require_in_range("SectionRequest", "frame_model", frame, 0, 2);
    o.frame.model = frame == 0 ? FrameModel::None : frame == 1 ? FrameModel::Shanley : FrameModel::FixedMass;
    o.frame.fixed_mass_kg = r.frame_mass_kg();
    o.frame.shanley_coefficient = r.shanley_coefficient();
    o.frame.depth_m = r.frame_depth_m();
    o.frame.web_thickness_m = r.frame_web_thickness_m();
    o.frame.modulus_Pa = r.frame_modulus_Pa();
    o.frame.density_kg_per_m3 = r.frame_density_kg_per_m3();
    job.safety_factor = r.safety_factor();
    require_in_range("SectionRequest", "safety_factor", job.safety_factor, 1.0, 5.0);
    o.scan_points = r.scan_points();
    o.refine_evaluations = r.refine_evaluations();
    o.pitch_tolerance_m = r.pitch_tolerance_m();
    o.tie_tolerance = r.tie_tolerance();
    o.max_stiffness_iterations = r.max_stiffness_iterations();
    o.stiffness_tolerance = r.stiffness_tolerance();
    o.preferred_frame_pitch_m = r.preferred_frame_pitch_m();
    o.preferred_pitch_tolerance = r.preferred_pitch_tolerance();
    validate(o);
    validate(job.loads, job.outline.length_m);
  } catch (const InvalidInput& e) {
    throw InvalidInput(who + ": " + e.what());
  }
  return job;
}

flexmdo::SectionDesign to_idl(const SectionLoopResult& result) {
  flexmdo::SectionDesign d;
  d.concept(translate::to_idl(result.concept));
  d.feasible(result.feasible);
  d.message(result.message);
  d.total_mass_kg(result.total_mass_kg);
  d.panels_sized(static_cast<unsigned long long>(result.panels_sized));
  d.panel_batches(static_cast<unsigned long long>(result.batches));
  d.wall_time_s(result.wall_time_s);
  for (const auto& s : result.sections) {
    flexmdo::SectionResult x;
    x.section_index(s.index);
    x.start_station_m(s.start_station_m);
    x.frame_pitch_m(s.frame_pitch_m);
    x.mass_per_length_kg_per_m(s.mass_per_length_kg_per_m);
    x.panel_mass_per_length_kg_per_m(s.panel_mass_per_length_kg_per_m);
    x.mass_kg(s.mass_kg);
    x.frame_mass_kg(s.frame_mass_kg);
    x.frame_required_ei_N_m2(s.frame.required_ei_N_m2);
    x.half_width_m(s.half_width_m);
    x.half_height_m(s.half_height_m);
    x.feasible(s.feasible);
    x.limiting(s.limiting);
    x.pitch_evaluations(s.pitch_evaluations);
    x.stiffness_iterations(s.stiffness_iterations);
    for (const auto& l : s.root_loads) x.root_loads().push_back(translate::to_idl(l.loads, l.name, s.start_station_m));
    for (std::size_t i = 0; i < s.panels.size(); ++i) {
      const auto& p = s.panels[i];
      domain::PanelSpec spec;
      spec.id = p.sized.design.id;
      spec.width_m = p.width_m;
      spec.frame_pitch_m = s.frame_pitch_m;
      spec.load_cases = p.load_cases;
      x.panel_specs().push_back(translate::to_idl(spec, result.concept));
      const auto& pd = p.sized.design;
      // height = t1 + t2 + web height (docs/panel.md)
      const double stiffener_thickness_m =
          p.sized.stiffened ? pd.height_m - pd.facing_thickness_m - p.sized.geometry.web_height_m : 0.0;
      x.panels().push_back(translate::to_idl(p.sized, stiffener_thickness_m));
    }
    d.sections().push_back(x);
  }
  return d;
}

std::string progress_phase(const SectionResult& s) {
  char line[160];
  std::snprintf(line, sizeof line, "section %d: %.3f to %.3f m, Ls %.3f m, %.2f kg/m%s", s.index, s.start_station_m,
                s.start_station_m + s.frame_pitch_m, s.frame_pitch_m, s.mass_per_length_kg_per_m,
                s.feasible ? "" : ", INFEASIBLE");
  return line;
}

nlohmann::json to_json(const flexmdo::SectionRequest& r, const flexmdo::SectionDesign& d) {
  static const char* frames[] = {"none", "shanley", "fixed_mass"};
  nlohmann::json j;
  j["concept"] = d.concept() == flexmdo::CONCEPT_FOAM_FILLED_STIFFENED ? "stiffened" : "sandwich";
  j["feasible"] = d.feasible();
  j["message"] = d.message();
  j["options"] = {{"min_frame_pitch_m", r.min_frame_pitch_m()},
                  {"max_frame_pitch_m", r.max_frame_pitch_m()},
                  {"max_frame_pitch_rule", r.max_frame_pitch_m() > 0 ? "user cap" : "the length left"},
                  {"frame_model", frames[std::clamp(static_cast<int>(r.frame_model()), 0, 2)]},
                  {"safety_factor", r.safety_factor()},
                  {"aft_fuselage_length_m", r.geometry().length_m()}};
  j["total_mass_kg"] = d.total_mass_kg();
  j["panels_sized"] = d.panels_sized();
  j["panel_batches"] = d.panel_batches();
  j["wall_time_s"] = d.wall_time_s();
  for (const auto& s : d.sections()) {
    nlohmann::json x = {{"section", s.section_index()},
                        {"start_station_m", s.start_station_m()},
                        {"length_m", s.frame_pitch_m()},
                        {"mass_per_length_kg_per_m", s.mass_per_length_kg_per_m()},
                        {"panel_mass_per_length_kg_per_m", s.panel_mass_per_length_kg_per_m()},
                        {"mass_kg", s.mass_kg()},
                        {"frame", {{"mass_kg", s.frame_mass_kg()}, {"required_ei_N_m2", s.frame_required_ei_N_m2()}}},
                        {"half_width_m", s.half_width_m()},
                        {"half_height_m", s.half_height_m()},
                        {"feasible", s.feasible()},
                        {"limiting", s.limiting()},
                        {"pitch_evaluations", s.pitch_evaluations()},
                        {"stiffness_iterations", s.stiffness_iterations()}};
    for (const auto& l : s.root_loads()) {
      nlohmann::json r = {{"case", l.load_case_name()}};
      const InternalLoads v = translate::from_idl(l);
      for (int c = 0; c < domain::kLoadComponents; ++c) {
        r[domain::kLoadKey[c]] = v[static_cast<domain::LoadComponent>(c)];
      }
      x["root_loads"].push_back(std::move(r));
    }
    for (std::size_t i = 0; i < s.panels().size(); ++i) {
      nlohmann::json p = panel::to_json(s.panels()[i]);
      if (i < s.panel_specs().size()) {
        const auto& spec = s.panel_specs()[i];
        p["width_m"] = spec.width_m();
        for (const auto& c : spec.load_cases()) {
          p["load_cases"].push_back({{"name", c.load_case_name()}, {"nx_N_per_m", c.nx_N_per_m()}, {"nxy_N_per_m", c.nxy_N_per_m()}});
        }
      }
      x["panels"].push_back(p);
    }
    j["sections"].push_back(x);
  }
  return j;
}

void write_outputs(const std::string& dir, const std::vector<nlohmann::json>& runs) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/sections.json") << nlohmann::json{{"runs", runs}}.dump(1) << "\n";
  std::ofstream csv(dir + "/sections.csv");
  csv << "concept,section,start_station_m,length_m,weight_per_length_kg_per_m,mass_kg,frame_mass_kg,feasible,limiting\n";
  for (const auto& r : runs) {
    const std::string concept = r["concept"];
    double length = 0, paper_total = 0;
    for (const auto& s : r.value("sections", nlohmann::json::array())) {
      const std::string limiting = s["limiting"];
      csv << csv_field(concept) << ',' << s["section"].get<int>() << ',' << s["start_station_m"].get<double>() << ','
          << s["length_m"].get<double>() << ',' << s["mass_per_length_kg_per_m"].get<double>() << ','
          << s["mass_kg"].get<double>() << ',' << s["frame"]["mass_kg"].get<double>() << ','
          << (s["feasible"].get<bool>() ? "yes" : "no") << ',' << csv_field(limiting) << '\n';
      length += s["length_m"].get<double>();
      paper_total += s["mass_per_length_kg_per_m"].get<double>();
    }
    // The paper's Table 3 'total' is the sum of the sections' weights per length.
    csv << csv_field(concept) << ",total,0," << length << ',' << paper_total << ',' << r["total_mass_kg"].get<double>() << ",,"
        << (r["feasible"].get<bool>() ? "yes" : "no") << ",sum of weights per length as in the paper's Table 3\n";
  }
}

void handle_request(const flexmdo::SectionRequest& request, flexmdo::SectionDesign& reply,
                    const std::function<PanelBatchSizer(PanelConcept, double)>& make_sizer,
                    const std::function<void(const SectionResult&)>& on_section) {
  const SectionJob job = from_request(request);
  const auto result = size_sections(job.outline, job.loads, job.options,
                                    make_sizer(job.options.concept, job.safety_factor), on_section);
  reply = to_idl(result);
  if (!result.feasible) throw Infeasible(result.message);
}

}  // namespace flexmdo::section
