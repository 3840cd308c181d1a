// The fit's speed and accuracy on the bundled example capsules (data/examples, made by
// `capfit synth`, truth in each folder's truth.json, which the fit never reads): for each capsule
// and law, the recovered alpha, law parameter and flow strength against the truth, the RMS
// distance, and the time and number of residual evaluations of one fit on one thread, as a
// markdown table (docs/results.md, "Speed and accuracy"); then, per fit, where its time went
// (LawFit::work: the starts, the search, its Jacobians and the end-point test; the forward solves
// and sensitivities with their mean cost) and its floor: the starts plus one warm evaluation per
// iteration, what the fit would cost if its Jacobians were free (docs/results.md, "Where a fit's
// time goes").
//
// Sample runs: build/bench/fit_table [--preset standard] [--laws sk] [--backend ceres]
//              [--profiles 3] [--threads 1] [--jacobian differences|sensitivity]
//              [EXAMPLES_DIR]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/manifest.h"
#include "data/measured_capsule_io.h"
#include "inverse/fit.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  capfit::FitOptions o;
  std::string dir = CAPFIT_EXAMPLES_DIR, preset = "standard", laws = "sk", backend = "ceres",
              jacobian = capfit::ToString(o.jacobian);
  int profiles = 0, threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--preset") preset = next();
    else if (a == "--laws") laws = next();
    else if (a == "--backend") backend = next();
    else if (a == "--jacobian") jacobian = next();
    else if (a == "--profiles") profiles = std::stoi(next());
    else if (a == "--threads") threads = std::stoi(next());
    else dir = a;
  }
  o.preset = preset;
  o.backend = backend == "nlopt" ? capfit::FitBackend::kNlopt : capfit::FitBackend::kCeres;
  o.threads = threads;
  if (!capfit::ParseFitJacobian(jacobian, &o.jacobian)) {
    std::fprintf(stderr, "--jacobian: sensitivity or differences\n");
    return 2;
  }
  o.critical_route = false;
  std::vector<capfit::FitLaw> fit_laws;
  std::string error;
  if (!capfit::ParseFitLawList(laws, &fit_laws, &error)) {
    std::fprintf(stderr, "--laws: %s\n", error.c_str());
    return 2;
  }
  std::vector<fs::path> folders;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / capfit::kManifestName)) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  std::printf("preset %s, backend %s, jacobian %s, %d thread(s)%s\n\n", preset.c_str(),
              backend.c_str(), jacobian.c_str(), threads,
              profiles ? (", first " + std::to_string(profiles) + " profiles").c_str() : "");
  std::string breakdown =
      "| capsule | law | seconds | starts | search (its Jacobians) | end point | iterations | "
      "warm solves | s per warm solve | operators per solve | of which for E | sensitivities | "
      "s per sensitivity | operators per sensitivity | floor | the solves' time |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::printf("| capsule | truth | law | status | alpha (%%) | law parameter | G_s (N/m) or eps | rms (R) "
              "| evaluations | seconds |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const fs::path& folder : folders) {
    capfit::MeasuredCapsule c;
    std::vector<capfit::ReadError> errors;
    if (!capfit::LoadMeasuredCapsule(folder.string(), &c, &errors)) {
      std::printf("| %s | load failed: %s |\n", folder.filename().c_str(), errors[0].ToString().c_str());
      continue;
    }
    if (profiles > 0 && static_cast<int>(c.profiles.size()) > profiles) c.profiles.resize(profiles);
    nlohmann::json truth;
    std::ifstream(folder / "truth.json") >> truth;
    char t[160];
    std::snprintf(t, sizeof t, "%s, alpha %.1f%%%s", truth["law_label"].get<std::string>().c_str(),
                  100 * truth["alpha"].get<double>(),
                  truth.contains("G_s_N_per_m")
                      ? (", G_s " + std::to_string(truth["G_s_N_per_m"].get<double>())).c_str()
                      : "");
    for (capfit::FitLaw law : fit_laws) {
      const capfit::LawFit f = capfit::FitLawToCapsule(c, law, o);
      std::string flow;
      char buf[64];
      if (std::isfinite(f.shear_modulus)) {
        std::snprintf(buf, sizeof buf, "%.4g +- %.2g", f.shear_modulus, f.shear_modulus_error);
        flow = buf;
      } else {
        flow = "eps given";
      }
      std::printf("| %s | %s | %s | %s | %.2f +- %.2f | %s %.3g +- %.2g | %s | %.2e | %d | %.1f |\n",
                  folder.filename().c_str(), t, capfit::ToString(law), capfit::ToString(f.status),
                  100 * f.alpha, 100 * f.alpha_error, capfit::LawParameterName(law),
                  f.law_parameter, f.law_parameter_error, flow.c_str(), f.rms, f.evaluations,
                  f.wall_seconds);
      std::fflush(stdout);
      const capfit::FitWork& w = f.work;
      const auto per = [](double total, int count) { return count > 0 ? total / count : 0.0; };
      // Warm solves: those after the starts.
      const double warm =
          per(w.solve_seconds - w.start_solve_seconds, w.solves - w.start_solves);
      const double floor = w.start_seconds +
                           (w.iterations + 1) * static_cast<double>(c.profiles.size()) * warm;
      char row[700];
      std::snprintf(row, sizeof row,
                    "| %s | %s | %.1f | %.1f | %.1f (%.1f) | %.1f | %d | %d | %.3f | %.1f | %d | "
                    "%d | %.3f | %.1f | %.1f | %s |\n",
                    folder.filename().c_str(), capfit::ToString(law), f.wall_seconds,
                    w.start_seconds, w.search_seconds, w.jacobian_seconds, w.end_seconds,
                    w.iterations, w.solves - w.start_solves, warm,
                    per(w.solve_operator_evaluations, w.solves),
                    w.solve_cost.sensitivity_evaluations, w.sensitivities,
                    per(w.sensitivity_seconds, w.sensitivities),
                    per(w.sensitivity_operator_evaluations, w.sensitivities), floor,
                    w.solve_cost.BriefReport().c_str());
      breakdown += row;
    }
  }
  std::printf("\nWhere the time went (seconds; solves and sensitivities summed over threads)\n\n%s",
              breakdown.c_str());
  return 0;
}
