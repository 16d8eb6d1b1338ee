#include "flexmdo/section/section_sizing.hpp"

#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/hull.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

namespace flexmdo::section {

namespace {
constexpr double kInfeasible = std::numeric_limits<double>::infinity();

}  // namespace

// ------------------------------------------------------------------- loads

void LoadTableBuilder::add(double station, const std::string& name, const InternalLoads& l) {
  if (!std::count(order_.begin(), order_.end(), name)) order_.push_back(name);
  values_[name][station] = l;
  stations_.insert(station);
}

LoadTable LoadTableBuilder::finish() {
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

void validate(const LoadTable& t, double length_m) {
  const std::string who = "loads " + t.source;
  if (t.station_m.size() < 2) throw InvalidInput(who + ": needs at least 2 aft fuselage stations, has " + std::to_string(t.station_m.size()));
  if (t.cases.empty()) throw InvalidInput(who + ": no load cases");
  for (std::size_t i = 1; i < t.station_m.size(); ++i) {
    if (!(t.station_m[i] > t.station_m[i - 1])) {
      throw InvalidInput(who + ": aft fuselage stations must increase; station " + format_value(t.station_m[i]) +
                         " m follows " + format_value(t.station_m[i - 1]) + " m");
    }
  }
  const double tol = 1e-6 * std::max(1.0, length_m);
  if (t.station_m.front() > tol || t.station_m.back() < length_m - tol) {
    throw InvalidInput(who + ": its aft fuselage stations span [" + format_value(t.station_m.front()) + ", " +
                       format_value(t.station_m.back()) + "] m but the case's aft fuselage is [0, " +
                       format_value(length_m) + "] m: are the loads from another case?");
  }
  for (const auto& c : t.cases) {
    if (c.at_station.size() != t.station_m.size()) {
      throw InvalidInput(who + ": case '" + c.name + "' has " + std::to_string(c.at_station.size()) + " stations, the table " +
                         std::to_string(t.station_m.size()));
    }
    for (std::size_t i = 0; i < c.at_station.size(); ++i) {
      const InternalLoads& l = c.at_station[i];
      const std::pair<const char*, double> v[] = {{"shear_x_N (axial)", l.fx_N}, {"shear_y_N", l.fy_N},
                                                  {"shear_z_N", l.fz_N}, {"torsion_N_m", l.mx_N_m},
                                                  {"bending_moment_y_N_m", l.my_N_m},
                                                  {"bending_moment_z_N_m", l.mz_N_m}};
      for (const auto& [name, value] : v) {
        if (!std::isfinite(value)) {
          throw InvalidInput(who + ": case '" + c.name + "' at station " + format_value(t.station_m[i]) + " m: " + name +
                             " = " + format_value(value) + " is not a finite number");
        }
      }
    }
  }
}

std::vector<NamedRootLoads> loads_at(const LoadTable& t, double x) {
  std::vector<NamedRootLoads> out;
  const auto& s = t.station_m;
  std::size_t i = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), x) - s.begin());
  i = std::clamp<std::size_t>(i, 1, s.size() - 1);
  const double u = std::clamp((x - s[i - 1]) / (s[i] - s[i - 1]), 0.0, 1.0);
  for (const auto& c : t.cases) {
    const InternalLoads& p = c.at_station[i - 1];
    const InternalLoads& q = c.at_station[i];
    auto mix = [u](double a, double b) { return (1 - u) * a + u * b; };
    out.push_back({c.name, {mix(p.fx_N, q.fx_N), mix(p.fy_N, q.fy_N), mix(p.fz_N, q.fz_N),
                            mix(p.mx_N_m, q.mx_N_m), mix(p.my_N_m, q.my_N_m),
                            mix(p.mz_N_m, q.mz_N_m)}});
  }
  return out;
}

LoadTable merge_load_tables(const LoadTable& table, const LoadTable& more) {
  LoadTableBuilder b(table.source + " and " + more.source);
  std::set<double> stations(table.station_m.begin(), table.station_m.end());
  stations.insert(more.station_m.begin(), more.station_m.end());
  for (double x : stations) {
    for (auto& c : loads_at(table, x)) b.add(x, c.name, c.loads);
    for (auto& c : loads_at(more, x)) b.add(x, c.name + " (" + more.source + ")", c.loads);
  }
  return b.finish();
}

domain::LoadVector design_loads_at(const LoadTable& table, double station_m) {
  domain::LoadVector m = domain::LoadVector::Zero();
  for (const auto& c : loads_at(table, station_m)) m = m.cwiseMax(c.loads.vector().cwiseAbs());
  return m;
}

double load_table_change(const LoadTable& before, const LoadTable& after) {
  std::vector<double> stations = after.station_m;
  stations.insert(stations.end(), before.station_m.begin(), before.station_m.end());
  std::sort(stations.begin(), stations.end());
  stations.erase(std::unique(stations.begin(), stations.end()), stations.end());
  std::vector<domain::LoadVector> now, then;
  double scale[2] = {0, 0};  // the largest force and moment of `after`
  for (double x : stations) {
    now.push_back(design_loads_at(after, x));
    then.push_back(design_loads_at(before, x));
    for (int k = 0; k < domain::kLoadComponents; ++k) scale[k / 3] = std::max(scale[k / 3], now.back()[k]);
  }
  double change = 0;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    change = std::max(change, domain::relative_load_change(now[i], then[i], scale[0], scale[1]));
  }
  return change;
}

// ------------------------------------------------------------------ frames


const char* frame_model_name(FrameModel m) {
  switch (m) {
    case FrameModel::None: return "none";
    case FrameModel::Shanley: return "shanley";
    case FrameModel::FixedMass: return "fixed_mass";
  }
  return "?";
}

FrameDesign frame_for(const FrameOptions& f, double moment, double depth, double perimeter, double pitch) {
  FrameDesign d;
  switch (f.model) {
    case FrameModel::None: return d;
    case FrameModel::FixedMass: d.mass_kg = f.fixed_mass_kg; return d;
    case FrameModel::Shanley: break;
  }
  d.required_ei_N_m2 = f.shanley_coefficient * std::abs(moment) * depth * depth / pitch;
  const double h = f.depth_m;
  const double web_ei = f.modulus_Pa * f.web_thickness_m * h * h * h / 12;
  d.cap_area_m2 = std::max(0.0, (d.required_ei_N_m2 - web_ei) * 2 / (f.modulus_Pa * h * h));
  d.mass_kg = f.density_kg_per_m3 * (2 * d.cap_area_m2 + f.web_thickness_m * h) * perimeter;
  return d;
}

// ------------------------------------------------------------ panel sizing

domain::LoadCase panel_load_case(const std::string& name, const PanelLoads& l) {
  domain::LoadCase c;
  c.name = name;
  c.nx_N_per_m = std::abs(l.nx_start_N_per_m) >= std::abs(l.nx_end_N_per_m) ? l.nx_start_N_per_m : l.nx_end_N_per_m;
  c.ny_N_per_m = 0;
  c.nxy_N_per_m = std::copysign(l.nxy_max_abs_N_per_m, l.nxy_mean_N_per_m);
  return c;
}

void validate(const SectionOptions& o) {
  const std::string who = "sections";
  require_positive(who, "min_frame_pitch_m", o.min_frame_pitch_m);
  if (o.max_frame_pitch_m < 0 || !std::isfinite(o.max_frame_pitch_m)) {
    throw InvalidInput(who + ": max_frame_pitch_m = " + format_value(o.max_frame_pitch_m) +
                       " must be > 0, or 0 for the length left");
  }
  if (o.max_frame_pitch_m > 0 && o.max_frame_pitch_m < o.min_frame_pitch_m) {
    throw InvalidInput(who + ": min_frame_pitch_m = " + format_value(o.min_frame_pitch_m) + " exceeds max_frame_pitch_m = " +
                       format_value(o.max_frame_pitch_m) + "; need Lmin <= Lmax");
  }
  require_in_range(who, "scan_points", o.scan_points, 3, 64);
  require_in_range(who, "refine_evaluations", o.refine_evaluations, 0, 200);
  require_positive(who, "pitch_tolerance_m", o.pitch_tolerance_m);
  require_in_range(who, "tie_tolerance", o.tie_tolerance, 0.0, 0.1);
  require_in_range(who, "max_stiffness_iterations", o.max_stiffness_iterations, 1, 20);
  require_positive(who, "stiffness_tolerance", o.stiffness_tolerance);
  require_in_range(who, "preferred_pitch_tolerance", o.preferred_pitch_tolerance, 0.0, 0.05);
  for (std::size_t i = 0; i < o.preferred_frame_pitch_m.size(); ++i) {
    require_in_range(who, "preferred_frame_pitch_m[" + std::to_string(i) + "]", o.preferred_frame_pitch_m[i], 1e-9, 1000);
  }
  const auto& f = o.frame;
  if (f.model == FrameModel::FixedMass) require_positive(who + ".frame", "mass_kg", f.fixed_mass_kg);
  if (f.model == FrameModel::Shanley) {
    require_positive(who + ".frame", "shanley_coefficient", f.shanley_coefficient);
    require_positive(who + ".frame", "depth_m", f.depth_m);
    require_positive(who + ".frame", "web_thickness_m", f.web_thickness_m);
    require_positive(who + ".frame", "modulus_Pa", f.modulus_Pa);
    require_positive(who + ".frame", "density_kg_per_m3", f.density_kg_per_m3);
  }
  domain::validate(o.ply);
  domain::validate(o.core);
}

// ------------------------------------------------------------- the loop

namespace {

struct Evaluation {
  double pitch_m = 0;
  double objective = kInfeasible;  ///< mass per length, +inf when a panel is infeasible
  double panel_mass_per_length = 0;
  FrameDesign frame;
  std::vector<PanelResult> panels;
  std::string limiting;
};

/// Cases whose six loads agree to 1e-9 of the largest force (or moment) of
/// any case are one case (e.g. the 1 g trim and the extremes of the axial
/// force, which stays at its trim value in a vertical gust); names are joined.
std::vector<NamedRootLoads> distinct(std::vector<NamedRootLoads> cases) {
  double force = 0, moment = 0;
  auto forces = [](const InternalLoads& l) { return std::array<double, 3>{l.fx_N, l.fy_N, l.fz_N}; };
  auto moments = [](const InternalLoads& l) {
    return std::array<double, 3>{l.mx_N_m, l.my_N_m, l.mz_N_m};
  };
  for (const auto& c : cases) {
    for (double v : forces(c.loads)) force = std::max(force, std::abs(v));
    for (double v : moments(c.loads)) moment = std::max(moment, std::abs(v));
  }
  std::vector<NamedRootLoads> out;
  for (auto& c : cases) {
    auto same = [&](const NamedRootLoads& d) {
      const auto f1 = forces(c.loads), f2 = forces(d.loads), m1 = moments(c.loads), m2 = moments(d.loads);
      for (int i = 0; i < 3; ++i) {
        if (std::abs(f1[i] - f2[i]) > 1e-9 * force || std::abs(m1[i] - m2[i]) > 1e-9 * moment) return false;
      }
      return true;
    };
    const auto it = std::find_if(out.begin(), out.end(), same);
    if (it == out.end()) {
      out.push_back(std::move(c));
    } else {
      it->name += ", " + c.name;
    }
  }
  return out;
}

// The mirror image of each panel about the plane y = 0: the panel whose
// ends are this one's ends with y negated (in the other order). A panel
// crossing y = 0 is its own mirror.
std::vector<int> mirror_panels(const std::vector<PanelGeometry>& panels) {
  std::vector<int> mirror(panels.size());
  double scale = 0;
  for (const auto& p : panels) scale = std::max({scale, p.start_m.norm(), p.end_m.norm()});
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const Eigen::Vector2d a(-panels[i].end_m.x(), panels[i].end_m.y()), b(-panels[i].start_m.x(), panels[i].start_m.y());
    mirror[i] = -1;
    for (std::size_t j = 0; j < panels.size(); ++j) {
      if ((panels[j].start_m - a).norm() <= 1e-9 * scale && (panels[j].end_m - b).norm() <= 1e-9 * scale) {
        mirror[i] = static_cast<int>(j);
      }
    }
    if (mirror[i] < 0) {
      throw std::logic_error("section outline: panel " + std::to_string(i + 1) + " has no mirror image about y = 0");
    }
  }
  return mirror;
}

// `into` with the cases of `more` that are not already in it (equal to 1e-9
// of the largest running load of either), each with `suffix` on its name.
std::vector<domain::LoadCase> merged(std::vector<domain::LoadCase> into, std::vector<domain::LoadCase> more,
                                     const std::string& suffix) {
  double scale = 0;
  for (const auto* list : {&into, &more}) {
    for (const auto& c : *list) scale = std::max({scale, std::abs(c.nx_N_per_m), std::abs(c.nxy_N_per_m)});
  }
  for (domain::LoadCase& c : more) {
    const bool repeat = std::any_of(into.begin(), into.end(), [&](const domain::LoadCase& o) {
      return std::abs(o.nx_N_per_m - c.nx_N_per_m) <= 1e-9 * scale &&
             std::abs(o.ny_N_per_m - c.ny_N_per_m) <= 1e-9 * scale &&
             std::abs(o.nxy_N_per_m - c.nxy_N_per_m) <= 1e-9 * scale;
    });
    if (repeat) continue;
    c.name += suffix;
    into.push_back(std::move(c));
  }
  return into;
}

// A panel's load cases with those of its mirror image, seen from this panel
// (the shear flow changes sign under the mirror: the numbering runs the
// other way round); a mirror case equal to one of the panel's own is left out.
std::vector<domain::LoadCase> symmetric_cases(const std::vector<domain::LoadCase>& own,
                                             std::vector<domain::LoadCase> mirror, int mirror_panel) {
  for (auto& c : mirror) c.nxy_N_per_m = -c.nxy_N_per_m;
  return merged(own, std::move(mirror), " (mirror, panel " + std::to_string(mirror_panel) + ")");
}

class SectionProblem {
 public:
  SectionProblem(const FuselageOutline& outline, const SectionOptions& o, const PanelBatchSizer& sizer,
                 SectionLoopResult& totals, int index, double start, std::vector<NamedRootLoads> loads)
      : outline_(outline), o_(o), sizer_(sizer), totals_(totals), index_(index), start_(start),
        loads_(distinct(std::move(loads))) {
    const auto [a, b] = half_axes_at(outline, start);
    half_width_ = a;
    half_height_ = b;
    for (const auto& c : loads_) {
      moment_ = std::max(moment_, std::hypot(c.loads.my_N_m, c.loads.mz_N_m));
    }
    // The structure is mirror-symmetric about the aircraft's plane of
    // symmetry: each panel of a mirror pair is sized once, for its own load
    // cases and its mirror's (shear flow reversed), and the mirror gets the
    // same design (ply angles mirrored). A symmetric aircraft in a vertical
    // gust then keeps a symmetric structure, instead of one whose mirror
    // panels differ by the optimizer's choice between near-equal designs.
    // The pairing depends on the outline only.
    mirror_ = mirror_panels(panels_at(outline_, start_, std::vector<double>(outline_.panel_count, 1.0)));
    slot_.resize(mirror_.size());
    for (std::size_t i = 0; i < mirror_.size(); ++i) {
      const std::size_t rep = std::min(i, static_cast<std::size_t>(mirror_[i]));
      if (rep == i) sized_panels_.push_back(i);
      slot_[i] = static_cast<std::size_t>(std::find(sized_panels_.begin(), sized_panels_.end(), rep) - sized_panels_.begin());
    }
  }

  /// The panels' axial stiffnesses for the next evaluations. With
  /// `accumulate`, the running loads they give join those of the earlier
  /// stiffnesses in the envelope every panel is sized for; otherwise they
  /// replace them. `iteration` (from 2 on) goes into the cases' names.
  void set_stiffness(std::vector<double> k, int iteration, bool accumulate) {
    k_ = std::move(k);
    cache_.clear();
    // Running loads depend on the stiffnesses only: compute them once per K.
    const auto panels = panels_at(outline_, start_, k_);
    perimeter_ = 0;
    widths_.clear();
    for (const auto& p : panels) {
      widths_.push_back((p.end_m - p.start_m).norm());
      perimeter_ += widths_.back();
    }
    std::vector<std::vector<domain::LoadCase>> cases = own_cases(panels);
    if (iteration > 1) {
      for (auto& panel : cases) {
        for (auto& c : panel) c.name += " (stiffnesses of iteration " + std::to_string(iteration) + ")";
      }
    }
    if (!accumulate) distributions_.clear();
    distributions_.push_back(std::move(cases));
    sized_cases_.assign(panels.size(), {});
    for (std::size_t i = 0; i < panels.size(); ++i) {
      std::vector<domain::LoadCase> own, mirror;
      for (const auto& d : distributions_) {
        own = merged(std::move(own), d[i], "");
        mirror = merged(std::move(mirror), d[static_cast<std::size_t>(mirror_[i])], "");
      }
      sized_cases_[i] = symmetric_cases(own, mirror, mirror_[i] + 1);
    }
  }
  const std::vector<double>& stiffness() const { return k_; }

  /// How far the running loads that stiffnesses k give (a design's own) lie
  /// outside the envelope the panels were sized for: per panel, the
  /// distance of each of its cases (and its mirror's) from the convex hull
  /// of its sized cases and the unloaded state in (Nx, Nxy), over the
  /// panel's peak |N| of the sized cases; the largest over the panels. A
  /// case inside never limits (every reserve factor is quasi-concave in the
  /// running loads, docs/panel.md).
  double envelope_excess(const std::vector<double>& k) const {
    const auto own = own_cases(panels_at(outline_, start_, k));
    double worst = 0;
    for (std::size_t i = 0; i < own.size(); ++i) {
      std::vector<Eigen::Vector2d> points{Eigen::Vector2d::Zero()};
      for (const auto& c : sized_cases_[i]) points.emplace_back(c.nx_N_per_m, c.nxy_N_per_m);
      double peak = 0;
      for (const auto& p : points) peak = std::max(peak, p.norm());
      std::vector<Eigen::Vector2d> corners;
      for (std::size_t j : convex_hull(points)) corners.push_back(points[j]);
      const auto cases = symmetric_cases(own[i], own[static_cast<std::size_t>(mirror_[i])], mirror_[i] + 1);
      for (const auto& c : cases) {
        const double d = distance_to_convex(corners, {c.nx_N_per_m, c.nxy_N_per_m});
        if (d > 0) worst = std::max(worst, peak > 0 ? d / peak : std::numeric_limits<double>::infinity());
      }
    }
    return worst;
  }

  /// Evaluates the pitches not yet in the cache, as one batch.
  void evaluate(const std::vector<double>& pitches) {
    std::vector<double> todo;
    for (double p : pitches) {
      if (!cache_.count(p) && std::find(todo.begin(), todo.end(), p) == todo.end()) todo.push_back(p);
    }
    if (todo.empty()) return;
    std::vector<domain::PanelSpec> specs;  // one per mirror pair and pitch
    for (double p : todo) {
      for (std::size_t i : sized_panels_) {
        domain::PanelSpec s;
        s.id = "S" + std::to_string(index_) + "-P" + std::to_string(i + 1);
        s.width_m = widths_[i];
        s.frame_pitch_m = p;
        s.load_cases = sized_cases_[i];
        s.ply = o_.ply;
        s.core = o_.core;
        specs.push_back(std::move(s));
      }
    }
    std::vector<SizedPanel> sized;
    try {
      sized = sizer_(specs);
    } catch (const InvalidInput& e) {
      throw InvalidInput("section " + std::to_string(index_) + " at station " + format_value(start_) + " m: " + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error("section " + std::to_string(index_) + " at station " + format_value(start_) +
                               " m: the panel sizer failed: " + e.what());
    }
    if (sized.size() != specs.size()) {
      throw std::runtime_error("section " + std::to_string(index_) + ": the panel sizer returned " +
                               std::to_string(sized.size()) + " designs for " + std::to_string(specs.size()) + " panels");
    }
    totals_.panels_sized += static_cast<long>(specs.size());
    totals_.batches++;
    const std::size_t n = widths_.size(), m = sized_panels_.size();
    for (std::size_t j = 0; j < todo.size(); ++j) {
      Evaluation e;
      e.pitch_m = todo[j];
      bool feasible = true;
      double worst_rf = kInfeasible;
      // Each panel is sized for the root loads but weighs what its own
      // (tapering) area weighs: mean width over the section by Simpson's rule.
      const auto mid = panels_at(outline_, start_ + 0.5 * e.pitch_m, k_);
      const auto end = panels_at(outline_, start_ + e.pitch_m, k_);
      for (std::size_t i = 0; i < n; ++i) {
        const double mean_width = (widths_[i] + 4 * (mid[i].end_m - mid[i].start_m).norm() +
                                   (end[i].end_m - end[i].start_m).norm()) / 6;
        PanelResult r;
        r.sized = sized[j * m + slot_[i]];
        if (static_cast<std::size_t>(mirror_[i]) < i) {
          // The mirror image of its pair's design: its own name.
          r.sized.design.id = "S" + std::to_string(index_) + "-P" + std::to_string(i + 1);
          r.sized.design.message += r.sized.design.message.empty() ? "" : "; ";
          r.sized.design.message += "mirror image of panel " + std::to_string(mirror_[i] + 1) + " (ply angles mirrored)";
        }
        r.width_m = widths_[i];
        r.load_cases = sized_cases_[i];
        const auto& d = r.sized.design;
        if (d.status != domain::SizingStatus::Feasible) {
          // The first panel that cannot be carried is what limits (not the
          // least reserve of the feasible panels before it).
          if (feasible) e.limiting = "panel " + std::to_string(i + 1) + ": " + d.message;
          feasible = false;
          r.axial_stiffness_N_per_m = k_[i];
        } else {
          e.panel_mass_per_length += d.mass_per_area_kg_per_m2 * mean_width;
          r.axial_stiffness_N_per_m = domain::axial_stiffness_N_per_m(d.equivalent);
          for (const auto& rf : d.reserve_factors) {
            if (feasible && rf.value < worst_rf) {
              worst_rf = rf.value;
              e.limiting = "panel " + std::to_string(i + 1) + " " + rf.constraint + " (RF " + format_value(rf.value) +
                           ", " + rf.load_case + ")";
            }
          }
        }
        e.panels.push_back(std::move(r));
      }
      e.frame = frame_for(o_.frame, moment_, 2 * std::max(half_width_, half_height_), perimeter_, e.pitch_m);
      if (feasible) e.objective = e.panel_mass_per_length + e.frame.mass_kg / e.pitch_m;
      cache_[e.pitch_m] = std::move(e);
    }
  }

  const Evaluation& at(double pitch) {
    evaluate({pitch});
    return cache_.at(pitch);
  }

  /// The chosen evaluation: the least mass per length, ties (within the
  /// tie tolerance) broken towards the longest pitch, among `allowed`.
  const Evaluation* best(const std::function<bool(double)>& allowed) const {
    double least = kInfeasible;
    for (const auto& [p, e] : cache_) {
      if (allowed(p)) least = std::min(least, e.objective);
    }
    if (!std::isfinite(least)) return nullptr;
    const Evaluation* pick = nullptr;
    for (const auto& [p, e] : cache_) {
      if (allowed(p) && e.objective <= least * (1 + o_.tie_tolerance)) pick = &e;  // map order: longest last
    }
    return pick;
  }

  /// The coarse scan of [lo, hi].
  std::vector<double> scan(double lo, double hi) const {
    std::vector<double> grid;
    for (int i = 0; i < o_.scan_points; ++i) grid.push_back(lo + (hi - lo) * i / (o_.scan_points - 1));
    grid.back() = hi;
    return grid;
  }

  /// Evaluates the grid (increasing, within [lo, hi]), then NLopt LN_BOBYQA
  /// on the bracket around its best point, on the mass per length less a
  /// reward for length of the size of the tie tolerance (so a plateau is left
  /// towards longer pitches), then bisects towards the longest tied pitch.
  void search(double lo, double hi, const std::vector<double>& grid) {
    if (hi - lo <= o_.pitch_tolerance_m) {
      evaluate({hi});
      return;
    }
    evaluate(grid);
    auto in = [lo, hi](double p) { return p >= lo && p <= hi; };
    const Evaluation* b = best(in);
    if (!b || o_.refine_evaluations == 0) return;
    const auto it = std::find(grid.begin(), grid.end(), b->pitch_m);
    const std::size_t k = static_cast<std::size_t>(it - grid.begin());
    const double left = grid[k == 0 ? 0 : k - 1], right = grid[std::min(k + 1, grid.size() - 1)];
    if (right - left <= o_.pitch_tolerance_m) return;
    const double reference = b->objective;
    struct Data {
      SectionProblem* self;
      double reference, hi;
      std::exception_ptr failure;
    } data{this, reference, hi, nullptr};
    nlopt::opt opt(nlopt::LN_BOBYQA, 1);
    opt.set_lower_bounds(std::vector<double>{left});
    opt.set_upper_bounds(std::vector<double>{right});
    opt.set_xtol_abs(o_.pitch_tolerance_m);
    opt.set_maxeval(o_.refine_evaluations);
    opt.set_initial_step(std::vector<double>{0.25 * (right - left)});
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* raw) -> double {
          auto* d = static_cast<Data*>(raw);
          try {
            const Evaluation& e = d->self->at(x[0]);
            const double w = std::isfinite(e.objective) ? e.objective : 10 * d->reference;
            return w - d->self->o_.tie_tolerance * d->reference * x[0] / d->hi;
          } catch (...) {
            d->failure = std::current_exception();
            throw nlopt::forced_stop();
          }
        },
        &data);
    std::vector<double> x{b->pitch_m};
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const std::runtime_error&) {
      // NLopt roundoff-limited stop: the evaluations made are in the cache.
    }
    if (data.failure) std::rethrow_exception(data.failure);
    // Ties: move to the longest pitch of least mass, by bisection between
    // the chosen pitch and the next one evaluated above it.
    for (int guard = 0; guard < 30; ++guard) {
      const Evaluation* chosen = best(in);
      const auto above = cache_.upper_bound(chosen->pitch_m);
      if (above == cache_.end() || above->first > hi || above->first - chosen->pitch_m <= o_.pitch_tolerance_m) break;
      evaluate({0.5 * (chosen->pitch_m + above->first)});
    }
  }

  int evaluations() const { return static_cast<int>(cache_.size()); }
  const std::vector<NamedRootLoads>& loads() const { return loads_; }

  /// Per panel, one case per root load case: the running loads of the
  /// section's panels (panels_at with the stiffnesses in question).
  std::vector<std::vector<domain::LoadCase>> own_cases(const std::vector<PanelGeometry>& panels) const {
    std::vector<std::vector<domain::LoadCase>> out(panels.size());
    for (const auto& c : loads_) {
      const auto pl = panel_loads(panels, c.loads);
      for (std::size_t i = 0; i < pl.size(); ++i) out[i].push_back(panel_load_case(c.name, pl[i]));
    }
    return out;
  }

 private:
  const FuselageOutline& outline_;
  const SectionOptions& o_;
  const PanelBatchSizer& sizer_;
  SectionLoopResult& totals_;
  int index_;
  double start_;
  std::vector<NamedRootLoads> loads_;
  double half_width_ = 0, half_height_ = 0, moment_ = 0, perimeter_ = 0;
  std::vector<double> k_, widths_;
  std::vector<std::vector<std::vector<domain::LoadCase>>> distributions_;  // per set, per panel, per root case
  std::vector<int> mirror_;                                 // per panel, its mirror image's index
  std::vector<std::size_t> sized_panels_;                   // the panel sized for each pair: the lower index
  std::vector<std::size_t> slot_;                           // per panel, its pair's place in a pitch's batch
  std::vector<std::vector<domain::LoadCase>> sized_cases_;   // per panel: the envelope's cases and its mirror's
  std::map<double, Evaluation> cache_;
};

}  // namespace

namespace {

/// Damped stiffness updates at the first search's pitch (choose_pitch, 2.).
constexpr int kDampedSteps = 3;

/// The pitches a section may take: in [Lmin, hi], leaving 0 or at least Lmin.
struct PitchWindow {
  double left = 0;  ///< the aft fuselage length left from the section's start
  double hi = 0;    ///< the largest pitch (Lmax or what is left)
  double lmin = 0;
  double eps = 0;   ///< length tolerance
  bool allows(double p) const {
    const double r = left - p;
    return p >= lmin - eps && p <= hi + eps && (r <= eps || r >= lmin - eps);
  }
};

/// The frame pitch of one section and the panels' stiffness iteration
/// (docs/section.md). 1. A scan and a refinement of the pitch with the
/// starting stiffnesses. 2. At that pitch, damped updates (the geometric mean
/// of the stiffnesses used and the designs' own). 3. If the designs' own
/// running loads are still outside what they were sized for, one more
/// update and a search around the pitch; the pitches that leave no sliver,
/// and the preferred (previous) pitch when it is as good within its
/// tolerance. 4. At the chosen pitch, the designs' own running loads join
/// the envelope the panels are sized for until they lie within it. Every
/// update counts against max_stiffness_iterations. Returns nothing when no
/// allowed pitch carries the loads.
std::optional<Evaluation> choose_pitch(SectionProblem& problem, const PitchWindow& w, const SectionOptions& o, int index,
                                      bool keep, SectionResult& s) {
  const double left = w.left, hi = w.hi, lmin = w.lmin, eps = w.eps;
  const auto allowed = [&w](double p) { return w.allows(p); };
  // How far the designs' own running loads lie outside those they were sized for.
  auto measure = [&](const Evaluation& e) {
    std::vector<double> k_design;
    for (const auto& p : e.panels) k_design.push_back(p.axial_stiffness_N_per_m);
    s.stiffness_mismatch = problem.envelope_excess(k_design);
    s.stiffness_converged = s.stiffness_mismatch <= o.stiffness_tolerance;
    return k_design;
  };
  int evaluations = 0;  // pitches evaluated with earlier stiffnesses
  int iteration = 1;
  s.stiffness_iterations = 1;
  auto update = [&](const std::vector<double>& k, bool accumulate) {
    evaluations += problem.evaluations();
    problem.set_stiffness(k, ++iteration, accumulate);
    s.stiffness_iterations = iteration;
  };
  auto damped = [&](const std::vector<double>& k_design) {
    std::vector<double> k(k_design.size());
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = std::sqrt(problem.stiffness()[i] * k_design[i]);
    return k;
  };
  auto finish = [&](std::optional<Evaluation> e) {
    s.pitch_evaluations = evaluations + problem.evaluations();
    return e;
  };
  // The best allowed pitch found; when the best leaves a sliver shorter than
  // Lmin, the two ways out are tried.
  auto pick = [&]() {
    const Evaluation* chosen = problem.best(allowed);
    if (!chosen) {
      std::vector<double> alternatives;
      if (left <= hi + eps) alternatives.push_back(left);
      if (left - lmin >= lmin - eps) alternatives.push_back(std::min(hi, left - lmin));
      problem.evaluate(alternatives);
      chosen = problem.best(allowed);
    }
    return chosen;
  };
  // 1. (A kept layout: the preferred pitch, without a search, when it
  // carries the loads.)
  const Evaluation* chosen = nullptr;
  bool kept = false;
  if (keep) {
    const double preferred = std::min(o.preferred_frame_pitch_m[index - 1], left);
    if (allowed(preferred)) {
      const Evaluation& e = problem.at(preferred);
      if (std::isfinite(e.objective)) {
        chosen = &e;
        kept = true;
      }
    }
  }
  if (!kept) {
    problem.search(lmin, hi, problem.scan(lmin, hi));
    chosen = pick();
    if (!chosen) return finish(std::nullopt);
  }
  Evaluation held = *chosen;
  std::vector<double> k_design = measure(held);
  // 2. While the damped updates bring the designs' own loads closer.
  bool searched = false, settling = true;
  for (int step = 0; step < kDampedSteps && !s.stiffness_converged && iteration < o.max_stiffness_iterations; ++step) {
    const double before = s.stiffness_mismatch;
    update(damped(k_design), false);
    const Evaluation& e = problem.at(held.pitch_m);
    if (!std::isfinite(e.objective)) {
      // The pitch no longer carries the loads: search around it.
      searched = true;
      break;
    }
    held = e;
    k_design = measure(held);
    if (s.stiffness_mismatch >= before) {
      settling = false;  // the designs alternate: from here on the envelope carries both
      break;
    }
  }
  // 3. (A kept pitch is searched around only when it no longer carries the
  // loads; otherwise step 4 settles its stiffnesses.)
  if (searched || (!kept && !s.stiffness_converged && iteration < o.max_stiffness_iterations)) {
    kept = false;
    if (!searched) {
      if (settling) {
        update(damped(k_design), false);
      } else {
        update(k_design, true);
      }
    }
    const double c = held.pitch_m, h = 0.5 * (hi - lmin) / (o.scan_points - 1);
    std::vector<double> local;
    for (double p : {c - h, c, c + h}) {
      if (p >= lmin && p <= hi && (local.empty() || p > local.back())) local.push_back(p);
    }
    const double mismatch = s.stiffness_mismatch;
    problem.search(lmin, hi, local);
    chosen = pick();
    if (!chosen) {
      // No pitch carries the loads of the updated stiffnesses: the design
      // before stands, reported as not converged.
      s.stiffness_mismatch = mismatch;
      s.stiffness_converged = false;
      return finish(held);
    }
    held = *chosen;
    k_design = measure(held);
  }
  s.pitch_searched = !kept;
  if (kept) s.kept_preferred_pitch = true;
  // Pitches the search found but that leave a sliver: also try the ways out.
  if (!kept) {
    std::vector<double> alternatives;
    if (left <= hi + eps) alternatives.push_back(left);
    if (left - lmin >= lmin - eps && left - lmin <= hi + eps) alternatives.push_back(left - lmin);
    if (!alternatives.empty()) {
      problem.evaluate(alternatives);
      const Evaluation* best = problem.best(allowed);
      if (best && best->pitch_m != held.pitch_m) {
        held = *best;
        k_design = measure(held);
      }
    }
  }
  // The previous design's pitch, when it is as good within its tolerance.
  if (!kept && static_cast<std::size_t>(index) <= o.preferred_frame_pitch_m.size()) {
    const double preferred = std::min(o.preferred_frame_pitch_m[index - 1], left);
    if (allowed(preferred) && std::abs(preferred - held.pitch_m) > eps) {
      const Evaluation& e = problem.at(preferred);
      if (e.objective <= held.objective * (1 + o.preferred_pitch_tolerance)) {
        held = e;
        k_design = measure(held);
        s.kept_preferred_pitch = true;
      }
    } else if (allowed(preferred)) {
      s.kept_preferred_pitch = true;
    }
  }
  // 4.
  while (!s.stiffness_converged && iteration < o.max_stiffness_iterations) {
    const double mismatch = s.stiffness_mismatch;
    const int before = s.stiffness_iterations;
    update(k_design, true);
    const Evaluation& e = problem.at(held.pitch_m);
    if (!std::isfinite(e.objective)) {
      // The panels cannot carry the wider envelope at this pitch: keep the
      // design before, reported as not converged.
      s.stiffness_mismatch = mismatch;
      s.stiffness_iterations = before;
      break;
    }
    held = e;
    k_design = measure(held);
  }
  return finish(held);
}

}  // namespace

SectionLoopResult size_sections(const FuselageOutline& outline, const LoadTable& table, const SectionOptions& o,
                                const PanelBatchSizer& sizer,
                                const std::function<void(const SectionResult&)>& on_section) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(outline);
  validate(o);
  validate(table, outline.length_m);
  if (!sizer) throw InvalidInput("sections: no panel sizer given");
  const double lf = outline.length_m, lmin = o.min_frame_pitch_m;
  if (lf < lmin) {
    throw InvalidInput("sections: the aft fuselage (" + format_value(lf) + " m) is shorter than min_frame_pitch_m = " +
                       format_value(lmin) + " m");
  }
  SectionLoopResult result;
  result.concept = o.concept;
  std::vector<double> k(outline.panel_count, 1.0);  // uniform until the first designs are known
  double x = 0;
  const double eps = 1e-9 * lf;
  double layout_x = 0;  // where the preferred layout starts this section
  for (int index = 1; x < lf - eps; ++index) {
    const double left = lf - x;
    const double hi = o.max_frame_pitch_m > 0 ? std::min(o.max_frame_pitch_m, left) : left;
    SectionProblem problem(outline, o, sizer, result, index, x, loads_at(table, x));
    problem.set_stiffness(k, 1, false);
    SectionResult s;
    s.index = index;
    s.start_station_m = x;
    s.root_loads = problem.loads();
    std::tie(s.half_width_m, s.half_height_m) = half_axes_at(outline, x);
    const PitchWindow window{left, hi, lmin, eps};
    const bool has_preferred = static_cast<std::size_t>(index) <= o.preferred_frame_pitch_m.size();
    const bool keep = o.keep_preferred_layout && has_preferred && std::abs(x - layout_x) <= eps;
    if (has_preferred) layout_x += o.preferred_frame_pitch_m[index - 1];
    const std::optional<Evaluation> chosen = choose_pitch(problem, window, o, index, keep, s);
    const auto allowed = [&window](double p) { return window.allows(p); };
    if (!chosen) {
      const Evaluation& at_min = problem.at(allowed(lmin) ? lmin : left);
      s.frame_pitch_m = at_min.pitch_m;
      s.feasible = false;
      s.limiting = at_min.limiting;
      s.panels = at_min.panels;
      s.frame = at_min.frame;
      if (on_section) on_section(s);
      result.sections.push_back(std::move(s));
      result.message = "section " + std::to_string(index) + " at station " + format_value(x) +
                       " m: no frame pitch in [" + format_value(lmin) + ", " + format_value(hi) +
                       "] m carries the loads; limiting: " + at_min.limiting;
      result.covered_length_m = x;
      result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return result;
    }
    const double pitch = (left - chosen->pitch_m <= eps) ? left : chosen->pitch_m;
    s.frame_pitch_m = pitch;
    s.feasible = true;
    s.limiting = chosen->limiting;
    s.panel_mass_per_length_kg_per_m = chosen->panel_mass_per_length;
    s.frame = chosen->frame;
    s.frame_mass_kg = chosen->frame.mass_kg;
    s.mass_per_length_kg_per_m = chosen->objective;
    s.mass_kg = chosen->panel_mass_per_length * pitch + chosen->frame.mass_kg;
    s.panels = chosen->panels;
    k.clear();
    for (const auto& p : s.panels) k.push_back(p.axial_stiffness_N_per_m);
    result.total_mass_kg += s.mass_kg;
    if (on_section) on_section(s);
    result.sections.push_back(std::move(s));
    x = (left - pitch <= eps) ? lf : x + pitch;
  }
  result.feasible = true;
  result.covered_length_m = lf;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace flexmdo::section
