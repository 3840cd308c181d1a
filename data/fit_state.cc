#include "data/fit_state.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "data/atomic_file.h"
#include "data/json_number.h"
#include "data/version.h"

namespace capfit {
namespace {

constexpr const char* kFormatName = "capfit fit state";
using FailureCounts = std::array<int, kEvaluationFailureKinds>;

// Each structure's fields are listed once, in a Fields overload that a Writer (S const) and a
// Reader (S mutable) both visit: io(key, field) for a value, io.Object / io.Array for nested
// structures, io.Law for a membrane law.
template <class S, class T>
using FieldsOf = std::enable_if_t<std::is_same_v<std::remove_const_t<S>, T>>;

template <class IO, class S>
FieldsOf<S, MaterialMap> Fields(IO& io, S& m) {
  io("strength", m.strength);
  io("center", m.center);
  io("width", m.width);
}

template <class IO, class S>
FieldsOf<S, ShapeEvidence> Fields(IO& io, S& e) {
  io("eps", e.eps);
  io("tail_score", e.tail_score);
  io("min_T1", e.min_T1);
  io("min_T2", e.min_T2);
  io("max_C1", e.max_C1);
  io("growth_rate", e.growth_rate);
  io("membrane_intervals", e.intervals);
}

template <class IO, class S>
FieldsOf<S, CapsuleParameters> Fields(IO& io, S& p) {
  io.Law(p.law);
  io("alpha", p.alpha);
  io("size", p.size);
  io("eps", p.eps);
  io("bending", p.bending);
}

template <class IO, class S>
FieldsOf<S, CapsuleSolution> Fields(IO& io, S& s) {
  io("status", s.status);
  io("failure", s.failure);
  io("message", s.message);
  io.Object("parameters", s.parameters);
  io("eps", s.eps);
  io("fold_eps", s.fold_eps);
  io("nodes", s.nodes);
  io.Object("map", s.map);
  io("U", s.U);
  io("dp", s.dp);
  io("dp_reciprocal", s.dp_reciprocal);
  io("Lx", s.Lx);
  io("Ly", s.Ly);
  io("Lfr", s.Lfr);
  io("Lm", s.Lm);
  io("Cf", s.Cf);
  io("Cr", s.Cr);
  io("T1f", s.T1f);
  io("T1r", s.T1r);
  io("T1max", s.T1max);
  io("lambda1_max", s.lambda1_max);
  io("volume_error", s.volume_error);
  io("residual", s.residual);
  io("max_growth_rate", s.max_growth_rate);
  io.Object("last_shape", s.last_shape);
  io("wall_seconds", s.wall_seconds);
  io("iterations", s.iterations);
  io("operator_evaluations", s.operator_evaluations);
  io("continuation_steps", s.continuation_steps);
  io("membrane_intervals", s.membrane_intervals);
}

template <class IO, class S>
FieldsOf<S, ProfileFit> Fields(IO& io, S& p) {
  io("name", p.name);
  io("eps", p.eps);
  io("eps_error", p.eps_error);
  io("offset", p.offset);
  io("rms", p.rms);
  io("distances", p.distances);
  io.Object("model", p.model);
}

template <class IO, class S>
FieldsOf<S, LawFit> Fields(IO& io, S& l) {
  io("law", l.law);
  io("status", l.status);
  io("message", l.message);
  io("alpha", l.alpha);
  io("alpha_error", l.alpha_error);
  io("law_parameter", l.law_parameter);
  io("law_parameter_error", l.law_parameter_error);
  io("shear_modulus", l.shear_modulus);
  io("shear_modulus_error", l.shear_modulus_error);
  io("Ks_over_Gs", l.Ks_over_Gs);
  io("cost", l.cost);
  io("rss", l.rss);
  io("rms", l.rms);
  io("aic", l.aic);
  io("bic", l.bic);
  io("wall_seconds", l.wall_seconds);
  io("parameter_names", l.parameter_names);
  io("covariance", l.covariance);
  io("correlation", l.correlation);
  io.Array("profiles", l.profiles);
  io("points", l.points);
  io("free_parameters", l.free_parameters);
  io("evaluations", l.evaluations);
  io("failed_evaluations", l.failed_evaluations);
  io("failures", l.failures);
  io("failure_summary", l.failure_summary);
  io("edge_failure", l.edge_failure);
}

template <class IO, class S>
FieldsOf<S, CriticalRouteResult> Fields(IO& io, S& c) {
  io("status", c.status);
  io("message", c.message);
  io("eps_slug", c.eps_slug);
  io("eps_parachute", c.eps_parachute);
  io("alpha_low", c.alpha_low);
  io("alpha_high", c.alpha_high);
  io("alphas", c.alphas);
  io("eps_c", c.eps_c);
  io("preset", c.preset);
  io("wall_seconds", c.wall_seconds);
}

template <class IO, class S>
FieldsOf<S, ModelCurve> Fields(IO& io, S& c) {
  io("eps", c.eps);
  io("Lx", c.Lx);
  io("Ly", c.Ly);
  io("Lfr", c.Lfr);
  io("Cr", c.Cr);
  io("failure", c.failure);
  io("failed_eps", c.failed_eps);
  io("message", c.message);
}

template <class IO, class S>
FieldsOf<S, CapsuleFit> Fields(IO& io, S& f) {
  io("id", f.id);
  io("status", f.status);
  io("message", f.message);
  io("size", f.size);
  io("size_spread", f.size_spread);
  io.Array("laws", f.laws);
  io.Object("critical_route", f.critical);
  io.Object("model_curve", f.curve);
  io("wall_seconds", f.wall_seconds);
}

template <class IO, class S>
FieldsOf<S, MeasuredProfile> Fields(IO& io, S& p) {
  io("name", p.name);
  io("points", p.points);
  io("samples", p.samples);
  io("eps", p.eps);
  io("mu_V", p.mu_V);
  io("fold_rms", p.fold_rms);
  io("crossing_scale", p.crossing_scale);
}

template <class IO, class S>
FieldsOf<S, MeasuredCapsule> Fields(IO& io, S& m) {
  io("id", m.id);
  io("source", m.source);
  io.Array("profiles", m.profiles);
  io("size", m.size);
  io("size_spread", m.size_spread);
  io("sigma", m.sigma);
  io("Ks_over_Gs", m.Ks_over_Gs);
}

template <class IO, class S>
FieldsOf<S, FittedCapsule> Fields(IO& io, S& c) {
  io.Object("measured", c.measured);
  io.Object("fit", c.fit);
}

// NaN as null (JsonNumber), the infinities as strings.
nlohmann::json ExactNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return JsonNumber(v);
}

// fit.h has no parser for FitStatus; its names are the ToString ones.
bool ParseFitStatus(const std::string& name, FitStatus* status) {
  for (FitStatus s : {FitStatus::kConverged, FitStatus::kNoSteadyState, FitStatus::kNotConverged,
                      FitStatus::kInvalidInput, FitStatus::kSolverEdge})
    if (name == ToString(s)) {
      *status = s;
      return true;
    }
  return false;
}

class Writer {
 public:
  explicit Writer(nlohmann::json* j) : j_(*j) {}

  void operator()(const char* key, double v) { j_[key] = ExactNumber(v); }
  void operator()(const char* key, int v) { j_[key] = v; }
  void operator()(const char* key, const std::string& v) { j_[key] = v; }
  void operator()(const char* key, const std::vector<std::string>& v) { j_[key] = v; }
  void operator()(const char* key, FitLaw v) { j_[key] = ToString(v); }
  void operator()(const char* key, FitStatus v) { j_[key] = ToString(v); }
  void operator()(const char* key, EvaluationFailure v) { j_[key] = ToString(v); }
  void operator()(const char* key, SolveStatus v) { j_[key] = ToString(v); }
  void operator()(const char* key, SolveFailure v) { j_[key] = ToString(v); }
  void operator()(const char* key, CriticalRouteResult::Status v) { j_[key] = ToString(v); }
  void operator()(const char* key, const FailureCounts& v) { j_[key] = FailureCountsJson(v); }
  // A matrix as its rows (a vector as its entries), as the Reader reads it.
  template <class M>
  void operator()(const char* key, const Eigen::PlainObjectBase<M>& m) {
    if constexpr (M::ColsAtCompileTime == 1) {
      nlohmann::json a = nlohmann::json::array();
      for (Eigen::Index i = 0; i < m.size(); ++i) a.push_back(ExactNumber(m(i)));
      j_[key] = std::move(a);
    } else {
      j_[key] = JsonMatrix(m, ExactNumber);
    }
  }
  void Law(const MembraneLaw& law) {
    j_["law"] = LawName(law);
    j_["law_parameter"] = ExactNumber(LawParameter(law));
  }
  template <class T>
  void Object(const char* key, const T& v) {
    j_[key] = Write(v);
  }
  template <class T>
  void Array(const char* key, const std::vector<T>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const T& x : v) a.push_back(Write(x));
    j_[key] = std::move(a);
  }

  template <class T>
  static nlohmann::json Write(const T& v) {
    nlohmann::json j = nlohmann::json::object();
    Writer w(&j);
    Fields(w, v);
    return j;
  }

 private:
  nlohmann::json& j_;
};

// Throws (std::runtime_error, or nlohmann::json::exception for a missing or ill-typed key);
// ParseFitState catches.
class Reader {
 public:
  explicit Reader(const nlohmann::json& j) : j_(j) {
    if (!j.is_object()) throw std::runtime_error("expected an object");
  }

  void operator()(const char* key, double& v) { v = Number(key, j_.at(key)); }
  void operator()(const char* key, int& v) { j_.at(key).get_to(v); }
  void operator()(const char* key, std::string& v) { j_.at(key).get_to(v); }
  void operator()(const char* key, std::vector<std::string>& v) { j_.at(key).get_to(v); }
  void operator()(const char* key, FitLaw& v) { Enum(key, &v, ParseLawFamily); }
  void operator()(const char* key, FitStatus& v) { Enum(key, &v, ParseFitStatus); }
  void operator()(const char* key, EvaluationFailure& v) { Enum(key, &v, ParseEvaluationFailure); }
  void operator()(const char* key, SolveStatus& v) { Enum(key, &v, ParseSolveStatus); }
  void operator()(const char* key, SolveFailure& v) { Enum(key, &v, ParseSolveFailure); }
  void operator()(const char* key, CriticalRouteResult::Status& v) {
    Enum(key, &v, ParseCriticalRouteStatus);
  }
  // Every reason's count, by name.
  void operator()(const char* key, FailureCounts& v) {
    const nlohmann::json& o = j_.at(key);
    if (!o.is_object()) throw std::runtime_error(std::string("'") + key + "' is not an object");
    for (int k = 0; k < kEvaluationFailureKinds; ++k)
      o.at(ToString(static_cast<EvaluationFailure>(k))).get_to(v[k]);
  }
  // A matrix from its rows (for a vector: from its entries).
  template <class M>
  void operator()(const char* key, Eigen::PlainObjectBase<M>& m) {
    const nlohmann::json& a = AsArray(key, j_.at(key));
    if constexpr (M::ColsAtCompileTime == 1) {
      m.resize(static_cast<Eigen::Index>(a.size()));
      for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = Number(key, a[i]);
    } else {
      const Eigen::Index rows = static_cast<Eigen::Index>(a.size());
      const Eigen::Index cols = rows ? static_cast<Eigen::Index>(AsArray(key, a[0]).size()) : 0;
      if (M::RowsAtCompileTime != Eigen::Dynamic && rows != M::RowsAtCompileTime)
        throw std::runtime_error(std::string("'") + key + "' must have " +
                                 std::to_string(M::RowsAtCompileTime) + " rows");
      m.resize(rows, cols);
      for (Eigen::Index i = 0; i < rows; ++i) {
        const nlohmann::json& row = AsArray(key, a[i]);
        if (static_cast<Eigen::Index>(row.size()) != cols)
          throw std::runtime_error(std::string("'") + key + "' has rows of different lengths");
        for (Eigen::Index k = 0; k < cols; ++k) m(i, k) = Number(key, row[k]);
      }
    }
  }
  void Law(MembraneLaw& law) {
    const std::string name = j_.at("law").get<std::string>();
    const double parameter = Number("law_parameter", j_.at("law_parameter"));
    LawFamily family;
    const bool known = ParseLawFamily(name, &family);
    if (known) law = MakeLaw(family, parameter);
    if (!known || (family == LawFamily::kNeoHookean && parameter != 1.0) || LawName(law) != name)
      throw std::runtime_error("law '" + name + "' with parameter " +
                               j_.at("law_parameter").dump() + " is not a membrane law");
  }
  template <class T>
  void Object(const char* key, T& v) {
    Reader r(j_.at(key));
    Fields(r, v);
  }
  template <class T>
  void Array(const char* key, std::vector<T>& v) {
    const nlohmann::json& a = AsArray(key, j_.at(key));
    v.assign(a.size(), T{});
    for (std::size_t i = 0; i < a.size(); ++i) {
      Reader r(a[i]);
      Fields(r, v[i]);
    }
  }

 private:
  static const nlohmann::json& AsArray(const char* key, const nlohmann::json& a) {
    if (!a.is_array()) throw std::runtime_error(std::string("'") + key + "' is not an array");
    return a;
  }
  static double Number(const char* key, const nlohmann::json& v) {
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (v == "inf") return std::numeric_limits<double>::infinity();
    if (v == "-inf") return -std::numeric_limits<double>::infinity();
    if (!v.is_number()) throw std::runtime_error(std::string("'") + key + "' is not a number");
    return v.get<double>();
  }
  template <class E>
  void Enum(const char* key, E* v, bool (*parse)(const std::string&, E*)) {
    const std::string name = j_.at(key).get<std::string>();
    if (!parse(name, v))
      throw std::runtime_error(std::string("'") + key + "': unknown name '" + name + "'");
  }
  const nlohmann::json& j_;
};

}  // namespace

nlohmann::json FitStateJson(const FittedCapsule& capsule, const std::string& input_fingerprint) {
  nlohmann::json j = Writer::Write(capsule);
  j["format"] = kFormatName;
  j["format_version"] = kFitStateVersion;
  j["tool_version"] = std::string(kToolName) + " " + ToolVersion();
  j["fingerprint"] = input_fingerprint;
  return j;
}

bool ParseFitState(const nlohmann::json& j, FittedCapsule* out, std::string* fingerprint,
                   std::string* error) {
  try {
    if (!j.is_object() || j.value("format", "") != kFormatName)
      throw std::runtime_error(std::string("not a ") + kFormatName);
    const int version = j.at("format_version").get<int>();
    if (version != kFitStateVersion)
      throw std::runtime_error("format version " + std::to_string(version) + ", expected " +
                               std::to_string(kFitStateVersion));
    FittedCapsule capsule;
    Reader r(j);
    Fields(r, capsule);
    std::string f = j.at("fingerprint").get<std::string>();
    *out = std::move(capsule);
    if (fingerprint) *fingerprint = std::move(f);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
}

nlohmann::json CapsuleSolutionJson(const CapsuleSolution& solution) {
  return Writer::Write(solution);
}

bool ParseCapsuleSolution(const nlohmann::json& j, CapsuleSolution* out, std::string* error) {
  try {
    CapsuleSolution s;
    Reader r(j);
    Fields(r, s);
    *out = std::move(s);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
}

bool WriteFitState(const std::string& path, const FittedCapsule& capsule,
                   const std::string& input_fingerprint, std::string* error) {
  return WriteFileAtomically(path, FitStateJson(capsule, input_fingerprint).dump(1) + "\n", error);
}

bool ReadFitState(const std::string& path, FittedCapsule* out, std::string* fingerprint,
                  std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot open";
    return false;
  }
  // parse(..., nullptr, false) gives a discarded value instead of throwing on malformed text.
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  std::string why = "not valid JSON (truncated?)";
  if (!j.is_discarded() && ParseFitState(j, out, fingerprint, &why)) return true;
  if (error) *error = path + ": " + why;
  return false;
}

}  // namespace capfit
