#include "data/fit_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <variant>

#include "tests/temp_dir.h"

namespace capfit {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Values with long binary expansions, so that any loss of digits shows.
Eigen::Matrix2Xd Outline(double rho, int n) {
  Eigen::Matrix2Xd p(2, n);
  for (int i = 0; i < n; ++i) {
    const double t = M_PI * i / (n - 1);
    p(0, i) = rho * std::cos(t) / 3.0;
    p(1, i) = rho * std::sin(t) / 7.0;
  }
  return p;
}

// A steady model with every field set away from its default.
CapsuleSolution SteadyModel() {
  CapsuleSolution s;
  s.status = SolveStatus::kSteady;
  s.message = "steady after 3 remaps";
  s.parameters = {SkalakLaw{1.0 / 3.0}, 0.025 / 3.0, 0.8 + 1e-13, 0.05 / 7.0, 1e-5 / 3.0};
  s.eps = 0.05 / 7.0;
  s.nodes = Outline(0.82, 13);
  s.map = {0.7 / 3.0, 2.9 / 3.0, 0.15 / 7.0};
  s.U = 1.2 / 7.0;
  s.dp = 3.5 / 3.0;
  s.dp_reciprocal = 3.5 / 3.0 + 1e-12;
  s.Lx = 1.64 / 3.0;
  s.Ly = 1.64 / 7.0;
  s.Lfr = 1.5 / 3.0;
  s.Lm = 0.2 / 3.0;
  s.Cf = 1.1 / 3.0;
  s.Cr = -1.0 / 0.82;
  s.T1f = 0.3 / 7.0;
  s.T1r = -0.0;
  s.T1max = 0.9 / 7.0;
  s.lambda1_max = 1.3 / 3.0;
  s.volume_error = 1e-310;  // subnormal
  s.residual = 3e-9 / 7.0;
  s.max_growth_rate = -0.25 / 3.0;
  s.last_shape = {0.05 / 7.0, 0.4 / 3.0, -0.02 / 3.0, 0.1 / 7.0, 40.0 / 3.0, 48, -0.3 / 7.0};
  s.iterations = 17;
  s.operator_evaluations = 23;
  s.continuation_steps = 5;
  s.wall_seconds = 2.5 / 3.0;
  return s;
}

// Two laws: Skalak converged with a 2 x 2 covariance and steady models (one with a clustered
// material map), and neo-Hookean without a steady state, NaN everywhere (and one infinity).
FittedCapsule Sample() {
  FittedCapsule c;
  MeasuredCapsule& m = c.measured;
  m.id = "caps \"1\"/a";
  m.source = "folder\nwith a line break";
  m.size = 0.8 / 3.0;
  m.size_spread = 0.002 / 7.0;
  m.sigma = 0.01 / 3.0;
  m.Ks_over_Gs = 3.0 / 7.0;
  for (int i = 0; i < 2; ++i) {
    MeasuredProfile p;
    p.name = "p" + std::to_string(i) + ".csv";
    p.points = Outline(0.8 + i / 3.0, 9 + i);
    if (i == 0) p.samples = Outline(0.81 / 3.0, 17);  // a full outline's halves; none for a half
    p.eps = i ? kNaN : 0.05 / 3.0;
    p.mu_V = i ? 0.01 / 7.0 : kNaN;
    p.fold_rms = 0.003 / 7.0;
    p.crossing_scale = 0.03 + 1.0 / 3.0;
    m.profiles.push_back(p);
  }
  CapsuleFit& f = c.fit;
  f.id = m.id;
  f.status = FitStatus::kConverged;
  f.message = "2 laws";
  f.size = 0.8 / 3.0;
  f.size_spread = 0.002 / 7.0;
  f.wall_seconds = 12.5 / 3.0;
  f.critical.status = CriticalRouteResult::Status::kEstimated;
  f.critical.message = "eps_c in (0.012, 0.06)";
  f.critical.eps_slug = 0.012;
  f.critical.eps_parachute = 0.06;
  f.critical.alpha_low = 0.01 / 3.0;
  f.critical.alpha_high = std::numeric_limits<double>::quiet_NaN();  // above the table
  f.critical.alphas = Eigen::VectorXd{{0.01, 0.025, 0.05}};
  f.critical.eps_c = Eigen::VectorXd{{0.02 / 3.0, 0.031, 0.07}};
  f.critical.wall_seconds = 4.0 / 3.0;
  f.critical.preset = "fine";
  f.curve.eps = Eigen::VectorXd{{0.02 / 3.0, 0.04 / 3.0}};
  f.curve.Lx = Eigen::VectorXd{{1.7 / 3.0, 1.9 / 7.0}};
  f.curve.Ly = Eigen::VectorXd{{1.6 / 3.0, 1.5 / 7.0}};
  f.curve.Lfr = Eigen::VectorXd{{1.65 / 3.0, 1.8 / 7.0}};
  f.curve.Cr = Eigen::VectorXd{{0.4 / 3.0, -0.2 / 7.0}};
  f.curve.failure = SolveFailure::kFold;
  f.curve.failed_eps = 0.06 / 7.0;
  f.curve.message = "no steady state: fold at eps 0.0086";

  LawFit sk;
  sk.law = FitLaw::kSkalak;
  sk.status = FitStatus::kConverged;
  sk.message = "converged";
  sk.alpha = 0.025 / 3.0;
  sk.alpha_error = 0.004 / 7.0;
  sk.law_parameter = 1.5 / 7.0;
  sk.law_parameter_error = 0.3 / 7.0;
  sk.shear_modulus = 0.1 / 3.0;
  sk.shear_modulus_error = 0.01 / 3.0;
  sk.Ks_over_Gs = 4.0 / 3.0;
  sk.parameter_names = {"alpha", "C"};
  sk.covariance.resize(2, 2);
  sk.covariance << 1.6e-5 / 3.0, 2e-4 / 7.0, 2e-4 / 7.0, 0.09 / 3.0;
  sk.correlation.resize(2, 2);
  sk.correlation << 1, 0.1667 / 3.0, 0.1667 / 3.0, 1;
  sk.cost = 2.0 / 3.0;
  sk.rss = 4e-4 / 7.0;
  sk.rms = 0.02 / 3.0;
  sk.aic = -60.0 / 7.0;
  sk.bic = -58.5 / 7.0;
  sk.points = 19;
  sk.free_parameters = 2;
  sk.evaluations = 42;
  sk.failed_evaluations = 3;
  sk.failure_summary = "2x no steady shape; 1x not converged";
  sk.failures[static_cast<int>(EvaluationFailure::kNoSteadyState)] = 2;
  sk.failures[static_cast<int>(EvaluationFailure::kTimeLimit)] = 1;
  sk.wall_seconds = 8.0 / 3.0;
  for (int i = 0; i < 2; ++i) {
    ProfileFit p;
    p.name = m.profiles[i].name;
    p.eps = 0.05 / 3.0 + i;
    p.eps_error = 0.001 / 7.0;
    p.offset = -0.05 / 3.0;
    p.rms = 0.02 / 7.0;
    p.distances = Eigen::VectorXd::LinSpaced(9 + i, -0.02 / 3.0, 0.02 / 7.0);
    p.model = SteadyModel();
    if (i) p.model.map = MaterialMap{};  // the identity
    sk.profiles.push_back(p);
  }

  LawFit nh;
  nh.law = FitLaw::kNeoHookean;
  nh.status = FitStatus::kNoSteadyState;
  nh.message = "no steady shape at eps 0.05, keeps lengthening";
  nh.aic = -kInf;
  nh.evaluations = 5;
  nh.failed_evaluations = 5;
  nh.edge_failure = EvaluationFailure::kUnstable;  // not the default: the field round-trips
  ProfileFit q;
  q.name = m.profiles[0].name;
  q.offset = kNaN;
  q.model.status = SolveStatus::kNoSteadyState;
  q.model.message = "keeps lengthening";
  q.model.parameters.law = MooneyRivlinLaw{1.0};
  q.model.residual = kInf;
  q.model.Lx = kNaN;
  nh.profiles = {q};
  f.laws = {sk, nh};
  return c;
}

// Exact equality; NaN equals NaN, and -0 differs from +0.
void ExpectSame(double a, double b, const std::string& what) {
  EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b)))
      << what << ": " << a << " vs " << b;
}
template <class M>
void ExpectSame(const Eigen::MatrixBase<M>& a, const Eigen::MatrixBase<M>& b,
                const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      ExpectSame(a(i, j), b(i, j), what + "(" + std::to_string(i) + "," + std::to_string(j) + ")");
}

void ExpectSame(const CapsuleSolution& a, const CapsuleSolution& b, const std::string& w) {
  EXPECT_EQ(a.status, b.status) << w;
  EXPECT_EQ(a.message, b.message) << w;
  const CapsuleParameters &pa = a.parameters, &pb = b.parameters;
  ASSERT_EQ(pa.law.index(), pb.law.index()) << w;
  if (const auto* sk = std::get_if<SkalakLaw>(&pa.law))
    ExpectSame(sk->C, std::get<SkalakLaw>(pb.law).C, w + ".C");
  if (const auto* mr = std::get_if<MooneyRivlinLaw>(&pa.law))
    ExpectSame(mr->psi, std::get<MooneyRivlinLaw>(pb.law).psi, w + ".psi");
  if (const auto* es = std::get_if<EvansSkalakLaw>(&pa.law))
    ExpectSame(es->A, std::get<EvansSkalakLaw>(pb.law).A, w + ".A");
  ExpectSame(pa.alpha, pb.alpha, w + ".parameters.alpha");
  ExpectSame(pa.size, pb.size, w + ".parameters.size");
  ExpectSame(pa.eps, pb.eps, w + ".parameters.eps");
  ExpectSame(pa.bending, pb.bending, w + ".parameters.bending");
  ExpectSame(a.eps, b.eps, w + ".eps");
  ExpectSame(a.nodes, b.nodes, w + ".nodes");
  ExpectSame(a.map.strength, b.map.strength, w + ".map.strength");
  ExpectSame(a.map.center, b.map.center, w + ".map.center");
  ExpectSame(a.map.width, b.map.width, w + ".map.width");
  ExpectSame(a.U, b.U, w + ".U");
  ExpectSame(a.dp, b.dp, w + ".dp");
  ExpectSame(a.dp_reciprocal, b.dp_reciprocal, w + ".dp_reciprocal");
  ExpectSame(a.Lx, b.Lx, w + ".Lx");
  ExpectSame(a.Ly, b.Ly, w + ".Ly");
  ExpectSame(a.Lfr, b.Lfr, w + ".Lfr");
  ExpectSame(a.Lm, b.Lm, w + ".Lm");
  ExpectSame(a.Cf, b.Cf, w + ".Cf");
  ExpectSame(a.Cr, b.Cr, w + ".Cr");
  ExpectSame(a.T1f, b.T1f, w + ".T1f");
  ExpectSame(a.T1r, b.T1r, w + ".T1r");
  ExpectSame(a.T1max, b.T1max, w + ".T1max");
  ExpectSame(a.lambda1_max, b.lambda1_max, w + ".lambda1_max");
  ExpectSame(a.volume_error, b.volume_error, w + ".volume_error");
  ExpectSame(a.residual, b.residual, w + ".residual");
  ExpectSame(a.max_growth_rate, b.max_growth_rate, w + ".max_growth_rate");
  ExpectSame(a.last_shape.eps, b.last_shape.eps, w + ".last_shape.eps");
  ExpectSame(a.last_shape.tail_score, b.last_shape.tail_score, w + ".last_shape.tail_score");
  ExpectSame(a.last_shape.min_T1, b.last_shape.min_T1, w + ".last_shape.min_T1");
  ExpectSame(a.last_shape.min_T2, b.last_shape.min_T2, w + ".last_shape.min_T2");
  ExpectSame(a.last_shape.max_C1, b.last_shape.max_C1, w + ".last_shape.max_C1");
  ExpectSame(a.last_shape.growth_rate, b.last_shape.growth_rate, w + ".last_shape.growth_rate");
  EXPECT_EQ(a.last_shape.intervals, b.last_shape.intervals) << w;
  EXPECT_EQ(a.iterations, b.iterations) << w;
  EXPECT_EQ(a.operator_evaluations, b.operator_evaluations) << w;
  EXPECT_EQ(a.continuation_steps, b.continuation_steps) << w;
  ExpectSame(a.wall_seconds, b.wall_seconds, w + ".wall_seconds");
}

void ExpectSame(const LawFit& a, const LawFit& b, const std::string& w) {
  EXPECT_EQ(a.law, b.law) << w;
  EXPECT_EQ(a.status, b.status) << w;
  EXPECT_EQ(a.message, b.message) << w;
  ExpectSame(a.alpha, b.alpha, w + ".alpha");
  ExpectSame(a.alpha_error, b.alpha_error, w + ".alpha_error");
  ExpectSame(a.law_parameter, b.law_parameter, w + ".law_parameter");
  ExpectSame(a.law_parameter_error, b.law_parameter_error, w + ".law_parameter_error");
  ExpectSame(a.shear_modulus, b.shear_modulus, w + ".shear_modulus");
  ExpectSame(a.shear_modulus_error, b.shear_modulus_error, w + ".shear_modulus_error");
  ExpectSame(a.Ks_over_Gs, b.Ks_over_Gs, w + ".Ks_over_Gs");
  EXPECT_EQ(a.parameter_names, b.parameter_names) << w;
  ExpectSame(a.covariance, b.covariance, w + ".covariance");
  ExpectSame(a.correlation, b.correlation, w + ".correlation");
  ASSERT_EQ(a.profiles.size(), b.profiles.size()) << w;
  for (std::size_t i = 0; i < a.profiles.size(); ++i) {
    const ProfileFit &pa = a.profiles[i], &pb = b.profiles[i];
    const std::string wp = w + ".profiles[" + std::to_string(i) + "]";
    EXPECT_EQ(pa.name, pb.name) << wp;
    ExpectSame(pa.eps, pb.eps, wp + ".eps");
    ExpectSame(pa.eps_error, pb.eps_error, wp + ".eps_error");
    ExpectSame(pa.offset, pb.offset, wp + ".offset");
    ExpectSame(pa.rms, pb.rms, wp + ".rms");
    ExpectSame(pa.distances, pb.distances, wp + ".distances");
    ExpectSame(pa.model, pb.model, wp + ".model");
  }
  ExpectSame(a.cost, b.cost, w + ".cost");
  ExpectSame(a.rss, b.rss, w + ".rss");
  ExpectSame(a.rms, b.rms, w + ".rms");
  ExpectSame(a.aic, b.aic, w + ".aic");
  ExpectSame(a.bic, b.bic, w + ".bic");
  EXPECT_EQ(a.points, b.points) << w;
  EXPECT_EQ(a.free_parameters, b.free_parameters) << w;
  EXPECT_EQ(a.evaluations, b.evaluations) << w;
  EXPECT_EQ(a.failed_evaluations, b.failed_evaluations) << w;
  EXPECT_EQ(a.failure_summary, b.failure_summary) << w;
  EXPECT_EQ(a.edge_failure, b.edge_failure) << w;
  EXPECT_EQ(a.failures, b.failures) << w;
  ExpectSame(a.wall_seconds, b.wall_seconds, w + ".wall_seconds");
}

void ExpectSame(const FittedCapsule& a, const FittedCapsule& b) {
  const MeasuredCapsule &ma = a.measured, &mb = b.measured;
  EXPECT_EQ(ma.id, mb.id);
  EXPECT_EQ(ma.source, mb.source);
  ASSERT_EQ(ma.profiles.size(), mb.profiles.size());
  for (std::size_t i = 0; i < ma.profiles.size(); ++i) {
    const MeasuredProfile &pa = ma.profiles[i], &pb = mb.profiles[i];
    const std::string w = "measured.profiles[" + std::to_string(i) + "]";
    EXPECT_EQ(pa.name, pb.name) << w;
    ExpectSame(pa.points, pb.points, w + ".points");
    ExpectSame(pa.samples, pb.samples, w + ".samples");
    ExpectSame(pa.eps, pb.eps, w + ".eps");
    ExpectSame(pa.mu_V, pb.mu_V, w + ".mu_V");
    ExpectSame(pa.fold_rms, pb.fold_rms, w + ".fold_rms");
    ExpectSame(pa.crossing_scale, pb.crossing_scale, w + ".crossing_scale");
  }
  ExpectSame(ma.size, mb.size, "measured.size");
  ExpectSame(ma.size_spread, mb.size_spread, "measured.size_spread");
  ExpectSame(ma.sigma, mb.sigma, "measured.sigma");
  ExpectSame(ma.Ks_over_Gs, mb.Ks_over_Gs, "measured.Ks_over_Gs");
  const CapsuleFit &fa = a.fit, &fb = b.fit;
  EXPECT_EQ(fa.id, fb.id);
  EXPECT_EQ(fa.status, fb.status);
  EXPECT_EQ(fa.message, fb.message);
  ExpectSame(fa.size, fb.size, "fit.size");
  ExpectSame(fa.size_spread, fb.size_spread, "fit.size_spread");
  ExpectSame(fa.wall_seconds, fb.wall_seconds, "fit.wall_seconds");
  const CriticalRouteResult &ca = fa.critical, &cb = fb.critical;
  EXPECT_EQ(ca.status, cb.status);
  EXPECT_EQ(ca.message, cb.message);
  ExpectSame(ca.eps_slug, cb.eps_slug, "critical.eps_slug");
  ExpectSame(ca.eps_parachute, cb.eps_parachute, "critical.eps_parachute");
  ExpectSame(ca.alpha_low, cb.alpha_low, "critical.alpha_low");
  ExpectSame(ca.alpha_high, cb.alpha_high, "critical.alpha_high");
  EXPECT_EQ(ca.alphas, cb.alphas);
  EXPECT_EQ(ca.eps_c, cb.eps_c);
  ExpectSame(ca.wall_seconds, cb.wall_seconds, "critical.wall_seconds");
  EXPECT_EQ(ca.preset, cb.preset);
  const ModelCurve &va = fa.curve, &vb = fb.curve;
  EXPECT_EQ(va.eps, vb.eps);
  EXPECT_EQ(va.Lx, vb.Lx);
  EXPECT_EQ(va.Ly, vb.Ly);
  EXPECT_EQ(va.Lfr, vb.Lfr);
  EXPECT_EQ(va.Cr, vb.Cr);
  EXPECT_EQ(va.failure, vb.failure);
  ExpectSame(va.failed_eps, vb.failed_eps, "curve.failed_eps");
  EXPECT_EQ(va.message, vb.message);
  ASSERT_EQ(fa.laws.size(), fb.laws.size());
  for (std::size_t k = 0; k < fa.laws.size(); ++k)
    ExpectSame(fa.laws[k], fb.laws[k], "fit.laws[" + std::to_string(k) + "]");
}


std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(FitState, RoundTripsThroughJsonText) {
  const FittedCapsule c = Sample();
  const std::string text = FitStateJson(c, "sha256:abc").dump();
  const nlohmann::json j = nlohmann::json::parse(text);  // valid JSON: no NaN reached it
  EXPECT_EQ(j["format_version"], kFitStateVersion);
  EXPECT_TRUE(j["fit"]["laws"][1]["alpha"].is_null());
  EXPECT_EQ(j["fit"]["laws"][1]["aic"], "-inf");
  FittedCapsule back;
  std::string fingerprint, error;
  ASSERT_TRUE(ParseFitState(j, &back, &fingerprint, &error)) << error;
  EXPECT_EQ(fingerprint, "sha256:abc");
  ExpectSame(c, back);
}

TEST(FitState, RoundTripsThroughAFile) {
  const FittedCapsule c = Sample();
  const ScopedTempDir dir("capfit_fit_state");
  const std::string path = dir / "caps.json";
  std::string error;
  ASSERT_TRUE(WriteFitState(path, c, "fp-1", &error)) << error;
  FittedCapsule back;
  std::string fingerprint;
  ASSERT_TRUE(ReadFitState(path, &back, &fingerprint, &error)) << error;
  EXPECT_EQ(fingerprint, "fp-1");
  ExpectSame(c, back);
}

TEST(FitState, TruncatedFileIsAnErrorNamingIt) {
  const ScopedTempDir dir("capfit_fit_state");
  const std::string path = dir / "caps.json";
  std::string error;
  ASSERT_TRUE(WriteFitState(path, Sample(), "fp", &error)) << error;
  const std::string text = ReadText(path);
  WriteText(path, text.substr(0, text.size() / 2));
  FittedCapsule back;
  std::string fingerprint = "unchanged";
  EXPECT_FALSE(ReadFitState(path, &back, &fingerprint, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_EQ(fingerprint, "unchanged");
  EXPECT_TRUE(back.fit.laws.empty());
  WriteText(path, "");
  EXPECT_FALSE(ReadFitState(path, &back, &fingerprint, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_FALSE(ReadFitState(path + ".missing", &back, &fingerprint, &error));
  EXPECT_NE(error.find(path + ".missing"), std::string::npos) << error;
}

TEST(FitState, OtherVersionIsAnErrorNamingTheFile) {
  const ScopedTempDir dir("capfit_fit_state");
  const std::string path = dir / "caps.json";
  nlohmann::json j = FitStateJson(Sample(), "fp");
  j["format_version"] = kFitStateVersion + 1;
  WriteText(path, j.dump());
  FittedCapsule back;
  std::string error;
  EXPECT_FALSE(ReadFitState(path, &back, nullptr, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("version"), std::string::npos) << error;
}

// Ill-typed or missing fields and unknown names are errors, never exceptions.
TEST(FitState, MalformedFieldsAreErrors) {
  const nlohmann::json good = FitStateJson(Sample(), "fp");
  auto expect_error = [](const nlohmann::json& j, const std::string& what) {
    FittedCapsule back;
    std::string error;
    EXPECT_FALSE(ParseFitState(j, &back, nullptr, &error)) << what;
    EXPECT_FALSE(error.empty()) << what;
  };
  nlohmann::json j = good;
  j["fit"]["laws"][0]["status"] = "bogus";
  expect_error(j, "unknown status");
  j = good;
  j["fit"]["laws"][0]["profiles"][0]["model"]["parameters"]["law"] = "nh";  // psi != 1
  expect_error(j, "law name against its parameter");
  j = good;
  j["fit"]["laws"][0]["profiles"][0]["model"]["nodes"].erase(1);
  expect_error(j, "nodes with one row");
  j = good;
  j["fit"]["laws"][0]["covariance"][1].erase(0);
  expect_error(j, "ragged covariance");
  j = good;
  j["measured"]["sigma"] = "small";
  expect_error(j, "string for a number");
  j = good;
  j["fit"].erase("wall_seconds");
  expect_error(j, "missing field");
  expect_error(nlohmann::json::array(), "not an object");
}

}  // namespace
}  // namespace capfit
