#include "apps/command_args.h"

#include <algorithm>
#include <iostream>

#include "apps/exit_codes.h"
#include "data/atomic_file.h"
#include "forward/presets.h"

std::string g_command = "capfit";

int Fail(const std::string& what, int code) {
  std::cerr << g_command << ": " << what << "\n";
  return code;
}

int WriteOut(const std::string& path, const std::string& content) {
  std::string error;
  if (!path.empty() && !capfit::WriteFileAtomically(path, content, &error))
    return Fail(error, kIoError);
  return kOk;
}

// --wall-h in place of the preset's wall element length (the graded part grows from it). For a
// resolution study that wall is kept as given: a capsule's film check is off (no refinement).
void OverrideWallH(const SolveArgs& args, capfit::TubeOptions* tube,
                   capfit::CapsuleResolutionOptions* resolution) {
  if (args.wall_h <= 0.0) return;
  tube->wall_h = args.wall_h;
  tube->wall_h_max = std::max(tube->wall_h_max, args.wall_h);
  if (resolution) resolution->min_wall_h = 0.0;
}

capfit::MembraneLaw MakeLaw(const SolveArgs& a) {
  using capfit::LawFamily;
  LawFamily family = LawFamily::kSkalak;
  capfit::ParseLawFamily(a.law, &family);  // checked by CLI11
  return capfit::MakeLaw(family, family == LawFamily::kMooneyRivlin  ? a.psi
                                 : family == LawFamily::kEvansSkalak ? a.A
                                                                     : a.C);
}

// Maps the flags onto the solver options, validated.
bool SolverSetup(const SolveArgs& args, capfit::CapsuleSolverOptions* options, std::string* error) {
  options->tube.end_gap = args.end_gap;
  options->method =
      args.method == "explicit" ? capfit::SteadyMethod::kExplicit : capfit::SteadyMethod::kNewton;
  if (!capfit::ApplyPreset(args.preset, options, error)) return false;
  if (args.intervals > 0) {
    options->resolution.membrane_intervals = args.intervals;
    options->resolution.max_membrane_intervals =
        std::max(options->resolution.max_membrane_intervals, args.intervals);
  }
  OverrideWallH(args, &options->tube, &options->resolution);
  return options->IsValid(error);
}

// Maps the flags onto the solver options and the capsule parameters, both validated.
bool CapsuleSetup(const SolveArgs& args, double eps, capfit::CapsuleSolverOptions* options,
                  capfit::CapsuleParameters* p, std::string* error) {
  p->law = MakeLaw(args);
  p->alpha = args.alpha;
  p->size = args.size;
  p->eps = eps;
  p->bending = args.bending;
  return SolverSetup(args, options, error) && p->IsValid(error);
}

// "a,b,c" or "start:stop:step" (inclusive) -> values; false on a malformed list.
bool ParseList(const std::string& text, std::vector<double>* out) {
  out->clear();
  try {
    const std::size_t c1 = text.find(':');
    if (c1 != std::string::npos) {
      const std::size_t c2 = text.find(':', c1 + 1);
      if (c2 == std::string::npos) return false;
      const double a = std::stod(text.substr(0, c1)),
                   b = std::stod(text.substr(c1 + 1, c2 - c1 - 1)),
                   h = std::stod(text.substr(c2 + 1));
      if (!(h > 0.0) || b < a || (b - a) / h > 10000) return false;
      for (int k = 0; a + k * h <= b + 1e-9 * h; ++k) out->push_back(a + k * h);
    } else {
      std::size_t start = 0;
      while (start <= text.size()) {
        const std::size_t comma = text.find(',', start);
        const std::string item =
            text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        std::size_t used = 0;
        out->push_back(std::stod(item, &used));
        if (used != item.size()) return false;
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
  } catch (const std::exception&) {
    return false;
  }
  return !out->empty();
}

void AddCapsuleOptions(CLI::App* cmd, SolveArgs& a, const std::vector<std::string>& laws) {
  cmd->add_option("--law", a.law, "Membrane law: sk (Skalak), mr (Mooney-Rivlin), nh, es, rigid")
      ->check(CLI::IsMember(laws));
  cmd->add_option("--C", a.C, "Skalak C (K_s/G_s = 1 + 2C)");
  cmd->add_option("--A", a.A, "Evans-Skalak A (K_s/G_s = A)");
  cmd->add_option("--psi", a.psi, "Mooney-Rivlin Psi in [0, 1]");
  cmd->add_option("--alpha", a.alpha, "Pre-inflation alpha (0.03 is 3%)");
  cmd->add_option("--size", a.size, "a/R, the inflated radius over the tube radius")->required();
  cmd->add_option("--bending", a.bending, "Bending modulus B = B_s/(G_s R^2)");
  cmd->add_option("--preset", a.preset, "Resolution preset: fast, standard, fine, extra")
      ->check(CLI::IsMember(capfit::PresetNames()));
  cmd->add_option("--end-gap", a.end_gap, "Tube length beyond the object on each side, in R");
  cmd->add_flag("--json", a.json, "Print one JSON object");
}
