#include "flexmdo/domain/panel.hpp"

#include "flexmdo/util/errors.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace flexmdo::domain {

const char* concept_name(PanelConcept c) { return c == PanelConcept::Sandwich ? "sandwich" : "stiffened"; }

void validate(const PanelSpec& s) {
  const std::string where = "panel '" + s.id + "'";
  require_positive(where, "width_m", s.width_m);
  require_positive(where, "frame_pitch_m", s.frame_pitch_m);
  if (s.load_cases.empty()) throw InvalidInput(where + ": load_cases is empty; give at least one load case");
  for (std::size_t k = 0; k < s.load_cases.size(); ++k) {
    const auto& c = s.load_cases[k];
    const std::string at = where + " load_cases[" + std::to_string(k) + "] '" + c.name + "'";
    require_finite(at, "nx_N_per_m", c.nx_N_per_m);
    require_finite(at, "ny_N_per_m", c.ny_N_per_m);
    require_finite(at, "nxy_N_per_m", c.nxy_N_per_m);
  }
  try {
    validate(s.ply);
    validate(s.core);
  } catch (const InvalidInput& e) {
    throw InvalidInput(where + ": " + e.what());
  }
}

Eigen::Matrix3d orthotropic_q(double e1, double e2, double g12, double nu12) {
  const double nu21 = nu12 * e2 / e1, den = 1 - nu12 * nu21;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = e1 / den;
  q(1, 1) = e2 / den;
  q(0, 1) = q(1, 0) = nu12 * e2 / den;
  q(2, 2) = g12;
  return q;
}

Eigen::Matrix3d membrane_stiffness(const EquivalentPanel& e) {
  const Eigen::Matrix3d qs = orthotropic_q(e.skin_e1_Pa, e.skin_e2_Pa, e.skin_g12_Pa, e.skin_nu12);
  const Eigen::Matrix3d qc = orthotropic_q(e.core_e1_Pa, e.core_e2_Pa, e.core_g12_Pa, e.core_nu12);
  return 2 * e.skin_thickness_m * qs + e.core_thickness_m * qc;
}

Eigen::Matrix3d bending_stiffness(const EquivalentPanel& e) {
  const Eigen::Matrix3d qs = orthotropic_q(e.skin_e1_Pa, e.skin_e2_Pa, e.skin_g12_Pa, e.skin_nu12);
  const Eigen::Matrix3d qc = orthotropic_q(e.core_e1_Pa, e.core_e2_Pa, e.core_g12_Pa, e.core_nu12);
  const double ts = e.skin_thickness_m, tc = e.core_thickness_m;
  return 2.0 / 3.0 * (std::pow(tc / 2 + ts, 3) - std::pow(tc / 2, 3)) * qs + tc * tc * tc / 12.0 * qc;
}

double axial_stiffness_N_per_m(const EquivalentPanel& e) { return 1.0 / membrane_stiffness(e).inverse()(0, 0); }

std::vector<long> PanelCosts::predict(const std::vector<PanelSpec>& specs) const {
  std::vector<long> predicted(specs.size(), -1);
  long known = 1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const auto it = evaluations_.find(specs[i].id);
      if (it == evaluations_.end()) continue;
      predicted[i] = std::max(1L, it->second);
      known = std::max(known, predicted[i]);
    }
  }
  for (long& p : predicted) p = p < 0 ? known : p;
  return predicted;
}

std::vector<std::size_t> PanelCosts::costliest_first(const std::vector<long>& predicted) {
  std::vector<std::size_t> order(predicted.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return predicted[a] > predicted[b]; });
  return order;
}

void PanelCosts::remember(const std::vector<PanelSpec>& specs, const std::vector<SizedPanel>& sized) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < specs.size() && i < sized.size(); ++i) evaluations_[specs[i].id] = sized[i].design.evaluations;
}

WorkerSpeeds::WorkerSpeeds(double equal_within, double decay) : equal_within_(equal_within), decay_(decay) {
  require_in_range("WorkerSpeeds", "equal_within", equal_within, 0.0, 0.999);
  require_in_range("WorkerSpeeds", "decay", decay, 1e-3, 0.999);
}

void WorkerSpeeds::record(const std::string& worker, long predicted_cost, std::size_t panels, double wall_s) {
  if (!(wall_s > 0) || predicted_cost <= 0 || !std::isfinite(wall_s)) return;  // nothing to learn from
  std::lock_guard<std::mutex> lock(mutex_);
  Estimate& e = by_worker_[worker];
  e.cost = decay_ * e.cost + static_cast<double>(predicted_cost);
  e.wall_s = decay_ * e.wall_s + wall_s;
  e.total.units++;
  e.total.panels += panels;
  e.total.predicted_cost += predicted_cost;
  e.total.wall_s += wall_s;
}

void WorkerSpeeds::record_resent(const std::string& worker, std::size_t panels) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tally& t = by_worker_[worker].total;
  t.units++;
  t.resent_units++;
  t.panels += panels;
}

std::vector<double> WorkerSpeeds::relative(const std::vector<std::string>& workers) const {
  std::vector<double> speed(workers.size(), -1);
  double fastest = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < workers.size(); ++i) {
      const auto it = by_worker_.find(workers[i]);
      if (it == by_worker_.end() || !(it->second.wall_s > 0)) continue;
      speed[i] = it->second.cost / it->second.wall_s;
      fastest = std::max(fastest, speed[i]);
    }
  }
  bool alike = true;
  for (double& v : speed) {
    v = v < 0 || !(fastest > 0) ? 1.0 : v / fastest;  // not heard from yet: as the fastest
    alike = alike && v >= 1 - equal_within_;
  }
  if (alike) std::fill(speed.begin(), speed.end(), 1.0);
  return speed;
}

std::vector<std::string> WorkerSpeeds::fastest_first(const std::vector<std::string>& workers) const {
  const std::vector<double> speed = relative(workers);
  std::vector<std::size_t> order(workers.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return speed[a] > speed[b]; });
  std::vector<std::string> out;
  out.reserve(workers.size());
  for (std::size_t i : order) out.push_back(workers[i]);
  return out;
}

std::vector<std::vector<std::size_t>> WorkerSpeeds::split(const std::vector<long>& predicted,
                                                          const std::vector<std::string>& workers, std::size_t units) {
  if (units == 0) throw InvalidInput("WorkerSpeeds::split: no unit to split into");
  std::vector<double> speed(units, 1.0);
  const std::size_t own = std::min(units, workers.size());
  const std::vector<double> rel = relative(workers);
  for (std::size_t u = 0; u < own; ++u) speed[u] = rel[u];
  std::vector<std::vector<std::size_t>> out = split_by_speed(predicted, speed);
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t u = 0; u < own; ++u) {
    Starved& st = starved_[workers[u]];
    if (!out[u].empty()) {
      st = Starved{};
      continue;
    }
    if (++st.batches < st.interval) continue;
    // The probe: the cheapest panel of the largest unit that keeps one.
    std::size_t from = units;
    for (std::size_t v = 0; v < units; ++v) {
      if (out[v].size() >= 2 && (from == units || out[v].size() > out[from].size())) from = v;
    }
    if (from == units) continue;  // a batch too small to spare a panel
    out[u].push_back(out[from].back());  // units are costliest first: the last is the cheapest
    out[from].pop_back();
    st.batches = 0;
    st.interval = std::min(2 * st.interval, kLastProbe);
  }
  return out;
}

WorkerSpeeds::Tally WorkerSpeeds::tally(const std::string& worker) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = by_worker_.find(worker);
  return it == by_worker_.end() ? Tally{} : it->second.total;
}

std::vector<std::vector<std::size_t>> split_by_speed(const std::vector<long>& predicted, const std::vector<double>& speeds) {
  if (speeds.empty()) throw InvalidInput("split_by_speed: no unit to split into");
  for (std::size_t u = 0; u < speeds.size(); ++u) {
    if (!(speeds[u] > 0) || !std::isfinite(speeds[u])) {
      throw InvalidInput("split_by_speed: speed " + std::to_string(u) + " is " + std::to_string(speeds[u]) +
                         "; it must be > 0");
    }
  }
  std::vector<std::vector<std::size_t>> units(speeds.size());
  std::vector<double> load(speeds.size(), 0.0);
  for (std::size_t i : PanelCosts::costliest_first(predicted)) {
    const double cost = static_cast<double>(std::max(1L, predicted[i]));
    std::size_t pick = 0;
    double soonest = std::numeric_limits<double>::infinity();
    for (std::size_t u = 0; u < speeds.size(); ++u) {
      const double done = (load[u] + cost) / speeds[u];
      if (done < soonest) {
        soonest = done;
        pick = u;
      }
    }
    units[pick].push_back(i);
    load[pick] += cost;
  }
  return units;
}

}  // namespace flexmdo::domain
