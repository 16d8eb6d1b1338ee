// The shell element and the condensation against independent references:
// membrane and bending patch tests on a patch of unequal rectangles (exact),
// rigid-body motions free of strain energy, a thin cylinder's condensed tip
// flexibility against beam theory (shear, axial, torsion), and Guyan
// frequencies as upper bounds of the full shell model's that converge as
// master stations are added.
#include "flexmdo/condensation/beam.hpp"
#include "flexmdo/condensation/condense.hpp"
#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flexmdo::condensation {
namespace {

ShellSection orthotropic() {
  ShellSection s;
  s.a << 4.0e7, 3.0e6, 0, 3.0e6, 2.5e7, 0, 0, 0, 8.0e6;
  s.d << 120, 20, 0, 20, 90, 0, 0, 0, 35;
  s.transverse_shear_N_per_m = 4.0e5;
  s.mass_per_area_kg_per_m2 = 1.2;
  return s;
}

// A 2 x 2 patch of unequal rectangles in the x-y plane (element axes =
// global axes): nodes on a 3 x 3 grid with x = {0, 0.3, 1.0}, y = {0, 0.55, 0.8}.
struct Patch {
  std::vector<double> xs = {0, 0.3, 1.0}, ys = {0, 0.55, 0.8};
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(54, 54);
  int id(int i, int j) const { return j * 3 + i; }
  Patch(const ShellSection& s) {
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        const auto ke = rectangle_stiffness(xs[i + 1] - xs[i], ys[j + 1] - ys[j], s);
        const int n[4] = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
        for (int a = 0; a < 4; ++a) {
          for (int b = 0; b < 4; ++b) k.block<6, 6>(6 * n[a], 6 * n[b]) += ke.block<6, 6>(6 * a, 6 * b);
        }
      }
    }
  }
  /// Prescribes every boundary node from the field, solves the centre node.
  Eigen::VectorXd solve(const std::function<Eigen::Matrix<double, 6, 1>(double, double)>& field) const {
    Eigen::VectorXd u(54);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) u.segment<6>(6 * id(i, j)) = field(xs[i], ys[j]);
    }
    const int c = 6 * id(1, 1);
    std::vector<int> bnd;
    for (int d = 0; d < 54; ++d) {
      if (d < c || d >= c + 6) bnd.push_back(d);
    }
    Eigen::Matrix<double, 6, 6> kcc = k.block<6, 6>(c, c);
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    for (int d : bnd) rhs -= k.block<6, 1>(c, d) * u(d);
    u.segment<6>(c) = kcc.ldlt().solve(rhs);
    return u;
  }
  Eigen::Matrix<double, 24, 1> element(const Eigen::VectorXd& u, int i, int j) const {
    const int n[4] = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
    Eigen::Matrix<double, 24, 1> e;
    for (int a = 0; a < 4; ++a) e.segment<6>(6 * a) = u.segment<6>(6 * n[a]);
    return e;
  }
};

TEST(ShellElement, MembranePatchTestIsExact) {
  const ShellSection s = orthotropic();
  const Patch patch(s);
  const double e1 = 1e-3, e2 = -4e-4, g12 = 7e-4;
  const auto field = [&](double x, double y) {
    Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
    f(0) = e1 * x + 0.5 * g12 * y;
    f(1) = e2 * y + 0.5 * g12 * x;
    f(5) = 0;  // no rigid rotation in this field
    return f;
  };
  const Eigen::VectorXd u = patch.solve(field);
  EXPECT_NEAR((u.segment<6>(6 * patch.id(1, 1)) - field(0.3, 0.55)).norm(), 0, 1e-12);
  const Eigen::Vector3d expected = s.a * Eigen::Vector3d(e1, e2, g12);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const auto r = rectangle_resultants(patch.xs[i + 1] - patch.xs[i], patch.ys[j + 1] - patch.ys[j], s, patch.element(u, i, j));
      EXPECT_NEAR((r.head<3>() - expected).norm(), 0, 1e-9 * expected.norm());
      EXPECT_NEAR(r.tail<3>().norm(), 0, 1e-9);
    }
  }
}

TEST(ShellElement, BendingPatchTestIsExact) {
  const ShellSection s = orthotropic();
  const Patch patch(s);
  const double k1 = 0.02, k2 = -0.015, k12 = 0.01;
  // w = -(k1 x^2 + k2 y^2 + k12 x y) / 2 with zero transverse shear:
  // beta_x = -dw/dx = r2, beta_y = -dw/dy = -r1.
  const auto field = [&](double x, double y) {
    Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
    f(2) = -0.5 * (k1 * x * x + k2 * y * y + k12 * x * y);
    const double bx = k1 * x + 0.5 * k12 * y, by = k2 * y + 0.5 * k12 * x;
    f(4) = bx;
    f(3) = -by;
    return f;
  };
  const Eigen::VectorXd u = patch.solve(field);
  EXPECT_NEAR((u.segment<6>(6 * patch.id(1, 1)) - field(0.3, 0.55)).norm(), 0, 1e-10);
  const Eigen::Vector3d expected = s.d * Eigen::Vector3d(k1, k2, k12);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const auto r = rectangle_resultants(patch.xs[i + 1] - patch.xs[i], patch.ys[j + 1] - patch.ys[j], s, patch.element(u, i, j));
      EXPECT_NEAR((r.tail<3>() - expected).norm(), 0, 1e-9 * expected.norm());
      EXPECT_NEAR(r.head<3>().norm(), 0, 1e-6);
    }
  }
}

TEST(ShellElement, RigidBodyMotionsStoreNoEnergy) {
  const ShellSection s = orthotropic();
  const double a = 0.4, b = 0.25;
  const auto k = rectangle_stiffness(a, b, s);
  const double x[4] = {0, a, a, 0}, y[4] = {0, 0, b, b};
  for (int mode = 0; mode < 6; ++mode) {
    Eigen::Matrix<double, 24, 1> u = Eigen::Matrix<double, 24, 1>::Zero();
    Eigen::Vector3d t = Eigen::Vector3d::Zero(), r = Eigen::Vector3d::Zero();
    (mode < 3 ? t : r)(mode % 3) = 1;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p(x[i], y[i], 0);
      u.segment<3>(6 * i) = t + r.cross(p);
      u.segment<3>(6 * i + 3) = r;
    }
    EXPECT_LT((k * u).norm(), 1e-9 * k.norm()) << "rigid mode " << mode;
  }
  // And no other zero-energy mode: exactly six eigenvalues near zero.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 24, 24>> e(k);
  EXPECT_LT(e.eigenvalues()(5), 1e-9 * e.eigenvalues()(23));
  EXPECT_GT(e.eigenvalues()(6), 1e-9 * e.eigenvalues()(23));
}

ShellModelSpec cylinder(int panels, double element_m, int masters, double radius = 0.9, double t = 2e-3) {
  ShellModelSpec s;
  s.outline.length_m = 7.1;
  s.outline.panel_count = panels;
  s.outline.profile_station_m = {0, 7.1};
  s.outline.half_width_m = {radius, radius};
  s.outline.half_height_m = {radius, radius};
  SectionProperties sec;
  sec.start_m = 0;
  sec.end_m = 7.1;
  sec.panels.assign(panels, isotropic_section(70e9, 0.33, t, 2700));
  s.sections = {sec};
  for (int i = 0; i < masters; ++i) s.master_station_m.push_back(7.1 * i / (masters - 1));
  s.elements_per_panel = 1;
  s.max_element_length_m = element_m;
  return s;
}

TEST(Condensation, CylinderTipFlexibilityMatchesBeamTheory) {
  const double r = 0.9, t = 2e-3, l = 7.1, e = 70e9, nu = 0.33, g = e / (2 * (1 + nu));
  ShellModelSpec spec = cylinder(48, 0.1, 11);
  spec.retained = {DofKind::TranslationX, DofKind::TranslationY, DofKind::TranslationZ, DofKind::RotationX,
                   DofKind::RotationY, DofKind::RotationZ};
  const CondensedMatrices c = condense_shell(spec);
  EXPECT_TRUE(c.checks.positive_definite);
  EXPECT_LT(c.checks.symmetry_error, 1e-9);
  const Eigen::MatrixXd f = c.stiffness.inverse();
  auto tip = [&](DofKind k) {
    for (std::size_t i = 0; i < c.labels.size(); ++i) {
      if (c.labels[i].station_id == 10 && c.labels[i].kind == k) return static_cast<int>(i);
    }
    return -1;
  };
  // The 48-gon's exact thin-walled properties (vertices on the circle).
  const int n = 48;
  const double side = 2 * r * std::sin(M_PI / n), apothem = r * std::cos(M_PI / n);
  double i_poly = 0;
  for (int k = 0; k < n; ++k) {
    const double z1 = r * std::sin(M_PI / 2 + M_PI / n - k * 2 * M_PI / n);
    const double z2 = r * std::sin(M_PI / 2 + M_PI / n - (k + 1) * 2 * M_PI / n);
    i_poly += t * side / 3 * (z1 * z1 + z1 * z2 + z2 * z2);
  }
  const double area = n * side * t, enclosed = 0.5 * n * side * apothem, perimeter = n * side;
  const double shear = l * l * l / (3 * e * i_poly) + l / (0.5 * g * area);
  const double axial = l / (e * area);
  const double torsion = l / (g * 4 * enclosed * enclosed * t / perimeter);
  std::printf("tip flexibility: shear %.6g (beam %.6g), axial %.6g (beam %.6g), torsion %.6g (beam %.6g); "
              "circle I %.6g, 48-gon I %.6g; %d DOFs\n",
              f(tip(DofKind::TranslationZ), tip(DofKind::TranslationZ)), shear, f(tip(DofKind::TranslationX), tip(DofKind::TranslationX)),
              axial, f(tip(DofKind::RotationX), tip(DofKind::RotationX)), torsion, M_PI * r * r * r * t, i_poly, c.size.full_dofs);
  EXPECT_NEAR(f(tip(DofKind::TranslationZ), tip(DofKind::TranslationZ)), shear, 0.02 * shear);
  EXPECT_NEAR(f(tip(DofKind::TranslationY), tip(DofKind::TranslationY)), shear, 0.02 * shear);
  EXPECT_NEAR(f(tip(DofKind::TranslationX), tip(DofKind::TranslationX)), axial, 0.02 * axial);
  EXPECT_NEAR(f(tip(DofKind::RotationX), tip(DofKind::RotationX)), torsion, 0.02 * torsion);
  EXPECT_NEAR(c.checks.structural_mass_kg, 2700 * area * l, 1e-9 * 2700 * area * l);
}

TEST(Condensation, GuyanFrequenciesAreUpperBoundsThatConverge) {
  // One model (rigid rings at 11 stations), condensed to more and more of
  // its master stations: a Rayleigh-Ritz sequence on the same model.
  ShellModelSpec spec = cylinder(12, 0.355, 11);
  const auto full = full_model_frequencies_hz(spec, 4);
  double previous_error = 1e300;
  for (const std::vector<int>& kept : std::vector<std::vector<int>>{{10}, {5, 10}, {2, 4, 6, 8, 10}, {}}) {
    spec.retained_stations = kept;
    const auto c = condense_shell(spec);
    ASSERT_GE(c.checks.frequencies_hz.size(), 4u);
    const double error = (c.checks.frequencies_hz[0] - full[0]) / full[0];
    std::printf("%2zu master stations: first frequencies %.4f, %.4f Hz (full shell model %.4f, %.4f Hz), error %.3g\n",
                kept.empty() ? 10 : kept.size(), c.checks.frequencies_hz[0], c.checks.frequencies_hz[1], full[0], full[1],
                error);
    for (int i = 0; i < 4; ++i) EXPECT_GE(c.checks.frequencies_hz[i], full[i] * (1 - 1e-9)) << "mode " << i;
    EXPECT_LT(error, previous_error);
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.01);
}

TEST(Condensation, BadInputNamesSectionPanelAndStation) {
  auto message = [](const ShellModelSpec& s) {
    try {
      condense_shell(s);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ShellModelSpec s = cylinder(12, 0.355, 5);
  s.sections[0].panels[4].a(0, 0) = -1;
  EXPECT_NE(message(s).find("section 1 panel 5: A and D must be positive definite"), std::string::npos) << message(s);
  s = cylinder(12, 0.355, 5);
  s.sections[0].panels.pop_back();
  EXPECT_NE(message(s).find("has 11 panels"), std::string::npos);
  s = cylinder(12, 0.355, 5);
  s.master_station_m.back() = 6.0;
  EXPECT_NE(message(s).find("master stations must run from 0"), std::string::npos);
  s = cylinder(12, 0.355, 5);
  s.sections[0].end_m = 5;
  EXPECT_NE(message(s).find("the sections end at 5 m"), std::string::npos) << message(s);
}

TEST(Condensation, AMechanismIsAnErrorNotAResult) {
  // Without the drilling penalty, a node inside a flat panel (two coplanar
  // elements) has a free rotation about the panel's normal: a mechanism.
  ShellModelSpec s = cylinder(12, 0.355, 11);  // rings between the master rings
  s.elements_per_panel = 2;
  s.element.drilling_factor = 0;
  try {
    condense_shell(s);
    ADD_FAILURE() << "a mechanism was condensed";
  } catch (const InvalidInput& e) {
    ADD_FAILURE() << "not a bad-input error: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mechanism"), std::string::npos) << e.what();
  }
}

TEST(BeamCondensation, SectionPropertiesOfAThinPolygon) {
  // 48-gon, isotropic: EI of the polygon, Bredt's GJ, and the thin circle's
  // shear coefficient 1/2 (GA_eff = G A / 2) in the many-sided limit.
  const double r = 0.9, t = 2e-3, e = 70e9, g = e / (2 * 1.33);
  const ShellModelSpec s = cylinder(48, 0.1, 11);
  const BeamSection b = beam_section(s, s.sections[0], 1.0);
  const int n = 48;
  const double side = 2 * r * std::sin(M_PI / n), apothem = r * std::cos(M_PI / n);
  const double area = n * side * t, enclosed = 0.5 * n * side * apothem;
  EXPECT_NEAR(b.ea_N, e * area, 1e-9 * e * area);
  EXPECT_NEAR(b.gj_N_m2, 4 * enclosed * enclosed * g * t / (n * side), 1e-9 * b.gj_N_m2);
  EXPECT_NEAR(b.ga_z_N / (g * area), 0.5, 0.005);
  EXPECT_NEAR(b.ga_y_N / (g * area), 0.5, 0.005);
  EXPECT_NEAR(b.ei_y_N_m2, b.ei_z_N_m2, 1e-9 * b.ei_y_N_m2);
  EXPECT_NEAR(b.ei_y_N_m2, e * M_PI * r * r * r * t, 0.005 * b.ei_y_N_m2);
  EXPECT_NEAR(b.mass_per_length_kg_per_m, 2700 * area, 1e-9 * 2700 * area);
}

TEST(BeamCondensation, AgreesWithTheShellModelOnTheCylinder) {
  // The two implementations of the service, same input: stiffness terms
  // within 3 % and the first bending frequency within 3 %.
  const ShellModelSpec spec = cylinder(48, 0.1, 11);
  const CondensedMatrices shell = condense_shell(spec), beam = condense_beam(spec);
  ASSERT_EQ(shell.labels.size(), beam.labels.size());
  for (std::size_t i = 0; i < shell.labels.size(); ++i) {
    EXPECT_EQ(shell.labels[i].station_id, beam.labels[i].station_id);
    EXPECT_EQ(shell.labels[i].kind, beam.labels[i].kind);
  }
  const Eigen::MatrixXd fs = shell.stiffness.inverse(), fb = beam.stiffness.inverse();
  double worst_k = 0, worst_f = 0;
  for (int i = 0; i < fs.rows(); ++i) {
    worst_k = std::max(worst_k, std::abs(beam.stiffness(i, i) / shell.stiffness(i, i) - 1));
    worst_f = std::max(worst_f, std::abs(fb(i, i) / fs(i, i) - 1));
  }
  const double f_shell = shell.checks.frequencies_hz[0], f_beam = beam.checks.frequencies_hz[0];
  std::printf("shell vs beam: worst diagonal stiffness %.3g, worst diagonal flexibility %.3g; first frequency %.4f vs "
              "%.4f Hz; mass %.3f vs %.3f kg\n", worst_k, worst_f, f_shell, f_beam, shell.checks.structural_mass_kg,
              beam.checks.structural_mass_kg);
  EXPECT_LT(worst_f, 0.03);
  EXPECT_LT(worst_k, 0.03);
  EXPECT_NEAR(f_beam, f_shell, 0.03 * f_shell);
  EXPECT_NEAR(beam.checks.structural_mass_kg, shell.checks.structural_mass_kg, 1e-9 * shell.checks.structural_mass_kg);
}

}  // namespace
}  // namespace flexmdo::condensation
