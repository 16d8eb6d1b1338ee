#include "flexmdo/orchestrator/loop.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace flexmdo::orchestrator {

void validate(const StudyOptions& o, const std::string& source) {
  const std::string where = source.empty() ? std::string("study") : source + ": study";
  require_in_range(where, "max_iterations", o.max_iterations, 1, 50);
  auto open_unit = [&](const char* field, double v) {
    if (!(v > 0 && v < 1)) {
      throw InvalidInput(where + "." + field + " = " + format_value(v) + " is outside (0, 1) (a relative change)");
    }
  };
  open_unit("mass_tolerance", o.mass_tolerance);
  open_unit("root_load_tolerance", o.root_load_tolerance);
  if (!(o.layout_tolerance_m > 0 && o.layout_tolerance_m <= 1)) {
    throw InvalidInput(where + ".layout_tolerance_m = " + format_value(o.layout_tolerance_m) + " is outside (0, 1] m");
  }
  if (!(o.loads_reuse_tolerance >= 0 && o.loads_reuse_tolerance < 1)) {
    throw InvalidInput(where + ".loads_reuse_tolerance = " + format_value(o.loads_reuse_tolerance) +
                       " is outside [0, 1) (0: never reuse the loads)");
  }
  require_in_range(where, "layout_keep_tolerance", o.layout_keep_tolerance, 0, 0.05);
  require_in_range(where, "layout_search_tolerance", o.layout_search_tolerance, 0, 0.05);
  require_in_range(where, "structural_mass_in_beam_kg", o.structural_mass_in_beam_kg, 0, 1e9);
  require_in_range(where, "frequency_count", o.frequency_count, 1, 20);
}

ConvergenceCheck check_convergence(const IterationState& prev, const IterationState& cur, const StudyOptions& o) {
  ConvergenceCheck c;
  c.mass_change = std::abs(cur.structural_mass_kg - prev.structural_mass_kg) /
                  std::max(std::abs(cur.structural_mass_kg), 1e-12);
  {
    // Forces (Fx Fy Fz) and moments (Mx My Mz) each against their own scale.
    const domain::LoadVector now = cur.root_loads.vector(), before = prev.root_loads.vector();
    double scale[2] = {0, 0};
    for (int k = 0; k < domain::kLoadComponents; ++k) {
      scale[k / 3] = std::max({scale[k / 3], std::abs(now[k]), std::abs(before[k])});
    }
    c.root_load_change = domain::relative_load_change(now, before, scale[0], scale[1]);
  }
  if (cur.section_lengths_m.size() != prev.section_lengths_m.size()) {
    c.layout_change_m = std::numeric_limits<double>::infinity();
  } else {
    for (std::size_t i = 0; i < cur.section_lengths_m.size(); ++i) {
      c.layout_change_m = std::max(c.layout_change_m, std::abs(cur.section_lengths_m[i] - prev.section_lengths_m[i]));
    }
  }
  c.layout_stable = c.layout_change_m <= o.layout_tolerance_m;
  c.converged = c.mass_change <= o.mass_tolerance && c.root_load_change <= o.root_load_tolerance && c.layout_stable;
  char line[256];
  if (std::isinf(c.layout_change_m)) {
    std::snprintf(line, sizeof line, "mass %.2e (tol %.1e), root loads %.2e (tol %.1e), section count %zu -> %zu",
                  c.mass_change, o.mass_tolerance, c.root_load_change, o.root_load_tolerance,
                  prev.section_lengths_m.size(), cur.section_lengths_m.size());
  } else {
    std::snprintf(line, sizeof line, "mass %.2e (tol %.1e), root loads %.2e (tol %.1e), layout %.3g m (tol %.3g m)",
                  c.mass_change, o.mass_tolerance, c.root_load_change, o.root_load_tolerance, c.layout_change_m,
                  o.layout_tolerance_m);
  }
  c.summary = line;
  return c;
}

bool designs_alternate(const IterationState& before_last, const IterationState& last, const IterationState& current,
                       const StudyOptions& o) {
  // The same design: mass and layout within the tolerances (the loads
  // each was sized for may differ; they are the other design's).
  auto same_design = [&o](const IterationState& a, const IterationState& b) {
    const ConvergenceCheck c = check_convergence(a, b, o);
    return c.mass_change <= o.mass_tolerance && c.layout_stable;
  };
  return same_design(before_last, current) && !same_design(last, current);
}

namespace {

double asymmetry(const Eigen::MatrixXd& a) {
  const double scale = a.cwiseAbs().maxCoeff();
  return scale > 0 ? (a - a.transpose()).cwiseAbs().maxCoeff() / scale : 0.0;
}

// Generalized eigenvalues of K x = lambda M x, ascending; M symmetric positive definite.
Eigen::VectorXd generalized_eigenvalues(const Eigen::MatrixXd& k, const Eigen::MatrixXd& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (k + k.transpose()), 0.5 * (m + m.transpose()),
                                                               Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) throw InvalidInput("mass matrix is not positive definite");
  return es.eigenvalues();
}

std::vector<double> lowest_frequencies_hz(const Eigen::MatrixXd& k, const Eigen::MatrixXd& m, int count) {
  const Eigen::VectorXd lambda = generalized_eigenvalues(k, m);
  std::vector<double> f;
  for (Eigen::Index i = 0; i < lambda.size() && static_cast<int>(f.size()) < count; ++i) {
    f.push_back(std::sqrt(std::max(lambda(i), 0.0)) / (2 * M_PI));
  }
  return f;
}

}  // namespace

MatrixCheck check_matrices(const Eigen::MatrixXd& k, const Eigen::MatrixXd& m) {
  MatrixCheck c;
  if (k.rows() == 0 || k.rows() != k.cols() || m.rows() != k.rows() || m.cols() != k.cols()) {
    c.message = "matrices are not square and of one size";
    return c;
  }
  if (!k.allFinite() || !m.allFinite()) {
    c.message = "matrices have entries that are not finite";
    return c;
  }
  c.asymmetry = std::max(asymmetry(k), asymmetry(m));
  const Eigen::VectorXd ek = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (k + k.transpose()),
                                                                             Eigen::EigenvaluesOnly).eigenvalues();
  const Eigen::VectorXd em = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose()),
                                                                             Eigen::EigenvaluesOnly).eigenvalues();
  const double kmax = std::max(ek.maxCoeff(), 1e-300), mmax = std::max(em.maxCoeff(), 1e-300);
  c.min_stiffness_eigenvalue_ratio = ek.minCoeff() / kmax;
  c.min_mass_eigenvalue_ratio = em.minCoeff() / mmax;
  const double symmetric_tol = 1e-8;
  // Round-off of a condensation: a semi-definite K may show -1e-12 relative.
  c.stiffness_ok = c.asymmetry <= symmetric_tol && c.min_stiffness_eigenvalue_ratio > -1e-10;
  c.mass_ok = c.asymmetry <= symmetric_tol && c.min_mass_eigenvalue_ratio > 0;
  // Say what K is: definite (a held structure), semi-definite within the
  // round-off band (a free one), or neither.
  const char* k_is = !c.stiffness_ok                                 ? "NOT positive semi-definite"
                     : c.min_stiffness_eigenvalue_ratio > 1e-10 ? "positive definite"
                                                                     : "positive semi-definite";
  char line[256];
  std::snprintf(line, sizeof line, "K %s (min/max eigenvalue %.2e), M %s (%.2e), asymmetry %.1e", k_is,
                c.min_stiffness_eigenvalue_ratio, c.mass_ok ? "positive definite" : "NOT positive definite",
                c.min_mass_eigenvalue_ratio, c.asymmetry);
  c.message = line;
  return c;
}

StructureChange structure_change(const std::vector<double>& f0, const std::vector<double>& f1,
                                 const Eigen::MatrixXd& k0, const Eigen::MatrixXd& k1, int count,
                                 const std::vector<int>& rows) {
  if (k0.rows() != k1.rows() || k0.cols() != k1.cols()) {
    throw InvalidInput("structure_change: the two stiffness matrices have different DOFs (" +
                       std::to_string(k0.rows()) + " and " + std::to_string(k1.rows()) + ")");
  }
  StructureChange c;
  const std::size_t n = std::min({f0.size(), f1.size(), static_cast<std::size_t>(std::max(count, 0))});
  c.frequencies_before_hz.assign(f0.begin(), f0.begin() + static_cast<std::ptrdiff_t>(n));
  c.frequencies_after_hz.assign(f1.begin(), f1.begin() + static_cast<std::ptrdiff_t>(n));
  for (std::size_t i = 0; i < n; ++i) {
    c.frequency_change = std::max(c.frequency_change, std::abs(f1[i] - f0[i]) / std::max(std::abs(f0[i]), 1e-300));
  }
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(k0.rows(), k0.cols());
  const Eigen::MatrixXd flex0 = Eigen::LDLT<Eigen::MatrixXd>(0.5 * (k0 + k0.transpose())).solve(id);
  const Eigen::MatrixXd flex1 = Eigen::LDLT<Eigen::MatrixXd>(0.5 * (k1 + k1.transpose())).solve(id);
  std::vector<int> chosen = rows;
  if (chosen.empty()) for (int i = 0; i < static_cast<int>(k0.rows()); ++i) chosen.push_back(i);
  for (int i : chosen) {
    if (i < 0 || i >= k0.rows()) throw InvalidInput("structure_change: flexibility row " + std::to_string(i) + " is outside the matrices");
    c.stiffness_change =
        std::max(c.stiffness_change, std::abs(flex1(i, i) - flex0(i, i)) / std::max(std::abs(flex0(i, i)), 1e-300));
  }
  return c;
}

std::vector<double> natural_frequencies_hz(const Eigen::MatrixXd& k, const Eigen::MatrixXd& m, int count) {
  return lowest_frequencies_hz(k, m, count);
}

double heave_mass_kg(const Eigen::MatrixXd& mass, const std::vector<int>& rows) {
  double sum = 0;
  for (int i : rows) for (int j : rows) sum += mass(i, j);
  return sum;
}

Eigen::MatrixXd combine_mass(const Eigen::MatrixXd& own, const std::vector<int>& rows, double structural_kg,
                             const Eigen::MatrixXd& condensed) {
  if (own.rows() != condensed.rows() || own.cols() != condensed.cols()) {
    throw InvalidInput("the condensed mass matrix is " + std::to_string(condensed.rows()) + "x" +
                       std::to_string(condensed.cols()) + " but the aft fuselage beam's is " +
                       std::to_string(own.rows()) + "x" + std::to_string(own.cols()));
  }
  const double beam_kg = heave_mass_kg(own, rows);
  if (!(structural_kg >= 0 && structural_kg < beam_kg)) {
    throw InvalidInput("study.structural_mass_in_beam_kg = " + format_value(structural_kg) + " is outside [0, " +
                       format_value(beam_kg) + ") kg (the aft fuselage beam's mass after its root section)");
  }
  return (1.0 - structural_kg / beam_kg) * own + condensed;
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::Running: return "running";
    case Verdict::Converged: return "converged";
    case Verdict::NotConverged: return "not-converged";
    case Verdict::Unstable: return "unstable";
    case Verdict::Infeasible: return "infeasible";
    case Verdict::Failed: return "failed";
  }
  return "?";
}

LoopDecision decide(const IterationOutcome& o, const StudyOptions& options) {
  LoopDecision d;
  const bool stable = o.closed_loop_stable && o.matrices_ok;
  if (o.converged) {
    d.stop = true;
    d.verdict = stable ? Verdict::Converged : Verdict::Unstable;
    d.message = stable ? "converged in " + std::to_string(o.iteration + 1) + " iterations"
                       : "converged but NOT stable: " + o.matrix_message +
                             (o.closed_loop_stable ? "" : "; closed loop has an eigenvalue with a positive real part");
    return d;
  }
  d.reuse_loads = o.structure_change < options.loads_reuse_tolerance;
  if (o.iteration + 1 >= options.max_iterations) {
    d.stop = true;
    d.verdict = stable ? Verdict::NotConverged : Verdict::Unstable;
    d.message = "not converged after study.max_iterations = " + std::to_string(o.iteration + 1) + " iterations" +
                (stable ? "" : "; and NOT stable: " + o.matrix_message);
  }
  return d;
}

}  // namespace flexmdo::orchestrator
