#include "flexmdo/dds/validate.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <cmath>

namespace flexmdo::dds {

namespace {

void check_square(const std::vector<double>& v, unsigned n, const std::string& where,
                  const std::string& name, bool diagonal_nonnegative) {
  const std::size_t expected = static_cast<std::size_t>(n) * n;
  if (v.size() != expected) {
    throw InvalidInput(where + "." + name + " has " + std::to_string(v.size()) +
                       " entries; dof_count = " + std::to_string(n) + " needs " +
                       std::to_string(expected) + " (dof_count^2, column-major)");
  }
  double largest = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      throw InvalidInput(where + "." + name + "[" + std::to_string(k) + "] (row " +
                         std::to_string(k % n) + ", column " + std::to_string(k / n) +
                         ") = " + format_value(v[k]) + " is not finite");
    }
    largest = std::max(largest, std::abs(v[k]));
  }
  const double tol = 1e-8 * largest;
  for (unsigned j = 0; j < n; ++j) {
    if (diagonal_nonnegative && v[j + static_cast<std::size_t>(j) * n] < 0) {
      throw InvalidInput(where + "." + name + " diagonal entry " + std::to_string(j) + " = " +
                         format_value(v[j + static_cast<std::size_t>(j) * n]) +
                         " is negative; a mass matrix has a non-negative diagonal");
    }
    for (unsigned i = j + 1; i < n; ++i) {
      const double a = v[i + static_cast<std::size_t>(j) * n];
      const double b = v[j + static_cast<std::size_t>(i) * n];
      if (std::abs(a - b) > tol) {
        throw InvalidInput(where + "." + name + " is not symmetric: entry (" + std::to_string(i) +
                           ", " + std::to_string(j) + ") = " + format_value(a) + " but (" +
                           std::to_string(j) + ", " + std::to_string(i) + ") = " +
                           format_value(b) + "; allowed difference " + format_value(tol));
      }
    }
  }
}

}  // namespace

void validate_structural_matrices(const flexmdo::StructuralMatrices& m, const std::string& where) {
  const unsigned n = m.dof_count();
  if (n < 1 || n > kMaxMatrixDofs) {
    throw InvalidInput(where + ".dof_count = " + std::to_string(n) + " is outside [1, " +
                       std::to_string(kMaxMatrixDofs) + "]");
  }
  if (m.dof_labels().size() != n) {
    throw InvalidInput(where + ".dof_labels has " + std::to_string(m.dof_labels().size()) +
                       " labels; dof_count = " + std::to_string(n) + " needs one per DOF");
  }
  for (std::size_t k = 0; k < m.dof_labels().size(); ++k) {
    const auto& label = m.dof_labels()[k];
    const std::string at = where + ".dof_labels[" + std::to_string(k) + "]";
    if (label.station_id() < 0) {
      throw InvalidInput(at + ".station_id = " + std::to_string(label.station_id()) +
                         " is negative; station ids count from 0 at the beam root");
    }
    require_finite(at, "station_m", label.station_m());
  }
  check_square(m.stiffness_si(), n, where, "stiffness_si", false);
  check_square(m.mass_si(), n, where, "mass_si", true);
}

}  // namespace flexmdo::dds
