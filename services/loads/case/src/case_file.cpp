#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/loads/bulk_data.hpp"

#include "flexmdo/util/errors.hpp"

#include "flexmdo/util/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <fstream>
#include <set>
#include <sstream>

namespace flexmdo::loads {

namespace {

double lerp(std::pair<double, double> p, double x) { return p.first + (p.second - p.first) * x; }

Section read_section(MapReader& r) {
  Section s;
  s.station_m = r.number("station_m");
  s.mass_kg = r.number("mass_kg");
  s.cg_offset_y_m = r.number("cg_offset_y_m", 0);
  s.cg_offset_z_m = r.number("cg_offset_z_m", 0);
  s.inertia_xx_kg_m2 = r.number("inertia_xx_kg_m2");
  s.inertia_yy_kg_m2 = r.number("inertia_yy_kg_m2", 0);
  s.inertia_zz_kg_m2 = r.number("inertia_zz_kg_m2", 0);
  s.ei_y_N_m2 = r.number("ei_y_N_m2", 0);
  s.ei_z_N_m2 = r.number("ei_z_N_m2", 0);
  s.ei_normal_N_m2 = r.number("ei_normal_N_m2", 0);
  s.gj_N_m2 = r.number("gj_N_m2");
  return s;
}

// Sections from per-length properties varying linearly from root to tip;
// each element's mass is lumped half to each end. On a straight axis the
// elements are equal; on a polyline (the stations of its points given) the
// element count is shared among the segments in proportion to their
// lengths, at least one each, so a node sits at every kink.
std::vector<Section> generate_sections(MapReader& r, const std::vector<double>& polyline_m) {
  const double count_d = r.number("element_count");
  if (count_d < 1 || count_d > 400 || count_d != std::floor(count_d)) {
    r.fail(r.child("element_count"), r.path("element_count") + " = " + format_value(count_d) +
                                          " must be a whole number in [1, 400]");
  }
  const int count = static_cast<int>(count_d);
  const double length = polyline_m.empty() ? r.number("length_m") : r.number("length_m", polyline_m.back());
  if (!(length > 0)) r.fail(r.child("length_m"), r.path("length_m") + " must be > 0");
  if (!polyline_m.empty() && std::abs(length - polyline_m.back()) > 1e-6 * (1 + length)) {
    r.fail(r.child("length_m"), r.path("length_m") + " = " + format_value(length) + " but the beam's reference_axis_m is " +
                                    format_value(polyline_m.back()) + " m long; leave length_m out or give that length");
  }
  std::vector<double> stations = {0.0}, fraction = {0.0};  // station, and its share of the length
  if (polyline_m.empty()) {
    for (int i = 1; i <= count; ++i) {
      stations.push_back(i * (length / count));
      fraction.push_back(static_cast<double>(i) / count);
    }
  } else {
    for (std::size_t k = 0; k + 1 < polyline_m.size(); ++k) {
      const double seg = polyline_m[k + 1] - polyline_m[k];
      const int n = std::max(1, static_cast<int>(std::lround(count * seg / length)));
      for (int e = 1; e <= n; ++e) {
        stations.push_back(e == n ? polyline_m[k + 1] : polyline_m[k] + seg * e / n);
        fraction.push_back(stations.back() / length);
      }
    }
  }
  const int elements = static_cast<int>(stations.size()) - 1;
  const auto m = r.pair("mass_per_length_kg_per_m");
  const auto ip = r.pair("torsional_inertia_per_length_kg_m");
  const auto ir = r.pair("rotary_inertia_per_length_kg_m", 0.0);
  const auto cy = r.pair("cg_offset_y_m", 0.0);
  const auto cz = r.pair("cg_offset_z_m", 0.0);
  const auto eiy = r.pair("ei_y_N_m2", 0.0);
  const auto eiz = r.pair("ei_z_N_m2", 0.0);
  const auto ein = r.pair("ei_normal_N_m2", 0.0);
  const auto gj = r.pair("gj_N_m2");
  std::vector<Section> out(elements + 1);
  for (int i = 0; i <= elements; ++i) {
    const double x = fraction[i];
    Section& s = out[i];
    s.station_m = stations[i];
    s.ei_y_N_m2 = lerp(eiy, x);
    s.ei_z_N_m2 = lerp(eiz, x);
    s.ei_normal_N_m2 = lerp(ein, x);
    s.gj_N_m2 = lerp(gj, x);
    s.cg_offset_y_m = lerp(cy, x);
    s.cg_offset_z_m = lerp(cz, x);
  }
  for (int e = 0; e < elements; ++e) {
    const bool equal = polyline_m.empty();
    const double dl = equal ? length / count : stations[e + 1] - stations[e];
    const double xm = equal ? (e + 0.5) / count : 0.5 * (fraction[e] + fraction[e + 1]);
    const double me = lerp(m, xm) * dl, ie = lerp(ip, xm) * dl, re = lerp(ir, xm) * dl;
    for (int end = 0; end < 2; ++end) {
      Section& s = out[e + end];
      s.mass_kg += 0.5 * me;
      s.inertia_yy_kg_m2 += 0.5 * re;
      s.inertia_zz_kg_m2 += 0.5 * re;
      s.inertia_xx_kg_m2 += 0.5 * ie;
    }
  }
  for (auto& s : out) {
    s.inertia_xx_kg_m2 += s.mass_kg * (s.cg_offset_y_m * s.cg_offset_y_m + s.cg_offset_z_m * s.cg_offset_z_m);
  }
  return out;
}

void add_point_masses(const YAML::Node& list, const std::string& path, const std::string& source,
                      std::vector<Section>& sections) {
  if (!list.IsSequence()) throw InvalidInput(source + ":" + std::to_string(list.Mark().line + 1) + ": " + path + " must be a list");
  for (std::size_t k = 0; k < list.size(); ++k) {
    MapReader r(list[k], path + "[" + std::to_string(k) + "]", source);
    const double station = r.number("station_m");
    const double m = r.number("mass_kg");
    const double cy = r.number("cg_offset_y_m", 0), cz = r.number("cg_offset_z_m", 0);
    const double ixx = r.number("inertia_xx_kg_m2", 0);
    const double iyy = r.number("inertia_yy_kg_m2", 0), izz = r.number("inertia_zz_kg_m2", 0);
    r.text("description", "");
    if (!(m > 0) || m > 1e7) r.fail(r.child("mass_kg"), r.path("mass_kg") + " = " + format_value(m) + " must be in (0, 1e7] kg");
    for (const auto& [key, value] : {std::pair<const char*, double>{"inertia_xx_kg_m2", ixx}, {"inertia_yy_kg_m2", iyy},
                                     {"inertia_zz_kg_m2", izz}}) {
      if (value < 0 || value > 1e9) {
        r.fail(r.has(key) ? r.child(key) : list[k], r.path(key) + " = " + format_value(value) + " must be in [0, 1e9] kg m^2");
      }
    }
    const double length = sections.back().station_m;
    if (station < 0 || station > length) {
      r.fail(r.child("station_m"), r.path("station_m") + " = " + format_value(station) + " is off the beam: allowed [0, " +
                                       format_value(length) + "] m");
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < sections.size(); ++i) {
      if (std::abs(sections[i].station_m - station) < std::abs(sections[best].station_m - station)) best = i;
    }
    Section& s = sections[best];
    // Combine: new c.g. offset, inertias about the reference axis add.
    const double mt = s.mass_kg + m;
    const double ixx_ref = s.inertia_xx_kg_m2 + ixx + m * (cy * cy + cz * cz);
    s.cg_offset_y_m = (s.mass_kg * s.cg_offset_y_m + m * cy) / mt;
    s.cg_offset_z_m = (s.mass_kg * s.cg_offset_z_m + m * cz) / mt;
    s.mass_kg = mt;
    s.inertia_xx_kg_m2 = ixx_ref;
    s.inertia_yy_kg_m2 += iyy;
    s.inertia_zz_kg_m2 += izz;
  }
}

Strip read_strip(MapReader& r) {
  Strip s;
  s.span_station_m = r.number("span_station_m");
  s.span_width_m = r.number("span_width_m");
  s.chord_m = r.number("chord_m");
  s.lift_slope_per_rad = r.number("lift_slope_per_rad");
  s.cl0 = r.number("cl0", 0);
  s.cm0 = r.number("cm0", 0);
  s.cd0 = r.number("cd0", 0);
  s.ref_axis_chord_fraction = r.number("ref_axis_chord_fraction", 0.4);
  s.control_effectiveness = r.number("control_effectiveness", 0);
  return s;
}

// Equal-width strips from `from_m` to `to_m` with linearly varying chord; the
// control surface acts on the strips whose centre lies in [control_from_m, control_to_m].
std::vector<Strip> generate_strips(MapReader& r) {
  const double count_d = r.number("strip_count");
  if (count_d < 1 || count_d > 400 || count_d != std::floor(count_d)) {
    r.fail(r.child("strip_count"), r.path("strip_count") + " must be a whole number in [1, 400]");
  }
  const int count = static_cast<int>(count_d);
  const double from = r.number("from_m", 0), to = r.number("to_m");
  const auto chord = r.pair("chord_m");
  const double a = r.number("lift_slope_per_rad");
  const double cl0 = r.number("cl0", 0), cm0 = r.number("cm0", 0), cd0 = r.number("cd0", 0);
  const double fr = r.number("ref_axis_chord_fraction", 0.4);
  const double tau = r.number("control_effectiveness", 0);
  const double cfrom = r.number("control_from_m", from), cto = r.number("control_to_m", to);
  std::vector<Strip> out;
  const double w = (to - from) / count;
  if (!(w > 0)) r.fail(r.child("to_m"), r.path("to_m") + " must be greater than from_m");
  for (int i = 0; i < count; ++i) {
    Strip s;
    s.span_station_m = from + (i + 0.5) * w;
    s.span_width_m = w;
    s.chord_m = lerp(chord, (s.span_station_m - from) / (to - from));
    s.lift_slope_per_rad = a;
    s.cl0 = cl0;
    s.cm0 = cm0;
    s.cd0 = cd0;
    s.ref_axis_chord_fraction = fr;
    s.control_effectiveness = (s.span_station_m >= cfrom && s.span_station_m <= cto) ? tau : 0.0;
    out.push_back(s);
  }
  return out;
}

BeamRole read_role(MapReader& r) {
  const std::string role = r.text("role");
  const auto parsed = beam_role_from_string(role);
  if (!parsed) {
    r.fail(r.child("role"), r.path("role") + " = '" + role +
                                "' is not a beam role; allowed: fore_fuselage, aft_fuselage, left_wing, "
                                "right_wing, left_horizontal_tail, right_horizontal_tail, vertical_tail");
  }
  return *parsed;
}

void read_strips(MapReader& r, const std::string& source, Beam& b) {
  if (!r.has("strips")) return;
  const YAML::Node list = r.child("strips");
  if (list.IsSequence()) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader sr(list[i], r.path("strips") + "[" + std::to_string(i) + "]", source);
      b.strips.push_back(read_strip(sr));
    }
  } else {
    MapReader gr(list, r.path("strips"), source);
    b.strips = generate_strips(gr);
  }
}

Beam read_beam(const YAML::Node& node, const std::string& path, const std::string& source) {
  MapReader r(node, path, source);
  Beam b;
  b.name = r.text("name");
  b.role = read_role(r);
  if (r.has("attach_m")) {
    const auto v = r.numbers("attach_m");
    if (v.size() != 3) r.fail(r.child("attach_m"), r.path("attach_m") + " must be [x, y, z]");
    b.attach_m = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  b.sweep_rad = r.number("sweep_deg", 0) * M_PI / 180;
  b.dihedral_rad = r.number("dihedral_deg", 0) * M_PI / 180;
  if (r.has("reference_axis_m")) {
    const YAML::Node list = r.child("reference_axis_m");
    const std::string at = r.path("reference_axis_m");
    if (!list.IsSequence() || list.size() < 2) {
      r.fail(list, at + " must be a list of at least 2 points [x, y, z] (root first), body axes [m]");
    }
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string here = at + "[" + std::to_string(k) + "]";
      if (!list[k].IsSequence() || list[k].size() != 3) r.fail(list[k], here + " must be a point [x, y, z]");
      Eigen::Vector3d p;
      for (int c = 0; c < 3; ++c) {
        try {
          p[c] = list[k][c].as<double>();
        } catch (const YAML::Exception&) {
          r.fail(list[k][c], here + "[" + std::to_string(c) + "] = '" + list[k][c].as<std::string>("?") + "' is not a number");
        }
        if (!std::isfinite(p[c])) r.fail(list[k][c], here + "[" + std::to_string(c) + "] is not finite");
      }
      b.reference_axis_m.push_back(p);
    }
    if (r.has("sweep_deg") || r.has("dihedral_deg")) {
      r.fail(list, at + " is given with sweep_deg or dihedral_deg; the polyline sets both, leave them out");
    }
    if (r.has("attach_m") && (b.attach_m - b.reference_axis_m.front()).norm() > 1e-9 * (1 + b.attach_m.norm())) {
      r.fail(r.child("attach_m"), r.path("attach_m") + " is not reference_axis_m[0]; the polyline starts at the root "
                                  "(leave attach_m out)");
    }
    b.attach_m = b.reference_axis_m.front();
  }
  b.incidence_rad = r.number("incidence_deg", 0) * M_PI / 180;
  b.downwash_gradient = r.number("downwash_gradient", 0);
  b.rigid = r.boolean("rigid", false);
  const bool listed = r.has("sections"), generated = r.has("distribution");
  if (listed == generated) {
    r.fail(node, path + " needs exactly one of 'sections' (a list) or 'distribution' (root-to-tip properties)");
  }
  if (listed) {
    const YAML::Node list = r.child("sections");
    if (!list.IsSequence()) r.fail(list, r.path("sections") + " must be a list of sections");
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader sr(list[i], r.path("sections") + "[" + std::to_string(i) + "]", source);
      b.sections.push_back(read_section(sr));
    }
  } else {
    MapReader dr(r.child("distribution"), r.path("distribution"), source);
    b.sections = generate_sections(dr, polyline_stations_m(b.reference_axis_m));
  }
  if (r.has("point_masses")) add_point_masses(r.child("point_masses"), r.path("point_masses"), source, b.sections);
  read_strips(r, source, b);
  return b;
}

// A beam of a Nastran aircraft: a chain of the deck's GRIDs with its strips;
// its stations are the arc lengths along the GRIDs, mass and stiffness the deck's.
Beam read_chain_beam(const YAML::Node& node, const std::string& path, const std::string& source, const StickModel& deck) {
  MapReader r(node, path, source);
  Beam b;
  b.name = r.text("name");
  b.role = read_role(r);
  for (const char* key : {"sections", "distribution", "point_masses", "attach_m", "sweep_deg", "dihedral_deg",
                          "reference_axis_m"}) {
    if (r.has(key)) {
      r.fail(r.child(key), r.path(key) + " is given, but the aircraft's structure is nastran_bulk_data: a beam is a "
                               "chain of its GRIDs ('grids'), which set its axis, mass and stiffness");
    }
  }
  if (r.has("rigid")) {
    r.fail(r.child("rigid"), r.path("rigid") + " is given, but the aircraft's structure is nastran_bulk_data: make the "
                             "chain rigid in the deck (RBE2s joining its GRIDs; those cuts then report force summation)");
  }
  b.incidence_rad = r.number("incidence_deg", 0) * M_PI / 180;
  b.downwash_gradient = r.number("downwash_gradient", 0);
  const YAML::Node list = r.child("grids");
  if (!list.IsSequence() || list.size() < 2) r.fail(list, r.path("grids") + " must be a list of at least 2 GRID ids, root first");
  std::map<int, const StickNode*> by_id;
  for (const auto& n : deck.nodes) by_id[n.id] = &n;
  double station = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = r.path("grids") + "[" + std::to_string(i) + "]";
    int id = 0;
    try {
      id = list[i].as<int>();
    } catch (const YAML::Exception&) {
      r.fail(list[i], at + " = '" + list[i].as<std::string>("?") + "' is not a GRID id (a whole number)");
    }
    const auto it = by_id.find(id);
    if (it == by_id.end()) r.fail(list[i], at + " = " + std::to_string(id) + " is not a GRID of " + deck.source);
    const Eigen::Vector3d p = it->second->position_m;
    if (i > 0) {
      const double step = (p - b.reference_axis_m.back()).norm();
      if (!(step > 1e-6)) {
        r.fail(list[i], at + " = GRID " + std::to_string(id) + " is at the previous GRID's point; a chain's GRIDs are apart");
      }
      station += step;
    }
    b.grids.push_back(id);
    b.reference_axis_m.push_back(p);
    Section s;
    s.station_m = station;
    b.sections.push_back(s);
  }
  b.attach_m = b.reference_axis_m.front();
  if (r.has("caero")) {
    const YAML::Node ids = r.child("caero");
    if (!ids.IsSequence()) r.fail(ids, r.path("caero") + " must be a list of CAERO1 ids");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const std::string at = r.path("caero") + "[" + std::to_string(i) + "]";
      int id = 0;
      try {
        id = ids[i].as<int>();
      } catch (const YAML::Exception&) {
        r.fail(ids[i], at + " = '" + ids[i].as<std::string>("?") + "' is not a CAERO1 id (a whole number)");
      }
      bool known = false;
      for (const auto& c : deck.aero_panels) known = known || c.id == id;
      if (!known) r.fail(ids[i], at + " = " + std::to_string(id) + " is not a CAERO1 of " + deck.source);
      b.caero.push_back(id);
    }
  }
  read_strips(r, source, b);
  return b;
}

// User-named cuts; the beam and the station are checked against the
// aircraft here, so the message can point at the line.
void read_monitoring_stations(const YAML::Node& list, Aircraft& a, const std::string& source) {
  if (!list.IsSequence()) {
    throw InvalidInput(source + ":" + std::to_string(list.Mark().line + 1) +
                       ": monitoring_stations must be a list of {name, beam, station_m, axes}");
  }
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string path = "monitoring_stations[" + std::to_string(k) + "]";
    MapReader r(list[k], path, source);
    MonitoringStation m;
    m.name = r.text("name");
    m.beam = r.text("beam");
    m.station_m = r.number("station_m");
    const std::string axes = r.text("axes", "beam");
    if (axes != "beam" && axes != "body") {
      r.fail(r.child("axes"), r.path("axes") + " = '" + axes + "'; allowed: beam (the beam's own reporting axes), body");
    }
    m.body_axes = axes == "body";
    r.finish();
    for (std::size_t j = 0; j < a.monitoring_stations.size(); ++j) {
      if (a.monitoring_stations[j].name == m.name) {
        r.fail(r.child("name"), r.path("name") + " = '" + m.name + "' is already used by monitoring_stations[" +
                                    std::to_string(j) + "]; names must be unique");
      }
    }
    try {
      validate_monitoring_station(a.beams, m, path + " '" + m.name + "'");
    } catch (const InvalidInput& e) {
      r.fail(list[k], e.what());
    }
    a.monitoring_stations.push_back(m);
  }
}

}  // namespace

namespace {

// A surface hangs on its nearest fuselage node by a rigid arm; an arm
// longer than half the fuselage (2 m at least) is a misplaced attach_m,
// not a design (a T-tail's arm is a fraction of the fuselage length).
void check_attachments(const std::vector<Beam>& beams, const YAML::Node& nodes, MapReader& r) {
  double fuselage_length_m = 0;
  for (const auto& b : beams) {
    if (is_fuselage(b.role) && !b.sections.empty()) fuselage_length_m += b.sections.back().station_m;
  }
  if (fuselage_length_m <= 0) return;
  const double allowed_m = std::max(2.0, 0.5 * fuselage_length_m);
  for (std::size_t i = 0; i < beams.size(); ++i) {
    const Beam& b = beams[i];
    if (is_fuselage(b.role)) continue;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& f : beams) {
      if (!is_fuselage(f.role)) continue;
      const double dir = f.role == BeamRole::ForeFuselage ? -1.0 : 1.0;
      for (const auto& sec : f.sections) {
        best = std::min(best, (f.attach_m + dir * sec.station_m * Eigen::Vector3d::UnitX() - b.attach_m).norm());
      }
    }
    if (best > allowed_m) {
      const YAML::Node at = nodes[i]["attach_m"] ? nodes[i]["attach_m"] : nodes[i];
      r.fail(at, "aircraft.beams[" + std::to_string(i) + "].attach_m = [" + format_value(b.attach_m.x()) + ", " +
                     format_value(b.attach_m.y()) + ", " + format_value(b.attach_m.z()) + "] m of beam '" + b.name +
                     "' is " + format_value(best) + " m from the nearest fuselage node; allowed: at most " +
                     format_value(allowed_m) + " m (half the fuselage length, 2 m at least)");
    }
  }
}

}  // namespace

Aircraft read_case_text(const std::string& yaml, const std::string& source) {
  return read_case_yaml(load_yaml(yaml, source), source);
}

Aircraft read_case_yaml(const YAML::Node& root, const std::string& source) {
  MapReader top = case_top_level(root, source);
  Aircraft a;
  {
    MapReader r(top.child("aircraft"), "aircraft", source);
    a.name = r.text("name");
    r.text("description", "");
    const YAML::Node beams = r.child("beams");
    if (!beams.IsSequence()) r.fail(beams, "aircraft.beams must be a list of beams");
    if (r.has("nastran_bulk_data")) {
      // The structure from a Nastran stick model, its path from the case file's folder.
      std::string deck = r.text("nastran_bulk_data");
      const auto slash = source.find_last_of('/');
      if (!deck.empty() && deck[0] != '/' && slash != std::string::npos) deck = source.substr(0, slash + 1) + deck;
      StickStructure st;
      try {
        st.model = read_bulk_data(deck);
      } catch (const InvalidInput& e) {
        r.fail(r.child("nastran_bulk_data"), std::string("aircraft.nastran_bulk_data: ") + e.what());
      }
      const double ref = r.number("reference_grid");
      if (ref != std::floor(ref) || ref < 1 || ref > 1e8) {
        r.fail(r.child("reference_grid"), "aircraft.reference_grid = " + format_value(ref) + " must be a GRID id (a whole number)");
      }
      st.reference_grid = static_cast<int>(ref);
      for (std::size_t i = 0; i < beams.size(); ++i) {
        a.beams.push_back(read_chain_beam(beams[i], "aircraft.beams[" + std::to_string(i) + "]", source, st.model));
      }
      a.stick = std::move(st);
    } else {
      if (r.has("reference_grid")) {
        r.fail(r.child("reference_grid"), "aircraft.reference_grid is given without nastran_bulk_data (the deck it is a GRID of)");
      }
      for (std::size_t i = 0; i < beams.size(); ++i) {
        a.beams.push_back(read_beam(beams[i], "aircraft.beams[" + std::to_string(i) + "]", source));
      }
      check_attachments(a.beams, beams, r);
    }
  }
  {
    MapReader r(top.child("flight"), "flight", source);
    a.flight.true_airspeed_m_per_s = r.number("true_airspeed_m_per_s");
    a.flight.altitude_m = r.number("altitude_m");
    a.flight.air_density_kg_per_m3 = r.number("air_density_kg_per_m3", 0);
    a.flight.thrust_line_z_m = r.number("thrust_line_z_m", 0);
  }
  {
    MapReader r(top.child("gust"), "gust", source);
    if (r.has("gradients_m")) a.gust.gradients_m = r.numbers("gradients_m");
    a.gust.up_and_down = r.boolean("up_and_down", true);
    a.gust.design_velocity_eas_m_per_s = r.number("design_velocity_eas_m_per_s", 0);
    // CS-25's Fg needs all four masses and altitudes: required unless a
    // design velocity (or the paper's gust duration with one) is given.
    const bool cs25 = a.gust.design_velocity_eas_m_per_s == 0;
    auto cs25_key = [&](const char* key) { return cs25 ? r.number(key) : r.number(key, 0); };
    a.gust.max_landing_mass_kg = cs25_key("max_landing_mass_kg");
    a.gust.max_takeoff_mass_kg = cs25_key("max_takeoff_mass_kg");
    a.gust.max_zero_fuel_mass_kg = cs25_key("max_zero_fuel_mass_kg");
    a.gust.max_operating_altitude_m = cs25_key("max_operating_altitude_m");
    a.gust.duration_s = r.number("duration_s", 0);
  }
  if (top.has("loads_options")) {
    MapReader r(top.child("loads_options"), "loads_options", source);
    auto& o = a.options;
    o.time_span_s = r.number("time_span_s", o.time_span_s);
    o.output_rate_hz = r.number("output_rate_hz", o.output_rate_hz);
    o.structural_damping_ratio = r.number("structural_damping_ratio", o.structural_damping_ratio);
    o.cvode_relative_tolerance = r.number("cvode_relative_tolerance", o.cvode_relative_tolerance);
    o.cvode_absolute_tolerance = r.number("cvode_absolute_tolerance", o.cvode_absolute_tolerance);
    const std::string integrator = r.text("integrator", "discrete");
    if (integrator == "cvode") o.integrator = Integrator::Cvode;
    else if (integrator == "discrete") o.integrator = Integrator::Discrete;
    else r.fail(r.child("integrator"), "loads_options.integrator = '" + integrator + "'; allowed: cvode, discrete");
    const std::string law = r.text("control_law", "lqr");
    if (law == "lqr") o.control_law = ControlLaw::Lqr;
    else if (law == "none") o.control_law = ControlLaw::None;
    else r.fail(r.child("control_law"), "loads_options.control_law = '" + law + "'; allowed: lqr, none");
    o.lqr_state_weight = r.number("lqr_state_weight", o.lqr_state_weight);
    o.lqr_control_weight = r.number("lqr_control_weight", o.lqr_control_weight);
    o.include_elastic = r.boolean("include_elastic", o.include_elastic);
    o.force_summation_check = r.boolean("force_summation_check", o.force_summation_check);
    o.penetration_delay = r.boolean("penetration_delay", o.penetration_delay);
    const double modes = r.number("elastic_mode_count", 0);
    if (modes < 0 || modes != std::floor(modes)) r.fail(r.child("elastic_mode_count"), "loads_options.elastic_mode_count must be a whole number >= 0");
    o.elastic_mode_count = static_cast<int>(modes);
    o.mode_cutoff_frequency_hz = r.number("mode_cutoff_frequency_hz", o.mode_cutoff_frequency_hz);
    if (!(o.mode_cutoff_frequency_hz > 0 && o.mode_cutoff_frequency_hz <= 1e12)) {
      r.fail(r.child("mode_cutoff_frequency_hz"), "loads_options.mode_cutoff_frequency_hz = " +
                                                      format_value(o.mode_cutoff_frequency_hz) + " must be in (0, 1e12] Hz");
    }
    o.stability_tolerance_per_s = r.number("stability_tolerance_per_s", o.stability_tolerance_per_s);
    if (!(o.stability_tolerance_per_s >= 0 && o.stability_tolerance_per_s <= 1e-2)) {
      r.fail(r.child("stability_tolerance_per_s"), "loads_options.stability_tolerance_per_s = " +
                                                       format_value(o.stability_tolerance_per_s) + " must be in [0, 0.01] 1/s");
    }
    o.fixed_control_loads = r.boolean("fixed_control_loads", o.fixed_control_loads);
  }
  if (top.has("aerodynamics")) {
    MapReader r(top.child("aerodynamics"), "aerodynamics", source);
    const std::string method = r.text("method", "strip");
    if (method == "strip") a.aerodynamics.method = AeroMethod::Strip;
    else if (method == "vortex_lattice") a.aerodynamics.method = AeroMethod::VortexLattice;
    else r.fail(r.child("method"), "aerodynamics.method = '" + method + "'; allowed: strip, vortex_lattice");
    auto count = [&](const char* key, int fallback, int low, int high) {
      const double v = r.number(key, fallback);
      if (v < low || v > high || v != std::floor(v)) {
        r.fail(r.child(key), r.path(key) + " = " + format_value(v) + " must be a whole number in [" +
                                 std::to_string(low) + ", " + std::to_string(high) + "]");
      }
      return static_cast<int>(v);
    };
    a.aerodynamics.chordwise_panels = count("chordwise_panels", a.aerodynamics.chordwise_panels, 1, 50);
    a.aerodynamics.spanwise_panels_per_strip =
        count("spanwise_panels_per_strip", a.aerodynamics.spanwise_panels_per_strip, 1, 20);
    a.aerodynamics.carry_through = r.boolean("carry_through", a.aerodynamics.carry_through);
    a.aerodynamics.unsteady = r.boolean("unsteady", a.aerodynamics.unsteady);
    if (a.aerodynamics.unsteady && a.aerodynamics.method == AeroMethod::VortexLattice) {
      r.fail(r.child("unsteady"), "aerodynamics.unsteady = true needs method: strip (the lattice is quasi-steady)");
    }
  }
  if (top.has("monitoring_stations")) read_monitoring_stations(top.child("monitoring_stations"), a, source);
  top.finish();
  try {
    validate(a);
  } catch (const InvalidInput& e) {
    throw InvalidInput(locate_message(root["aircraft"], source, e.what()));
  }
  return a;
}

Aircraft read_case_file(const std::string& path) { return read_case_text(read_text_file(path), path); }


std::string deck_case_yaml(const Aircraft& a, const std::vector<std::vector<int>>& chains, const std::string& deck_file,
                           const std::string& case_text, const std::string& source) {
  YAML::Node root = load_yaml(case_text, source);
  YAML::Node aircraft;
  aircraft["name"] = a.name;
  aircraft["nastran_bulk_data"] = deck_file;
  aircraft["reference_grid"] = 1;
  for (std::size_t b = 0; b < a.beams.size(); ++b) {
    const Beam& beam = a.beams[b];
    YAML::Node n;
    n["name"] = beam.name;
    n["role"] = to_string(beam.role);
    if (beam.incidence_rad != 0) n["incidence_deg"] = beam.incidence_rad * 180 / M_PI;
    if (beam.downwash_gradient != 0) n["downwash_gradient"] = beam.downwash_gradient;
    YAML::Node grids(YAML::NodeType::Sequence);
    for (int id : chains.at(b)) grids.push_back(id);
    grids.SetStyle(YAML::EmitterStyle::Flow);
    n["grids"] = grids;
    if (!beam.caero.empty()) {
      YAML::Node ids(YAML::NodeType::Sequence);
      for (int id : beam.caero) ids.push_back(id);
      ids.SetStyle(YAML::EmitterStyle::Flow);
      n["caero"] = ids;
    }
    if (!beam.strips.empty()) {
      for (const Strip& s : beam.strips) {
        YAML::Node st(YAML::NodeType::Map);
        st["span_station_m"] = s.span_station_m;
        st["span_width_m"] = s.span_width_m;
        st["chord_m"] = s.chord_m;
        st["lift_slope_per_rad"] = s.lift_slope_per_rad;
        st["cl0"] = s.cl0;
        st["cm0"] = s.cm0;
        st["cd0"] = s.cd0;
        st["ref_axis_chord_fraction"] = s.ref_axis_chord_fraction;
        st["control_effectiveness"] = s.control_effectiveness;
        st.SetStyle(YAML::EmitterStyle::Flow);
        n["strips"].push_back(st);
      }
    }
    aircraft["beams"].push_back(n);
  }
  root["aircraft"] = aircraft;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("flexmdo-loads export-bdf of " + source + ": the aircraft read back from " + deck_file) << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace flexmdo::loads
