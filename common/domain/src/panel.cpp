#include "flexmdo/domain/panel.hpp"

#include "flexmdo/util/errors.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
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

}  // namespace flexmdo::domain
