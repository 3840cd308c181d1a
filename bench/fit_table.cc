// The fit's speed and accuracy on the bundled example capsules (data/examples, made by
// `capfit synth`, truth in each folder's truth.json, which the fit never reads): for each capsule
// and law, the recovered alpha, law parameter and flow strength against the truth, the RMS
// distance, and the time and number of residual evaluations of one fit on one thread, as a
// markdown table (docs/results.md, "Speed and accuracy").
//
// Sample runs: build/bench/fit_table [--preset standard] [--laws sk] [--backend ceres]
//              [--profiles 3] [--threads 1] [--jacobian sensitivity|differences]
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
  std::string dir = CAPFIT_EXAMPLES_DIR, preset = "standard", laws = "sk", backend = "ceres",
              jacobian = "sensitivity";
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
  capfit::FitOptions o;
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
    }
  }
  return 0;
}
