#include "data/fit_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>

#include "data/atomic_file.h"
#include "data/fit_options_json.h"
#include "data/hdf5_writer.h"
#include "data/json_number.h"
#include "data/units.h"
#include "data/version.h"

namespace capfit {
namespace {

bool Steady(const ProfileFit& p) {
  return p.model.status == SolveStatus::kSteady && p.model.nodes.cols() > 0;
}

nlohmann::json ProfileJson(const ProfileFit& p) {
  nlohmann::json j;
  j["name"] = p.name;
  j["eps"] = JsonNumber(p.eps);
  j["eps_error"] = JsonNumber(p.eps_error);
  j["offset"] = JsonNumber(p.offset);
  j["rms"] = JsonNumber(p.rms);
  j["points"] = p.distances.size();
  j["model_status"] = ToString(p.model.status);
  j["model_message"] = p.model.message;
  if (Steady(p)) {
    const CapsuleSolution& s = p.model;
    j["model"] = {{"Lx", JsonNumber(s.Lx)}, {"Ly", JsonNumber(s.Ly)}, {"Lfr", JsonNumber(s.Lfr)},
                  {"Cr", JsonNumber(s.Cr)}, {"U", JsonNumber(s.U)},   {"dp", JsonNumber(s.dp)}};
  } else {
    j["model"] = nullptr;
  }
  return j;
}

nlohmann::json LawJson(const CapsuleFit& fit, std::size_t rank) {
  const LawFit& l = fit.laws[rank];
  nlohmann::json j;
  j["rank"] = rank + 1;
  j["law"] = ToString(l.law);
  j["status"] = ToString(l.status);
  j["message"] = l.message;
  j["alpha"] = JsonNumber(l.alpha);
  j["alpha_error"] = JsonNumber(l.alpha_error);
  j["law_parameter_name"] = LawParameterName(l.law);
  j["law_parameter"] = JsonNumber(l.law_parameter);
  j["law_parameter_error"] = JsonNumber(l.law_parameter_error);
  j["G_s"] = JsonNumber(l.shear_modulus);
  j["G_s_error"] = JsonNumber(l.shear_modulus_error);
  j["Ks_over_Gs"] = JsonNumber(l.Ks_over_Gs);
  j["cost"] = JsonNumber(l.cost);
  j["rss"] = JsonNumber(l.rss);
  j["rms"] = JsonNumber(l.rms);
  j["aic"] = JsonNumber(l.aic);
  j["bic"] = JsonNumber(l.bic);
  j["delta_aic"] = JsonNumber(DeltaAic(fit, l));
  j["points"] = l.points;
  j["free_parameters"] = l.free_parameters;
  j["evaluations"] = l.evaluations;
  j["failed_evaluations"] = l.failed_evaluations;
  j["failures"] = FailureCountsJson(l.failures);
  j["failure_summary"] = l.failure_summary;
  if (l.status == FitStatus::kSolverEdge) j["edge_failure"] = ToString(l.edge_failure);
  j["wall_seconds"] = JsonNumber(l.wall_seconds);
  j["parameter_names"] = l.parameter_names;
  j["covariance"] = JsonMatrix(l.covariance);
  j["correlation"] = JsonMatrix(l.correlation);
  j["profiles"] = nlohmann::json::array();
  for (const ProfileFit& p : l.profiles) j["profiles"].push_back(ProfileJson(p));
  return j;
}

// RFC 4180: a field with a comma, quote or line break is quoted, its quotes doubled.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// NaN is an empty field, as in sweep.csv.
std::string CsvNumber(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// HDF5 link names cannot contain '/' and "." is the group itself; the exact name stays in the
// `id` or `name` attribute.
std::string LinkName(const std::string& s) {
  if (s.empty() || s == ".") return "_";
  std::string n = s;
  for (char& c : n)
    if (c == '/') c = '_';
  return n;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

// Eigen is column-major; the datasets are row-major.
H5::DataSet EigenDataset(H5::Group& g, const std::string& name, const Eigen::MatrixXd& m,
                         const std::string& columns) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  return MatrixDataset(g, name, r.data(),
                       {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())}, columns);
}

// A half-profile (2 x n, x then r) as an n x 2 dataset in R.
H5::DataSet ProfileDataset(H5::Group& g, const std::string& name, const Eigen::Matrix2Xd& xr) {
  H5::DataSet d = EigenDataset(g, LinkName(name), xr.transpose(), "x,r");
  StringAttribute(d, "name", name);
  StringAttribute(d, "units", "R");
  return d;
}

void LawGroup(H5::Group& laws, const CapsuleFit& fit, std::size_t rank) {
  const LawFit& l = fit.laws[rank];
  H5::Group g = laws.createGroup(ToString(l.law));
  IntAttribute(g, "rank", static_cast<int>(rank + 1));
  StringAttribute(g, "status", ToString(l.status));
  StringAttribute(g, "message", l.message);
  StringAttribute(g, "failure_summary", l.failure_summary);
  if (l.status == FitStatus::kSolverEdge)
    StringAttribute(g, "edge_failure", ToString(l.edge_failure));
  StringAttribute(g, "law_parameter_name", LawParameterName(l.law));
  StringAttribute(g, "parameter_names", Join(l.parameter_names));
  const std::pair<const char*, double> numbers[] = {{"alpha", l.alpha},
                                                    {"alpha_error", l.alpha_error},
                                                    {"law_parameter", l.law_parameter},
                                                    {"law_parameter_error", l.law_parameter_error},
                                                    {"G_s", l.shear_modulus},
                                                    {"G_s_error", l.shear_modulus_error},
                                                    {"Ks_over_Gs", l.Ks_over_Gs},
                                                    {"cost", l.cost},
                                                    {"rss", l.rss},
                                                    {"rms", l.rms},
                                                    {"aic", l.aic},
                                                    {"bic", l.bic},
                                                    {"delta_aic", DeltaAic(fit, l)},
                                                    {"wall_seconds", l.wall_seconds}};
  for (const auto& [name, v] : numbers) DoubleAttribute(g, name, v);
  const std::pair<const char*, int> counts[] = {{"points", l.points},
                                                {"free_parameters", l.free_parameters},
                                                {"evaluations", l.evaluations},
                                                {"failed_evaluations", l.failed_evaluations}};
  for (const auto& [name, v] : counts) IntAttribute(g, name, v);
  for (int k = 0; k < kEvaluationFailureKinds; ++k)
    IntAttribute(g, std::string("failed_") + ToString(static_cast<EvaluationFailure>(k)),
                 l.failures[k]);
  EigenDataset(g, "covariance", l.covariance, Join(l.parameter_names));
  EigenDataset(g, "correlation", l.correlation, Join(l.parameter_names));
  H5::Group model = g.createGroup("model");
  for (const ProfileFit& p : l.profiles) {
    if (!Steady(p)) continue;
    H5::DataSet d = ProfileDataset(model, p.name, p.model.nodes);
    DoubleAttribute(d, "eps", p.eps);
    DoubleAttribute(d, "offset", p.offset);
    DoubleAttribute(d, "rms", p.rms);
  }
}

void CapsuleGroup(H5::Group& capsules, const FittedCapsule& c) {
  const CapsuleFit& fit = c.fit;
  H5::Group g = capsules.createGroup(LinkName(fit.id));
  StringAttribute(g, "id", fit.id);
  StringAttribute(g, "source", c.measured.source);
  StringAttribute(g, "status", ToString(fit.status));
  StringAttribute(g, "message", fit.message);
  DoubleAttribute(g, "size", fit.size);
  DoubleAttribute(g, "size_spread", fit.size_spread);
  DoubleAttribute(g, "sigma", c.measured.sigma);
  DoubleAttribute(g, "wall_seconds", fit.wall_seconds);
  H5::Group measured = g.createGroup("measured");
  H5::Group samples = g.createGroup("samples");  // the fit's data: every measured point
  for (const MeasuredProfile& p : c.measured.profiles) {
    H5::DataSet d = ProfileDataset(measured, p.name, p.points);
    DoubleAttribute(d, "eps", p.eps);
    DoubleAttribute(d, "mu_V", p.mu_V);
    DoubleAttribute(d, "fold_rms", p.fold_rms);
    ProfileDataset(samples, p.name, p.Samples());
  }
  H5::Group laws = g.createGroup("laws");
  for (std::size_t k = 0; k < fit.laws.size(); ++k) LawGroup(laws, fit, k);
}

// The population table, one row per capsule (results-best.csv, results.h5 /population): the
// best law's values (empty names and NaN when no law converged), the delta AIC to the second
// converged law and its name, and the capsule's a/R, profile count, status and message.
struct PopulationRow {
  std::string id, best_law, law_param_name, second_law, status, message;
  double alpha, alpha_err, law_param, law_param_err, Gs, Gs_err, Ks_over_Gs, rms, aic,
      delta_aic_second, size, size_spread;
  int profiles;
};

PopulationRow PopulationRowOf(const FittedCapsule& c) {
  const CapsuleFit& fit = c.fit;
  const LawFit* best = BestLaw(fit);
  const LawFit* second = SecondLaw(fit);
  const LawFit none;  // its numbers are NaN
  const LawFit& b = best ? *best : none;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PopulationRow r;
  r.id = fit.id;
  r.best_law = best ? ToString(best->law) : "";
  r.law_param_name = best ? LawParameterName(best->law) : "";
  r.second_law = second ? ToString(second->law) : "";
  r.status = ToString(fit.status);
  r.message = fit.message;
  r.alpha = b.alpha;
  r.alpha_err = b.alpha_error;
  r.law_param = b.law_parameter;
  r.law_param_err = b.law_parameter_error;
  r.Gs = b.shear_modulus;
  r.Gs_err = b.shear_modulus_error;
  r.Ks_over_Gs = b.Ks_over_Gs;
  r.rms = b.rms;
  r.aic = b.aic;
  r.delta_aic_second = second ? DeltaAic(fit, *second) : nan;
  r.size = fit.size;
  r.size_spread = fit.size_spread;
  r.profiles = static_cast<int>(c.measured.profiles.size());
  return r;
}

// The columns in file order; one list, so that results-best.csv and /population cannot differ.
struct PopulationColumn {
  const char* name;
  const char* units;  // a number's (results.h5 `units`; "1": dimensionless); "" for text
  std::variant<std::string PopulationRow::*, double PopulationRow::*, int PopulationRow::*> field;
};

constexpr PopulationColumn kPopulationColumns[] = {
    {"id", "", &PopulationRow::id},
    {"best_law", "", &PopulationRow::best_law},
    {"alpha", "1", &PopulationRow::alpha},
    {"alpha_err", "1", &PopulationRow::alpha_err},
    {"law_param_name", "", &PopulationRow::law_param_name},
    {"law_param", "1", &PopulationRow::law_param},
    {"law_param_err", "1", &PopulationRow::law_param_err},
    {"Gs", "N/m", &PopulationRow::Gs},
    {"Gs_err", "N/m", &PopulationRow::Gs_err},
    {"Ks_over_Gs", "1", &PopulationRow::Ks_over_Gs},
    {"rms", "R", &PopulationRow::rms},
    {"aic", "1", &PopulationRow::aic},
    {"delta_aic_second", "1", &PopulationRow::delta_aic_second},
    {"second_law", "", &PopulationRow::second_law},
    {"size", "R", &PopulationRow::size},
    {"size_spread", "R", &PopulationRow::size_spread},
    {"profiles", "1", &PopulationRow::profiles},
    {"status", "", &PopulationRow::status},
    {"message", "", &PopulationRow::message},
};

// The CSV header and the group's `columns` attribute.
std::string PopulationColumnNames() {
  std::vector<std::string> names;
  for (const PopulationColumn& col : kPopulationColumns) names.push_back(col.name);
  return Join(names);
}

std::string CsvCell(const std::string& s) { return CsvField(s); }
std::string CsvCell(double v) { return CsvNumber(v); }
std::string CsvCell(int n) { return std::to_string(n); }

H5::DataSet ColumnDataset(H5::Group& g, const char* name, const std::vector<std::string>& v) {
  return StringDataset(g, name, v);
}
H5::DataSet ColumnDataset(H5::Group& g, const char* name, const std::vector<int>& v) {
  return IntDataset(g, name, v);
}
H5::DataSet ColumnDataset(H5::Group& g, const char* name, const std::vector<double>& v) {
  return MatrixDataset(g, name, v.data(), {v.size()}, "");
}

// One 1-d dataset per column, row k the k-th capsule, so that h5py or pandas read the table at
// once; the group's `columns` keeps the table's order (h5py lists the datasets by name).
void PopulationGroup(H5::H5File& f, const std::vector<FittedCapsule>& capsules) {
  std::vector<PopulationRow> rows;
  for (const FittedCapsule& c : capsules) rows.push_back(PopulationRowOf(c));
  H5::Group g = f.createGroup("population");
  for (const PopulationColumn& col : kPopulationColumns) {
    std::visit(
        [&](auto field) {
          std::vector<std::decay_t<decltype(std::declval<PopulationRow&>().*field)>> v;
          for (const PopulationRow& r : rows) v.push_back(r.*field);
          H5::DataSet d = ColumnDataset(g, col.name, v);
          if (*col.units) StringAttribute(d, "units", col.units);
        },
        col.field);
  }
  StringAttribute(g, "columns", PopulationColumnNames());
}

}  // namespace

nlohmann::json FailureCountsJson(const std::array<int, kEvaluationFailureKinds>& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < kEvaluationFailureKinds; ++k)
    j[ToString(static_cast<EvaluationFailure>(k))] = counts[k];
  return j;
}

std::string FailureCountsText(const std::array<int, kEvaluationFailureKinds>& counts) {
  std::string s;
  for (int k = 0; k < kEvaluationFailureKinds; ++k)
    if (counts[k] > 0)
      s += (s.empty() ? "" : ", ") + std::to_string(counts[k]) + " " +
           ToString(static_cast<EvaluationFailure>(k));
  return s;
}

std::string FitOutputPath(const std::string& directory, const char* name) {
  return directory.empty() ? name : directory + "/" + name;
}

const LawFit* BestLaw(const CapsuleFit& fit) {
  for (const LawFit& l : fit.laws)
    if (l.status == FitStatus::kConverged) return &l;
  return nullptr;
}

const LawFit* SecondLaw(const CapsuleFit& fit) {
  const LawFit* best = BestLaw(fit);
  for (const LawFit& l : fit.laws)
    if (&l != best && l.status == FitStatus::kConverged) return &l;
  return nullptr;
}

double DeltaAic(const CapsuleFit& fit, const LawFit& law) {
  const LawFit* best = BestLaw(fit);
  return best ? law.aic - best->aic : std::numeric_limits<double>::quiet_NaN();  // NaN stays NaN
}

nlohmann::json FitResultsJson(const std::vector<FittedCapsule>& capsules,
                              const FitOptions& options) {
  nlohmann::json j;
  j["tool"] = kToolName;
  j["version"] = ToolVersion();
  j["units"] = kUnitsNote;
  j["fit_units"] = kFitUnitsNote;
  j["options"] = FitOptionsJson(options);
  j["capsules"] = nlohmann::json::array();
  for (const FittedCapsule& c : capsules) {
    const CapsuleFit& fit = c.fit;
    nlohmann::json cj;
    cj["id"] = fit.id;
    cj["source"] = c.measured.source;
    cj["status"] = ToString(fit.status);
    cj["message"] = fit.message;
    cj["size"] = JsonNumber(fit.size);
    cj["size_spread"] = JsonNumber(fit.size_spread);
    cj["sigma"] = JsonNumber(c.measured.sigma);
    cj["wall_seconds"] = JsonNumber(fit.wall_seconds);
    cj["laws"] = nlohmann::json::array();
    for (std::size_t k = 0; k < fit.laws.size(); ++k) cj["laws"].push_back(LawJson(fit, k));
    const CriticalRouteResult& cr = fit.critical;
    cj["critical_route"] = {{"status", ToString(cr.status)},
                            {"message", cr.message},
                            {"eps_slug", JsonNumber(cr.eps_slug)},
                            {"eps_parachute", JsonNumber(cr.eps_parachute)},
                            {"alpha_low", JsonNumber(cr.alpha_low)},
                            {"alpha_high", JsonNumber(cr.alpha_high)},
                            {"table_alpha", JsonMatrix(cr.alphas.transpose())[0]},
                            {"table_eps_c", JsonMatrix(cr.eps_c.transpose())[0]},
                            {"preset", cr.preset}};
    const ModelCurve& mc = fit.curve;
    cj["model_curve"] = {{"eps", JsonMatrix(mc.eps.transpose())[0]},
                         {"Lx", JsonMatrix(mc.Lx.transpose())[0]},
                         {"Ly", JsonMatrix(mc.Ly.transpose())[0]},
                         {"Lfr", JsonMatrix(mc.Lfr.transpose())[0]},
                         {"Cr", JsonMatrix(mc.Cr.transpose())[0]},
                         {"failure", ToString(mc.failure)},
                         {"failed_eps", JsonNumber(mc.failed_eps)},
                         {"message", mc.message}};
    j["capsules"].push_back(cj);
  }
  return j;
}

std::string FitResultsCsv(const std::vector<FittedCapsule>& capsules) {
  std::ostringstream out;
  out << "# " << kToolName << " " << ToolVersion()
      << " fit results: one row per (capsule, law), laws ranked by AIC (empty: not available)\n"
      << "# units: " << kFitUnitsNote << "; " << kUnitsNote << "\n"
      << "capsule,rank,law,status,alpha,alpha_err,law_param_name,law_param,law_param_err,Gs,"
         "Gs_err,Ks_over_Gs,rms,aic,bic,delta_aic,points,evaluations,failed_evaluations,"
         "message\n";
  for (const FittedCapsule& c : capsules) {
    const CapsuleFit& fit = c.fit;
    for (std::size_t k = 0; k < fit.laws.size(); ++k) {
      const LawFit& l = fit.laws[k];
      out << CsvField(fit.id) << "," << k + 1 << "," << ToString(l.law) << ","
          << ToString(l.status);
      for (double v : {l.alpha, l.alpha_error}) out << "," << CsvNumber(v);
      out << "," << LawParameterName(l.law);
      for (double v : {l.law_parameter, l.law_parameter_error, l.shear_modulus,
                       l.shear_modulus_error, l.Ks_over_Gs, l.rms, l.aic, l.bic, DeltaAic(fit, l)})
        out << "," << CsvNumber(v);
      out << "," << l.points << "," << l.evaluations << "," << l.failed_evaluations << ","
          << CsvField(l.message) << "\n";
    }
  }
  return out.str();
}

std::string FitResultsBestCsv(const std::vector<FittedCapsule>& capsules) {
  std::ostringstream out;
  out << "# " << kToolName << " " << ToolVersion()
      << " fit results: one row per capsule, its best law (lowest AIC); delta_aic_second: the"
         " second converged law's AIC minus the best's (empty: not available)\n"
      << "# units: " << kFitUnitsNote << "; " << kUnitsNote << "\n";
  out << PopulationColumnNames() << "\n";
  for (const FittedCapsule& c : capsules) {
    const PopulationRow r = PopulationRowOf(c);
    for (const PopulationColumn& col : kPopulationColumns) {
      out << (&col == kPopulationColumns ? "" : ",");
      std::visit([&](auto field) { out << CsvCell(r.*field); }, col.field);
    }
    out << "\n";
  }
  return out.str();
}

bool WriteFitResultsJson(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                         const FitOptions& options, std::string* error) {
  return WriteFileAtomically(FitOutputPath(directory, kResultsJsonName),
                             FitResultsJson(capsules, options).dump(2) + "\n", error);
}

bool WriteFitResultsCsv(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                        std::string* error) {
  return WriteFileAtomically(FitOutputPath(directory, kResultsCsvName), FitResultsCsv(capsules),
                             error);
}

bool WriteFitResultsBestCsv(const std::string& directory,
                            const std::vector<FittedCapsule>& capsules, std::string* error) {
  return WriteFileAtomically(FitOutputPath(directory, kResultsBestCsvName),
                             FitResultsBestCsv(capsules), error);
}

bool WriteFitResultsHdf5(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                         const FitOptions& options, std::string* error) {
  return WriteHdf5Atomically(
      FitOutputPath(directory, kResultsHdf5Name),
      [&](H5::H5File& f) {
        StringAttribute(f, "units", kUnitsNote);
        StringAttribute(f, "fit_units", kFitUnitsNote);
        StringAttribute(f, "tool_version", std::string(kToolName) + " " + ToolVersion());
        std::vector<std::string> laws;
        for (FitLaw l : options.laws) laws.push_back(ToString(l));
        StringAttribute(f, "laws", Join(laws));
        StringAttribute(f, "backend", ToString(options.backend));
        StringAttribute(f, "metric", ToString(options.metric));
        StringAttribute(f, "preset", options.preset);
        DoubleAttribute(f, "max_wall_seconds", options.max_wall_seconds);
        StringAttribute(f, "atlases", Join(AtlasSources(options)));
        H5::Group g = f.createGroup("capsules");
        for (const FittedCapsule& c : capsules) CapsuleGroup(g, c);
        PopulationGroup(f, capsules);
      },
      error);
}

}  // namespace capfit
