#include "data/fit_io.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <regex>
#include <sstream>

#include "data/fit_outputs.h"
#include "data/fit_report.h"
#include "data/units.h"
#include "data/version.h"
#include "inverse/atlas.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Half circle of radius rho centred at x = 0, front pole (x = rho) first.
Eigen::Matrix2Xd HalfCircle(double rho, int n) {
  Eigen::Matrix2Xd p(2, n);
  for (int i = 0; i < n; ++i) {
    const double t = M_PI * i / (n - 1);
    p(0, i) = rho * std::cos(t);
    p(1, i) = rho * std::sin(t);
  }
  return p;
}

// One capsule with one profile: a measured circle of radius 0.8, a converged Skalak fit whose
// model is a circle of radius 0.82 shifted by 0.05, and a neo-Hookean law without a steady state
// (all NaN). The id and the messages carry HTML and CSV specials.
FittedCapsule Sample() {
  FittedCapsule c;
  c.measured.id = "a<b&\"c\"";
  c.measured.source = "synthetic, by hand";
  c.measured.sigma = 0.01;
  MeasuredProfile m;
  m.name = "p1.csv";
  m.points = HalfCircle(0.8, 9);
  m.eps = 0.05;
  c.measured.profiles = {m};
  CapsuleFit& f = c.fit;
  f.id = c.measured.id;
  f.status = FitStatus::kConverged;
  f.size = 0.8;
  f.size_spread = 0.002;
  LawFit sk;
  sk.law = FitLaw::kSkalak;
  sk.status = FitStatus::kConverged;
  sk.alpha = 0.025;
  sk.alpha_error = 0.004;
  sk.law_parameter = 1.5;
  sk.law_parameter_error = 0.3;
  sk.Ks_over_Gs = 4.0;
  sk.parameter_names = {"alpha", "C"};
  sk.covariance.resize(2, 2);
  sk.covariance << 1.6e-5, 2e-4, 2e-4, 0.09;
  sk.correlation.resize(2, 2);
  sk.correlation << 1, 0.1667, 0.1667, 1;
  sk.cost = 2.0;
  sk.rss = 4e-4;
  sk.rms = 0.02;
  sk.aic = -60.0;
  sk.bic = -58.5;
  sk.points = 9;
  sk.free_parameters = 2;
  sk.evaluations = 42;
  sk.failed_evaluations = 3;
  sk.failures[static_cast<int>(EvaluationFailure::kUnderResolved)] = 2;
  sk.failures[static_cast<int>(EvaluationFailure::kTimeLimit)] = 1;
  ProfileFit p;
  p.name = m.name;
  p.eps = 0.05;
  p.offset = 0.05;
  p.rms = 0.02;
  p.distances = Eigen::VectorXd::Constant(9, 0.02);
  p.model.status = SolveStatus::kSteady;
  p.model.nodes = HalfCircle(0.82, 13);
  p.model.Lx = 1.64;
  p.model.Ly = 1.64;
  p.model.Lfr = 1.64;
  p.model.Cr = 1 / 0.82;
  p.model.U = 1.2;
  p.model.dp = 3.5;
  sk.profiles = {p};
  LawFit nh;
  nh.law = FitLaw::kNeoHookean;
  nh.status = FitStatus::kNoSteadyState;
  nh.message = "no steady shape at eps 0.05, keeps lengthening";
  ProfileFit q;
  q.name = m.name;
  q.eps = 0.05;
  q.model.status = SolveStatus::kNoSteadyState;
  nh.profiles = {q};
  nh.evaluations = 5;
  nh.failed_evaluations = 5;
  f.laws = {sk, nh};
  return c;
}


std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The JSON text parses (NaN must not reach it: JSON has no NaN), keeps the values and the ranking,
// states units and version, and writes null for every NaN of the failed law.
TEST(FitIo, JsonParsesWithValuesAndNullForNaN) {
  FitOptions options;
  options.laws = {FitLaw::kSkalak, FitLaw::kNeoHookean};
  const std::string text = FitResultsJson({Sample()}, options).dump(2);
  const nlohmann::json j = nlohmann::json::parse(text);  // throws on invalid JSON
  EXPECT_EQ(j["tool"], "capfit");
  EXPECT_EQ(j["version"], ToolVersion());
  EXPECT_EQ(j["units"], kUnitsNote);
  EXPECT_EQ(j["options"]["laws"], nlohmann::json({"sk", "nh"}));
  EXPECT_EQ(j["options"]["backend"], "ceres");
  const nlohmann::json& c = j["capsules"][0];
  EXPECT_EQ(c["id"], "a<b&\"c\"");
  EXPECT_DOUBLE_EQ(c["size"].get<double>(), 0.8);
  const nlohmann::json& sk = c["laws"][0];
  EXPECT_EQ(sk["rank"], 1);
  EXPECT_EQ(sk["law"], "sk");
  EXPECT_EQ(sk["law_parameter_name"], "C");
  EXPECT_DOUBLE_EQ(sk["alpha"].get<double>(), 0.025);
  EXPECT_DOUBLE_EQ(sk["law_parameter_error"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(sk["delta_aic"].get<double>(), 0.0);
  EXPECT_TRUE(sk["G_s"].is_null());  // eps given per profile: no G_s
  EXPECT_DOUBLE_EQ(sk["covariance"][1][1].get<double>(), 0.09);
  EXPECT_EQ(sk["parameter_names"], nlohmann::json({"alpha", "C"}));
  // Failed evaluations by reason: every reason named, the counts as set.
  EXPECT_EQ(sk["failures"].size(), static_cast<std::size_t>(kEvaluationFailureKinds));
  EXPECT_EQ(sk["failures"]["under_resolved"], 2);
  EXPECT_EQ(sk["failures"]["time_limit"], 1);
  EXPECT_EQ(sk["failures"]["no_steady_state"], 0);
  EXPECT_EQ(FailureCountsText(Sample().fit.laws[0].failures), "2 under_resolved, 1 time_limit");
  EXPECT_DOUBLE_EQ(sk["profiles"][0]["offset"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(sk["profiles"][0]["model"]["Cr"].get<double>(), 1 / 0.82);
  const nlohmann::json& nh = c["laws"][1];
  EXPECT_EQ(nh["status"], "no_steady_state");
  EXPECT_EQ(nh["law_parameter_name"], "");
  for (const char* key : {"alpha", "alpha_error", "law_parameter", "rms", "aic", "delta_aic"})
    EXPECT_TRUE(nh[key].is_null()) << key;
  EXPECT_TRUE(nh["profiles"][0]["model"].is_null());  // no steady model, no descriptors
  EXPECT_EQ(nh["covariance"], nlohmann::json::array());
}

// A law at the solver's edge (fit_minimum.h) is written with its status and typed reason, and its
// dAIC is taken from the best converged law, even where its own AIC, an upper bound, is lower.
TEST(FitIo, SolverEdgeLawHasItsReasonAndTheConvergedReference) {
  FittedCapsule c = Sample();
  LawFit mr;
  mr.law = FitLaw::kMooneyRivlin;
  mr.status = FitStatus::kSolverEdge;
  mr.edge_failure = EvaluationFailure::kUnderResolved;
  mr.aic = c.fit.laws[0].aic - 5.0;
  c.fit.laws.insert(c.fit.laws.begin() + 1, mr);
  FitOptions options;
  const nlohmann::json j = FitResultsJson({c}, options)["capsules"][0]["laws"];
  EXPECT_EQ(j[0]["status"], "converged");
  EXPECT_FALSE(j[0].contains("edge_failure"));
  EXPECT_EQ(j[1]["status"], "solver_edge");
  EXPECT_EQ(j[1]["edge_failure"], "under_resolved");
  EXPECT_DOUBLE_EQ(j[1]["delta_aic"].get<double>(), -5.0);
  EXPECT_DOUBLE_EQ(j[0]["delta_aic"].get<double>(), 0.0);
}

// The CSV has its '#' lines with the units, the column header, one row per law in rank order, an
// id with quotes quoted and its quotes doubled (RFC 4180), and empty fields for NaN.
TEST(FitIo, CsvHasHeaderOneRowPerLawAndQuoting) {
  const std::vector<std::string> lines = Lines(FitResultsCsv({Sample()}));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0].rfind("# capfit ", 0), 0u);
  EXPECT_NE(lines[1].find(kUnitsNote), std::string::npos);
  EXPECT_EQ(lines[2].rfind("capsule,rank,law,status,alpha,alpha_err,law_param_name,law_param,"
                           "law_param_err,Gs,Gs_err,Ks_over_Gs,rms,aic,bic,delta_aic,points,"
                           "evaluations,failed_evaluations",
                           0),
            0u);
  EXPECT_EQ(lines[3],
            "\"a<b&\"\"c\"\"\",1,sk,converged,0.025,0.004,C,1.5,0.3,,,4,0.02,-60,-58.5,"
            "0,9,42,3,");
  // The message has a comma: quoted.
  EXPECT_EQ(lines[4],
            "\"a<b&\"\"c\"\"\",2,nh,no_steady_state,,,,,,,,,,,,,0,5,5,"
            "\"no steady shape at eps 0.05, keeps lengthening\"");
}

std::string ReadString(const H5::H5Object& obj, const std::string& name) {
  H5::Attribute a = obj.openAttribute(name);
  EXPECT_EQ(a.getStrType().getCset(), H5T_CSET_UTF8) << name;  // h5py reads str, not bytes
  EXPECT_TRUE(a.getStrType().isVariableStr()) << name;
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}

double ReadDouble(const H5::H5Object& obj, const std::string& name) {
  double v = kNaN;
  obj.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}

// Reads a 2-d dataset; dims returned through rows/cols.
std::vector<double> ReadMatrix(const H5::DataSet& d, hsize_t* rows, hsize_t* cols) {
  hsize_t dims[2] = {0, 0};
  EXPECT_EQ(d.getSpace().getSimpleExtentNdims(), 2);
  d.getSpace().getSimpleExtentDims(dims);
  *rows = dims[0];
  *cols = dims[1];
  std::vector<double> v(dims[0] * dims[1]);
  if (!v.empty()) d.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

// The HDF5 file reads back with the documented layout: UTF-8 string attributes at the root and
// the capsule (its id with '<' and quotes intact), measured and model profiles as n x 2 (x, r)
// rows, the law attributes with NaN kept as NaN, the covariance k x k, and no model for the law
// without a steady state.
TEST(FitIo, Hdf5ReadsBack) {
  const ScopedTempDir temp("capfit_fit_io");
  const std::string dir = temp.path();
  std::string error;
  const FittedCapsule c = Sample();
  FitOptions options;
  for (const char* source : {"sk.h5", "es.h5"}) {
    auto atlas = std::make_shared<Atlas>();
    atlas->source = source;
    options.atlases.push_back(atlas);
  }
  ASSERT_TRUE(WriteFitResultsHdf5(dir, {c}, options, &error)) << error;
  H5::H5File f(dir + "/results.h5", H5F_ACC_RDONLY);
  EXPECT_EQ(ReadString(f, "units"), kUnitsNote);
  EXPECT_EQ(ReadString(f, "atlases"), "sk.h5,es.h5");
  EXPECT_EQ(ReadString(f, "tool_version"), std::string("capfit ") + ToolVersion());
  H5::Group g = f.openGroup("capsules/a<b&\"c\"");
  EXPECT_EQ(ReadString(g, "id"), "a<b&\"c\"");
  EXPECT_EQ(ReadString(g, "status"), "converged");
  EXPECT_DOUBLE_EQ(ReadDouble(g, "size"), 0.8);
  hsize_t rows, cols;
  H5::DataSet md = g.openDataSet("measured/p1.csv");
  EXPECT_EQ(ReadString(md, "units"), "R");
  std::vector<double> m = ReadMatrix(md, &rows, &cols);
  ASSERT_EQ(rows, 9u);
  ASSERT_EQ(cols, 2u);
  EXPECT_DOUBLE_EQ(m[2 * 4 + 0], c.measured.profiles[0].points(0, 4));  // row 4: x, r
  EXPECT_DOUBLE_EQ(m[2 * 4 + 1], c.measured.profiles[0].points(1, 4));
  // A half outline's samples are its points; a full outline's, both halves (the fit's data).
  std::vector<double> half = ReadMatrix(g.openDataSet("samples/p1.csv"), &rows, &cols);
  EXPECT_EQ(half, m);
  FittedCapsule full = c;
  full.measured.profiles[0].samples = HalfCircle(0.81, 17);
  ASSERT_TRUE(WriteFitResultsHdf5(dir, {full}, options, &error)) << error;
  H5::H5File f2(dir + "/results.h5", H5F_ACC_RDONLY);
  std::vector<double> both =
      ReadMatrix(f2.openDataSet("capsules/a<b&\"c\"/samples/p1.csv"), &rows, &cols);
  ASSERT_EQ(rows, 17u);
  EXPECT_DOUBLE_EQ(both[2 * 16 + 1], full.measured.profiles[0].samples(1, 16));
  H5::Group sk = g.openGroup("laws/sk");
  EXPECT_DOUBLE_EQ(ReadDouble(sk, "alpha"), 0.025);
  EXPECT_DOUBLE_EQ(ReadDouble(sk, "aic"), -60.0);
  EXPECT_TRUE(std::isnan(ReadDouble(sk, "G_s")));
  EXPECT_EQ(ReadString(sk, "status"), "converged");
  int failed = 0;
  sk.openAttribute("failed_time_limit").read(H5::PredType::NATIVE_INT, &failed);
  EXPECT_EQ(failed, 1);
  std::vector<double> cov = ReadMatrix(sk.openDataSet("covariance"), &rows, &cols);
  ASSERT_EQ(rows, 2u);
  ASSERT_EQ(cols, 2u);
  EXPECT_DOUBLE_EQ(cov[3], 0.09);
  std::vector<double> model = ReadMatrix(sk.openDataSet("model/p1.csv"), &rows, &cols);
  ASSERT_EQ(rows, 13u);
  EXPECT_DOUBLE_EQ(model[2 * 12], c.fit.laws[0].profiles[0].model.nodes(0, 12));
  H5::Group nh = g.openGroup("laws/nh");
  EXPECT_EQ(ReadString(nh, "status"), "no_steady_state");
  EXPECT_EQ(ReadString(nh, "message"), c.fit.laws[1].message);
  EXPECT_TRUE(std::isnan(ReadDouble(nh, "alpha")));
  EXPECT_EQ(nh.openGroup("model").getNumObjs(), 0u);
}

// Write errors name the file, and an HDF5 failure is returned, not thrown.
TEST(FitIo, WriteErrorsNameThePath) {
  std::string error;
  EXPECT_FALSE(WriteFitResultsHdf5("/nonexistent-capfit-dir", {Sample()}, FitOptions{}, &error));
  EXPECT_NE(error.find("/nonexistent-capfit-dir/results.h5"), std::string::npos) << error;
  EXPECT_FALSE(WriteFitResultsJson("/nonexistent-capfit-dir", {Sample()}, FitOptions{}, &error));
  EXPECT_NE(error.find("/nonexistent-capfit-dir/results.json"), std::string::npos) << error;
  EXPECT_FALSE(WriteFitResultsBestCsv("/nonexistent-capfit-dir", {Sample()}, &error));
  EXPECT_NE(error.find("/nonexistent-capfit-dir/results-best.csv"), std::string::npos) << error;
  EXPECT_FALSE(WriteFitReport("/nonexistent-capfit-dir", {Sample()}, FitOptions{}, &error));
  EXPECT_NE(error.find("/nonexistent-capfit-dir/report.html"), std::string::npos) << error;
}

// The population: (0) Sample() with G_s fitted, id "x, y", and a converged ES law second (AIC
// 7.5 above Skalak's); (1) Sample() as it is (eps given: no G_s; no second converged law);
// (2) a capsule of two profiles where no law converged.
std::vector<FittedCapsule> Population() {
  FittedCapsule a = Sample();
  a.measured.id = a.fit.id = "x, y";
  a.fit.laws[0].shear_modulus = 0.012;
  a.fit.laws[0].shear_modulus_error = 0.0011;
  LawFit es;
  es.law = FitLaw::kEvansSkalak;
  es.status = FitStatus::kConverged;
  es.alpha = 0.03;
  es.law_parameter = 3.0;
  es.aic = -52.5;
  a.fit.laws.insert(a.fit.laws.begin() + 1, es);
  FittedCapsule none = Sample();
  none.measured.id = none.fit.id = "none";
  none.measured.profiles.push_back(none.measured.profiles[0]);
  none.measured.profiles[1].name = "p2.csv";
  none.fit.status = FitStatus::kNoSteadyState;
  none.fit.message = "no law converged, none steady";
  none.fit.size = 0.79;
  none.fit.size_spread = 0.003;
  none.fit.laws.erase(none.fit.laws.begin());  // only NH, without a steady state
  return {a, Sample(), none};
}

const char kPopulationHeader[] =
    "id,best_law,alpha,alpha_err,law_param_name,law_param,law_param_err,Gs,Gs_err,Ks_over_Gs,rms,"
    "aic,delta_aic_second,second_law,size,size_spread,profiles,status,message";

// The second converged law is the first converged one after the best, never a failed law.
TEST(FitIo, SecondLawIsTheNextConvergedOne) {
  const std::vector<FittedCapsule> p = Population();
  ASSERT_NE(SecondLaw(p[0].fit), nullptr);
  EXPECT_EQ(SecondLaw(p[0].fit)->law, FitLaw::kEvansSkalak);
  EXPECT_EQ(SecondLaw(p[1].fit), nullptr);  // the NH after Skalak did not converge
  EXPECT_EQ(SecondLaw(p[2].fit), nullptr);
}

// results-best.csv: the '#' lines with the units, the header, one row per capsule with its best
// law, the delta AIC to the second converged law and that law's name; empty G_s with eps given;
// an empty law and the capsule's status and message when none converged; RFC 4180 quoting.
TEST(FitIo, BestCsvHasOneRowPerCapsule) {
  const std::vector<std::string> lines = Lines(FitResultsBestCsv(Population()));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0].rfind(std::string("# capfit ") + ToolVersion() + " ", 0), 0u);
  EXPECT_EQ(lines[1], std::string("# units: ") + kFitUnitsNote + "; " + kUnitsNote);
  EXPECT_EQ(lines[2], kPopulationHeader);
  EXPECT_EQ(lines[3],
            "\"x, y\",sk,0.025,0.004,C,1.5,0.3,0.012,0.0011,4,0.02,-60,7.5,es,0.8,0.002,1,"
            "converged,");
  EXPECT_EQ(lines[4],
            "\"a<b&\"\"c\"\"\",sk,0.025,0.004,C,1.5,0.3,,,4,0.02,-60,,,0.8,0.002,1,converged,");
  EXPECT_EQ(lines[5],
            "none,,,,,,,,,,,,,,0.79,0.003,2,no_steady_state,\"no law converged, none steady\"");
}

// The file written is the text, and WriteFitOutputs writes it with the others.
TEST(FitIo, FitOutputsIncludeResultsBestCsv) {
  const ScopedTempDir temp("capfit_fit_best");
  std::string error;
  ASSERT_TRUE(WriteFitOutputs(temp.path(), Population(), FitOptions{}, &error)) << error;
  std::ifstream in(temp.path() + "/results-best.csv", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), FitResultsBestCsv(Population()));
}

// A 1-d dataset's values (its length checked against n).
template <typename T>
std::vector<T> ReadColumn(const H5::Group& g, const std::string& name, const H5::PredType& type,
                          hsize_t n) {
  const H5::DataSet d = g.openDataSet(name);
  EXPECT_EQ(d.getSpace().getSimpleExtentNdims(), 1) << name;
  EXPECT_EQ(static_cast<hsize_t>(d.getSpace().getSimpleExtentNpoints()), n) << name;
  std::vector<T> v(n);
  if (n > 0) d.read(v.data(), type);
  return v;
}

std::vector<std::string> ReadStrings(const H5::Group& g, const std::string& name, hsize_t n) {
  const H5::DataSet d = g.openDataSet(name);
  EXPECT_EQ(d.getStrType().getCset(), H5T_CSET_UTF8) << name;
  EXPECT_TRUE(d.getStrType().isVariableStr()) << name;
  EXPECT_EQ(static_cast<hsize_t>(d.getSpace().getSimpleExtentNpoints()), n) << name;
  if (n == 0) return {};
  std::vector<char*> raw(n);
  d.read(raw.data(), d.getStrType());
  const std::vector<std::string> v(raw.begin(), raw.end());
  H5::DataSet::vlenReclaim(raw.data(), d.getStrType(), d.getSpace());
  return v;
}

// results.h5 /population: the table of results-best.csv, one 1-d dataset per column of one row
// per capsule, in the `columns` order, NaN kept, numbers with their units; /capsules unchanged.
TEST(FitIo, Hdf5PopulationTableReadsBack) {
  const ScopedTempDir temp("capfit_fit_population");
  std::string error;
  ASSERT_TRUE(WriteFitResultsHdf5(temp.path(), Population(), FitOptions{}, &error)) << error;
  H5::H5File f(temp.path() + "/results.h5", H5F_ACC_RDONLY);
  EXPECT_EQ(f.openGroup("capsules").getNumObjs(), 3u);
  EXPECT_DOUBLE_EQ(ReadDouble(f.openGroup("capsules/x, y/laws/es"), "delta_aic"), 7.5);
  const H5::Group g = f.openGroup("population");
  EXPECT_EQ(ReadString(g, "columns"), kPopulationHeader);
  EXPECT_EQ(g.getNumObjs(), 19u);  // one dataset per column
  EXPECT_EQ(ReadStrings(g, "id", 3), (std::vector<std::string>{"x, y", "a<b&\"c\"", "none"}));
  EXPECT_EQ(ReadStrings(g, "best_law", 3), (std::vector<std::string>{"sk", "sk", ""}));
  EXPECT_EQ(ReadStrings(g, "law_param_name", 3), (std::vector<std::string>{"C", "C", ""}));
  EXPECT_EQ(ReadStrings(g, "second_law", 3), (std::vector<std::string>{"es", "", ""}));
  EXPECT_EQ(ReadStrings(g, "status", 3),
            (std::vector<std::string>{"converged", "converged", "no_steady_state"}));
  EXPECT_EQ(ReadStrings(g, "message", 3)[2], "no law converged, none steady");
  const H5::PredType& dbl = H5::PredType::NATIVE_DOUBLE;
  const std::vector<double> alpha = ReadColumn<double>(g, "alpha", dbl, 3);
  EXPECT_DOUBLE_EQ(alpha[0], 0.025);
  EXPECT_DOUBLE_EQ(alpha[1], 0.025);
  EXPECT_TRUE(std::isnan(alpha[2]));
  const std::vector<double> gs = ReadColumn<double>(g, "Gs", dbl, 3);
  EXPECT_DOUBLE_EQ(gs[0], 0.012);
  EXPECT_TRUE(std::isnan(gs[1]));  // eps given per profile
  EXPECT_TRUE(std::isnan(gs[2]));
  const std::vector<double> second = ReadColumn<double>(g, "delta_aic_second", dbl, 3);
  EXPECT_DOUBLE_EQ(second[0], 7.5);
  EXPECT_TRUE(std::isnan(second[1]));
  EXPECT_DOUBLE_EQ(ReadColumn<double>(g, "law_param_err", dbl, 3)[0], 0.3);
  EXPECT_DOUBLE_EQ(ReadColumn<double>(g, "size", dbl, 3)[2], 0.79);
  EXPECT_EQ(ReadColumn<int>(g, "profiles", H5::PredType::NATIVE_INT, 3),
            (std::vector<int>{1, 1, 2}));
  EXPECT_EQ(ReadString(g.openDataSet("Gs"), "units"), "N/m");
  EXPECT_EQ(ReadString(g.openDataSet("rms"), "units"), "R");
  EXPECT_EQ(ReadString(g.openDataSet("alpha"), "units"), "1");
  EXPECT_FALSE(g.openDataSet("id").attrExists("units"));
}

// No capsule yet (a batch before its first one): the table is there, every column empty.
TEST(FitIo, Hdf5PopulationTableOfNoCapsules) {
  const ScopedTempDir temp("capfit_fit_population");
  std::string error;
  ASSERT_TRUE(WriteFitResultsHdf5(temp.path(), {}, FitOptions{}, &error)) << error;
  H5::H5File f(temp.path() + "/results.h5", H5F_ACC_RDONLY);
  const H5::Group g = f.openGroup("population");
  EXPECT_EQ(ReadString(g, "columns"), kPopulationHeader);
  EXPECT_EQ(ReadStrings(g, "id", 0), std::vector<std::string>{});
  EXPECT_EQ(ReadColumn<double>(g, "alpha", H5::PredType::NATIVE_DOUBLE, 0), std::vector<double>{});
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The report is self-contained (no script, no external reference), has the two figures of the one
// profile (shape and residuals), escapes the capsule id, marks the law without a steady state
// with its message, and shows alpha in %.
TEST(FitReport, SelfContainedEscapedWithOneSvgPerFigure) {
  const std::string html = FitReportHtml({Sample()}, FitOptions{});
  EXPECT_EQ(Count(html, "<script"), 0);
  EXPECT_EQ(Count(html, "href=\""), Count(html, "href=\"#"));  // links within the page only
  EXPECT_EQ(Count(html, "src="), 0);
  // The capsule's section; the overview before it has its own plots (fit_report_test.cc).
  const std::string section = html.substr(html.find("<details"));
  EXPECT_EQ(Count(section, "<svg"), 2);
  EXPECT_EQ(Count(section, "<figure>"), 2);
  EXPECT_EQ(Count(html, "a<b"), 0);
  EXPECT_NE(html.find("Capsule a&lt;b&amp;&quot;c&quot;"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"nss\">"), std::string::npos);
  EXPECT_NE(html.find("<b>no steady state</b> at the measured flow strengths: no steady shape"),
            std::string::npos);
  EXPECT_NE(html.find("2.5 &plusmn; 0.4 %"), std::string::npos);
  EXPECT_NE(html.find(kUnitsNote), std::string::npos);
  EXPECT_EQ(Count(html, "class=\"measured\""), 2 * 9 + 1);  // both halves, plus the legend's
}

// The best model's path is the full outline of the model nodes shifted by the profile's offset
// (upper half y = -r front to rear, then the mirror image), to 4 significant digits: the figure
// shows the fitted model where the fit put it.
TEST(FitReport, ModelPathIsTheShiftedModel) {
  const FittedCapsule c = Sample();
  const std::string html = FitReportHtml({c}, FitOptions{});
  const std::smatch path = [&] {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(html, m, std::regex("<path d=\"M([^\"]*)Z\" class=\"best\"")));
    return m;
  }();
  ASSERT_EQ(path.size(), 2u);
  std::string d = path[1];
  for (char& ch : d)
    if (ch == 'L' || ch == ',') ch = ' ';
  std::istringstream in(d);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  const ProfileFit& p = c.fit.laws[0].profiles[0];
  const Eigen::Matrix2Xd& nodes = p.model.nodes;
  const int n = static_cast<int>(nodes.cols());
  ASSERT_EQ(v.size(), 2u * (2 * n - 2));
  for (int k = 0; k < 2 * n - 2; ++k) {
    const int i = k < n ? k : 2 * n - 2 - k;
    const double sign = k < n ? -1.0 : 1.0;
    EXPECT_NEAR(v[2 * k], nodes(0, i) + p.offset, 1e-3) << k;
    EXPECT_NEAR(v[2 * k + 1], sign * nodes(1, i), 1e-3) << k;
  }
}

}  // namespace
}  // namespace capfit
