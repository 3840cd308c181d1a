// Clustering map of the material nodes (material_map.h).
#include "forward/material_map.h"

#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace capfit {
namespace {

std::vector<MaterialMap> Maps() {
  return {MaterialMap::ClusteredAt(2.2, 0.5, 0.3), MaterialMap::ClusteredAt(2.0, 0.95, 0.3),
          MaterialMap::ClusteredAt(M_PI, 0.9, 0.3), MaterialMap::ClusteredAt(0.3, 0.9, 0.5)};
}

// g(0) = 0 and g(pi) = pi, and g - phi is odd about both poles (so fields keep their parity in
// phi): exact identities of the construction, checked to round-off.
TEST(MaterialMap, FixesThePolesWithOddSymmetry) {
  for (const MaterialMap& m : Maps()) {
    ASSERT_TRUE(m.IsValid(nullptr));
    EXPECT_NEAR(m.MaterialAngle(0.0), 0.0, 1e-14);
    EXPECT_NEAR(m.MaterialAngle(M_PI), M_PI, 1e-13);
    for (double phi : {0.1, 0.7, 1.9, 2.8}) {
      EXPECT_NEAR(m.MaterialAngle(-phi), -m.MaterialAngle(phi), 1e-13);
      EXPECT_NEAR(m.MaterialAngle(2 * M_PI - phi), 2 * M_PI - m.MaterialAngle(phi), 1e-13);
    }
  }
}

// The closed-form g equals the integral of g' by GSL's adaptive Gauss-Kronrod quadrature (to
// its requested 1e-13), and g^-1 inverts g.
TEST(MaterialMap, AngleIsTheIntegralOfItsRate) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(200);
  for (const MaterialMap& m : Maps()) {
    gsl_function F;
    F.function = [](double phi, void* p) {
      return static_cast<const MaterialMap*>(p)->MaterialAngleRate(phi);
    };
    F.params = const_cast<MaterialMap*>(&m);
    for (double phi : {0.4, 1.3, 2.1, 3.0}) {
      double value, error;
      ASSERT_EQ(gsl_integration_qag(&F, 0.0, phi, 1e-13, 1e-13, 200, GSL_INTEG_GAUSS61, w, &value,
                                    &error),
                0);
      EXPECT_NEAR(m.MaterialAngle(phi), value, 1e-12) << phi;
      EXPECT_NEAR(m.SpectralAngle(m.MaterialAngle(phi)), phi, 1e-12);
    }
  }
  gsl_integration_workspace_free(w);
}

// ClusteredAt puts the densest nodes at the requested material angle, with the node density
// 1/g'(phi_c) = (1 - s m)/(1 - s) of the header (m the mean of the kernel sum).
TEST(MaterialMap, ClustersWhereAsked) {
  const MaterialMap m = MaterialMap::ClusteredAt(2.2, 0.9, 0.3);
  EXPECT_NEAR(m.MaterialAngle(m.center), 2.2, 1e-12);
  const double q = 0.7, c = 1 + (1 - q) * (1 - q) / (1 - 2 * q * std::cos(2 * m.center) + q * q);
  const double mean = 2 * (1 - q) / ((1 + q) * c);
  EXPECT_NEAR(1.0 / m.MaterialAngleRate(m.center), (1 - 0.9 * mean) / (1 - 0.9), 1e-12);
  for (double phi = 0.0; phi <= M_PI; phi += 0.01)
    EXPECT_GE(m.MaterialAngleRate(phi), m.MaterialAngleRate(m.center) - 1e-12) << phi;
  EXPECT_FALSE((MaterialMap{1.0, 1.0, 0.3}).IsValid(nullptr));
  EXPECT_FALSE((MaterialMap{0.5, 1.0, 0.0}).IsValid(nullptr));
  EXPECT_TRUE(MaterialMap{}.IsIdentity());
}

}  // namespace
}  // namespace capfit
