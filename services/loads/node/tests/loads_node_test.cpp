// The loads translator: a request built from an aircraft comes back as the
// same aircraft; bad members are named in the error.
#include "loads_node.hpp"

#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/util/errors.hpp"

#include <gtest/gtest.h>

namespace flexmdo::loads {
namespace {

Aircraft example() {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  return read_case_file(std::string(src != nullptr ? src : ".") + "/examples/bizjet.yaml");
}

TEST(LoadsTranslator, RequestRoundTripKeepsTheAircraft) {
  const Aircraft a = example();
  const Aircraft b = from_request(to_request(a));
  ASSERT_EQ(a.beams.size(), b.beams.size());
  const LinearModel ma(a), mb(b);
  EXPECT_EQ(ma.size(), mb.size());
  EXPECT_DOUBLE_EQ((ma.mass() - mb.mass()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ((ma.stiffness() - mb.stiffness()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ((ma.aero_stiffness() - mb.aero_stiffness()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.options.elastic_mode_count, b.options.elastic_mode_count);
  EXPECT_EQ(a.gust.gradients_m, b.gust.gradients_m);
}

TEST(LoadsTranslator, BadMembersAreNamed) {
  auto error_of = [](const LoadsRequest& r) {
    try {
      from_request(r);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  LoadsRequest r = to_request(example());
  r.beams()[1].sections()[2].mass_kg(-5);
  EXPECT_NE(error_of(r).find("LoadsRequest: beams[1] 'aft_fuselage' sections[2]: mass_kg = -5 must be greater than 0"),
            std::string::npos) << error_of(r);
  r = to_request(example());
  r.flight().true_airspeed_m_per_s(std::nan(""));
  EXPECT_NE(error_of(r).find("true_airspeed_m_per_s = NaN is not a finite number"), std::string::npos) << error_of(r);
  r = to_request(example());
  r.beams()[2].sections().resize(1);
  EXPECT_NE(error_of(r).find("has 1 section(s); a beam needs at least 2"), std::string::npos) << error_of(r);
  r = to_request(example());
  r.beams()[3].strips()[0].chord_m(0);
  EXPECT_NE(error_of(r).find("strips[0]: chord_m = 0 must be greater than 0"), std::string::npos) << error_of(r);
}

TEST(LoadsTranslator, AftFuselageOverrideTravelsWithItsLabels) {
  Aircraft a = example();
  MatrixOverride ov = LinearModel(a).aft_fuselage_matrices();
  ov.source = "flexmdo-condensation";
  a.aft_fuselage_override = ov;
  const LoadsRequest r = to_request(a);
  ASSERT_EQ(r.aft_fuselage_override().size(), 1u);
  EXPECT_EQ(r.aft_fuselage_override()[0].dof_count(), ov.labels.size());
  const Aircraft b = from_request(r);
  ASSERT_TRUE(b.aft_fuselage_override.has_value());
  EXPECT_EQ(b.aft_fuselage_override->source, "flexmdo-condensation");
  EXPECT_DOUBLE_EQ((b.aft_fuselage_override->stiffness - ov.stiffness).cwiseAbs().maxCoeff(), 0.0);
  const AnalysisResult result = [&] {
    Aircraft c = b;
    c.gust.gradients_m = {40};
    c.gust.up_and_down = false;
    c.options.time_span_s = 1;
    return analyze(c);
  }();
  const LoadSet set = to_load_set(b, result, "s", 0);
  EXPECT_EQ(set.aft_fuselage_matrices_source(), "flexmdo-condensation");
  // Each envelope point names its quantity right: the correlated value of
  // that quantity is the extreme itself.
  for (const auto& e : set.components()[1].envelope()) {
    const double v = e.quantity() == LOAD_BENDING_Y ? e.correlated().bending_moment_y_N_m()
                   : e.quantity() == LOAD_TORSION   ? e.correlated().torsion_N_m()
                   : e.quantity() == LOAD_SHEAR_Z   ? e.correlated().shear_z_N()
                                                    : 0.0;
    if (e.quantity() == LOAD_BENDING_Y || e.quantity() == LOAD_TORSION || e.quantity() == LOAD_SHEAR_Z) {
      const int q = e.quantity() == LOAD_BENDING_Y ? kMomentY : e.quantity() == LOAD_TORSION ? kTorsion : kShearZ;
      bool found = false;
      for (std::size_t st = 0; st < result.envelope.size() && !found; ++st) {
        for (const auto& p : result.envelope[st].points) {
          if (p.quantity == q && p.maximum == e.is_maximum() && p.value == v) found = true;
        }
      }
      EXPECT_TRUE(found) << "envelope value " << v << " of quantity " << static_cast<int>(e.quantity());
    }
  }

  LoadsRequest bad = r;
  bad.aft_fuselage_override()[0].dof_labels()[7].station_id(40);
  try {
    from_request(bad);
    FAIL() << "a label outside the beam was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("LoadsRequest: aft_fuselage_override.labels[7].station_id = 40 is outside [1, 10]"),
              std::string::npos) << e.what();
  }
  bad = r;
  bad.aft_fuselage_override()[0].stiffness_si()[3] = std::nan("");
  try {
    from_request(bad);
    FAIL() << "NaN accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("LoadsRequest.aft_fuselage_override[0].stiffness_si[3]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flexmdo::loads
