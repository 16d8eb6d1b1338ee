#include "section_node.hpp"

#include "flexmdo/util/csv.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/yaml_reader.hpp"
#include "flexmdo/translate/section.hpp"
#include "panel_io.hpp"

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <memory>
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
  LoadTableBuilder b(path);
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
  LoadTableBuilder b(source);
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
                          dds::CallOptions call, int min_chunks, std::shared_ptr<domain::WorkerSpeeds> speeds) {
  // What each panel id took when last sized (domain::PanelCosts) balances
  // the units of a batch, and how fast each worker has answered so far
  // (domain::WorkerSpeeds) weighs their shares. Only which worker sizes a
  // panel changes, never a design.
  auto costs = std::make_shared<domain::PanelCosts>();
  if (!speeds) speeds = std::make_shared<domain::WorkerSpeeds>();
  return [&client, &tracker, concept, safety_factor, call, min_chunks, costs,
          speeds](const std::vector<domain::PanelSpec>& specs) {
    if (specs.empty()) return std::vector<SizedPanel>{};
    std::vector<std::string> workers;  // the live ones, the fastest first, each the first choice of one unit
    for (const auto& w : tracker.live("panel-sizer")) workers.push_back(w.instance_id());
    workers = speeds->fastest_first(workers);  // a batch of fewer panels than workers: the fastest ones
    auto live_workers = [&] { return std::max<std::size_t>(1, tracker.live("panel-sizer").size()); };
    // One unit per live worker (at least min_chunks), worker u's a share of
    // the batch's predicted cost by its speed (all alike: equal shares): the
    // costliest panel first to the unit that would finish it soonest, and
    // now and then a panel to a worker too slow for a share, to measure it
    // again (domain::WorkerSpeeds::split); a panel not sized before counts
    // as the costliest known. Every unit is one round trip, which costs the
    // section sizer 0.3 ms of CPU on the cores the workers share
    // (docs/section.md): four units a worker, the last ones handed out as
    // workers freed up, took 7 to 9 % longer on two workers.
    const std::size_t units = std::min(
        specs.size(), std::max<std::size_t>(kUnitsPerWorker * std::max<std::size_t>(1, workers.size()),
                                            static_cast<std::size_t>(min_chunks)));
    std::vector<std::size_t> order(specs.size());  // the units' panels, unit by unit
    std::vector<std::pair<std::size_t, std::size_t>> ranges;  // each unit's positions in `order`
    std::vector<long> unit_cost;                               // each unit's predicted cost
    {
      const std::vector<long> predicted = costs->predict(specs);
      std::size_t at = 0;
      for (const auto& m : speeds->split(predicted, workers, units)) {
        ranges.emplace_back(at, at + m.size());
        long c = 0;
        for (std::size_t i : m) {
          order[at++] = i;
          c += std::max(1L, predicted[i]);
        }
        unit_cost.push_back(c);
      }
    }
    std::vector<SizedPanel> out(specs.size());
    auto take = [&](std::size_t c, const flexmdo::PanelBatchReply& rep) {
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
      for (std::size_t j = from; j < to; ++j) {
        const std::size_t i = order[j];
        out[i] = translate::from_idl(rep.designs()[j - from], "PanelBatchReply.designs[" + std::to_string(j - from) + "]");
        if (out[i].stiffened != (concept == PanelConcept::Stiffened)) {
          throw std::runtime_error("panel-sizer " + rep.header().sender_instance() + " returned a " +
                                   (out[i].stiffened ? "stiffened" : "sandwich") + " design for a " +
                                   domain::concept_name(concept) + " panel");
        }
      }
    };
    // At most kInFlightPerWorker units per live worker are out at once (one
    // computing, one queued behind it so no worker waits for a round trip);
    // each unit goes first to the worker whose share it is (the client
    // resends one that worker does not take to the one with the fewest in
    // flight).
    std::vector<std::pair<std::size_t, std::future<flexmdo::PanelBatchReply>>> pending;
    std::vector<std::chrono::steady_clock::time_point> sent(units);
    std::size_t next = 0;
    while (next < units || !pending.empty()) {
      const std::size_t limit = kInFlightPerWorker * live_workers();
      while (next < units && pending.size() < limit) {
        if (ranges[next].first == ranges[next].second) {  // a worker too slow to get any of this batch
          ++next;
          continue;
        }
        flexmdo::PanelBatchRequest r;
        r.safety_factor(safety_factor);
        for (std::size_t j = ranges[next].first; j < ranges[next].second; ++j) {
          r.panels().push_back(translate::to_idl(specs[order[j]], concept));
        }
        dds::CallOptions o = call;
        if (next < workers.size()) o.preferred_instance = workers[next];
        sent[next] = std::chrono::steady_clock::now();
        pending.emplace_back(next, client.call_async(std::move(r), o));
        ++next;
      }
      if (pending.empty()) continue;
      // The first unit to finish, whichever it is: woken when a call ends
      // (a poll every 200 us took a core's share from the two workers).
      auto done = pending.end();
      while (done == pending.end()) {
        const std::uint64_t seen = client.settled();
        for (auto it = pending.begin(); it != pending.end() && done == pending.end(); ++it) {
          if (it->second.wait_for(std::chrono::seconds(0)) == std::future_status::ready) done = it;
        }
        if (done == pending.end()) client.wait_settled(seen, 0.1);
      }
      const std::size_t c = done->first;
      const flexmdo::PanelBatchReply rep = done->second.get();
      pending.erase(done);
      take(c, rep);
      // A unit answered by another worker than its own (resent: its own was
      // lost or stalled) took the resend's delay too: it says nothing of
      // either worker's speed.
      const std::string& by = rep.header().sender_instance();
      const std::size_t panels = ranges[c].second - ranges[c].first;
      if (c >= workers.size() || by == workers[c]) {
        speeds->record(by, unit_cost[c], panels,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - sent[c]).count());
      } else {
        speeds->record_resent(by, panels);
      }
    }
    costs->remember(specs, out);
    return out;
  };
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
                        {"pitch_searched", s.pitch_searched()},
                        {"stiffness_iterations", s.stiffness_iterations()}};
    for (const auto& l : s.root_loads()) {
      nlohmann::json row = {{"case", l.load_case_name()}};
      const InternalLoads v = translate::from_idl(l);
      for (int c = 0; c < domain::kLoadComponents; ++c) {
        row[domain::kLoadKey[c]] = v[static_cast<domain::LoadComponent>(c)];
      }
      x["root_loads"].push_back(std::move(row));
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
  const SectionJob job = translate::from_idl(request);
  const auto result = size_sections(job.outline, job.loads, job.options,
                                    make_sizer(job.options.concept, job.safety_factor), on_section);
  reply = translate::to_idl(result);
  if (!result.feasible) throw Infeasible(result.message);
}

}  // namespace flexmdo::section
