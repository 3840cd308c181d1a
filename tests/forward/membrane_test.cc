// Membrane kinematics, tensions, moments and load (membrane.h, paper eqs 2.7-2.18).
#include "forward/membrane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "forward/membrane_boundary.h"
#include "forward/validation.h"

namespace capfit {
namespace {

std::vector<MembraneLaw> Laws() {
  return {SkalakLaw{1.0}, SkalakLaw{10.0}, MooneyRivlinLaw{0.0}, MooneyRivlinLaw{1.0},
          EvansSkalakLaw{1.0}, EvansSkalakLaw{3.0}};
}

// Inflated sphere of radius a, pre-inflation alpha (a0 = a/(1 + alpha)): in equilibrium with the
// uniform overpressure 2 T0/a, so Delta f . n = -2 T0/a and Delta f . tau = 0 at every node,
// poles included; isotropic inflation leaves no bending moment (section 2.2.4).
TEST(Membrane, InflatedSphereIsInEquilibrium) {
  for (int n : {16, 64, 512}) {
    const MeridianSpectral sp(n);
    for (double alpha : {0.0, 0.03, 0.1}) {
      const double a = 0.8;
      const Eigen::Matrix2Xd X = SphereNodes(a, sp);
      for (const MembraneLaw& law : Laws()) {
        const MembraneModel model{law, a / (1 + alpha), 1e-5};
        MembraneState s;
        std::string error;
        ASSERT_TRUE(ComputeMembraneState(X, model, sp, &s, &error)) << error;
        const double T0 = IsotropicTension(law, alpha);
        const double scale = std::max(std::abs(2 * T0 / a), 1.0 / a);
        for (int i = 0; i <= n; ++i) {
          EXPECT_NEAR(s.load_normal[i], -2 * T0 / a, 1e-8 * scale) << "node " << i << " N " << n;
          EXPECT_NEAR(s.load_tangential[i], 0.0, 1e-8 * scale) << "node " << i << " N " << n;
          EXPECT_NEAR(s.m1[i], 0.0, 1e-15);
          EXPECT_NEAR(s.m2[i], 0.0, 1e-15);
          EXPECT_NEAR(s.C1[i], 1 / a, 1e-9 / a);
          EXPECT_NEAR(s.C2[i], 1 / a, 1e-9 / a);
        }
      }
    }
  }
}

// Affine stretch of the unstressed sphere, X = a0 (s1 cos t, s2 sin t): a spheroid whose
// stretches are l1 = sqrt(s1^2 sin^2 t + s2^2 cos^2 t), l2 = s2 and curvatures
// C1 = s1 s2/(a0 W^3), C2 = s1/(a0 s2 W) with W = l1; tensions then follow from the law.
// With clustered material nodes (material_map.h, densest 1/g' = 6 at theta = 2.2) the same closed
// forms hold at the nodes' material angles; x(phi) = a0 s1 cos g(phi) then carries the map's
// modes, which decay as 0.7^k, so N = 128 is used.
void CheckAffineStretch(const MeridianSpectral& sp, double tol1, double tol2) {
  const double a0 = 0.9;
  const int n = sp.intervals();
  for (auto [s1, s2] : {std::pair{1.3, 0.9}, {0.85, 1.1}}) {
    Eigen::Matrix2Xd X(2, n + 1);
    for (int i = 0; i <= n; ++i) {
      const double t = sp.material_angle()[i];
      X.col(i) = a0 * Eigen::Vector2d(s1 * std::cos(t), s2 * std::sin(t));
    }
    X(1, 0) = X(1, n) = 0.0;
    for (const MembraneLaw& law : Laws()) {
      MembraneState s;
      std::string error;
      ASSERT_TRUE(ComputeMembraneState(X, {law, a0, 0.0}, sp, &s, &error)) << error;
      for (int i = 0; i <= n; ++i) {
        const double t = sp.material_angle()[i];
        const double W =
            std::sqrt(s1 * s1 * std::sin(t) * std::sin(t) + s2 * s2 * std::cos(t) * std::cos(t));
        EXPECT_NEAR(s.lambda1[i], W, 1e-12 * tol1);
        EXPECT_NEAR(s.lambda2[i], s2, 1e-12 * tol1);
        EXPECT_NEAR(s.C1[i], s1 * s2 / (a0 * W * W * W), 1e-10 * tol2);
        EXPECT_NEAR(s.C2[i], s1 / (a0 * s2 * W), 1e-10 * tol2);
        const PrincipalTensions T = Tensions(law, W, s2);
        EXPECT_NEAR(s.T1[i], T.T1, 1e-10 * tol1 * (1 + std::abs(T.T1)));
        EXPECT_NEAR(s.T2[i], T.T2, 1e-10 * tol1 * (1 + std::abs(T.T2)));
      }
    }
  }
}

TEST(Membrane, AffineStretchClosedForms) { CheckAffineStretch(MeridianSpectral(48), 1.0, 1.0); }

// Round-off of the k-th spectral derivative grows as (N/g')^k: (128/48 x 6)^k = 16 for the
// stretches and tensions, 250 for the curvatures (measured: 1.4e-11 in lambda1, 3.8e-9 in C1).
TEST(Membrane, AffineStretchClosedFormsOnClusteredNodes) {
  CheckAffineStretch(MeridianSpectral(128, MaterialMap::ClusteredAt(2.2, 0.9, 0.3)), 16.0, 250.0);
}

// Reference states of scripts/reference/membrane_reference.py (40-digit mpmath, independent
// differentiation) for a prolate and an oblate spheroid and a concave-rear (parachute) shape,
// four laws, B = 0 and 0.01, at theta_j = pi j/16 including both poles.
struct Reference {
  std::string shape, law, param;
  double bending;
  int j;
  double v[10];  // lambda1 lambda2 C1 C2 T1 T2 m1 m2 load_t load_n
};

std::vector<Reference> ReadReference() {
  std::ifstream in(std::string(CAPFIT_TEST_DATA_DIR) + "/membrane_reference.csv");
  std::vector<Reference> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("shape", 0) == 0) continue;
    std::stringstream ss(line);
    Reference r;
    std::string field;
    std::getline(ss, r.shape, ',');
    std::getline(ss, r.law, ',');
    std::getline(ss, r.param, ',');
    std::getline(ss, field, ',');
    r.bending = std::stod(field);
    std::getline(ss, field, ',');
    r.j = std::stoi(field);
    for (double& v : r.v) {
      std::getline(ss, field, ',');
      v = std::stod(field);
    }
    rows.push_back(r);
  }
  return rows;
}

Eigen::Matrix2Xd ShapeNodes(const std::string& shape, const MeridianSpectral& sp) {
  Eigen::Matrix2Xd X(2, sp.intervals() + 1);
  for (int i = 0; i <= sp.intervals(); ++i) {
    const double t = sp.theta()[i];
    if (shape == "prolate") X.col(i) = Eigen::Vector2d(1.2 * std::cos(t), 0.85 * std::sin(t));
    if (shape == "oblate") X.col(i) = Eigen::Vector2d(0.8 * std::cos(t), 1.05 * std::sin(t));
  }
  if (shape == "concave") return ConcaveRearNodes(sp);
  X(1, 0) = X(1, sp.intervals()) = 0.0;
  return X;
}

MembraneLaw LawNamed(const std::string& name, double p) {
  LawFamily family = LawFamily::kSkalak;
  EXPECT_TRUE(ParseLawFamily(name, &family)) << name;
  return MakeLaw(family, p);
}

// Largest error, per quantity group, over all reference rows at resolution n.
struct Errors {
  double geometry = 0, tension = 0, moment = 0, load = 0;
};
Errors ReferenceErrors(int n, const std::vector<Reference>& ref, bool bending) {
  const MeridianSpectral sp(n);
  Errors e;
  for (const Reference& r : ref) {
    if ((r.bending > 0) != bending) continue;
    const double a0 = r.shape == "concave" ? 0.8 : 0.9;
    MembraneState s;
    std::string error;
    EXPECT_TRUE(ComputeMembraneState(ShapeNodes(r.shape, sp),
                                     {LawNamed(r.law, std::stod(r.param)), a0, r.bending}, sp, &s,
                                     &error)) << error;
    const int i = r.j * n / 16;
    const double got[10] = {s.lambda1[i], s.lambda2[i], s.C1[i], s.C2[i], s.T1[i], s.T2[i],
                            s.m1[i], s.m2[i], s.load_tangential[i], s.load_normal[i]};
    for (int k = 0; k < 10; ++k) {
      const double err = std::abs(got[k] - r.v[k]) / (1.0 + std::abs(r.v[k]));
      double& slot = k < 4 ? e.geometry : k < 6 ? e.tension : k < 8 ? e.moment : e.load;
      slot = std::max(slot, err);
    }
  }
  return e;
}

// Spectral convergence of every quantity with the number of nodes, and agreement with the
// reference to near round-off at N = 128. Measured load errors (relative to 1 + |value|) for
// N = 16, 32, 64, 128: 1.7e-1, 2.4e-3, 3.3e-7, 5.2e-12 with B = 0 and 1.6e-1, 4.0e-3, 1.2e-6,
// 4.7e-12 with B = 0.01; geometry and tensions are exact to 2e-15 here because these shapes are
// low trigonometric polynomials. Asserted: a drop of at least 50x from N = 32 to 64 (an order
// above 5.6) and floors of 1e-9 (1e-7 with bending) at N = 128.
TEST(Membrane, ConvergesToReferenceStates) {
  const std::vector<Reference> ref = ReadReference();
  ASSERT_EQ(ref.size(), 408u);
  for (bool bending : {false, true}) {
    std::map<int, Errors> e;
    for (int n : {16, 32, 64, 128}) e[n] = ReferenceErrors(n, ref, bending);
    for (int n : {16, 32, 64, 128})
      std::printf("N = %3d bending %d: geometry %.1e tension %.1e moment %.1e load %.1e\n", n,
                  bending, e[n].geometry, e[n].tension, e[n].moment, e[n].load);
    EXPECT_GT(e[32].load / e[64].load, 50.0);
    EXPECT_LT(e[128].geometry, 1e-11);
    EXPECT_LT(e[128].tension, 1e-11);
    EXPECT_LT(e[128].load, bending ? 1e-7 : 1e-9);
  }
}

// Every node count from 16 to 512 gives finite states, poles included, on a parachute shape with
// bending.
TEST(Membrane, FiniteForAllNodeCounts) {
  for (int n : {16, 24, 100, 256, 512}) {
    const MeridianSpectral sp(n);
    MembraneState s;
    std::string error;
    ASSERT_TRUE(ComputeMembraneState(ShapeNodes("concave", sp), {SkalakLaw{1.0}, 0.8, 1e-5}, sp,
                                     &s, &error)) << error;
    EXPECT_TRUE(s.load.allFinite());
    EXPECT_LT(s.C1[n], 0.0);  // concave rear
    EXPECT_GT(s.C1[0], 0.0);
  }
}

TEST(Membrane, DegenerateInputIsAnError) {
  const MeridianSpectral sp(16);
  const MembraneModel model{SkalakLaw{1.0}, 0.8, 0.0};
  MembraneState s;
  std::string error;
  Eigen::Matrix2Xd X = SphereNodes(0.8, sp);
  X.col(5) = X.col(4);
  EXPECT_FALSE(ComputeMembraneState(X, model, sp, &s, &error));
  EXPECT_NE(error.find("node 4"), std::string::npos) << error;
  X = SphereNodes(0.8, sp);
  X(1, 7) = -0.1;
  EXPECT_FALSE(ComputeMembraneState(X, model, sp, &s, &error));
  EXPECT_NE(error.find("node 7"), std::string::npos) << error;
  X = SphereNodes(0.8, sp);
  X(1, 16) = 0.05;
  EXPECT_FALSE(ComputeMembraneState(X, model, sp, &s, &error));
  EXPECT_NE(error.find("axis"), std::string::npos) << error;
  X = SphereNodes(0.8, sp);
  X(0, 3) = std::nan("");
  MembraneFailure kind = MembraneFailure::kNone;
  EXPECT_FALSE(ComputeMembraneState(X, model, sp, &s, &error, &kind));
  EXPECT_NE(error.find("finite"), std::string::npos) << error;
  EXPECT_EQ(kind, MembraneFailure::kNonFinite);
  X = SphereNodes(0.8, sp);
  X.col(5) = X.col(4);
  EXPECT_FALSE(ComputeMembraneState(X, model, sp, &s, &error, &kind));
  EXPECT_EQ(kind, MembraneFailure::kDegenerate);
  EXPECT_TRUE(ComputeMembraneState(SphereNodes(0.8, sp), model, sp, &s, &error, &kind));
  EXPECT_EQ(kind, MembraneFailure::kNone);
  EXPECT_FALSE(ComputeMembraneState(SphereNodes(0.8, MeridianSpectral(8)), model, sp, &s, &error));
  EXPECT_FALSE(ComputeMembraneState(SphereNodes(0.8, sp), {MooneyRivlinLaw{2.0}, 0.8, 0.0}, sp,
                                    &s, &error));
}

}  // namespace
}  // namespace capfit

namespace capfit {
namespace {

// Strain energies per unstressed area (G_s = 1) whose tensions are the laws of membrane_law.h,
// T1 = (1/lambda2) dw/dlambda1: Skalak et al. (1973), w = (I1^2 + 2 I1 - 2 I2 + C I2^2)/4 with
// I1 = l1^2 + l2^2 - 2, I2 = l1^2 l2^2 - 1; neo-Hookean, w = (l1^2 + l2^2 + 1/(l1 l2)^2 - 3)/2.
double SkalakEnergy(double l1, double l2, double C) {
  const double I1 = l1 * l1 + l2 * l2 - 2, I2 = l1 * l1 * l2 * l2 - 1;
  return 0.25 * (I1 * I1 + 2 * I1 - 2 * I2 + C * I2 * I2);
}
double NeoHookeanEnergy(double l1, double l2) {
  return 0.5 * (l1 * l1 + l2 * l2 + 1.0 / (l1 * l1 * l2 * l2) - 3.0);
}

// Virtual work, a check of the load independent of the equilibrium equations (2.15)-(2.16) and
// their signs: for any displacement dX, int Delta f . dX dA = -dW/dh (W the elastic energy of the
// deformed membrane, dA the deformed area), here on the parachute shape with B = 0.
TEST(Membrane, LoadIsTheVariationOfTheElasticEnergy) {
  const int n = 64;
  const MeridianSpectral sp(n);
  const double a0 = 0.8;
  const Eigen::Matrix2Xd X = ConcaveRearNodes(sp);
  auto displacement = [](double t) {
    return Eigen::Vector2d(0.01 * std::cos(3 * t) + 0.004 * std::cos(t),
                           0.01 * std::sin(2 * t) + 0.003 * std::sin(t));
  };
  Eigen::Matrix2Xd dX(2, n + 1);
  for (int i = 0; i <= n; ++i) dX.col(i) = displacement(sp.theta()[i]);
  dX(1, 0) = dX(1, n) = 0.0;
  for (bool skalak : {true, false}) {
    const MembraneLaw law = skalak ? MembraneLaw(SkalakLaw{1.0}) : MembraneLaw(MooneyRivlinLaw{1.0});
    auto energy = [&](const Eigen::Matrix2Xd& Y) {
      double W = 0.0;
      MembraneBoundary(Y, sp).ForEachQuadraturePoint([&](double t, const CurvePoint& p, double w) {
        const double l1 = p.dx.norm() / a0, l2 = p.x.y() / (a0 * std::sin(t));
        const double e = skalak ? SkalakEnergy(l1, l2, 1.0) : NeoHookeanEnergy(l1, l2);
        W += e * 2 * M_PI * a0 * a0 * std::sin(t) * w;
      });
      return W;
    };
    const double step = 1e-5;
    const double dW = (energy(X + step * dX) - energy(X - step * dX)) / (2 * step);
    MembraneState s;
    ASSERT_TRUE(ComputeMembraneState(X, {law, a0, 0.0}, sp, &s, nullptr));
    const MembraneBoundary m(X, sp);
    std::vector<double> even(n + 1), odd(n + 1);
    double work = 0.0;
    m.ForEachQuadraturePoint([&](double t, const CurvePoint& p, double w) {
      m.Cardinal(t, even.data(), odd.data());
      double fx = 0, fr = 0;
      for (int j = 0; j <= n; ++j) {
        fx += even[j] * s.load(0, j);
        fr += odd[j] * s.load(1, j);
      }
      work += displacement(t).dot(Eigen::Vector2d(fx, fr)) * 2 * M_PI * p.x.y() * p.dx.norm() * w;
    });
    EXPECT_NEAR(work, -dW, 1e-8 * std::abs(dW)) << (skalak ? "Skalak" : "neo-Hookean");
  }
}

}  // namespace
}  // namespace capfit
